#include "softdrone/rom/ecsw.hpp"

#include <string>

#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/nnls.hpp"

namespace softdrone {
namespace {

// Phi_e^T g_e(Y) of element E (r).
Eigen::VectorXd element_reduced_force(const ElementEnergy& term, int e,
                                      const Eigen::MatrixXd& basis, const Eigen::VectorXd& y) {
  const auto nodes = term.element_nodes(e);
  const auto k = static_cast<Eigen::Index>(nodes.size());
  Eigen::VectorXd x(3 * k), g(3 * k);
  for (Eigen::Index a = 0; a < k; ++a)
    x.segment<3>(3 * a) = y.segment<3>(3 * nodes[static_cast<std::size_t>(a)]);
  term.element_eval(e, x.data(), g.data(), nullptr, false);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(basis.cols());
  for (Eigen::Index a = 0; a < k; ++a)
    f += basis.middleRows(3 * nodes[static_cast<std::size_t>(a)], 3).transpose() *
         g.segment<3>(3 * a);
  return f;
}

}  // namespace

ElementSample ecsw_sample(const ElementEnergy& term, const Eigen::MatrixXd& basis,
                          const std::vector<Eigen::VectorXd>& snapshots, double tolerance,
                          bool per_snapshot) {
  if (snapshots.empty() || basis.cols() == 0) throw InputError("ECSW: no snapshots or no basis");
  if (!(tolerance > 0.0 && tolerance < 1.0)) throw InputError("ECSW: tolerance outside (0, 1)");
  for (const Eigen::VectorXd& y : snapshots)
    if (y.size() != basis.rows())
      throw InputError("ECSW: a snapshot has " + std::to_string(y.size()) + " entries, the basis " +
                       std::to_string(basis.rows()) + " rows");
  const Eigen::Index r = basis.cols();
  const auto s = static_cast<Eigen::Index>(snapshots.size());
  const int n = term.num_elements();
  // G: one column per element, the r reduced force entries of each snapshot stacked; b = G 1.
  Eigen::MatrixXd g(r * s, n);
  for (int e = 0; e < n; ++e)
    for (Eigen::Index k = 0; k < s; ++k)
      g.col(e).segment(k * r, r) =
          element_reduced_force(term, e, basis, snapshots[static_cast<std::size_t>(k)]);
  Eigen::VectorXd b = g.rowwise().sum();
  if (per_snapshot)
    for (Eigen::Index k = 0; k < s; ++k) {
      const double norm = b.segment(k * r, r).norm();
      if (norm > 0.0) {
        g.middleRows(k * r, r) /= norm;
        b.segment(k * r, r) /= norm;
      }
    }
  const NnlsResult fit = nnls(g, b, tolerance);
  ElementSample sample;
  sample.num_elements = n;
  for (int e = 0; e < n; ++e)
    if (fit.x[e] > 0.0) {
      sample.elements.push_back(e);
      sample.weights.push_back(fit.x[e]);
    }
  sample.training_error = fit.relative_residual;
  return sample;
}

Eigen::VectorXd sampled_reduced_force(const ElementEnergy& term, const ElementSample& sample,
                                      const Eigen::MatrixXd& basis, const Eigen::VectorXd& y) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(basis.cols());
  for (std::size_t k = 0; k < sample.elements.size(); ++k)
    f += sample.weights[k] * element_reduced_force(term, sample.elements[k], basis, y);
  return f;
}

Eigen::VectorXd full_reduced_force(const ElementEnergy& term, const Eigen::MatrixXd& basis,
                                   const Eigen::VectorXd& y) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(basis.cols());
  for (int e = 0; e < term.num_elements(); ++e) f += element_reduced_force(term, e, basis, y);
  return f;
}

}  // namespace softdrone
