#pragma once
// The geometric tracking controller of Lee, Leok & McClamroch 2010 on SE(3), as written in the
// thesis (2.18)-(2.21) for world z up. The desired attitude R_d is built from the commanded force
// F = -k_p e_p - k_v e_v - m g + m p''_d and the desired heading b1d; Omega_d and dOmega_d are its
// exact time derivatives, using the measured (or else the model's) acceleration and the model's
// jerk for the derivatives of the errors (no numerical differentiation).
#include <Eigen/Core>
#include <optional>

#include "softdrone/control/quadrotor_dynamics.hpp"
#include "softdrone/trajectory/flatness.hpp"

namespace softdrone {

// The thesis gains (Sec. 4.1.1, "as in [27]"). Lee et al. write k_x = 16 m, k_v = 5.6 m: with
// scale_with_mass the position gains are multiplied by the controller mass in kg.
struct GeometricGains {
  double k_p = 16.0;      // N/m (per kg with scale_with_mass)
  double k_v = 5.6;       // N s/m (per kg with scale_with_mass)
  double k_r = 8.81;      // N m
  double k_omega = 2.54;  // N m s
  bool scale_with_mass = true;
};

// A desired state from the flat outputs: position and its derivatives up to snap (world), and
// the heading b1d with two derivatives.
struct FlatReference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();
  Eigen::Vector3d snap = Eigen::Vector3d::Zero();
  VectorJet heading = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

struct ControlOutput {
  double thrust = 0.0;                               // f (N), (2.19)
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // tau (N m, body), (2.20)-(2.21)
  Eigen::Vector3d e_p = Eigen::Vector3d::Zero();     // (2.18)
  Eigen::Vector3d e_v = Eigen::Vector3d::Zero();
  Eigen::Vector3d e_r = Eigen::Vector3d::Zero();
  Eigen::Vector3d e_omega = Eigen::Vector3d::Zero();
  AttitudeReference desired;  // R_d, Omega_d, dOmega_d
};

// Additive terms an adaptive law feeds into the controller: a force (world, with its first two
// time derivatives) added to F, and a torque (body) added to tau.
// MEASURED_ACCELERATION, when given, replaces the model's p'' in the error derivatives: with an
// unmodelled constant force the model would see a spurious acceleration error and command a
// spinning R_d (k_v e_a / |F| rad/s) even at rest.
struct ControlBias {
  VectorJet force;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> measured_acceleration;
};

class GeometricController {
 public:
  // MODEL: the mass, inertia and gravity the controller believes (the total of base and load).
  GeometricController(const RigidBodyParams& model, const GeometricGains& gains);

  ControlOutput compute(const RigidBodyState& state, const FlatReference& reference,
                        const ControlBias& bias = {}) const;
  // Feed-forward only (all gains zero): thrust and torque of the nominal trajectory by flatness.
  ControlOutput feedforward(const RigidBodyState& state, const FlatReference& reference) const;

  const RigidBodyParams& model() const { return m_model; }
  const GeometricGains& gains() const { return m_gains; }

 private:
  ControlOutput compute_with(const RigidBodyState& state, const FlatReference& reference,
                             const ControlBias& bias, double k_p, double k_v, double k_r,
                             double k_omega) const;
  RigidBodyParams m_model;
  GeometricGains m_gains;
};

}  // namespace softdrone
