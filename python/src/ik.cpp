// ik(scene, target, ...): the tendon rest lengths that optimise a fingertip objective on the
// FEM equilibrium of a gripper scene inside the design's winch travel (`softdrone ik`).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "cancellable_model.hpp"
#include "ik_answer.hpp"
#include "interrupt.hpp"
#include "json_value.hpp"
#include "rom_handle.hpp"
#include "scene_state.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/ik/fem_fingertip_model.hpp"
#include "softdrone/ik/grasp_objective.hpp"
#include "softdrone/ik/rom_fingertip_model.hpp"
#include "softdrone/ik/rom_polish.hpp"
#include "softdrone/ik/scene_ik_setup.hpp"
#include "softdrone/ik/tendon_ik.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone::python {
namespace {

struct IkArgs {
  Eigen::Vector3d target;
  std::string objective, method, strategy;
  std::optional<Eigen::Vector3d> drone_position;
  std::optional<Eigen::Matrix4d> base_pose;
  std::optional<Eigen::Vector3d> body_acceleration;
  std::optional<Eigen::VectorXd> initial;
  int max_iterations;
  std::optional<RomArgument> rom;
  bool polish;
  bool full;
};

// As `softdrone ik`: four groups, the design's winch travel as bounds, the start inside it.
ik::IkProblem ik_problem(const FemScene& scene, const IkArgs& a) {
  ik::IkProblem p;
  p.objective = ik::objective_from_string(a.objective, "objective");
  p.target = a.target;
  if (a.base_pose) p.base.pose.matrix() = *a.base_pose;
  if (a.drone_position) p.base.pose.translation() = *a.drone_position;
  if (a.body_acceleration) p.base.acceleration = *a.body_acceleration;
  if (scene.design.empty())
    throw InputError("", "scene", "the IK needs a design scene (mesh.design) for the winch travel");
  ik::set_winch_travel(p, scene, load_finger_design(scene.design), "", a.initial, "initial");
  return p;
}

IkAnswer run_ik(SceneState& state, const IkArgs& a) {
  const ik::IkProblem problem = ik_problem(state.scene, a);
  ik::IkOptions options;
  options.method = ik::ik_method_from_string(a.method, "method");
  options.strategy = ik::ik_strategy_from_string(a.strategy, "strategy");
  if (a.max_iterations < 1) throw InputError("", "max_iterations", "must be >= 1");
  options.max_iterations = a.max_iterations;
  if (const std::optional<RomArgument> chosen = state.chosen_rom(a.rom, a.full)) {
    const std::shared_ptr<RomHandle> rom = rom_handle(*chosen, &state.scene);
    std::vector<RomCertificate> certificates;
    bool extrapolated = false;
    IkAnswer answer = run_interruptible([&](std::function<bool()> cancel) {
      ik::RomFingertipModel model(state.scene, *rom->model);
      CancellableModel stoppable(model, cancel);
      IkAnswer result{ik::solve_tendon_ik(stoppable, problem, options), 0, {}, {}};
      result.newton_iterations = model.newton_iterations();
      certificates = model.certificates();
      extrapolated = model.extrapolated();
      if (a.polish && result.result.usable()) {
        // On the scene's own solver: an Equilibrium of an earlier solve is stale afterwards.
        ++state.solves;
        const CancelHook hook(*state.solver, cancel);
        if (const auto p = ik::polish_on_full_model(state.scene, *state.solver, problem,
                                                    result.result.rest_lengths, model))
          result.polish = p->to_json();
      }
      return result;
    });
    answer.rom = rom_report(*rom, certificates, extrapolated);
    return answer;
  }
  if (a.polish) throw InputError("", "polish", "needs rom= (a reduced model to polish)");
  return run_interruptible([&](std::function<bool()> cancel) {
    ik::FemFingertipModel model(state.scene);
    const CancelHook hook(model.solver(), cancel);
    CancellableModel stoppable(model, cancel);
    IkAnswer answer{ik::solve_tendon_ik(stoppable, problem, options), 0, {}, {}};
    answer.newton_iterations = model.newton_iterations();
    return answer;
  });
}

}  // namespace

