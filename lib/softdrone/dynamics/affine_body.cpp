#include "softdrone/dynamics/affine_body.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

#include "softdrone/fem/dual2.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {

AffineBody AffineBody::from_density(const RigidShape& shape, double density) {
  std::string error;
  if (!shape.is_valid(&error)) throw InputError("object shape: " + error);
  if (!(density > 0.0) || !std::isfinite(density))
    throw InputError("object density must be positive and finite (kg/m^3)");
  AffineBody body;
  body.shape = shape;
  body.mass = density * shape.volume();
  body.inertia = density * shape.unit_density_inertia();
  return body;
}

bool AffineBody::is_valid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!shape.is_valid(error)) return false;
  if (!(mass > 0.0) || !std::isfinite(mass)) return fail("mass must be positive and finite (kg)");
  if (!(orthogonality_stiffness > 0.0) || !std::isfinite(orthogonality_stiffness))
    return fail("orthogonality stiffness must be positive and finite (Pa)");
  if (!inertia.allFinite() || (inertia - inertia.transpose()).norm() > 1e-12 * inertia.norm())
    return fail("inertia must be a finite symmetric matrix (kg m^2)");
  // J = tr(I)/2 - I must be positive definite: the principal moments obey the triangle
  // inequality strictly.
  const Eigen::Matrix3d j = 0.5 * inertia.trace() * Eigen::Matrix3d::Identity() - inertia;
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(j).eigenvalues().minCoeff() <= 0.0)
    return fail(
        "inertia is not that of a solid body (each principal moment must be less than "
        "the sum of the other two)");
  return true;
}

Matrix12d AffineBody::mass_matrix() const {
  const Eigen::Matrix3d j = 0.5 * inertia.trace() * Eigen::Matrix3d::Identity() - inertia;
  Matrix12d m = Matrix12d::Zero();
  m.topLeftCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      m.block<3, 3>(3 + 3 * a, 3 + 3 * b) = j(a, b) * Eigen::Matrix3d::Identity();
  return m;
}

double AffineBody::orthogonality_energy(const Vector12d& q, double* gradient, double* hessian,
                                        bool project_psd) const {
  // On the 9 entries of A (columns a_0, a_1, a_2): sum over (i, j) of (a_i . a_j - delta_ij)^2.
  std::array<DualPoint<9>, 3> a = dual_points<9>(q.data() + 3);
  Dual2<9> e = Dual2<9>::constant(0.0);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      const Dual2<9> r = dot(a[i], a[j]) - Dual2<9>::constant(i == j ? 1.0 : 0.0);
      e = e + r * r;
    }
  const double scale = orthogonality_stiffness * shape.volume();
  e = scale * e;
  if (gradient) {
    Eigen::Map<Vector12d> g(gradient);
    g.setZero();
    g.tail<9>() = e.g;
  }
  if (hessian) {
    Eigen::Map<Matrix12d> h(hessian);
    h.setZero();
    Eigen::Matrix<double, 9, 9> block;
    store_derivatives(e, nullptr, block.data(), project_psd);
    h.bottomRightCorner<9, 9>() = block;
  }
  return e.v;
}

Vector12d affine_coordinates(const Eigen::Isometry3d& pose) {
  Vector12d q;
  q.head<3>() = pose.translation();
  const Eigen::Matrix3d r = pose.linear();
  for (int c = 0; c < 3; ++c) q.segment<3>(3 + 3 * c) = r.col(c);
  return q;
}

Vector12d affine_moved(const Vector12d& q, const Eigen::Isometry3d& motion) {
  Vector12d moved;
  moved.head<3>() = motion * Eigen::Vector3d(q.head<3>());
  for (int c = 0; c < 3; ++c)
    moved.segment<3>(3 + 3 * c) = motion.linear() * q.segment<3>(3 + 3 * c);
  return moved;
}

Eigen::Isometry3d affine_pose(const Vector12d& q) {
  Eigen::Matrix3d a;
  for (int c = 0; c < 3; ++c) a.col(c) = q.segment<3>(3 + 3 * c);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = svd.matrixU() * d * svd.matrixV().transpose();
  pose.translation() = q.head<3>();
  return pose;
}

Eigen::Vector3d affine_point(const Vector12d& q, const Eigen::Vector3d& x) {
  return q.head<3>() + x[0] * q.segment<3>(3) + x[1] * q.segment<3>(6) + x[2] * q.segment<3>(9);
}

Eigen::Matrix<double, 3, 12> affine_point_jacobian(const Eigen::Vector3d& x) {
  Eigen::Matrix<double, 3, 12> j;
  j.leftCols<3>().setIdentity();
  for (int c = 0; c < 3; ++c) j.block<3, 3>(0, 3 + 3 * c) = x[c] * Eigen::Matrix3d::Identity();
  return j;
}

Eigen::Vector3d affine_body_point(const Vector12d& q, const Eigen::Vector3d& world_point) {
  Eigen::Matrix3d a;
  for (int c = 0; c < 3; ++c) a.col(c) = q.segment<3>(3 + 3 * c);
  return a.partialPivLu().solve(world_point - q.head<3>());
}

}  // namespace softdrone
