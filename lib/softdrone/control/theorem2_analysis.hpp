#pragma once
// One Theorem 2 analysis: closed-form quantities, the assumption check, and the two simulations
// (attitude loop with theta_d fixed; coupled attitude + velocity loop), gathered in a report
// that prints as the `softdrone stability --json` object.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "softdrone/control/planar_simulation.hpp"
#include "softdrone/control/theorem2_bounds.hpp"
#include "softdrone/io/json_reader.hpp"

namespace softdrone {

struct Theorem2Setup {
  PlanarParams params;
  double theta_d = 0.3;  // rad, desired angle of the attitude analysis, |theta_d| < pi/2
  double theta0 = 0.0;   // rad, initial attitude of both simulations
  double omega0 = 0.0;   // rad/s
  // Initial velocity error of the coupled loop; default: [m g tan(theta_d) / k_v, 0], the error
  // whose desired angle (6.47) is theta_d.
  std::optional<std::array<double, 2>> initial_velocity_error;
  SimulationOptions simulation;
  bool simulate = true;
  // Final-state tolerances for "converged".
  double theta_tolerance = 1e-6;     // rad, |theta_final - theta_eq|
  double velocity_tolerance = 1e-4;  // m/s, ||e_v|| at the end of the coupled run
  void validate() const;             // throws InputError
};

struct Theorem2Report {
  double eta = 0.0;
  double load_ratio = 0.0;
  ThetaEqResult theta_eq;
  ThetaEqBounds bounds;
  bool theta_eq_within_bounds = false;
  double er_eq = 0.0;  // |e_r(theta_eq)| = |sin(theta_eq - theta_d)|
  double er_eq_bound = 0.0;
  double er_eq_bound_tight = 0.0;
  // Thresholds at the coupled loop's initial state.
  double ev_stable = 0.0;
  double evx_stable = 0.0;
  double evz_stable = 0.0;
  std::array<double, 2> initial_velocity_error{};
  AssumptionCheck assumptions;
  std::optional<PlanarSimulation> attitude;
  std::optional<PlanarSimulation> coupled;
  bool attitude_converged = false;
  bool velocity_converged = false;
  // Both simulations (those run) ended ok.
  bool ok() const;
  // "ok", or the first simulation that did not end ok: "attitude: left_domain", "coupled: ...".
  std::string status() const;
  // One JSON object with the keys of issue 7 (eta, theta_eq, ..., theta_final) and details.
  nlohmann::json to_json(bool with_violations = true) const;
};

// Reads the setup keys of a config or study object (all optional, DEFAULTS otherwise): k_v, k_r,
// k_omega, mass, inertia, m_L, gravity, theta_d, theta0, omega0, initial_velocity_error [x, z],
// duration, rtol, atol, max_step. Range errors name the file and field. Does not call finish().
Theorem2Setup read_theorem2_setup(JsonReader& reader, const Theorem2Setup& defaults);

Theorem2Report analyze_theorem2(const Theorem2Setup& setup, const LoadTorque& load);

nlohmann::json to_json(const AssumptionCheck& a);
nlohmann::json to_json(const Violation& v);

}  // namespace softdrone
