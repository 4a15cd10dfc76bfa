#pragma once
// Differential flatness of the quadrotor (Mellinger & Kumar 2011; Lee et al. 2010): the desired
// rotation R_d, angular velocity Omega_d and its derivative from a desired force direction and a
// desired heading, with all time derivatives in closed form (no finite differences).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace softdrone {

// The hat map: hat(w) * v = w x v.
inline Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

// The vee map, inverse of hat (reads the skew-symmetric part of M).
inline Eigen::Vector3d vee(const Eigen::Matrix3d& m) {
  return {0.5 * (m(2, 1) - m(1, 2)), 0.5 * (m(0, 2) - m(2, 0)), 0.5 * (m(1, 0) - m(0, 1))};
}

// A vector and its first two time derivatives.
struct VectorJet {
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  Eigen::Vector3d d1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d d2 = Eigen::Vector3d::Zero();
};

// The unit vector v/|v| and its first two time derivatives. @pre |v| > 0.
VectorJet normalized_jet(const VectorJet& v);

// The desired attitude and its derivatives.
struct AttitudeReference {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();      // R_d = [b1 b2 b3], body to world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // Omega_d (body, rad/s)
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // dOmega_d/dt (rad/s^2)
  double thrust = 0.0;                                             // |F| (N)
};

// R_d from the desired force F (world, N, along b3 = F/|F|) and the heading b1d (world, not
// necessarily unit, not parallel to F) as in Lee et al. 2010: b2 = b3 x b1d / |b3 x b1d|,
// R_d = [b2 x b3, b2, b3]; Omega_d = (R_d^T dR_d)^vee, dOmega_d = (R_d^T d2R_d -
// hat(Omega_d)^2)^vee.
AttitudeReference attitude_from_force(const VectorJet& force, const VectorJet& heading);

// The heading b1d = (cos yaw, sin yaw, 0) and its derivatives from yaw and its derivatives.
VectorJet heading_from_yaw(double yaw, double yaw_rate, double yaw_acceleration);

// Flatness of a trajectory: the force m (p'' - g) and its derivatives m p''', m p''''.
// ACCEL, JERK, SNAP in m/s^2, m/s^3, m/s^4; MASS in kg; GRAVITY the vector (m/s^2).
AttitudeReference flat_attitude(double mass, const Eigen::Vector3d& gravity,
                                const Eigen::Vector3d& accel, const Eigen::Vector3d& jerk,
                                const Eigen::Vector3d& snap, const VectorJet& heading);

}  // namespace softdrone
