#pragma once
// A rigid object as an affine body (Lan et al., "Affine Body Dynamics", SIGGRAPH 2022): its 12
// coordinates q = (p, a_0, a_1, a_2), the centre of mass p and the columns of A, place a
// body-frame point X at x = p + A X. The kinetic energy of that motion integrated over the body
// is exactly 1/2 q'^T M q' with the constant
//   M = diag(m I_3, J (x) I_3),   J = integral of rho X X^T dV = tr(I)/2 I_3 - I
// (I the inertia tensor about the centre), and a stiff orthogonality energy
//   E_orth = kappa V |A^T A - I|_F^2
// keeps A a rotation to the order of (load / (kappa V)). Contact points move linearly in q, so
// the barrier contact and friction of contact_barrier.hpp see the object like any FEM node.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "softdrone/dynamics/rigid_shape.hpp"

namespace softdrone {

using Vector12d = Eigen::Matrix<double, 12, 1>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;

struct AffineBody {
  RigidShape shape;
  double mass = 0.1;                                      // kg
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();  // about the centre, body frame
  double orthogonality_stiffness = 1e9;                   // kappa (Pa)

  // SHAPE of DENSITY (kg/m^3): mass and inertia from its volume.
  static AffineBody from_density(const RigidShape& shape, double density);
  bool is_valid(std::string* error = nullptr) const;

  Matrix12d mass_matrix() const;
  // E_orth at Q with its gradient and Hessian (12, 12 by 12 column-major) where non-null;
  // PROJECT_PSD clamps the Hessian's negative eigenvalues.
  double orthogonality_energy(const Vector12d& q, double* gradient, double* hessian,
                              bool project_psd) const;
};

// The coordinates of a rigid pose (world from body).
Vector12d affine_coordinates(const Eigen::Isometry3d& pose);
// The rotation nearest to A (polar decomposition) with p: the pose to report.
Eigen::Isometry3d affine_pose(const Vector12d& q);
// The coordinates of the body at Q moved rigidly by MOTION (world): (R p + t, R a_0, R a_1, R a_2).
Vector12d affine_moved(const Vector12d& q, const Eigen::Isometry3d& motion);
// x = p + A X.
Eigen::Vector3d affine_point(const Vector12d& q, const Eigen::Vector3d& body_point);
// dx/dq (3 by 12) of the body point X: [I, X_0 I, X_1 I, X_2 I].
Eigen::Matrix<double, 3, 12> affine_point_jacobian(const Eigen::Vector3d& body_point);
// The body-frame point at world point X: A^-1 (x - p).
Eigen::Vector3d affine_body_point(const Vector12d& q, const Eigen::Vector3d& world_point);

}  // namespace softdrone
