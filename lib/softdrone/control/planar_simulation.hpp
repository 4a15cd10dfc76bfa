#pragma once
// Closed-loop simulation of the planar quadrotor (planar_quadrotor.hpp) with the adaptive
// Dormand-Prince 5(4) integrator and the Lyapunov checks of Theorem 2: V_theta (6.33) must not
// increase (6.34), V_theta + integral k_Omega e_Omega^2 must stay constant, and outside the
// velocity thresholds (6.61), (6.62), (6.67) the corresponding error must decrease.
//
// Why Dormand-Prince with tight tolerances: the checks compare V_theta against its exact rate,
// so the integration error must sit far below the effects being tested (a fixed-step RK4
// would need ~1e-4 s steps for the stiffest gains, k_r = 80, to reach the same accuracy, and
// has no error estimate). The energy-balance residual reported below measures the achieved
// accuracy directly.
#include <map>
#include <string>
#include <vector>

#include "softdrone/control/planar_quadrotor.hpp"

namespace softdrone {

struct SimulationOptions {
  double duration = 20.0;      // s
  double rtol = 1e-10;         // relative error per step
  double atol = 1e-12;         // absolute error per step
  double initial_step = 1e-4;  // s
  double max_step = 0.01;      // s
  long max_steps = 5'000'000;
  double record_interval = 1e-3;  // s between stored samples (checks run on every step)
  // V_theta may rise by at most this times max(1, max |V_theta|) between steps.
  double monotone_tolerance = 1e-8;
  int max_violations_kept = 20;  // per check; all are counted
  // @pre everything positive; throws InputError otherwise.
  void validate() const;
};

struct PlanarSample {
  double t = 0.0;
  PlanarState state;
  double theta_d = 0.0;
  double theta_d_dot = 0.0;
  double e_r = 0.0;
  double e_omega = 0.0;
  double load_torque = 0.0;
  double v_theta = 0.0;
  double v_v = 0.0;
  double v_vz = 0.0;
  double dissipated = 0.0;  // integral of k_Omega e_Omega^2
  double load_work = 0.0;   // integral of tau_load theta_d' (zero when theta_d is fixed)
  double theta_eq = 0.0;    // theta_eq(theta_d(t)) of (6.35)
  double s_dtheta = 0.0;    // sin(theta - theta_eq)
  double ev_stable = 0.0;   // thresholds at this state (coupled loop only)
  double evx_stable = 0.0;
  double evz_stable = 0.0;
};

// One failed check, with where it happened.
struct Violation {
  std::string check;  // "V_theta_increase", "ev_stable", "evx_stable", "evz_stable", "er_bound"
  double t = 0.0;
  double value = 0.0;      // the quantity tested (increase, rate, |e_r|)
  double threshold = 0.0;  // what it had to stay within
  std::string detail;
};

// left_domain: |theta| or |theta_d| reached pi/2, or theta left a table.
enum class PlanarStatus { ok, left_domain, step_size_underflow, max_steps };
const char* to_string(PlanarStatus status);

struct PlanarSimulation {
  PlanarStatus status = PlanarStatus::ok;
  std::vector<PlanarSample> samples;  // every record_interval, plus the first and last
  long accepted_steps = 0;
  long rejected_steps = 0;
  double v_max_increase = 0.0;  // max over steps of V_theta(t_{k+1}) - V_theta(t_k), >= 0
  double v_tolerance = 0.0;
  bool v_monotone = true;
  // max |V(t) + dissipated(t) + load_work(t) - V(0)|: the exact balance of V_theta' =
  // -k_Omega e_Omega^2 - tau_load theta_d' (integration accuracy).
  double energy_residual = 0.0;
  // max |V(t) + dissipated(t) - V(0)|: departure from the thesis rate (6.34), which omits
  // -tau_load theta_d' (exact only when theta_d is constant).
  double rate_residual_634 = 0.0;
  std::vector<Violation> violations;
  std::map<std::string, long> violation_counts;
  long total_violations() const;
};

// Integrates LOOP from INITIAL for options.duration seconds.
PlanarSimulation simulate_planar(const PlanarClosedLoop& loop, const PlanarState& initial,
                                 const SimulationOptions& options = {});

}  // namespace softdrone
