#include "softdrone/fem/permuted_pattern.hpp"

#include "softdrone/fem/supernodal_cholesky.hpp"

namespace softdrone {

PermutedPattern::PermutedPattern(const Eigen::SparseMatrix<double>& lower)
    : m_perm(fill_reducing_ordering(lower)) {
  // Entry (r, c) of H goes to (max, min) of (P^-1 r, P^-1 c).
  const int n = size();
  std::vector<int> inverse(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    inverse[static_cast<std::size_t>(m_perm[static_cast<std::size_t>(k)])] = k;
  m_gather = make_lower_gather(lower, inverse, n);
}

const Eigen::SparseMatrix<double>& PermutedPattern::gather(
    const Eigen::SparseMatrix<double>& h_lower) {
  m_gather.gather(h_lower);
  return m_gather.lower;
}

Eigen::MatrixXd PermutedPattern::to_permuted(const Eigen::MatrixXd& v) const {
  Eigen::MatrixXd p(v.rows(), v.cols());
  for (Eigen::Index k = 0; k < v.rows(); ++k) p.row(k) = v.row(m_perm[static_cast<std::size_t>(k)]);
  return p;
}

Eigen::MatrixXd PermutedPattern::from_permuted(const Eigen::MatrixXd& p) const {
  Eigen::MatrixXd v(p.rows(), p.cols());
  for (Eigen::Index k = 0; k < p.rows(); ++k) v.row(m_perm[static_cast<std::size_t>(k)]) = p.row(k);
  return v;
}

}  // namespace softdrone
