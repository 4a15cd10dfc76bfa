#pragma once
// The dense r by r Hessian of a reduced model in the Newton loop's sparse lower-triangle form
// (every entry of the lower triangle is a nonzero), for DenseCholeskySolver.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace softdrone {

// The pattern of every lower-triangle entry of an R by R matrix (values zero).
Eigen::SparseMatrix<double> dense_lower_pattern(Eigen::Index r);
// Writes the lower triangle of the symmetric part of DENSE into LOWER (which takes the pattern
// PATTERN, dense_lower_pattern of the same size).
void fill_dense_lower(const Eigen::MatrixXd& dense, const Eigen::SparseMatrix<double>& pattern,
                      Eigen::SparseMatrix<double>& lower);

}  // namespace softdrone
