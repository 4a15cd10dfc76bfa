#include "softdrone/rom/pod_basis.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <string>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

PodBasis pod_basis(const Eigen::MatrixXd& snapshots, double energy_tolerance, int max_modes,
                   int modes) {
  if (snapshots.rows() == 0 || snapshots.cols() == 0) throw InputError("POD basis: no snapshots");
  if (!(energy_tolerance >= 0.0 && energy_tolerance < 1.0))
    throw InputError("POD basis: energy tolerance " + std::to_string(energy_tolerance) +
                     " outside [0, 1)");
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
  int r = 0;
  if (modes > 0) {
    r = std::min(modes, rank);
  } else {
    double captured = 0.0;
    while (r < rank && (total <= 0.0 || 1.0 - captured / total > energy_tolerance)) {
      captured += energy[r];
      ++r;
    }
    if (max_modes > 0) r = std::min(r, max_modes);
  }
  basis.modes = svd.matrixU().leftCols(r);
  basis.captured = total > 0.0 ? energy.head(r).sum() / total : 1.0;
  return basis;
}

}  // namespace softdrone
