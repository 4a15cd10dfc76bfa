// _timed_cpp_solves(scene, repetitions): the C++ call Scene.solve wraps, EquilibriumSolver::solve
// on the scene's own solver, timed in C++ (no binding per call), for the binding's overhead
// benchmark (python/bench/bench_solve_overhead.py).
#include <pybind11/stl.h>

#include <chrono>

#include "bindings.hpp"
#include "scene_state.hpp"

namespace softdrone::python {

void bind_bench(py::module_& m) {
  m.def(
      "_timed_cpp_solves",
      [](SceneState& state, int repetitions) {
        std::vector<double> seconds;
        const py::gil_scoped_release release;
        EquilibriumSolver& solver = *state.solver;
        solver.set_body_acceleration(state.scene.body_acceleration);
        for (int r = 0; r < repetitions; ++r) {
          const auto start = std::chrono::steady_clock::now();
          solver.solve(state.scene.rest_lengths, state.scene.base_pose);
          seconds.push_back(
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        }
        ++state.solves;  // the scene's last Equilibrium is not its solver's state any more
        return seconds;
      },
      py::arg("scene"), py::arg("repetitions"),
      "Wall seconds of REPETITIONS EquilibriumSolver::solve calls on SCENE's solver with its "
      "file's loads, timed in C++ (for the binding overhead benchmark)");
}

}  // namespace softdrone::python