void bind_ik(py::module_& m) {
  py::class_<IkAnswer>(m, "IkResult", "The answer of ik()")
      .def_property_readonly(
          "status", [](const IkAnswer& a) { return a.result.status_name(); },
          "converged, max_iterations, ..., equilibrium_failed, solvable_edge")
      .def_property_readonly("converged", [](const IkAnswer& a) { return a.result.converged(); })
      .def_property_readonly(
          "rest_lengths_m", [](const IkAnswer& a) { return a.result.rest_lengths; }, "(4,) m")
      .def_property_readonly(
          "initial_rest_lengths_m", [](const IkAnswer& a) { return a.result.initial_rest_lengths; },
          "(4,) m, as used (clamped, slack taken up)")
      .def_property_readonly(
          "fingertips", [](const IkAnswer& a) { return a.result.fingertips; },
          "(F, 3) m, world frame, at rest_lengths_m")
      .def_property_readonly("objective", [](const IkAnswer& a) { return a.result.objective; })
      .def_property_readonly("initial_objective",
                             [](const IkAnswer& a) { return a.result.initial_objective; })
      .def_property_readonly(
          "kkt_error", [](const IkAnswer& a) { return a.result.kkt_error; },
          "projected gradient (NaN where not computed)")
      .def_property_readonly("iterations", [](const IkAnswer& a) { return a.result.iterations; })
      .def_property_readonly(
          "solves", [](const IkAnswer& a) { return a.result.solves; }, "equilibrium solves")
      .def_property_readonly("failed_trials",
                             [](const IkAnswer& a) { return a.result.failed_trials; })
      .def_readonly("newton_iterations", &IkAnswer::newton_iterations,
                    "Newton iterations of the forward model (ik() only; 0 in a grasp plan)")
      .def_property_readonly("time_s", [](const IkAnswer& a) { return a.result.time_s; })
      .def_property_readonly(
          "model", [](const IkAnswer& a) { return a.rom ? "rom" : "fem"; },
          "the forward model: fem, or rom (ik(..., rom=...))")
      .def_property_readonly(
          "rom",
          [](const IkAnswer& a) -> py::object { return a.rom ? python_value(*a.rom) : py::none(); },
          "on the reduced model, the full model's certificate of the answer (dict, as `softdrone "
          "ik --rom --json`'s rom); None otherwise")
      .def_property_readonly(
          "polish",
          [](const IkAnswer& a) -> py::object {
            return a.polish ? python_value(*a.polish) : py::none();
          },
          "with polish=True, the full FEM at the answer from the reduced state: status, "
          "iterations, residual, solve_s, fingertip_shift_m, rom_objective, objective, "
          "objective_change, fingertips (as `softdrone ik --rom --polish --json`'s polish)")
      .def_property_readonly("report", [](const IkAnswer& a) { return a.result.brief_report(); });
  m.def(
      "ik",
      [](SceneState& scene, const Eigen::Vector3d& target, const std::string& objective,
         std::optional<Eigen::Vector3d> drone_position, std::optional<Eigen::Matrix4d> base_pose,
         std::optional<Eigen::Vector3d> body_acceleration, const std::string& method,
         const std::string& strategy, std::optional<Eigen::VectorXd> initial, int max_iterations,
         std::optional<RomArgument> rom, bool polish, bool full) {
        return run_ik(scene,
                      {target, objective, method, strategy, drone_position, base_pose,
                       body_acceleration, initial, max_iterations, std::move(rom), polish, full});
      },
      py::arg("scene"), py::arg("target"), py::arg("objective") = "grasp",
      py::arg("drone_position") = py::none(), py::arg("base_pose") = py::none(),
      py::arg("body_acceleration") = py::none(), py::arg("method") = "ipopt",
      py::arg("strategy") = "trust-region", py::arg("initial") = py::none(),
      py::arg("max_iterations") = 200, py::arg("rom") = py::none(), py::arg("polish") = false,
      py::arg("full") = false,
      "Rest lengths l* optimising OBJECTIVE (grasp | approach-c1 | approach-c2) for the target "
      "centroid TARGET ((3,), m, world) with the drone at DRONE_POSITION ((3,), m, level) or "
      "BASE_POSE (4 x 4), inside the scene design's winch travel, from INITIAL ((4,), m; "
      "default the scene's); the equilibria on the reduced model ROM (a ReducedModel or a ROM "
      "file) "
      "if given, with POLISH the full FEM's equilibrium at the answer afterwards (on the scene's "
      "solver). Releases the GIL; Ctrl-C raises KeyboardInterrupt.");
}

}  // namespace softdrone::python
