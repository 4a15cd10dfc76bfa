#include "softdrone/dynamics/reduced_fictitious_forces.hpp"

#include <string>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// The N rows of coordinate K of a 3N-row matrix or vector.
Eigen::MatrixXd coordinate_rows(const Eigen::MatrixXd& m, int k) {
  Eigen::MatrixXd rows(m.rows() / 3, m.cols());
  for (Eigen::Index i = 0; i < rows.rows(); ++i) rows.row(i) = m.row(3 * i + k);
  return rows;
}

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace

ReducedFictitiousForces::ReducedFictitiousForces(const Eigen::SparseMatrix<double>& mass_lower,
                                                 const Eigen::MatrixXd& basis,
                                                 const Eigen::VectorXd& rest) {
  if (basis.rows() != rest.size() || mass_lower.rows() != rest.size() || rest.size() % 3 != 0)
    throw InputError("reduced fictitious forces: a basis of " + std::to_string(basis.rows()) +
                     " rows, a mass of " + std::to_string(mass_lower.rows()) + " and " +
                     std::to_string(rest.size()) + " rest coordinates");
  const Eigen::MatrixXd m_phi = mass_lower.selfadjointView<Eigen::Lower>() * basis;
  const Eigen::MatrixXd x0 = rest;
  for (int j = 0; j < 3; ++j) {
    const Eigen::MatrixXd mj = coordinate_rows(m_phi, j);  // (M Phi)_j, N by r
    m_m[static_cast<std::size_t>(j)] = mj.transpose() * Eigen::VectorXd::Ones(mj.rows());
    for (int k = 0; k < 3; ++k) {
      const auto jk = static_cast<std::size_t>(3 * j + k);
      m_p[jk] = mj.transpose() * coordinate_rows(basis, k);  // M symmetric: (M Phi)_j^T Phi_k
      m_px[jk] = mj.transpose() * coordinate_rows(x0, k);
    }
  }
}

Eigen::VectorXd ReducedFictitiousForces::force(const Eigen::VectorXd& q,
                                               const Eigen::VectorXd& q_velocity,
                                               const FrameMotion& motion) const {
  const Eigen::Vector3d& w = motion.angular_velocity;
  const Eigen::Vector3d& c = motion.rotation_centre;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(q.size());
  if (w.squaredNorm() == 0.0 && motion.angular_acceleration.squaredNorm() == 0.0) return f;
  const Eigen::Matrix3d cw = cross_matrix(w);
  const Eigen::Matrix3d a = cross_matrix(motion.angular_acceleration) + cw * cw;
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) {
      const auto jk = static_cast<std::size_t>(3 * j + k);
      const double ajk = a(j, k), wjk = 2.0 * cw(j, k);
      if (ajk != 0.0) {
        f.noalias() -= ajk * (m_p[jk] * q);
        f -= ajk * (m_px[jk] - c[k] * m_m[static_cast<std::size_t>(j)]);
      }
      if (wjk != 0.0) f.noalias() -= wjk * (m_p[jk] * q_velocity);
    }
  return f;
}

}  // namespace softdrone
