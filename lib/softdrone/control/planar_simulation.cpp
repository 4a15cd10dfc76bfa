#include "softdrone/control/planar_simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

using Vec = std::array<double, 6>;  // theta, omega, e_vx, e_vz, dissipated, load_work

PlanarState to_state(const Vec& y) {
  return {y[0], y[1], y[2], y[3]};
}

// The right-hand side; returns false where the model is undefined.
bool rhs(const PlanarClosedLoop& loop, const Vec& y, Vec& dy, PlanarEvaluation* keep = nullptr) {
  const PlanarEvaluation e = loop.evaluate(to_state(y));
  if (!e.valid) return false;
  dy[0] = y[1];
  dy[1] = e.omega_dot;
  dy[2] = e.evx_dot;
  dy[3] = e.evz_dot;
  dy[4] = loop.params().k_omega * e.e_omega * e.e_omega;
  dy[5] = e.load_torque * e.theta_d_dot;
  if (keep) *keep = e;
  return true;
}

struct StepResult {
  bool valid = false;
  Vec y{};
  Vec k7{};  // derivative at the new point (FSAL)
  double error = 0.0;
};

// A stage outside the model (rhs false): the step is rejected.
struct LeftModel {};

// One Dormand-Prince 5(4) step of length H from Y with derivative K1 (Boost.Odeint's
// runge_kutta_dopri5, first-same-as-last), and its error in the RMS norm of ATOL + RTOL |y|.
StepResult dopri_step(const PlanarClosedLoop& loop, const Vec& y, const Vec& k1, double h,
                      const SimulationOptions& o) {
  namespace odeint = boost::numeric::odeint;
  StepResult r;
  odeint::runge_kutta_dopri5<Vec> stepper;
  Vec err{};
  auto system = [&](const Vec& x, Vec& dx, double) {
    if (!rhs(loop, x, dx)) throw LeftModel{};
  };
  try {
    stepper.do_step(system, y, k1, 0.0, r.y, r.k7, h, err);  // autonomous: t is not used
  } catch (const LeftModel&) {
    return r;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < 6; ++i) {
    const double scale = o.atol + o.rtol * std::max(std::abs(y[i]), std::abs(r.y[i]));
    sum += (err[i] / scale) * (err[i] / scale);
  }
  r.error = std::sqrt(sum / 6.0);
  r.valid = std::isfinite(r.error);
  return r;
}

std::string format(const char* what, double a, const char* rel, double b, const char* tail = "") {
  std::ostringstream s;
  s.precision(6);
  s << what << a << rel << b << tail;
  return s.str();
}

class Checker {
 public:
  Checker(const PlanarClosedLoop& loop, const SimulationOptions& o, PlanarSimulation& out)
      : m_loop(loop), m_o(o), m_out(out) {}

  PlanarSample sample(double t, const Vec& y, const PlanarEvaluation& e) const {
    PlanarSample s;
    s.t = t;
    s.state = to_state(y);
    s.theta_d = e.theta_d;
    s.theta_d_dot = e.theta_d_dot;
    s.e_r = e.e_r;
    s.e_omega = e.e_omega;
    s.load_torque = e.load_torque;
    s.v_theta = m_loop.v_theta(s.state, e);
    s.v_v = m_loop.v_v(s.state);
    s.v_vz = m_loop.v_vz(s.state);
    s.dissipated = y[4];
    s.load_work = y[5];
    s.theta_eq = theta_eq_fast(m_loop.params(), m_loop.load(), e.theta_d);
    s.s_dtheta = std::sin(s.state.theta - s.theta_eq);
    if (m_loop.loop() == PlanarLoop::coupled) {
      const PlanarParams& p = m_loop.params();
      s.ev_stable = ev_stable(p, s.state.evx, s.s_dtheta);
      s.evx_stable = evx_stable(p, s.s_dtheta);
      s.evz_stable = evz_stable(p, s.state.evx, s.s_dtheta);
    }
    return s;
  }

  void first(const PlanarSample& s) {
    m_v0 = s.v_theta;
    m_prev_v = s.v_theta;
    m_v_scale = std::max(1.0, std::abs(s.v_theta));
  }

