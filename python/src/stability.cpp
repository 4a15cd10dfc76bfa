// stability(...): the Theorem 2 numerics of `softdrone stability` (closed-form bounds, the load
// assumptions (6.26)-(6.27), the attitude and the coupled closed loops) for a config file and
// keyword values on top; its report is the CLI's --json object, its simulations numpy columns.
// stability_study(study, out): the sweep of `softdrone stability --study --out`.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include "bindings.hpp"
#include "interrupt.hpp"
#include "json_value.hpp"
#include "softdrone/control/theorem2_inputs.hpp"
#include "softdrone/control/theorem2_study.hpp"

namespace softdrone::python {
namespace {

// One simulation as columns: every recorded sample's time, state and Lyapunov quantities.
py::dict trace(const PlanarSimulation& s) {
  const auto n = static_cast<py::ssize_t>(s.samples.size());
  auto column = [&](auto value) {
    py::array_t<double> a(n);
    double* out = a.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) out[i] = value(s.samples[static_cast<std::size_t>(i)]);
    return a;
  };
  py::dict d;
  d["status"] = to_string(s.status);
  d["t"] = column([](const PlanarSample& x) { return x.t; });
  d["theta"] = column([](const PlanarSample& x) { return x.state.theta; });
  d["omega"] = column([](const PlanarSample& x) { return x.state.omega; });
  d["evx"] = column([](const PlanarSample& x) { return x.state.evx; });
  d["evz"] = column([](const PlanarSample& x) { return x.state.evz; });
  d["theta_d"] = column([](const PlanarSample& x) { return x.theta_d; });
  d["e_r"] = column([](const PlanarSample& x) { return x.e_r; });
  d["e_omega"] = column([](const PlanarSample& x) { return x.e_omega; });
  d["load_torque"] = column([](const PlanarSample& x) { return x.load_torque; });
  d["v_theta"] = column([](const PlanarSample& x) { return x.v_theta; });
  d["v_v"] = column([](const PlanarSample& x) { return x.v_v; });
  d["theta_eq"] = column([](const PlanarSample& x) { return x.theta_eq; });
  d["ev_stable"] = column([](const PlanarSample& x) { return x.ev_stable; });
  return d;
}

Theorem2Answer stability(const std::optional<std::filesystem::path>& config,
                         const Theorem2Overrides& given) {
  const Theorem2Inputs inputs = read_theorem2_inputs(config.value_or(""), given);
  // A fem: load solves the FEM at 31 angles: Ctrl-C stops it within a Newton iteration.
  return run_interruptible([&](const std::function<bool()>& cancel) {
    return analyze_theorem2(inputs, "load", cancel);
  });
}

}  // namespace

void bind_stability(py::module_& m) {
  using A = Theorem2Answer;
  py::class_<A>(m, "StabilityResult", "The answer of stability()")
      .def_property_readonly(
          "ok", [](const A& a) { return a.report.ok(); },
          "both simulations ended ok (the CLI's exit code 0)")
      .def_property_readonly(
          "status", [](const A& a) { return a.report.status(); },
          "ok, or the first simulation that did not end ok ('attitude: left_domain', ...)")
      .def_property_readonly(
          "report", [](const A& a) { return python_value(a.to_json()); },
          "the object of `softdrone stability --json` (dict)")
      .def_property_readonly(
          "attitude",
          [](const A& a) -> py::object {
            return a.report.attitude ? py::object(trace(*a.report.attitude)) : py::none();
          },
          "the attitude loop (theta_d fixed) as columns of (S,) float64 arrays: t (s), theta, "
          "omega (rad/s), evx, evz (m/s), theta_d, e_r, e_omega, load_torque (N m), v_theta, "
          "v_v, theta_eq, ev_stable; and status")
      .def_property_readonly(
          "coupled",
          [](const A& a) -> py::object {
            return a.report.coupled ? py::object(trace(*a.report.coupled)) : py::none();
          },
          "the coupled attitude + velocity loop, the same columns");
  m.def(
      "stability",
      [](std::optional<std::filesystem::path> config, std::optional<double> k_v,
         std::optional<double> k_r, std::optional<double> k_omega, std::optional<double> mass,
         std::optional<double> inertia, std::optional<double> m_L, std::optional<double> theta_d,
         std::optional<double> theta0, std::optional<double> duration,
         std::optional<std::string> load) {
        return stability(config, {k_v, k_r, k_omega, mass, inertia, m_L, theta_d, theta0, duration,
                                  std::move(load)});
      },
      py::arg("config") = py::none(), py::kw_only(), py::arg("k_v") = py::none(),
      py::arg("k_r") = py::none(), py::arg("k_omega") = py::none(), py::arg("mass") = py::none(),
      py::arg("inertia") = py::none(), py::arg("m_L") = py::none(), py::arg("theta_d") = py::none(),
      py::arg("theta0") = py::none(), py::arg("duration") = py::none(),
      py::arg("load") = py::none(),
      "Theorem 2 numerics (Sec. 2.3.2, App. 6.2) for the planar quadrotor with a load: gains "
      "k_v (N s/m), k_r (N m), k_omega (N m s), mass (kg), inertia (kg m^2), first moment m_L "
      "(kg m), theta_d and theta0 (rad), duration (s), load (rigid | soft:S | table:FILE | "
      "fem:SCENE.json); each replaces the key of the CONFIG file. ValueError names the field.");
  m.def(
      "stability_study",
      [](const std::filesystem::path& study, const std::filesystem::path& out) {
        nlohmann::json summary;
        {
          const py::gil_scoped_release release;
          summary = run_theorem2_study(study, out);
        }
        return python_value(summary);
      },
      py::arg("study"), py::arg("out"),
      "The Theorem 2 sweep of a study file (studies/theorem2_gains.json) into OUT (summary.csv, "
      "summary.md, summary.json, plots/); returns the summary of `softdrone stability --study "
      "--json`");
}

}  // namespace softdrone::python
