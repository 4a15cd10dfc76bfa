#pragma once
// Non-negative least squares, min |A x - b| subject to x >= 0, by the active-set method of
// Lawson and Hanson (Solving Least Squares Problems, 1974, Ch. 23), stopped as soon as the
// residual is within a relative tolerance: started from x = 0 it adds one column at a time, so
// a loose tolerance gives a sparse x (the element sampling of energy-conserving
// hyper-reduction uses exactly that). The passive least squares are solved on a QR
// factorisation grown column by column (O(m k) a column), not refactored.
#include <Eigen/Core>

namespace softdrone {

struct NnlsResult {
  Eigen::VectorXd x;
  double relative_residual = 0.0;  // |A x - b| / |b| (0 for b = 0)
  int iterations = 0;              // columns added
  bool converged = false;          // residual within the tolerance, or the KKT conditions hold
};

// A: m by n; B: m. Stops when |A x - b| <= TOLERANCE |b|, when no column can lower the residual
// (the KKT point), or after MAX_ITERATIONS (<= 0: 3 n) additions.
NnlsResult nnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, double tolerance,
                int max_iterations = 0);

}  // namespace softdrone
