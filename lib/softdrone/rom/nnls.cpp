#include "softdrone/rom/nnls.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// The thin QR factorisation A_P = Q R of the passive columns, grown one column at a time by
// classical Gram-Schmidt with one reorthogonalisation (CGS2, orthogonal to working precision),
// so that each least-squares solve on the passive set costs O(m k) for the new column and a
// k by k triangular solve, not a fresh O(m k^2) factorisation (Lawson and Hanson's own
// algorithm updates its factorisation the same way).
class GrowingQr {
 public:
  GrowingQr(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) : m_a(a), m_b(b) {}

  // Appends column J; false (and nothing appended) if it is numerically in the span of those.
  bool add(int j) {
    const auto k = static_cast<Eigen::Index>(m_columns.size());
    if (k == m_q.cols()) reserve(std::max<Eigen::Index>(16, 2 * k));
    Eigen::VectorXd v = m_a.col(j);
    const double original = v.norm();
    Eigen::VectorXd r = Eigen::VectorXd::Zero(k);
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::VectorXd c = m_q.leftCols(k).transpose() * v;
      v.noalias() -= m_q.leftCols(k) * c;
      r += c;
    }
    const double rho = v.norm();
    if (!(rho > 1e-10 * original)) return false;
    m_q.col(k) = v / rho;
    m_r.col(k).head(k) = r;
    m_r(k, k) = rho;
    m_qtb[k] = m_q.col(k).dot(m_b);
    m_columns.push_back(j);
    return true;
  }
  // Refactors from scratch on COLUMNS; returns those left out as dependent on the others.
  std::vector<int> reset(const std::vector<int>& columns) {
    m_columns.clear();
    std::vector<int> dependent;
    for (int j : columns)
      if (!add(j)) dependent.push_back(j);
    return dependent;
  }
  const std::vector<int>& columns() const { return m_columns; }
  // b - A_P z_P at the least-squares solution z on columns(): b - Q Q^T b (b if none).
  Eigen::VectorXd residual() const {
    const auto k = static_cast<Eigen::Index>(m_columns.size());
    if (k == 0) return m_b;
    return m_b - m_q.leftCols(k) * m_qtb.head(k);
  }
  // The least-squares coefficients on columns() (in their order), as a full vector of N.
  Eigen::VectorXd solution(Eigen::Index n) const {
    const auto k = static_cast<Eigen::Index>(m_columns.size());
    const Eigen::VectorXd zp =
        m_r.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(m_qtb.head(k));
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < k; ++i) z[m_columns[static_cast<std::size_t>(i)]] = zp[i];
    return z;
  }

 private:
  void reserve(Eigen::Index capacity) {
    m_q.conservativeResize(m_a.rows(), capacity);
    m_r.conservativeResize(capacity, capacity);
    m_qtb.conservativeResize(capacity);
  }
  const Eigen::MatrixXd& m_a;
  const Eigen::VectorXd& m_b;
  Eigen::MatrixXd m_q, m_r;
  Eigen::VectorXd m_qtb;  // Q^T b
  std::vector<int> m_columns;
};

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
  const double a_norm = a.norm();
  // 0: active (x_j = 0), 1: passive, 2: left out (dependent on the passive columns when tried).
  std::vector<char> state(static_cast<std::size_t>(n), 0);
  GrowingQr qr(a, b);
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
      if (state[static_cast<std::size_t>(j)] == 0 && w[j] > largest) {
        largest = w[j];
        best = j;
      }
    // KKT: no column with a positive dual; round-off keeps a tiny positive one from looping.
    if (best < 0 || largest <= 1e-14 * a_norm * residual.norm()) {
      r.converged = true;
      break;
    }
    ++r.iterations;
    if (!qr.add(static_cast<int>(best))) {
      state[static_cast<std::size_t>(best)] = 2;
      continue;
    }
    state[static_cast<std::size_t>(best)] = 1;
    // Inner loop: move towards the passive least-squares solution, dropping columns whose
    // coefficients would turn negative.
    while (true) {
      const Eigen::VectorXd z = qr.solution(n);
      bool feasible = true;
      for (int j : qr.columns()) feasible = feasible && z[j] > 0.0;
      if (feasible) {
        r.x = z;
        break;
      }
      double alpha = std::numeric_limits<double>::infinity();
      for (int j : qr.columns())
        if (z[j] <= 0.0) alpha = std::min(alpha, r.x[j] / (r.x[j] - z[j]));
      r.x += alpha * (z - r.x);
      std::vector<int> kept;
      for (int j : qr.columns()) {
        if (r.x[j] > 1e-15 * r.x.cwiseAbs().maxCoeff()) {
          kept.push_back(j);
        } else {
          r.x[j] = 0.0;
          state[static_cast<std::size_t>(j)] = 0;
        }
      }
      for (int j : qr.reset(kept)) {
        r.x[j] = 0.0;  // dependent once the others are gone: leave it out from now on
        state[static_cast<std::size_t>(j)] = 2;
      }
      if (qr.columns().empty()) break;
    }
    residual = qr.residual();
  }
  return r;
}

}  // namespace softdrone
