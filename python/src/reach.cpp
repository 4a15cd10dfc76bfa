// reach(design, ...): the FEM reach sweep of one finger (the `fem` part of `softdrone reach
// --model fem`): flexors shortened from slack in continuation steps, per step the fingertip,
// reach, joint angles and tension, plus the fingertip stiffness of the straight finger.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "interrupt.hpp"
#include "json_value.hpp"
#include "softdrone/geometry/study_design.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/metrics/fem_reach.hpp"
#include "softdrone/metrics/reach_study.hpp"

namespace softdrone::python {
namespace {

// Per-step arrays of a sweep, shape (S,) or (S, 3).
Eigen::VectorXd per_step(const FemReachResult& r, double (*value)(const FemReachStep&)) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(r.steps.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = value(r.steps[static_cast<std::size_t>(i)]);
  return v;
}

Eigen::MatrixXd per_step3(const FemReachResult& r, Eigen::Vector3d (*value)(const FemReachStep&)) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(r.steps.size()), 3);
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    m.row(i) = value(r.steps[static_cast<std::size_t>(i)]).transpose();
  return m;
}

struct ReachArgs {
  int steps;
  double edge_length;
  int element_order;
  bool gravity;
  bool fingertip_stiffness;
  double flexor_rest_length_end;
  double tendon_stiffness;
  bool self_contact;
  std::optional<double> tolerance;
};

FemReachResult reach(const StudyDesign& design, const ReachArgs& a) {
  FemReachOptions o;
  o.steps = a.steps;
  o.meshing.edge_length = a.edge_length;
  o.element_order = a.element_order;
  o.gravity = a.gravity;
  o.fingertip_stiffness = a.fingertip_stiffness;
  o.flexor_rest_length_end = a.flexor_rest_length_end;
  o.tendon_stiffness = a.tendon_stiffness;
  o.self_contact.enabled = a.self_contact;
  if (a.tolerance) o.solver.tolerance = *a.tolerance;
  std::string error;
  if (!o.is_valid(&error)) throw InputError("", "reach options", error);
  o.meshing.validate();
  return run_interruptible([&](std::function<bool()> cancel) {
    o.cancelled = cancel;
    o.solver.cancel = cancel;
    return fem_reach(design.finger, o);
  });
}

}  // namespace

void bind_reach(py::module_& m) {
  py::class_<FemReachResult>(m, "Reach", "A FEM reach sweep of finger 0 (docs/reach.md)")
      .def_property_readonly(
          "status", [](const FemReachResult& r) { return std::string(to_string(r.status)); },
          "ok, newton_failed or cancelled")
      .def_property_readonly(
          "stop_reason",
          [](const FemReachResult& r) { return std::string(to_string(r.stop_reason)); },
          "contact, joint_limit, rest_length_limit, newton_failed, cancelled")
      .def_readonly("nodes", &FemReachResult::nodes)
      .def_readonly("tets", &FemReachResult::tets)
      .def_readonly("seconds", &FemReachResult::seconds, "s, the sweep without meshing")
      .def_readonly("workspace_m2", &FemReachResult::workspace, "m^2 swept by base-to-tip")
      .def_readonly("fingertip_stiffness_n_per_m", &FemReachResult::fingertip_stiffness,
                    "N/m of the straight finger (NaN unless fingertip_stiffness=True)")
      .def_readonly("max_path_distance_m", &FemReachResult::max_path_distance)
      .def_readonly("rms_path_distance_m", &FemReachResult::rms_path_distance)
      .def_readonly("max_reach_difference_m", &FemReachResult::max_reach_difference)
      .def_readonly("max_tip_offplane_m", &FemReachResult::max_tip_offplane)
      .def_readonly("final_joint1_rad", &FemReachResult::final_joint1)
      .def_property_readonly(
          "base_m", [](const FemReachResult& r) { return Eigen::Vector3d(r.base); },
          "mounting-face centre (3,), gripper frame")
      .def_property_readonly(
          "flexor_rest_length_m",
          [](const FemReachResult& r) {
            return per_step(r, [](const FemReachStep& s) { return s.flexor_rest_length; });
          },
          "(S,) m, per converged step (the straight rest state first)")
      .def_property_readonly(
          "reach_m",
          [](const FemReachResult& r) {
            return per_step(r, [](const FemReachStep& s) { return s.reach; });
          },
          "(S,) m, |tip - base|")
      .def_property_readonly(
          "flexor_tension_n",
          [](const FemReachResult& r) {
            return per_step(r, [](const FemReachStep& s) { return s.flexor_tension; });
          },
          "(S,) N, mean of the two flexors")
      .def_property_readonly(
          "tips_m",
          [](const FemReachResult& r) {
            return per_step3(r, [](const FemReachStep& s) { return Eigen::Vector3d(s.tip); });
          },
          "(S, 3) m, fingertip in the gripper frame")
      .def_property_readonly(
          "joint_angles_rad",
          [](const FemReachResult& r) {
            return per_step3(r,
                             [](const FemReachStep& s) { return Eigen::Vector3d(s.joint_angles); });
          },
          "(S, 3) rad, equivalent joint angles, closing positive")
      .def(
          "to_json", [](const FemReachResult& r) { return python_value(fem_reach_json(r)); },
          "The `fem` object of `softdrone reach --model fem --json` (degrees where it says so)");
  m.def(
      "reach",
      [](const StudyDesign& design, int steps, double edge_length_m, int element_order,
         bool gravity, bool fingertip_stiffness, double flexor_rest_length_end_m,
         double tendon_stiffness_n_per_m, bool self_contact, std::optional<double> tolerance) {
        return reach(design,
                     {steps, edge_length_m, element_order, gravity, fingertip_stiffness,
                      flexor_rest_length_end_m, tendon_stiffness_n_per_m, self_contact, tolerance});
      },
      py::arg("design"), py::arg("steps") = 30, py::arg("edge_length_m") = kDefaultEdgeLength,
      py::arg("element_order") = kDefaultElementOrder, py::arg("gravity") = false,
      py::arg("fingertip_stiffness") = false, py::arg("flexor_rest_length_end_m") = 0.0,
      py::arg("tendon_stiffness_n_per_m") = 1.0e4, py::arg("self_contact") = true,
      py::arg("tolerance") = py::none(),
      "The FEM reach sweep of DESIGN's finger 0 (meshes it first; the material is the sweep's "
      "default, Dragon Skin 30). flexor_rest_length_end_m <= 0: the design's rest_length_min. "
      "Releases the GIL; Ctrl-C raises KeyboardInterrupt.");
}

}  // namespace softdrone::python
