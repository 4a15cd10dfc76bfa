// plan_grasp(plan): the open-loop grasp plan of a plan file (`softdrone plan-grasp`): t_a, the
// IKs at t_a and t_g, the tendon schedule (evaluated on numpy arrays) and its byte stream. The
// FEM scene of the plan, or without one the kinematic stand-in, as the CLI chooses.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>

#include "bindings.hpp"
#include "cancellable_model.hpp"
#include "ik_answer.hpp"
#include "interrupt.hpp"
#include "json_value.hpp"
#include "rom_handle.hpp"
#include "scene_state.hpp"
#include "softdrone/ik/scene_ik_setup.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/scene/scene_file.hpp"

namespace softdrone::python {
namespace {

struct Plan {
  ik::GraspPlanSpec spec;
  ik::GraspPlan plan;
  std::string model;                  // "fem", "rom" or "kinematic"
  std::optional<nlohmann::json> rom;  // on a reduced model, its report of the grasp IK's answer
};

Plan plan_grasp(const std::filesystem::path& path, bool full) {
  Plan p;
  p.spec = ik::load_grasp_plan(path);
  std::optional<FemScene> scene;
  if (p.spec.scene_path) {
    const py::gil_scoped_release release;  // meshing
    scene = load_fem_scene(*p.spec.scene_path);
  }
  ik::choose_plan_rom(p.spec, scene, full);
  std::shared_ptr<RomHandle> rom;
  if (p.spec.rom_path) rom = read_rom(*p.spec.rom_path, scene ? &*scene : nullptr);
  std::vector<RomCertificate> certificates;
  bool extrapolated = false;
  p.plan = run_interruptible([&](std::function<bool()> cancel) {
    const ik::GraspPlanModel model =
        ik::grasp_plan_model(p.spec, scene, rom ? rom->model.get() : nullptr);
    p.model = model.name;
    std::optional<CancelHook> hook;
    if (model.fem) hook.emplace(model.fem->solver(), cancel);
    CancellableModel stoppable(*model.model, cancel);
    ik::GraspPlan plan = ik::plan_grasp(p.spec, stoppable);
    if (model.reduced) {
      certificates = model.reduced->certificates();
      extrapolated = model.reduced->extrapolated();
    }
    return plan;
  });
  if (rom) p.rom = rom_report(*rom, certificates, extrapolated);
  return p;
}

const ik::TendonSchedule& schedule_of(const Plan& p) {
  if (!p.plan.schedule)
    throw ComputationError("the grasp plan's IK failed: it has no schedule (status ik_failed)");
  return *p.plan.schedule;
}

// l(t) at every time of T: shape T's shape plus (4,).
py::array_t<double> rest_lengths_at(const Plan& p, const py::array_t<double>& t) {
  const ik::TendonSchedule& s = schedule_of(p);
  const py::array_t<double, py::array::c_style | py::array::forcecast> times(t);
  std::vector<py::ssize_t> shape(times.shape(), times.shape() + times.ndim());
  shape.push_back(4);
  py::array_t<double> out(shape);
  double* values = out.mutable_data();
  for (py::ssize_t i = 0; i < times.size(); ++i) {
    const Eigen::VectorXd l = s.at(times.data()[i]);
    for (int k = 0; k < 4; ++k) values[4 * i + k] = l[k];
  }
  return out;
}

}  // namespace

void bind_grasp_plan(py::module_& m) {
  py::class_<Plan>(m, "GraspPlan", "An open-loop grasp plan (docs/ik.md)")
      .def_property_readonly(
          "status", [](const Plan& p) { return std::string(ik::to_string(p.plan.status)); },
          "converged, solvable_edge or ik_failed")
      .def_readonly("model", &Plan::model, "fem, rom (the plan's \"rom\") or kinematic")
      .def_property_readonly(
          "rom",
          [](const Plan& p) -> py::object { return p.rom ? python_value(*p.rom) : py::none(); },
          "on a reduced model, the full model's certificate of the grasp IK's answer (dict, as "
          "`softdrone plan-grasp --json`'s rom); None otherwise")
      .def_property_readonly("t_a_s", [](const Plan& p) { return p.plan.approach_time.t_a; })
      .def_property_readonly("t_g_s", [](const Plan& p) { return p.spec.grasp_time; })
      .def_property_readonly("t_f_s", [](const Plan& p) { return p.spec.final_time; })
      .def_property_readonly("leading_fingers",
                             [](const Plan& p) {
                               return p.plan.approach_time.leading_pair == 0
                                          ? std::vector<int>{0, 1}
                                          : std::vector<int>{2, 3};
                             })
      .def_property_readonly("initial_rest_lengths_m",
                             [](const Plan& p) { return p.spec.initial_rest_lengths; })
      .def_property_readonly(
          "approach",
          [](const Plan& p) {
            return IkAnswer{p.plan.approach, 0, {}, {}};
          },
          "the IK at t_a (IkResult)")
      .def_property_readonly(
          "grasp",
          [](const Plan& p) {
            return IkAnswer{p.plan.grasp, 0, {}, {}};
          },
          "the IK at t_g (IkResult)")
      .def_property_readonly("j_tendon_m_s", [](const Plan& p) { return p.plan.j_tendon; })
      .def_property_readonly("time_s", [](const Plan& p) { return p.plan.time_s; })
      .def("rest_lengths", &rest_lengths_at, py::arg("t"),
           "The schedule l(t) (m) at times T (any shape, s): shape T.shape + (4,)")
      .def(
          "setpoints",
          [](const Plan& p) {
            const std::vector<std::uint8_t> b =
                ik::encode_schedule(schedule_of(p), p.spec.stream_rate_hz);
            return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
          },
          "The microcontroller byte stream (setpoints.bin of `softdrone plan-grasp`)");
  m.def("plan_grasp", &plan_grasp, py::arg("plan"), py::arg("full") = false,
        "Plans the grasp of a plan file (its FEM scene, on the reduced model its \"rom\" or its "
        "scene's names unless FULL, or the kinematic stand-in without a scene); writes nothing. "
        "Releases the GIL; Ctrl-C raises KeyboardInterrupt.");
}

}  // namespace softdrone::python
