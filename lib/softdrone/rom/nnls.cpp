#include "softdrone/rom/nnls.hpp"

#include <Eigen/QR>
#include <limits>
#include <string>
#include <vector>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// The least-squares solution on the columns PASSIVE of A (the others zero), as a full vector.
Eigen::VectorXd passive_solution(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                 const std::vector<int>& passive) {
  Eigen::MatrixXd ap(a.rows(), static_cast<Eigen::Index>(passive.size()));
  for (std::size_t k = 0; k < passive.size(); ++k)
    ap.col(static_cast<Eigen::Index>(k)) = a.col(passive[k]);
  const Eigen::VectorXd zp = ap.colPivHouseholderQr().solve(b);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(a.cols());
  for (std::size_t k = 0; k < passive.size(); ++k) z[passive[k]] = zp[static_cast<Eigen::Index>(k)];
  return z;
}

}  // namespace

NnlsResult nnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, double tolerance,
                int max_iterations) {
  if (a.rows() != b.size())
    throw InputError("NNLS: A has " + std::to_string(a.rows()) + " rows, b " +
                     std::to_string(b.size()) + " entries");
  if (!(tolerance >= 0.0)) throw InputError("NNLS: tolerance must be >= 0");
  const Eigen::Index n = a.cols();
  if (max_iterations <= 0) max_iterations = static_cast<int>(3 * n);
  NnlsResult r;
  r.x = Eigen::VectorXd::Zero(n);
  const double b_norm = b.norm();
  if (b_norm == 0.0) {
    r.converged = true;
    return r;
  }
  std::vector<char> in_passive(static_cast<std::size_t>(n), 0);
  std::vector<int> passive;
  Eigen::VectorXd residual = b;
  while (true) {
    r.relative_residual = residual.norm() / b_norm;
    if (r.relative_residual <= tolerance) {
      r.converged = true;
      break;
    }
    if (r.iterations >= max_iterations) break;
    // The column along which the residual falls fastest (the largest dual w = A^T residual).
    const Eigen::VectorXd w = a.transpose() * residual;
    Eigen::Index best = -1;
    double largest = 0.0;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!in_passive[static_cast<std::size_t>(j)] && w[j] > largest) {
        largest = w[j];
        best = j;
      }
    // KKT: no column with a positive dual; round-off keeps a tiny positive one from looping.
    if (best < 0 || largest <= 1e-14 * a.norm() * residual.norm()) {
      r.converged = true;
      break;
    }
    in_passive[static_cast<std::size_t>(best)] = 1;
    passive.push_back(static_cast<int>(best));
    ++r.iterations;
    // Inner loop: move towards the passive least-squares solution, dropping columns whose
    // coefficients would turn negative.
    while (true) {
      const Eigen::VectorXd z = passive_solution(a, b, passive);
      bool feasible = true;
      for (int j : passive) feasible = feasible && z[j] > 0.0;
      if (feasible) {
        r.x = z;
        break;
      }
      double alpha = std::numeric_limits<double>::infinity();
      for (int j : passive)
        if (z[j] <= 0.0) alpha = std::min(alpha, r.x[j] / (r.x[j] - z[j]));
      r.x += alpha * (z - r.x);
      std::vector<int> kept;
      for (int j : passive) {
        if (r.x[j] > 1e-15 * r.x.cwiseAbs().maxCoeff()) {
          kept.push_back(j);
        } else {
          r.x[j] = 0.0;
          in_passive[static_cast<std::size_t>(j)] = 0;
        }
      }
      passive = std::move(kept);
      if (passive.empty()) break;
    }
    residual = b - a * r.x;
  }
  return r;
}

}  // namespace softdrone
