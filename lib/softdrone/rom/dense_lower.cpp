#include "softdrone/rom/dense_lower.hpp"

#include <vector>

namespace softdrone {

Eigen::SparseMatrix<double> dense_lower_pattern(Eigen::Index r) {
  std::vector<Eigen::Triplet<double>> lower;
  lower.reserve(static_cast<std::size_t>(r * (r + 1) / 2));
  for (Eigen::Index j = 0; j < r; ++j)
    for (Eigen::Index i = j; i < r; ++i) lower.emplace_back(i, j, 0.0);
  Eigen::SparseMatrix<double> pattern(r, r);
  pattern.setFromTriplets(lower.begin(), lower.end());
  return pattern;
}

void fill_dense_lower(const Eigen::MatrixXd& dense, const Eigen::SparseMatrix<double>& pattern,
                      Eigen::SparseMatrix<double>& lower) {
  lower = pattern;
  for (Eigen::Index j = 0; j < lower.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(lower, j); it; ++it)
      it.valueRef() = 0.5 * (dense(it.row(), j) + dense(j, it.row()));
}

}  // namespace softdrone
