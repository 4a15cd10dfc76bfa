#pragma once
// A fill-reducing symmetric permutation P of a sparse pattern, found once: the lower triangle of
// P H P^T gathered straight from H's lower triangle (no transpose), and P applied to vectors.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "softdrone/fem/lower_gather.hpp"

namespace softdrone {

class PermutedPattern {
 public:
  PermutedPattern() = default;
  // CHOLMOD's fill-reducing ordering of the pattern of LOWER (the lower triangle of H).
  explicit PermutedPattern(const Eigen::SparseMatrix<double>& lower);

  int size() const { return static_cast<int>(m_perm.size()); }
  // The lower triangle of P H P^T for H's lower triangle H_LOWER (@pre the pattern given).
  const Eigen::SparseMatrix<double>& gather(const Eigen::SparseMatrix<double>& h_lower);
  const Eigen::SparseMatrix<double>& permuted() const { return m_gather.lower; }
  // P V and P^T V for matrices of size() rows.
  Eigen::MatrixXd to_permuted(const Eigen::MatrixXd& v) const;
  Eigen::MatrixXd from_permuted(const Eigen::MatrixXd& p) const;

 private:
  std::vector<int> m_perm;  // row k of P H P^T is row m_perm[k] of H
  LowerGather m_gather;
};

}  // namespace softdrone
