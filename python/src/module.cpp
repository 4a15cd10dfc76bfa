// The `softdrone` Python module: numpy in and out, SI units; each area registers itself.
#include "bindings.hpp"

PYBIND11_MODULE(softdrone, m) {
  using namespace softdrone::python;
  m.doc() =
      "softdrone: design and analysis of a quadrotor with a tendon-driven soft gripper.\n"
      "Lengths in m, angles in rad unless a name ends in _deg, forces in N, stiffness in N/m.";
  m.attr("__version__") = SOFTDRONE_VERSION;
  bind_errors(m);
  bind_design(m);
  bind_mesh(m);
  bind_reduced_model(m);
  bind_scene(m);
  bind_rom_training(m);
  bind_reach(m);
  bind_ik(m);
  bind_grasp_plan(m);
  bind_trajectory(m);
  bind_simulate(m);
  bind_stability(m);
  bind_mold(m);
  bind_study(m);
  bind_bench(m);
}
