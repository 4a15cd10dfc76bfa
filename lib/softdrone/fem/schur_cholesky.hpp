#pragma once
// A sparse Cholesky solver that splits an SPD matrix H in two halves and a separator and
// factorises the halves independently, on two threads when it has the machine to itself:
//
//   H = [ A   0   Ca ]    (rows of half 0, half 1, separator; no entry couples the halves,
//       [ 0   B   Cb ]     METIS's node bisection of H's graph, cholmod_bisect)
//       [ Ca' Cb' S  ]
//
// Each half M0 = [A Ca; Ca' S] (and M1 likewise), separator last, has a CHOLMOD supernodal
// factor [L11 0; L21 L22], with L22 L22' = S - Ca' A^-1 Ca (positive definite when H is: it
// exceeds the Schur complement T of H by Cb' B^-1 Cb >= 0). H's Schur complement is then
// T = L22_0 L22_0' + L22_1 L22_1' - S, a small dense matrix (Cholesky, Eigen). A solve runs the
// halves' forward sweeps (CHOLMOD_L), T, and their backward sweeps (CHOLMOD_Lt):
//   x_S = T^-1 (b_S + L22_0 y0_S + L22_1 y1_S),  y_h = L_h^-1 [b_h; 0],
//   x_h = the interior of L_h^-T [y_h interior; L22_h' x_S].
// CHOLMOD 3's supernodal factorisation and solves are single-threaded (its OpenMP regions are
// per-supernode loops) and threaded BLAS gains nothing on these supernodes (BENCHMARKS.md), so
// this tree-level split is what lets one body use two cores. The arithmetic is the same
// whether the halves run on one thread or two: results are bitwise independent of the
// thread count.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <vector>

#include "softdrone/fem/lower_gather.hpp"
#include "softdrone/fem/supernodal_cholesky.hpp"

namespace softdrone {

class SchurCholesky {
 public:
  // Bisects, orders and analyses the pattern of the symmetric matrix with lower triangle
  // LOWER (values ignored). Throws ComputationError if CHOLMOD cannot.
  explicit SchurCholesky(const Eigen::SparseMatrix<double>& lower);

  // Factorises the matrix with lower triangle LOWER (@pre the constructor's pattern); false if
  // it is not positive definite.
  bool factorize(const Eigen::SparseMatrix<double>& lower);
  // H^-1 B with the last successful factorisation.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;

  const std::vector<int>& separator() const { return m_separator; }  // H's rows, ascending
  int separator_size() const { return static_cast<int>(m_separator.size()); }
  int half_size(int h) const {
    return static_cast<int>(m_half[static_cast<std::size_t>(h)].interior.size());
  }
  double flops() const;     // of one factorisation: both halves (CHOLMOD's analyses) and T
  double nonzeros() const;  // nnz of both halves' factors and of T's
  // Whether factorize() and solve() run the halves on two threads: where the calling thread
  // may use threads (SerialOpenMpScope::may_use_threads).
  static bool runs_parallel();

 private:
  struct Half {
    std::vector<int> interior;  // H's rows of the interior, in the half's (fill-reducing) order
    LowerGather gather;         // M_h's lower triangle (interior, then separator) from H's values
    std::unique_ptr<SupernodalCholesky> llt;
    Eigen::MatrixXd l22;  // L22 of the half's factor (dense lower triangle)
  };
  // Runs TASK(0) and TASK(1), on two threads if runs_parallel(); rethrows the first exception.
  template <typename Task>
  void for_both_halves(const Task& task) const;

  std::array<Half, 2> m_half;
  std::vector<int> m_separator;  // H's rows of the separator, in order
  struct Entry {
    int source, row,
        col;  // H's value source goes to S(row, col) (and, off the diagonal, S(col, row))
  };
  std::vector<Entry> m_separator_entries;
  Eigen::LLT<Eigen::MatrixXd> m_schur;  // of T
};

}  // namespace softdrone
