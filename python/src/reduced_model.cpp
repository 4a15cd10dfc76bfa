// ReducedModel and train_rom(): a finger's reduced-order model (`softdrone rom train`,
// docs/rom.md), read from its file or trained from a scene; Scene.solve and ik() take it as rom=.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "interrupt.hpp"
#include "json_value.hpp"
#include "rom_handle.hpp"
#include "scene_state.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/rom/rom_choice.hpp"
#include "softdrone/rom/rom_report.hpp"
#include "softdrone/rom/rom_training.hpp"

namespace softdrone::python {

std::shared_ptr<RomHandle> read_rom(const std::filesystem::path& path, const FemScene* scene) {
  auto handle = std::make_shared<RomHandle>();
  const py::gil_scoped_release release;
  if (path == kAutoRom) {
    if (scene == nullptr)
      throw InputError("", "rom", "\"auto\" needs the scene whose finger the model is for");
    LoadedRom loaded = load_rom(kAutoRom, *scene, log_info);
    handle->path = loaded.file;
    handle->model = std::move(loaded.model);
    return handle;
  }
  handle->path = path;
  handle->model = std::make_shared<const ReducedModel>(read_reduced_model(path));
  return handle;
}

std::shared_ptr<RomHandle> rom_handle(const RomArgument& rom, const FemScene* scene) {
  if (const auto* handle = std::get_if<std::shared_ptr<RomHandle>>(&rom)) return *handle;
  return read_rom(std::get<std::filesystem::path>(rom), scene);
}

nlohmann::json rom_report(const RomHandle& rom, const std::vector<RomCertificate>& certificates,
                          bool extrapolated) {
  if (extrapolated &&
      PyErr_WarnEx(PyExc_RuntimeWarning,
                   "the loads leave the reduced model's training box (extrapolated)", 1) != 0)
    throw py::error_already_set();
  return rom_answer_report(rom.path.string(), *rom.model, certificates, extrapolated);
}

namespace {

struct TrainArgs {
  int samples, validation, modes;
  double max_acceleration, ecsw_tolerance, sample_time_limit_s;
  bool ecsw_per_snapshot, tangent_snapshots, energy_norm_pod;
  std::optional<std::pair<double, double>> rest_length_range;
  std::optional<std::function<void(const std::string&)>> progress;
};

// Trains SCENE's finger into OUT (written atomically, nothing if interrupted or failed).
std::shared_ptr<RomHandle> train(const SceneState& scene, const std::filesystem::path& out,
                                 const TrainArgs& a) {
  RomTrainingOptions o;
  o.samples = a.samples;
  o.validation = a.validation;
  o.modes = a.modes;
  o.max_acceleration = a.max_acceleration;
  o.ecsw_tolerance = a.ecsw_tolerance;
  o.ecsw_per_snapshot = a.ecsw_per_snapshot;
  o.sample_time_limit_s = a.sample_time_limit_s;
  o.tangent_snapshots = a.tangent_snapshots;
  o.energy_norm_pod = a.energy_norm_pod;
  set_rest_length_box(o, scene.scene, a.rest_length_range, "rest_length_range");
  std::optional<py::error_already_set> callback_error;
  auto handle = std::make_shared<RomHandle>();
  handle->path = out;
  handle->model = run_interruptible([&](std::function<bool()> cancel) {
    o.cancel = [&, cancel] { return callback_error.has_value() || cancel(); };
    if (a.progress) {
      o.progress = [&](const std::string& line) {
        const py::gil_scoped_acquire gil;
        try {
          (*a.progress)(line);
        } catch (py::error_already_set& e) {
          if (!callback_error) callback_error = std::move(e);
        }
      };
    }
    try {
      auto model = std::make_shared<const ReducedModel>(train_reduced_model(scene.scene, o));
      write_reduced_model(out, *model);
      return model;
    } catch (const ComputationError&) {
      if (callback_error) return std::shared_ptr<const ReducedModel>();
      throw;
    }
  });
  if (callback_error) throw *callback_error;
  return handle;
}

py::dict training_box(const RomHandle& h) {
  const RomTrainingBox& b = h.model->box;
  py::dict d;
  d["rest_length_min_m"] = b.rest_length_min;
  d["rest_length_max_m"] = b.rest_length_max;
  d["gravity_m_s2"] = Eigen::Vector3d(b.gravity);
  d["max_acceleration_m_s2"] = b.max_acceleration;
  return d;
}

}  // namespace

void bind_reduced_model(py::module_& m) {
  using Ref = py::return_value_policy;
  py::class_<RomHandle, std::shared_ptr<RomHandle>>(
      m, "ReducedModel", "A finger's reduced-order model (a ROM file of `softdrone rom train`)")
      .def_static(
          "load", [](const std::filesystem::path& path) { return read_rom(path); }, py::arg("path"),
          "Reads a ROM file (docs/rom.md); ValueError names the file")
      .def_property_readonly("path", [](const RomHandle& h) { return h.path; })
      .def_property_readonly("modes", [](const RomHandle& h) { return h.model->modes(); })
      .def_property_readonly(
          "fingerprint", [](const RomHandle& h) { return h.model->fingerprint; },
          "of the finger it was trained on (mesh, material, tendons, pins, contact)")
      .def_property_readonly(
          "basis", [](const RomHandle& h) -> const Eigen::MatrixXd& { return h.model->basis; },
          Ref::reference_internal,
          "POD modes (3N, r) float64, finger-frame displacements, node-major rows")
      .def_property_readonly(
          "summary", [](const RomHandle& h) { return python_value(h.model->summary()); },
          "sizes and errors against the full FEM (dict, as `softdrone rom train --json`)")
      .def_property_readonly(
          "training_box", &training_box,
          "the loads it was trained over: rest lengths per tendon (m), the nominal effective "
          "gravity (base frame) and the acceleration bound around it")
      .def("__repr__", [](const RomHandle& h) {
        return "ReducedModel('" + h.path.string() + "', modes=" + std::to_string(h.model->modes()) +
               ")";
      });
}

void bind_rom_training(py::module_& m) {
  m.def(
      "train_rom",
      [](const SceneState& scene, const std::filesystem::path& out, int samples, int validation,
         int modes, double max_acceleration, double ecsw_tolerance, bool ecsw_per_snapshot,
         bool tangent_snapshots, bool energy_norm_pod, double sample_time_limit_s,
         std::optional<std::pair<double, double>> rest_length_range,
         std::optional<std::function<void(const std::string&)>> progress) {
        return train(scene, out,
                     {samples, validation, modes, max_acceleration, ecsw_tolerance,
                      sample_time_limit_s, ecsw_per_snapshot, tangent_snapshots, energy_norm_pod,
                      rest_length_range, std::move(progress)});
      },
      py::arg("scene"), py::arg("out"), py::arg("samples") = 32, py::arg("validation") = 8,
      py::arg("modes") = 0, py::arg("max_acceleration") = 5.0, py::arg("ecsw_tolerance") = 1e-3,
      py::arg("ecsw_per_snapshot") = false, py::arg("tangent_snapshots") = false,
      py::arg("energy_norm_pod") = false, py::arg("sample_time_limit_s") = 60.0,
      py::arg("rest_length_range") = py::none(), py::arg("progress") = py::none(),
      "Trains the reduced model of SCENE's finger (`softdrone rom train`) and writes it to OUT: "
      "SAMPLES training and VALIDATION held-out full equilibria over REST_LENGTH_RANGE ((min, "
      "max), m; default the design's winch travel) and base accelerations up to "
      "MAX_ACCELERATION (m/s^2); MODES POD modes (0: by energy); ECSW_PER_SNAPSHOT, "
      "TANGENT_SNAPSHOTS, ENERGY_NORM_POD as `rom train --ecsw-per-snapshot --tangent-snapshots "
      "--energy-norm-pod`; SAMPLE_TIME_LIMIT_S as `--sample-time-limit`. PROGRESS(line) per "
      "sample. "
      "Releases the GIL; Ctrl-C raises KeyboardInterrupt and writes nothing.");
}

}  // namespace softdrone::python
