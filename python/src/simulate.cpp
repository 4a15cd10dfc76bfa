// simulate(spec): the closed-loop flights of a simulation file (`softdrone simulate`), one
// SimulationResult per run with its histories as numpy arrays (one row per control step).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "interrupt.hpp"
#include "softdrone/control/simulation_spec.hpp"

namespace softdrone::python {
namespace {

using R = SimulationResult;
using Ref = py::return_value_policy;

// A history column as a numpy array (copied: a few thousand values).
template <typename T>
py::array_t<T> column(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

// Every run of the file; Ctrl-C stops at the next control step (SimulationConfig::cancel).
std::vector<R> simulate_file(const std::filesystem::path& path) {
  const SimulationSpec spec = load_simulation_spec(path);
  return run_interruptible([&](const std::function<bool()>& cancel) {
    std::vector<R> runs;
    for (SimulationConfig c : simulation_runs(spec)) {
      c.cancel = cancel;
      runs.push_back(simulate(c));
      if (runs.back().status == SimulationStatus::cancelled) break;
    }
    return runs;
  });
}

}  // namespace

void bind_simulate(py::module_& m) {
  auto matrix = [](Eigen::MatrixXd R::*member) {
    return [member](const R& r) -> const Eigen::MatrixXd& { return r.*member; };
  };
  auto series = [](std::vector<double> R::*member) {
    return [member](const R& r) { return column(r.*member); };
  };
  py::class_<R>(m, "SimulationResult", "One closed-loop flight; histories have N rows")
      .def_property_readonly(
          "status", [](const R& r) { return std::string(to_string(r.status)); }, "ok or diverged")
      .def_readonly("final_position_error_m", &R::final_position_error)
      .def_readonly("decay_95_s", &R::decay_95_time, "NaN if the error never stays below 5 %")
      .def_readonly("max_position_error_m", &R::max_position_error)
      .def_readonly("saturated_steps", &R::saturated_steps)
      .def_readonly("load_solves", &R::load_solves)
      .def_readonly("load_failed_solves", &R::load_failed_solves)
      .def_readonly("load_worst_residual", &R::load_worst_residual)
      .def_property_readonly("time", series(&R::time), "(N,) s")
      .def_property_readonly("position", matrix(&R::position), Ref::reference_internal, "(N, 3) m")
      .def_property_readonly("velocity", matrix(&R::velocity), Ref::reference_internal,
                             "(N, 3) m/s")
      .def_property_readonly("rotation", matrix(&R::rotation), Ref::reference_internal,
                             "(N, 9) body to world, row-major per step")
      .def_property_readonly("angular_velocity", matrix(&R::angular_velocity),
                             Ref::reference_internal, "(N, 3) rad/s, body")
      .def_property_readonly("desired_position", matrix(&R::desired_position),
                             Ref::reference_internal, "(N, 3) m")
      .def_property_readonly("desired_velocity", matrix(&R::desired_velocity),
                             Ref::reference_internal, "(N, 3) m/s")
      .def_property_readonly("rotor_forces", matrix(&R::rotor_forces), Ref::reference_internal,
                             "(N, 4) N")
      .def_property_readonly("error_position", series(&R::error_position), "(N,) m, |e_p|")
      .def_property_readonly("error_velocity", series(&R::error_velocity), "(N,) m/s")
      .def_property_readonly("error_rotation", series(&R::error_rotation), "(N,)")
      .def_property_readonly("thrust", series(&R::thrust), "(N,) N");
  m.def("simulate", &simulate_file, py::arg("spec"),
        "Every run of a simulation file (one per target, or the one reference); writes nothing");
}

}  // namespace softdrone::python
