#pragma once
// Solves with H = K + V V^T (V: n by k, k small) through a factor of K alone, by
// Sherman-Morrison-Woodbury: H^-1 = K^-1 - W S^-1 W^T with W = K^-1 V and S = I + V^T W (k extra
// solves per factorisation; S is SPD when K is). The FEM's taut tendons give V = U D^1/2 of
// H = K + U D U^T (LowRankHessian, thesis (6.15)): their dense rank-one couplings stay out of
// the sparse factor.
#include <Eigen/Cholesky>
#include <memory>

#include "softdrone/fem/linear_solver.hpp"

namespace softdrone {

class LowRankUpdateSolver {
 public:
  explicit LowRankUpdateSolver(std::unique_ptr<LinearSolver> k_solver) : m_k(std::move(k_solver)) {}

  void analyse(const Eigen::SparseMatrix<double>& k_lower) {
    m_k->analyse(k_lower);
    m_factorised = false;
  }
  // Factorises K (lower triangle K_LOWER) and the capacitance matrix S of V (k >= 0 columns):
  // the factor then stands for K + V V^T. False, leaving no factor, unless both are SPD.
  bool factorise(const Eigen::SparseMatrix<double>& k_lower, const Eigen::MatrixXd& v);
  // (K + V V^T)^-1 B with the last successful factorisation.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;
  bool factorised() const { return m_factorised; }
  const LinearSolver& k_solver() const { return *m_k; }

 private:
  std::unique_ptr<LinearSolver> m_k;
  Eigen::MatrixXd m_v, m_w;  // V and W = K^-1 V of the factorisation
  Eigen::LLT<Eigen::MatrixXd> m_capacitance;
  bool m_factorised = false;
};

}  // namespace softdrone
