#include "softdrone/rom/reduced_problem.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/dense_lower.hpp"

namespace softdrone {

RomCertificate certify(const FemModel& model, const Eigen::VectorXd& y) {
  RomCertificate c;
  Eigen::VectorXd g;
  model.gradient(y, g);
  const FemNewtonProblem full(model);
  const double scale = full.load_scale(y);
  c.residual = g.norm() / (scale > 0.0 ? scale : full.reference_force());
  c.min_volume_ratio = model.min_volume_ratio(y);
  return c;
}

RomCertificate worst_certificate(const std::vector<RomCertificate>& certificates) {
  RomCertificate w;
  w.min_volume_ratio = std::numeric_limits<double>::infinity();
  for (const RomCertificate& c : certificates) {
    w.residual = std::max(w.residual, c.residual);
    w.min_volume_ratio = std::min(w.min_volume_ratio, c.min_volume_ratio);
  }
  return w;
}

ReducedProblem::ReducedProblem(const FemModel& model, Eigen::VectorXd reference,
                               Eigen::MatrixXd basis)
    : m_full(model), m_reference(std::move(reference)), m_basis(std::move(basis)) {
  if (m_reference.size() != model.num_dofs() || m_basis.rows() != model.num_dofs() ||
      m_basis.cols() < 1)
    throw InputError("reduced problem: expected a reference of " +
                     std::to_string(model.num_dofs()) + " entries and a basis of as many rows");
  m_pattern = dense_lower_pattern(m_basis.cols());
}

double ReducedProblem::gradient(const Eigen::VectorXd& q, Eigen::VectorXd& g) const {
  Eigen::VectorXd full;
  const double e = m_full.model().gradient(reconstruct(q), full);
  g = m_basis.transpose() * full;
  return e;
}

void ReducedProblem::hessian(const Eigen::VectorXd& q, bool project_psd, bool /*low_rank*/,
                             LowRankHessian& h) const {
  m_full.model().hessian(reconstruct(q), project_psd, m_full_hessian);
  const Eigen::MatrixXd h_phi = m_full_hessian.selfadjointView<Eigen::Lower>() * m_basis;
  fill_dense_lower(m_basis.transpose() * h_phi, m_pattern, h.k);
  h.u.resize(num_dofs(), 0);
  h.d.resize(0);
}

}  // namespace softdrone
