#include "softdrone/dynamics/reduced_finger_dynamics.hpp"

#include "softdrone/dynamics/mass_matrix.hpp"
#include "softdrone/fem/dense_cholesky_solver.hpp"

namespace softdrone {
namespace {

Eigen::SparseMatrix<double> dense_lower(const Eigen::MatrixXd& m) {
  std::vector<Eigen::Triplet<double>> entries;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = j; i < m.rows(); ++i) entries.emplace_back(i, j, m(i, j));
  Eigen::SparseMatrix<double> lower(m.rows(), m.cols());
  lower.setFromTriplets(entries.begin(), entries.end());
  return lower;
}

Eigen::Vector3d node(const Eigen::VectorXd& y, Eigen::Index i) {
  return y.segment<3>(3 * i);
}

}  // namespace

Eigen::VectorXd rotational_fictitious_force(const Eigen::SparseMatrix<double>& mass_lower,
                                            const Eigen::MatrixXd& basis, const Eigen::VectorXd& y,
                                            const Eigen::VectorXd& v, const FrameMotion& motion) {
  const Eigen::Vector3d& w = motion.angular_velocity;
  const Eigen::Vector3d& alpha = motion.angular_acceleration;
  if (w.squaredNorm() == 0.0 && alpha.squaredNorm() == 0.0)
    return Eigen::VectorXd::Zero(basis.cols());
  // Through the consistent mass: exact, the field being affine in the position (plus Coriolis).
  Eigen::VectorXd a(y.size());
  for (Eigen::Index i = 0; i < y.size() / 3; ++i) {
    const Eigen::Vector3d r = node(y, i) - motion.rotation_centre;
    a.segment<3>(3 * i) = alpha.cross(r) + w.cross(w.cross(r)) + 2.0 * w.cross(node(v, i));
  }
  const Eigen::VectorXd ma = mass_lower.selfadjointView<Eigen::Lower>() * a;
  return -(basis.transpose() * ma);
}

ReducedFingerDynamics::ReducedFingerDynamics(ReducedFinger& finger, double density,
                                             const TimeIntegrationOptions& integration,
                                             const NewtonOptions& newton)
    : m_finger(finger) {
  m_mass = consistent_mass_matrix(finger.model().body(), density);
  const Eigen::MatrixXd& basis = finger.rom().basis;
  const Eigen::MatrixXd m_phi = m_mass.selfadjointView<Eigen::Lower>() * basis;
  m_reduced_mass = basis.transpose() * m_phi;
  m_reduced_mass = 0.5 * (m_reduced_mass + m_reduced_mass.transpose()).eval();
  NewtonOptions plain = newton;
  plain.reuse_factorization = false;  // as ReducedFinger: an r by r factor is cheap
  m_stepper =
      std::make_unique<TimeStepper>(finger.problem(), dense_lower(m_reduced_mass), integration,
                                    plain, [] { return std::make_unique<DenseCholeskySolver>(); });
}

void ReducedFingerDynamics::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& q_velocity,
                                  double t) {
  m_stepper->reset({q, q_velocity}, t);
}

Eigen::VectorXd ReducedFingerDynamics::positions() const {
  return m_finger.problem().reconstruct(state().y);
}

Eigen::VectorXd ReducedFingerDynamics::velocities() const {
  return m_finger.rom().basis * state().v;
}

StepReport ReducedFingerDynamics::step(double h, const Eigen::VectorXd& lengths,
                                       const FrameMotion& motion, const Eigen::VectorXd& external) {
  m_finger.set_loads(lengths, motion.effective_gravity);
  Eigen::VectorXd force = external.size() ? external : Eigen::VectorXd::Zero(state().y.size());
  force +=
      rotational_fictitious_force(m_mass, m_finger.rom().basis, positions(), velocities(), motion);
  return m_stepper->step(h, force);
}

VibrationModes ReducedFingerDynamics::modes(const Eigen::VectorXd& q,
                                            const Eigen::VectorXd& lengths,
                                            const Eigen::Vector3d& g_finger, int count) {
  m_finger.set_loads(lengths, g_finger);
  LowRankHessian h;
  m_finger.problem().hessian(q, false, false, h);
  return lowest_vibration_modes(h.k, dense_lower(m_reduced_mass), count);
}

}  // namespace softdrone
