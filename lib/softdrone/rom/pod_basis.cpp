#include "softdrone/rom/pod_basis.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <string>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

namespace {

void check_input(const Eigen::MatrixXd& snapshots, double energy_tolerance) {
  if (snapshots.rows() == 0 || snapshots.cols() == 0) throw InputError("POD basis: no snapshots");
  if (!(energy_tolerance >= 0.0 && energy_tolerance < 1.0))
    throw InputError("POD basis: energy tolerance " + std::to_string(energy_tolerance) +
                     " outside [0, 1)");
}

// How many of the leading modes to keep, ENERGY their captured energies (descending), the first
// RANK of them above round-off: MODES if given, else by ENERGY_TOLERANCE capped at MAX_MODES.
int kept_modes(const Eigen::VectorXd& energy, int rank, double energy_tolerance, int max_modes,
               int modes) {
  if (modes > 0) return std::min(modes, rank);
  const double total = energy.sum();
  double captured = 0.0;
  int r = 0;
  while (r < rank && (total <= 0.0 || 1.0 - captured / total > energy_tolerance)) {
    captured += energy[r];
    ++r;
  }
  return max_modes > 0 ? std::min(r, max_modes) : r;
}

}  // namespace

PodBasis pod_basis(const Eigen::MatrixXd& snapshots, double energy_tolerance, int max_modes,
                   int modes) {
  check_input(snapshots, energy_tolerance);
  // Thin SVD of the tall 3N by S matrix: S is a few hundred at most.
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(snapshots, Eigen::ComputeThinU);
  PodBasis basis;
  basis.singular_values = svd.singularValues();
  const Eigen::VectorXd energy = basis.singular_values.array().square();
  const double total = energy.sum();
  // Numerical rank: singular values above round-off of the largest.
  const double floor = basis.singular_values.size() > 0
                           ? 1e-12 * basis.singular_values[0] * std::sqrt(snapshots.rows())
                           : 0.0;
  int rank = 0;
  while (rank < basis.singular_values.size() && basis.singular_values[rank] > floor) ++rank;
  const int r = kept_modes(energy, rank, energy_tolerance, max_modes, modes);
  basis.modes = svd.matrixU().leftCols(r);
  basis.captured = total > 0.0 ? energy.head(r).sum() / total : 1.0;
  return basis;
}

PodBasis pod_basis(const Eigen::MatrixXd& snapshots, const Eigen::SparseMatrix<double>& inner,
                   double energy_tolerance, int max_modes, int modes) {
  check_input(snapshots, energy_tolerance);
  if (inner.rows() != snapshots.rows() || inner.cols() != snapshots.rows())
    throw InputError("POD basis: the inner product's size is not the snapshots'");
  // The method of snapshots in the inner product: C = U^T K U = V L V^T, modes U V L^-1/2.
  const Eigen::MatrixXd ku = inner.selfadjointView<Eigen::Lower>() * snapshots;
  const Eigen::MatrixXd c = snapshots.transpose() * ku;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (c + c.transpose()));
  const Eigen::Index s = c.rows();
  Eigen::VectorXd lambda(s);
  Eigen::MatrixXd v(s, s);
  for (Eigen::Index i = 0; i < s; ++i) {  // descending
    lambda[i] = std::max(0.0, eig.eigenvalues()[s - 1 - i]);
    v.col(i) = eig.eigenvectors().col(s - 1 - i);
  }
  PodBasis basis;
  basis.singular_values = lambda.cwiseSqrt();
  const double total = lambda.sum();
  const double floor = lambda.size() > 0 ? 1e-20 * lambda[0] * static_cast<double>(s) : 0.0;
  int rank = 0;
  while (rank < s && lambda[rank] > floor) ++rank;
  const int r = kept_modes(lambda, rank, energy_tolerance, max_modes, modes);
  Eigen::MatrixXd phi = snapshots * v.leftCols(r);
  for (int i = 0; i < r; ++i) phi.col(i) /= std::sqrt(lambda[i]);
  // The same span, orthonormal in the Euclidean inner product (what the model's projections use).
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(phi);
  basis.modes = qr.householderQ() * Eigen::MatrixXd::Identity(phi.rows(), r);
  basis.captured = total > 0.0 ? lambda.head(r).sum() / total : 1.0;
  return basis;
}

}  // namespace softdrone
