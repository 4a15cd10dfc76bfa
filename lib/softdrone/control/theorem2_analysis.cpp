#include "softdrone/control/theorem2_analysis.hpp"

#include <cmath>
#include <numbers>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

nlohmann::json number(double v) {
  // JSON has no infinity: a threshold that says nothing is null.
  if (!std::isfinite(v)) return nullptr;
  return v;
}

nlohmann::json simulation_json(const PlanarSimulation& s, bool with_violations) {
  nlohmann::json counts = nlohmann::json::object();
  for (const auto& [name, count] : s.violation_counts) counts[name] = count;
  nlohmann::json out = {
      {"status", to_string(s.status)},        {"accepted_steps", s.accepted_steps},
      {"rejected_steps", s.rejected_steps},   {"V_monotone", s.v_monotone},
      {"V_max_increase", s.v_max_increase},   {"V_tolerance", s.v_tolerance},
      {"energy_residual", s.energy_residual}, {"rate_residual_6_34", s.rate_residual_634},
      {"violation_counts", counts},           {"violation_total", s.total_violations()}};
  const PlanarSample& f = s.samples.back();
  out["t_final"] = f.t;
  out["theta_final"] = f.state.theta;
  out["omega_final"] = f.state.omega;
  out["theta_eq_final"] = f.theta_eq;
  out["evx_final"] = f.state.evx;
  out["evz_final"] = f.state.evz;
  out["V_theta_initial"] = s.samples.front().v_theta;
  out["V_theta_final"] = f.v_theta;
  out["V_v_initial"] = s.samples.front().v_v;
  out["V_v_final"] = f.v_v;
  if (with_violations) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& v : s.violations) list.push_back(to_json(v));
    out["violations"] = list;
  }
  return out;
}

}  // namespace

void Theorem2Setup::validate() const {
  params.validate();
  require_valid_theta_d(theta_d);
  if (!(std::abs(theta0) < std::numbers::pi / 2)) {
    throw InputError("", "theta0",
                     "must be in (-pi/2, pi/2) rad (6.25), got " + std::to_string(theta0));
  }
  if (!std::isfinite(omega0)) throw InputError("", "omega0", "must be finite");
  if (initial_velocity_error) {
    const auto& e = *initial_velocity_error;
    if (!std::isfinite(e[0]) || !std::isfinite(e[1]) ||
        !(params.k_v * e[1] < params.mass * params.gravity)) {
      throw InputError("", "initial_velocity_error",
                       "must be finite with k_v e_vz < m g (so |theta_d| < pi/2)");
    }
  }
  simulation.validate();
}

Theorem2Setup read_theorem2_setup(JsonReader& r, const Theorem2Setup& defaults) {
  Theorem2Setup s = defaults;
  const Range positive = Range::positive();
  const Range angle = Range::open(-std::numbers::pi / 2, std::numbers::pi / 2);
  s.params.k_v = r.number_or("k_v", s.params.k_v, positive);
  s.params.k_r = r.number_or("k_r", s.params.k_r, positive);
  s.params.k_omega = r.number_or("k_omega", s.params.k_omega, positive);
  s.params.mass = r.number_or("mass", s.params.mass, positive);
  s.params.inertia = r.number_or("inertia", s.params.inertia, positive);
  s.params.m_L = r.number_or("m_L", s.params.m_L, Range::non_negative());
  s.params.gravity = r.number_or("gravity", s.params.gravity, positive);
  s.theta_d = r.number_or("theta_d", s.theta_d, angle);
  s.theta0 = r.number_or("theta0", s.theta0, angle);
  s.omega0 = r.number_or("omega0", s.omega0);
  if (r.has("initial_velocity_error")) {
    const std::vector<double> e = r.numbers("initial_velocity_error");
    if (e.size() != 2) r.fail("initial_velocity_error", "expected [e_vx, e_vz] in m/s");
    s.initial_velocity_error = std::array<double, 2>{e[0], e[1]};
  }
  s.simulation.duration = r.number_or("duration", s.simulation.duration, positive);
  s.simulation.rtol = r.number_or("rtol", s.simulation.rtol, Range::open(0.0, 1e-3));
  s.simulation.atol = r.number_or("atol", s.simulation.atol, Range::open(0.0, 1e-3));
  s.simulation.max_step = r.number_or("max_step", s.simulation.max_step, positive);
  return s;
}

nlohmann::json to_json(const AssumptionCheck& a) {
  return {{"holds", a.holds},
          {"holds_6_26", a.holds_6_26},
          {"holds_6_27", a.holds_6_27},
          {"margin", a.margin},
          {"worst_theta", a.worst_theta},
          {"margin_6_26", a.margin_6_26},
          {"worst_theta_6_26", a.worst_theta_6_26},
          {"margin_6_27", a.margin_6_27},
          {"worst_theta_6_27", a.worst_theta_6_27},
          {"torque_at_zero", a.torque_at_zero},
          {"max_odd_defect", a.max_odd_defect},
          {"theta_range", {a.theta_min, a.theta_max}},
          {"samples", a.samples},
          {"tolerance", a.tolerance}};
}

nlohmann::json to_json(const Violation& v) {
  return {{"check", v.check},
          {"t", v.t},
          {"value", v.value},
          {"threshold", v.threshold},
          {"detail", v.detail}};
}

