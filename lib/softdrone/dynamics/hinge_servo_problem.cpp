#include "softdrone/dynamics/hinge_servo_problem.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

bool HingeServo::is_valid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(stiffness > 0.0) || !std::isfinite(stiffness)) return fail("servo stiffness must be > 0");
  if (!(max_torque > 0.0) || !std::isfinite(max_torque))
    return fail("servo max_torque must be > 0");
  return true;
}

HingeServoProblem::HingeServoProblem(std::vector<HingeServo> servos, double kappa)
    : m_hinges(static_cast<int>(servos.size())), m_servos(std::move(servos)), m_kappa(kappa) {
  std::string error;
  if (m_hinges < 1) throw InputError("hinge servos: at least one hinge");
  for (const HingeServo& servo : m_servos) {
    if (!servo.is_valid(&error)) throw InputError("hinge servos: " + error);
    m_torque_scale = std::max(m_torque_scale, servo.max_torque);
    m_noise += 1e-15 * (kappa + servo.stiffness + servo.max_torque);
  }
  if (!(kappa > 0.0)) throw InputError("hinge servos: kappa must be > 0");
  const int hinges = m_hinges;
  m_commands = Eigen::VectorXd::Zero(hinges);
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < hinges; ++k) {
    entries.emplace_back(2 * k, 2 * k, 0.0);
    entries.emplace_back(2 * k + 1, 2 * k, 0.0);
    entries.emplace_back(2 * k + 1, 2 * k + 1, 0.0);
  }
  m_pattern.resize(2 * hinges, 2 * hinges);
  m_pattern.setFromTriplets(entries.begin(), entries.end());
  m_pattern.makeCompressed();
}

void HingeServoProblem::set_commands(const Eigen::VectorXd& angles) {
  if (angles.size() != m_hinges) throw InputError("hinge servos: one command per hinge");
  m_commands = angles;
}

Eigen::VectorXd HingeServoProblem::angles(const Eigen::VectorXd& z) {
  Eigen::VectorXd a(z.size() / 2);
  for (Eigen::Index k = 0; k < a.size(); ++k) a[k] = std::atan2(z[2 * k + 1], z[2 * k]);
  return a;
}

Eigen::VectorXd HingeServoProblem::unknowns(const Eigen::VectorXd& angles) {
  Eigen::VectorXd z(2 * angles.size());
  for (Eigen::Index k = 0; k < angles.size(); ++k) {
    z[2 * k] = std::cos(angles[k]);
    z[2 * k + 1] = std::sin(angles[k]);
  }
  return z;
}

Eigen::VectorXd HingeServoProblem::torques(const Eigen::VectorXd& z) const {
  Eigen::VectorXd g;
  gradient(z, g);
  Eigen::VectorXd t(m_hinges);
  // dE/dtheta along the circle through z: grad . (-v, u); the orthogonality term has none.
  for (int k = 0; k < m_hinges; ++k) t[k] = -(g[2 * k] * -z[2 * k + 1] + g[2 * k + 1] * z[2 * k]);
  return t;
}

double HingeServoProblem::evaluate(const Eigen::VectorXd& z, Eigen::VectorXd* g,
                                   Eigen::MatrixXd* blocks, bool project_psd) const {
  if (g) g->setZero(2 * m_hinges);
  if (blocks) blocks->setZero(2, 2 * m_hinges);
  double e = 0.0, magnitude = 0.0;
  for (int k = 0; k < m_hinges; ++k) {
    const HingeServo& drive = m_servos[static_cast<std::size_t>(k)];
    const double k_s = drive.stiffness, tau = drive.max_torque, w0 = tau / k_s;
    const Eigen::Vector2d zk = z.segment<2>(2 * k);
    const double r2m1 = zk.squaredNorm() - 1.0;
    const double orth = 0.25 * m_kappa * r2m1 * r2m1;
    // The servo on w = n_c . z, n_c = (-sin theta_c, cos theta_c).
    const Eigen::Vector2d nc(-std::sin(m_commands[k]), std::cos(m_commands[k]));
    const double w = nc.dot(zk);
    const bool stalled = std::abs(w) > w0;
    const double servo = stalled ? tau * (std::abs(w) - 0.5 * w0) : 0.5 * k_s * w * w;
    e += orth + servo;
    magnitude += orth + servo;
    if (g) {
      const double ds = stalled ? tau * (w > 0.0 ? 1.0 : -1.0) : k_s * w;
      g->segment<2>(2 * k) = m_kappa * r2m1 * zk + ds * nc;
    }
    if (blocks) {
      // kappa ((|z|^2 - 1) I + 2 z z^T): eigenvalues kappa (|z|^2 - 1) (tangent, negative
      // inside the circle: dropped when projected) and kappa (3 |z|^2 - 1) (radial).
      Eigen::Matrix2d h =
          m_kappa * (r2m1 * Eigen::Matrix2d::Identity() + 2.0 * zk * zk.transpose());
      if (project_psd) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(h);
        h = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
            eig.eigenvectors().transpose();
      }
      if (!stalled) h += k_s * nc * nc.transpose();
      blocks->middleCols<2>(2 * k) = h;
    }
  }
  m_magnitude = magnitude;
  return e;
}

double HingeServoProblem::gradient(const Eigen::VectorXd& z, Eigen::VectorXd& g) const {
  return evaluate(z, &g, nullptr);
}

void HingeServoProblem::hessian(const Eigen::VectorXd& z, bool project_psd, bool,
                                LowRankHessian& h) const {
  Eigen::MatrixXd blocks;
  evaluate(z, nullptr, &blocks, project_psd);
  h.k = m_pattern;
  for (int c = 0; c < h.k.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(h.k, c); it; ++it)
      it.valueRef() = blocks(it.row() % 2, c);
  h.u.resize(2 * m_hinges, 0);
  h.d.resize(0);
}

}  // namespace softdrone
