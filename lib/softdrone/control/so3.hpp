#pragma once
// Small SO(3) helpers for the geometric controller and the rigid-body integrator
// (hat and vee live in trajectory/flatness.hpp, which the trajectory module also needs).
#include <Eigen/Core>

#include "softdrone/trajectory/flatness.hpp"

namespace softdrone {

// The exponential map exp(hat(w)) (Rodrigues), accurate for small |w|.
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w);

// The rotation nearest to M in the Frobenius norm (polar factor, via SVD), det = +1.
Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& m);

// Lee et al. 2010 attitude error e_R = 1/2 (R_d^T R - R^T R_d)^vee (2.18).
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& r, const Eigen::Matrix3d& r_desired);

// Lee et al. 2010 attitude error function Psi = 1/2 tr(I - R_d^T R), in [0, 2].
double rotation_error_function(const Eigen::Matrix3d& r, const Eigen::Matrix3d& r_desired);

// Rotation from roll, pitch, yaw (rad): Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);

}  // namespace softdrone
