#include "softdrone/rom/reduced_problem.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "softdrone/io/input_error.hpp"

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

ReducedProblem::ReducedProblem(const FemModel& model, Eigen::VectorXd reference,
                               Eigen::MatrixXd basis)
    : m_full(model), m_reference(std::move(reference)), m_basis(std::move(basis)) {
  if (m_reference.size() != model.num_dofs() || m_basis.rows() != model.num_dofs() ||
      m_basis.cols() < 1)
    throw InputError("reduced problem: expected a reference of " +
                     std::to_string(model.num_dofs()) + " entries and a basis of as many rows");
  const auto r = m_basis.cols();
  std::vector<Eigen::Triplet<double>> lower;
  for (Eigen::Index j = 0; j < r; ++j)
    for (Eigen::Index i = j; i < r; ++i) lower.emplace_back(i, j, 0.0);
  m_pattern.resize(r, r);
  m_pattern.setFromTriplets(lower.begin(), lower.end());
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
  Eigen::MatrixXd reduced = m_basis.transpose() * h_phi;
  reduced = 0.5 * (reduced + reduced.transpose());
  h.k = m_pattern;
  for (Eigen::Index j = 0; j < h.k.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(h.k, j); it; ++it)
      it.valueRef() = reduced(it.row(), j);
  h.u.resize(num_dofs(), 0);
  h.d.resize(0);
}

}  // namespace softdrone