  // Checks after each accepted step.
  void check(const PlanarSample& s, const PlanarEvaluation& e) {
    m_v_scale = std::max(m_v_scale, std::abs(s.v_theta));
    const double tol = m_o.monotone_tolerance * m_v_scale;
    m_out.v_tolerance = tol;
    const double rise = s.v_theta - m_prev_v;
    m_out.v_max_increase = std::max(m_out.v_max_increase, rise);
    if (rise > tol) {
      add({"V_theta_increase", s.t, rise, tol,
           format("V_theta rose by ", rise, " > tolerance ", tol, " over one step (6.34)")});
    }
    m_prev_v = s.v_theta;
    m_out.energy_residual =
        std::max(m_out.energy_residual, std::abs(s.v_theta + s.dissipated + s.load_work - m_v0));
    m_out.rate_residual_634 =
        std::max(m_out.rate_residual_634, std::abs(s.v_theta + s.dissipated - m_v0));
    if (m_loop.loop() != PlanarLoop::coupled) return;

    const PlanarParams& p = m_loop.params();
    const double evx = s.state.evx, evz = s.state.evz;
    const double norm = std::hypot(evx, evz);
    const double rate_tol = 1e-9 * p.mass * norm * (p.gravity + p.k_v * norm / p.mass) + 1e-14;
    const double vv_dot = p.mass * (evx * e.evx_dot + evz * e.evz_dot);  // (6.54)
    if (norm > s.ev_stable * (1.0 + 1e-9) + 1e-12 && vv_dot > rate_tol) {
      add({"ev_stable", s.t, vv_dot, 0.0,
           format("||e_v|| = ", norm, " > e_v^stable = ", s.ev_stable, " (6.61)") +
               format(" but V_v' = ", vv_dot, " > ", 0.0)});
    }
    const double vx_dot = p.mass * evx * e.evx_dot;
    if (std::abs(evx) > s.evx_stable * (1.0 + 1e-9) + 1e-12 && vx_dot > rate_tol) {
      add({"evx_stable", s.t, vx_dot, 0.0,
           format("|e_vx| = ", std::abs(evx), " > e_vx^stable = ", s.evx_stable, " (6.62)") +
               format(" but d/dt(m e_vx^2/2) = ", vx_dot, " > ", 0.0)});
    }
    const double vz_dot = p.mass * evz * e.evz_dot;  // (6.64)
    if (std::abs(evz) > s.evz_stable * (1.0 + 1e-9) + 1e-12 && vz_dot > rate_tol) {
      add({"evz_stable", s.t, vz_dot, 0.0,
           format("|e_vz| = ", std::abs(evz), " > e_vz^stable = ", s.evz_stable, " (6.67)") +
               format(" but V_vz' = ", vz_dot, " > ", 0.0)});
    }
    const double er_bound = eta(p) * std::abs(std::sin(s.theta_d)) + std::abs(s.s_dtheta);
    if (std::abs(s.e_r) > er_bound + 1e-12) {
      add({"er_bound", s.t, std::abs(s.e_r), er_bound,
           format("|e_r| = ", std::abs(s.e_r), " > eta |sin theta_d| + |s_dtheta| = ", er_bound,
                  " (6.43)")});
    }
  }

 private:
  void add(Violation v) {
    long& count = m_out.violation_counts[v.check];
    if (count < m_o.max_violations_kept) m_out.violations.push_back(std::move(v));
    ++count;
  }
  const PlanarClosedLoop& m_loop;
  const SimulationOptions& m_o;
  PlanarSimulation& m_out;
  double m_v0 = 0.0;
  double m_prev_v = 0.0;
  double m_v_scale = 1.0;
};

}  // namespace

const char* to_string(PlanarStatus status) {
  switch (status) {
    case PlanarStatus::ok:
      return "ok";
    case PlanarStatus::left_domain:
      return "left_domain";
    case PlanarStatus::step_size_underflow:
      return "step_size_underflow";
    case PlanarStatus::max_steps:
      break;
  }
  return "max_steps";
}

void SimulationOptions::validate() const {
  auto positive = [](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InputError("", field, "must be in (0, inf), got " + std::to_string(v));
    }
  };
  positive(duration, "duration");
  positive(rtol, "rtol");
  positive(atol, "atol");
  positive(initial_step, "initial_step");
  positive(max_step, "max_step");
  positive(record_interval, "record_interval");
  positive(monotone_tolerance, "monotone_tolerance");
  if (max_steps <= 0) throw InputError("", "max_steps", "must be positive");
}

long PlanarSimulation::total_violations() const {
  long n = 0;
  for (const auto& [name, count] : violation_counts) n += count;
  return n;
}

PlanarSimulation simulate_planar(const PlanarClosedLoop& loop, const PlanarState& initial,
                                 const SimulationOptions& o) {
  o.validate();
  PlanarSimulation out;
  Vec y{initial.theta, initial.omega, initial.evx, initial.evz, 0.0, 0.0};
  if (loop.loop() == PlanarLoop::attitude) y[2] = y[3] = 0.0;
  Vec k1{};
  PlanarEvaluation e;
  if (!rhs(loop, y, k1, &e)) {
    throw InputError("", "initial state",
                     "outside the model: needs |theta0| < pi/2 inside the load's range and "
                     "k_v e_vz < m g (so |theta_d| < pi/2)");
  }
  Checker checker(loop, o, out);
  PlanarSample s = checker.sample(0.0, y, e);
  checker.first(s);
  out.samples.push_back(s);
  double t = 0.0;
  double h = std::min(o.initial_step, o.max_step);
  double last_record = 0.0;
  while (t < o.duration) {
    if (out.accepted_steps + out.rejected_steps >= o.max_steps) {
      out.status = PlanarStatus::max_steps;
      break;
    }
    h = std::min(h, o.duration - t);
    if (h < 1e-14 * std::max(1.0, t)) {
      out.status = PlanarStatus::step_size_underflow;
      break;
    }
    const StepResult r = dopri_step(loop, y, k1, h, o);
    if (!r.valid) {
      // A stage left the model; shrink the step. If the true solution leaves, h underflows.
      ++out.rejected_steps;
      h *= 0.25;
      if (h < 1e-12) {
        out.status = PlanarStatus::left_domain;
        break;
      }
      continue;
    }
    if (r.error > 1.0) {
      ++out.rejected_steps;
      h *= std::max(0.2, 0.9 * std::pow(r.error, -0.2));
      continue;
    }
    t += h;
    y = r.y;
    k1 = r.k7;
    ++out.accepted_steps;
    Vec unused{};
    rhs(loop, y, unused, &e);
    s = checker.sample(t, y, e);
    checker.check(s, e);
    if (t - last_record >= o.record_interval || t >= o.duration) {
      out.samples.push_back(s);
      last_record = t;
    }
    const double grow = r.error > 0.0 ? 0.9 * std::pow(r.error, -0.2) : 5.0;
    h = std::min(o.max_step, h * std::clamp(grow, 0.2, 5.0));
  }
  if (out.samples.back().t < t) out.samples.push_back(s);
  out.v_monotone = out.violation_counts.count("V_theta_increase") == 0;
  return out;
}

}  // namespace softdrone