Theorem2Report analyze_theorem2(const Theorem2Setup& setup, const LoadTorque& load) {
  setup.validate();
  const PlanarParams& p = setup.params;
  Theorem2Report r;
  r.eta = eta(p);
  r.load_ratio = load_ratio(p);
  r.theta_eq = solve_theta_eq(p, load, setup.theta_d);
  r.bounds = theta_eq_bounds(p, setup.theta_d);
  r.er_eq_bound = er_eq_bound(p, setup.theta_d);
  r.er_eq_bound_tight = er_eq_bound_tight(p, setup.theta_d);
  if (r.theta_eq.found) {
    const double mag = std::abs(r.theta_eq.theta);
    const double slack = 1e-12;
    r.theta_eq_within_bounds = mag >= r.bounds.lower - slack && mag <= r.bounds.upper + slack &&
                               (setup.theta_d == 0.0 || r.theta_eq.theta * setup.theta_d >= 0.0);
    r.er_eq = std::abs(std::sin(r.theta_eq.theta - setup.theta_d));
  }
  r.assumptions = check_assumptions(load);
  r.initial_velocity_error = setup.initial_velocity_error.value_or(
      std::array<double, 2>{velocity_error_for_theta_d(p, setup.theta_d), 0.0});
  {
    // Thresholds at the coupled loop's initial state: theta_d(0) from (6.47).
    const double a = p.k_v * r.initial_velocity_error[0];
    const double b = p.mass * p.gravity - p.k_v * r.initial_velocity_error[1];
    const double theta_d0 = std::atan2(a, b);
    const double s = std::sin(setup.theta0 - theta_eq_fast(p, load, theta_d0));
    r.ev_stable = ev_stable(p, r.initial_velocity_error[0], s);
    r.evx_stable = evx_stable(p, s);
    r.evz_stable = evz_stable(p, r.initial_velocity_error[0], s);
  }
  if (!setup.simulate) return r;
  const PlanarClosedLoop attitude(p, load, PlanarLoop::attitude, setup.theta_d);
  r.attitude = simulate_planar(attitude, {setup.theta0, setup.omega0, 0.0, 0.0}, setup.simulation);
  const PlanarClosedLoop coupled(p, load, PlanarLoop::coupled);
  r.coupled = simulate_planar(
      coupled,
      {setup.theta0, setup.omega0, r.initial_velocity_error[0], r.initial_velocity_error[1]},
      setup.simulation);
  const PlanarSample& fa = r.attitude->samples.back();
  r.attitude_converged = r.attitude->status == PlanarStatus::ok && r.theta_eq.found &&
                         std::abs(fa.state.theta - r.theta_eq.theta) <= setup.theta_tolerance &&
                         std::abs(fa.state.omega) <= setup.theta_tolerance * 10.0;
  const PlanarSample& fc = r.coupled->samples.back();
  r.velocity_converged = r.coupled->status == PlanarStatus::ok &&
                         std::hypot(fc.state.evx, fc.state.evz) <= setup.velocity_tolerance;
  return r;
}

bool Theorem2Report::ok() const {
  return (!attitude || attitude->status == PlanarStatus::ok) &&
         (!coupled || coupled->status == PlanarStatus::ok);
}

std::string Theorem2Report::status() const {
  if (attitude && attitude->status != PlanarStatus::ok)
    return std::string("attitude: ") + to_string(attitude->status);
  if (coupled && coupled->status != PlanarStatus::ok)
    return std::string("coupled: ") + to_string(coupled->status);
  return to_string(PlanarStatus::ok);
}

nlohmann::json Theorem2Report::to_json(bool with_violations) const {
  nlohmann::json out = {
      {"status", status()},
      {"eta", eta},
      {"load_ratio", load_ratio},
      {"theta_eq", theta_eq.found ? nlohmann::json(theta_eq.theta) : nlohmann::json(nullptr)},
      {"theta_eq_found", theta_eq.found},
      {"theta_eq_in_theorem_interval", theta_eq.in_theorem_interval},
      {"theta_eq_stable", theta_eq.stable},
      {"theta_eq_roots", theta_eq.roots},
      {"theta_eq_lower", bounds.lower},
      {"theta_eq_upper", bounds.upper},
      {"theta_eq_within_bounds", theta_eq_within_bounds},
      {"er_eq", er_eq},
      {"er_eq_bound", er_eq_bound},
      {"er_eq_bound_tight", er_eq_bound_tight},
      {"ev_stable", number(ev_stable)},
      {"evx_stable", number(evx_stable)},
      {"evz_stable", number(evz_stable)},
      {"initial_velocity_error", initial_velocity_error},
      {"assumptions_hold", assumptions.holds},
      {"assumption_margin", assumptions.margin},
      {"assumption_worst_theta", assumptions.worst_theta},
      {"assumptions", softdrone::to_json(assumptions)},
  };
  if (attitude) {
    out["V_monotone"] = attitude->v_monotone;
    out["V_max_increase"] = attitude->v_max_increase;
    out["theta_final"] = attitude->samples.back().state.theta;
    out["attitude_converged"] = attitude_converged;
    out["attitude_simulation"] = simulation_json(*attitude, with_violations);
  }
  if (coupled) {
    out["velocity_converged"] = velocity_converged;
    out["coupled_simulation"] = simulation_json(*coupled, with_violations);
    out["violation_total"] = attitude->total_violations() + coupled->total_violations();
  }
  return out;
}

}  // namespace softdrone
