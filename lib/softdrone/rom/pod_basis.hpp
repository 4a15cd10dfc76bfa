#pragma once
// Proper orthogonal decomposition of equilibrium snapshots: the reduced-order model's basis.
// The columns of a snapshot matrix are displacements u_s = y_s - x (3N each, one per solved
// equilibrium, from a common reference configuration x); the basis is their leading left
// singular vectors, as many as capture all but ENERGY_TOLERANCE of sum sigma_i^2 (the
// snapshots' squared Frobenius norm), or a given count.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace softdrone {

struct PodBasis {
  Eigen::MatrixXd modes;            // 3N by r, orthonormal columns
  Eigen::VectorXd singular_values;  // every singular value of the snapshots, descending
  double captured = 0.0;            // sum of the r leading sigma^2 / sum of all (1 if all zero)
  int size() const { return static_cast<int>(modes.cols()); }
};

// The POD basis of SNAPSHOTS (3N by S, S >= 1): the fewest modes that leave at most
// ENERGY_TOLERANCE (in [0, 1)) of the squared norm uncaptured, at most MAX_MODES (<= 0: no cap);
// or, with MODES > 0, exactly min(MODES, rank) modes. InputError for an empty matrix or a
// tolerance out of range.
PodBasis pod_basis(const Eigen::MatrixXd& snapshots, double energy_tolerance, int max_modes = 0,
                   int modes = 0);

// The same in the inner product <u, v> = u^T K v of INNER (lower triangle of a symmetric
// positive semi-definite 3N by 3N K, e.g. the stiffness at rest): the modes capture all but
// ENERGY_TOLERANCE of the snapshots' summed squared K-norm; returned orthonormal in the
// Euclidean inner product (the same span), singular_values the K-norm ones.
PodBasis pod_basis(const Eigen::MatrixXd& snapshots, const Eigen::SparseMatrix<double>& inner,
                   double energy_tolerance, int max_modes = 0, int modes = 0);

}  // namespace softdrone
