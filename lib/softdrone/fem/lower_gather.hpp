#pragma once
// The lower triangle of a reindexed principal submatrix of a symmetric sparse matrix, with the
// map that gathers its values from the matrix's own: built once per pattern, so that each new
// Hessian costs one indexed copy (no transpose, no sort).
#include <Eigen/SparseCore>
#include <vector>

namespace softdrone {

struct LowerGather {
  Eigen::SparseMatrix<double> lower;  // the pattern; values set by gather()
  std::vector<int> source;            // lower's value k is the input's value source[k]
  // lower's values from H_LOWER (@pre the pattern this gather was made from).
  void gather(const Eigen::SparseMatrix<double>& h_lower);
};

// From the lower triangle H_LOWER of a symmetric n x n matrix and INDEX (size n, the new index
// of each row and column in [0, size), or -1 to drop it): entry (r, c) goes to
// (max, min)(INDEX[r], INDEX[c]) of a SIZE x SIZE lower triangle, with H_LOWER's values.
LowerGather make_lower_gather(const Eigen::SparseMatrix<double>& h_lower,
                              const std::vector<int>& index, int size);

}  // namespace softdrone
