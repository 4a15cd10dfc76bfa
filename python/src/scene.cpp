// Scene and Equilibrium: a scene file read once (meshed once), solved any number of times by
// the same EquilibriumSolver (the CLI's `softdrone solve`), each answer as numpy views of the
// Equilibrium's own arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>

#include "bindings.hpp"
#include "interrupt.hpp"
#include "json_value.hpp"
#include "rom_handle.hpp"
#include "scene_state.hpp"
#include "softdrone/fem/equilibrium_output.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/scene/scene_file.hpp"

namespace softdrone::python {
namespace {

using Ref = py::return_value_policy;

std::shared_ptr<SceneState> load_scene(const std::filesystem::path& path) {
  auto state = std::make_shared<SceneState>();
  const py::gil_scoped_release release;  // meshing (CGAL) polls nothing: not interruptible
  state->scene = load_fem_scene(path);
  state->solver = std::make_unique<EquilibriumSolver>(state->scene);
  return state;
}

// A scene object built in Python (the scene file's keys); paths in it relative to BASE_DIR.
std::shared_ptr<SceneState> scene_from_dict(const py::dict& scene,
                                            const std::filesystem::path& base_dir) {
  const std::string text =
      py::str(py::module_::import("json").attr("dumps")(scene, py::arg("allow_nan") = false));
  JsonReader reader(nlohmann::json::parse(text), base_dir / "<dict>");
  auto state = std::make_shared<SceneState>();
  const py::gil_scoped_release release;
  state->scene = read_fem_scene(reader);
  state->solver = std::make_unique<EquilibriumSolver>(state->scene);
  return state;
}

Eigen::Isometry3d pose_from(const std::optional<Eigen::Matrix4d>& pose,
                            const Eigen::Isometry3d& fallback) {
  if (!pose) return fallback;
  Eigen::Isometry3d x;
  x.matrix() = *pose;
  return x;
}

// The answer of the full model (SOLVER's last solve) into E.
void full_answer(const std::shared_ptr<SceneState>& state, const Eigen::VectorXd& l,
                 const Eigen::Isometry3d& pose, const Eigen::Vector3d& acceleration,
                 const std::optional<Eigen::MatrixXd>& warm_start, Equilibrium& e) {
  EquilibriumSolver& solver = *state->solver;
  solver.set_body_acceleration(acceleration);
  e.summary = run_interruptible([&](std::function<bool()> cancel) {
    const CancelHook hook(solver, std::move(cancel));
    return solver.solve(l, pose, warm_start ? &*warm_start : nullptr);
  });
  e.positions = solver.positions();
  e.tendon_tensions = solver.tendon_tensions();
}

// The answer of ROM's reduced scene into E, with its certificate (`solve --rom`).
void reduced_answer(const std::shared_ptr<SceneState>& state, const RomHandle& rom,
                    const Eigen::VectorXd& l, const Eigen::Isometry3d& pose,
                    const Eigen::Vector3d& acceleration, Equilibrium& e) {
  std::vector<RomCertificate> certificates;
  bool extrapolated = false;
  e.summary = run_interruptible([&](std::function<bool()>) {  // milliseconds: nothing to poll
    ReducedScene& reduced = state->reduced_scene(rom);
    reduced.set_body_acceleration(acceleration);
    const SolveSummary s = reduced.solve(l, pose);
    e.positions = reduced.positions();
    e.tendon_tensions = reduced.tendon_tensions();
    certificates = reduced.certificates();
    extrapolated = reduced.extrapolated();
    return s;
  });
  e.rom = rom_report(rom, certificates, extrapolated);
}

Equilibrium solve(const std::shared_ptr<SceneState>& state,
                  std::optional<Eigen::VectorXd> rest_lengths,
                  std::optional<Eigen::Vector3d> body_acceleration,
                  std::optional<Eigen::Matrix4d> base_pose,
                  std::optional<Eigen::MatrixXd> warm_start, std::optional<RomArgument> rom_given,
                  bool full) {
  const std::optional<RomArgument> rom = state->chosen_rom(rom_given, full);
  const EquilibriumSolver& solver = *state->solver;
  const Eigen::VectorXd l = rest_lengths ? *rest_lengths : state->scene.rest_lengths;
  if (l.size() != solver.num_groups())
    throw InputError("", "rest_lengths",
                     "expected " + std::to_string(solver.num_groups()) + " rest lengths (m), got " +
                         std::to_string(l.size()));
  if (rom && warm_start)
    throw InputError("", "warm_start",
                     "the reduced model starts from its own last answer; give no warm_start");
  const Eigen::Isometry3d pose = pose_from(base_pose, state->scene.base_pose);
  const Eigen::Vector3d a = body_acceleration ? *body_acceleration : state->scene.body_acceleration;
  Equilibrium e;
  e.state = state;
  e.rest_lengths = l;
  if (rom) {
    reduced_answer(state, *rom_handle(*rom, &state->scene), l, pose, a, e);
  } else {
    full_answer(state, l, pose, a, warm_start, e);
  }
  e.solve = ++state->solves;
  const std::vector<int> tips = solver.fingertips();
  e.fingertip_nodes = tips;
  e.fingertips = solver.fingertip_positions(e.positions);
  return e;
}

void bind_equilibrium(py::module_& m) {
  py::class_<Equilibrium>(m, "Equilibrium", "One answer of Scene.solve")
      .def_property_readonly(
          "status", [](const Equilibrium& e) { return std::string(to_string(e.summary.status)); },
          "converged, max_iterations, line_search_failed, "
          "factorization_failed, inverted_input, stalled, time_limit, cancelled")
      .def_property_readonly("converged",
                             [](const Equilibrium& e) { return e.summary.converged(); })
      .def_property_readonly(
          "model", [](const Equilibrium& e) { return e.rom ? "rom" : "fem"; },
          "fem (the full model) or rom (a reduced answer)")
      .def_property_readonly(
          "rom",
          [](const Equilibrium& e) -> py::object {
            return e.rom ? python_value(*e.rom) : py::none();
          },
          "a reduced answer's report (dict, as `softdrone solve --rom --json`'s rom: file, "
          "certificate_residual, certificate_min_volume_ratio, extrapolated, modes, "
          "sampled_elements); None for the full model")
      .def_property_readonly(
          "iterations", [](const Equilibrium& e) { return e.summary.iterations; },
          "Newton iterations (all bodies' worst)")
      .def_property_readonly(
          "residual", [](const Equilibrium& e) { return e.summary.residual; },
          "|grad E| / load scale (relative force residual)")
      .def_property_readonly("load_scale_n",
                             [](const Equilibrium& e) { return e.summary.load_scale; })
      .def_property_readonly("factorizations",
                             [](const Equilibrium& e) { return e.summary.factorizations; })
      .def_property_readonly("continuation_steps",
                             [](const Equilibrium& e) { return e.summary.continuation_steps; })
      .def_property_readonly(
          "solve_s", [](const Equilibrium& e) { return e.summary.solve_seconds; },
          "s, wall time of the solve")
      .def_property_readonly(
          "positions", [](const Equilibrium& e) -> const Eigen::MatrixXd& { return e.positions; },
          Ref::reference_internal, "deformed nodes (N, 3) float64, m, world frame, assembled")
      .def_property_readonly(
          "fingertips", [](const Equilibrium& e) -> const Eigen::MatrixXd& { return e.fingertips; },
          Ref::reference_internal, "fingertip positions (F, 3) float64, m")
      .def_property_readonly(
          "fingertip_nodes",
          [](const Equilibrium& e) {
            return py::array_t<int>(static_cast<py::ssize_t>(e.fingertip_nodes.size()),
                                    e.fingertip_nodes.data());
          },
          "assembled node index of each fingertip, (F,) int32")
      .def_property_readonly(
          "tendon_tensions",
          [](const Equilibrium& e) -> const Eigen::VectorXd& { return e.tendon_tensions; },
          Ref::reference_internal, "tension of every tendon (T,) float64, N")
      .def_property_readonly(
          "rest_lengths",
          [](const Equilibrium& e) -> const Eigen::VectorXd& { return e.rest_lengths; },
          Ref::reference_internal, "the rest length of each group solved for (G,), m")
      .def("actuator_jacobian", &actuator_jacobian,
           "dY/dl (3N, G) float64 at this equilibrium (node-major rows x0 y0 z0 x1 ...); "
           "RuntimeError unless converged to a strict minimum or if the scene was solved since")
      .def("save", &save_equilibrium, py::arg("path"),
           "Writes the HDF5 result file of `softdrone solve --out` (atomically)")
      .def("__repr__", [](const Equilibrium& e) {
        return "Equilibrium(status='" + std::string(to_string(e.summary.status)) +
               "', iterations=" + std::to_string(e.summary.iterations) + ")";
      });
}

}  // namespace

void bind_scene(py::module_& m) {
  bind_equilibrium(m);
  py::class_<SceneState, std::shared_ptr<SceneState>>(m, "Scene",
                                                      "A scene file, meshed and ready to solve")
      .def_static("load", &load_scene, py::arg("path"),
                  "Reads a scene file (docs/fem.md); ValueError names the file and field")
      .def_static("from_dict", &scene_from_dict, py::arg("scene"), py::arg("base_dir") = ".",
                  "A scene from a dict with a scene file's keys (paths in it relative to "
                  "BASE_DIR); ValueError names the field")
      .def_property_readonly("num_bodies",
                             [](const SceneState& s) { return s.solver->num_bodies(); })
      .def_property_readonly("num_nodes", [](const SceneState& s) { return s.solver->num_nodes(); })
      .def_property_readonly(
          "num_groups", [](const SceneState& s) { return s.solver->num_groups(); },
          "actuators: one rest length each")
      .def_property_readonly(
          "body_offsets", [](const SceneState& s) { return s.solver->body_offsets(); },
          "first assembled node of each body, then num_nodes")
      .def_property_readonly(
          "rest_lengths",
          [](const SceneState& s) -> const Eigen::VectorXd& { return s.scene.rest_lengths; },
          Ref::reference_internal, "the scene file's rest lengths (G,), m")
      .def_property_readonly(
          "body_acceleration",
          [](const SceneState& s) { return Eigen::Vector3d(s.scene.body_acceleration); },
          "the scene file's base acceleration (3,), m/s^2, world")
      .def_property_readonly(
          "design", [](const SceneState& s) { return s.scene.design; },
          "the design file of a design scene (empty otherwise)")
      .def_property_readonly(
          "rom", [](const SceneState& s) { return s.scene.rom; },
          "the scene's \"rom\": the reduced model solve() and ik() use unless full=True (empty: "
          "none)")
      .def(
          "rest_positions", [](const SceneState& s) { return s.solver->rest_positions(); },
          "rest nodes (N, 3) float64, m, base frame, assembled")
      .def("solve", &solve, py::arg("rest_lengths") = py::none(),
           py::arg("body_acceleration") = py::none(), py::arg("base_pose") = py::none(),
           py::arg("warm_start") = py::none(), py::arg("rom") = py::none(), py::arg("full") = false,
           "Equilibrium for REST_LENGTHS ((G,), m; default the scene's) with the base "
           "accelerating at BODY_ACCELERATION ((3,), m/s^2, world; default the scene's), the "
           "base at BASE_POSE (4 x 4, world from base; default the scene's), from WARM_START "
           "((N, 3), m; default rest); on the reduced model ROM (a ReducedModel or a ROM file) if "
           "given or named by the scene's \"rom\" (unless FULL), certified by the full model. "
           "Releases the GIL; Ctrl-C raises "
           "KeyboardInterrupt.");
}

}  // namespace softdrone::python
