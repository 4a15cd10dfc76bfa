#include "softdrone/rom/reduced_finger.hpp"

#include <Eigen/Cholesky>
#include <limits>
#include <string>

#include "softdrone/fem/dense_cholesky_solver.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/finger_frame.hpp"
#include "softdrone/rom/load_samples.hpp"

namespace softdrone {

ReducedFinger::ReducedFinger(FemBody finger_body, const Material& material, double pin_stiffness,
                             const ContactOptions& self_contact, ReducedModel rom,
                             const NewtonOptions& options)
    : m_rom(std::move(rom)) {
  require_trained_finger(m_rom.fingerprint,
                         body_fingerprint(finger_body, material, pin_stiffness, self_contact),
                         "the scene's finger");
  const int groups = static_cast<int>(scene_groups(finger_body).size());
  m_model = std::make_unique<FemModel>(std::move(finger_body), material, pin_stiffness, groups,
                                       self_contact);
  m_problem = std::make_unique<HyperReducedProblem>(*m_model, m_rom.basis, m_rom.sample);
  // Plain Newton: an r by r factorisation costs less than the CG with a lagged one. (Modified
  // Newton, the last factor kept while it contracts the residual by 4x, took four times the
  // iterations and twice the time: the reduced Hessian costs only about five gradients.)
  NewtonOptions reduced = options;
  reduced.reuse_factorization = false;
  m_loop = std::make_unique<NewtonLoop>(*m_problem, reduced,
                                        [] { return std::make_unique<DenseCholeskySolver>(); });
  m_loop->set_positions(Eigen::VectorXd::Zero(m_problem->num_dofs()));
}

Eigen::VectorXd ReducedFinger::nearest_training_state(const Eigen::VectorXd& lengths,
                                                      const Eigen::Vector3d& g_finger) const {
  LoadSample asked, trained;
  asked.lengths = lengths;
  asked.g_finger = g_finger;
  double best = std::numeric_limits<double>::infinity();
  Eigen::Index nearest = -1;
  for (Eigen::Index s = 0; s < m_rom.training_lengths.rows(); ++s) {
    trained.lengths = m_rom.training_lengths.row(s).transpose();
    trained.g_finger = m_rom.training_gravity.row(s).transpose();
    if (const double d = distance(asked, trained, m_rom.box); d < best) {
      best = d;
      nearest = s;
    }
  }
  if (nearest < 0) return Eigen::VectorXd::Zero(m_problem->num_dofs());
  return m_rom.training_coordinates.row(nearest).transpose();
}

void ReducedFinger::set_loads(const Eigen::VectorXd& lengths, const Eigen::Vector3d& g_finger) {
  m_model->set_base(Eigen::Isometry3d::Identity(), g_finger);
  m_model->set_rest_lengths(lengths);
}

SolveSummary ReducedFinger::solve(const Eigen::VectorXd& lengths, const Eigen::Vector3d& g_finger,
                                  const Eigen::Vector3d& g_base, const Eigen::VectorXd* q_start) {
  set_loads(lengths, g_finger);
  m_extrapolated = !m_rom.box.contains(lengths, g_base);
  const Eigen::VectorXd start = q_start ? *q_start : nearest_training_state(lengths, g_finger);
  return m_loop->solve(start);
}

Eigen::MatrixXd ReducedFinger::coordinate_jacobian(const Eigen::VectorXd& lengths,
                                                   const Eigen::Vector3d& g_finger,
                                                   const Eigen::VectorXd& q) {
  set_loads(lengths, g_finger);
  LowRankHessian h;
  m_problem->hessian(q, false, false, h);
  const Eigen::LLT<Eigen::MatrixXd> llt(Eigen::MatrixXd(h.k).selfadjointView<Eigen::Lower>());
  if (llt.info() != Eigen::Success)
    throw ComputationError(
        "reduced actuator Jacobian: the reduced Hessian is not positive definite");
  return -llt.solve(m_problem->rest_length_mixed_derivative(q));
}

Eigen::MatrixXd ReducedFinger::actuator_jacobian(const Eigen::VectorXd& lengths,
                                                 const Eigen::Vector3d& g_finger,
                                                 const Eigen::VectorXd& q) {
  return m_problem->basis() * coordinate_jacobian(lengths, g_finger, q);
}

Eigen::MatrixXd ReducedFinger::coordinate_tangent() const {
  // The factor must be this solve's own (one of another body or solve would make the result
  // depend on which finger solved what).
  const SolveSummary& s = m_loop->summary();
  if (!s.converged() || s.iterations == 0) return {};
  const Eigen::MatrixXd dq =
      m_loop->solve_with_last_factor(m_problem->rest_length_mixed_derivative(coordinates()));
  if (dq.size() == 0 || !dq.allFinite()) return {};
  return -dq;
}

RomCertificate ReducedFinger::certificate() const {
  return certify(*m_model, positions());
}

RomCertificate ReducedFinger::certificate(const Eigen::VectorXd& lengths,
                                          const Eigen::Vector3d& g_finger,
                                          const Eigen::VectorXd& y) {
  set_loads(lengths, g_finger);
  return certify(*m_model, y);
}

}  // namespace softdrone
