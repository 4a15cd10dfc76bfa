// min_snap(spec): the minimum-snap trajectory of a trajectory file (`softdrone trajectory`) as a
// piecewise polynomial that evaluates on numpy arrays of times.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "softdrone/trajectory/trajectory_spec.hpp"

namespace softdrone::python {
namespace {

// The ORDER-th derivative of the four outputs at every time of T: shape T's shape plus (4,).
py::array_t<double> evaluate(const PiecewisePolynomial& p, const py::array_t<double>& t,
                             int order) {
  if (order < 0) throw py::value_error("order must be >= 0");
  const py::array_t<double, py::array::c_style | py::array::forcecast> times(t);
  std::vector<py::ssize_t> shape(times.shape(), times.shape() + times.ndim());
  shape.push_back(kFlatOutputs);
  py::array_t<double> out(shape);
  const double* in = times.data();
  double* values = out.mutable_data();
  const py::ssize_t n = times.size();
  {
    const py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const Eigen::Vector4d v = p.evaluate(in[i], order);
      for (int k = 0; k < kFlatOutputs; ++k) values[kFlatOutputs * i + k] = v[k];
    }
  }
  return out;
}

}  // namespace

void bind_trajectory(py::module_& m) {
  py::class_<PiecewisePolynomial>(m, "PiecewisePolynomial",
                                  "Outputs x, y, z (m) and yaw (rad) over time (s)")
      .def_property_readonly("start_time", &PiecewisePolynomial::start_time, "s")
      .def_property_readonly("end_time", &PiecewisePolynomial::end_time, "s")
      .def_property_readonly("segments", &PiecewisePolynomial::segments)
      .def_property_readonly("degree", &PiecewisePolynomial::degree)
      .def_property_readonly("times", &PiecewisePolynomial::times, "waypoint times (s)")
      .def_property_readonly("coefficients", &PiecewisePolynomial::coefficients,
                             "per segment (degree + 1, 4) tau^k coefficients, tau in [0, 1]")
      .def("__call__", &evaluate, py::arg("t"), py::arg("order") = 0,
           "The ORDER-th time derivative at times T (any shape, s): shape T.shape + (4,); "
           "clamped to the time range (derivatives zero outside)")
      .def("snap_cost_per_output",
           [](const PiecewisePolynomial& p) { return Eigen::Vector4d(p.snap_cost_per_output()); });
  py::class_<MinSnapResult>(m, "MinSnapResult", "A solved minimum-snap trajectory")
      .def_property_readonly(
          "trajectory",
          [](const MinSnapResult& s) -> const PiecewisePolynomial& { return s.trajectory; },
          py::return_value_policy::reference_internal)
      .def_property_readonly("snap_cost", [](const MinSnapResult& s) { return s.snap_cost; })
      .def_property_readonly("constraint_residual",
                             [](const MinSnapResult& s) { return s.constraint_residual; })
      .def_property_readonly(
          "free_derivative_jump", [](const MinSnapResult& s) { return s.free_derivative_jump; },
          "NaN unless degree 7");
  m.def(
      "min_snap",
      [](const std::filesystem::path& spec) {
        const TrajectorySpec s = load_trajectory_spec(spec);
        return solve_trajectory_spec(s, spec);
      },
      py::arg("spec"),
      "Solves the minimum-snap trajectory of a trajectory file (waypoints with t, p, v, a, j, "
      "yaw; time allocation if it asks); ValueError names the file and field");
}

}  // namespace softdrone::python
