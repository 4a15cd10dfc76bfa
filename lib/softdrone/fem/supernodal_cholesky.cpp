// GCC 12 reports a false -Wnull-dereference inside Eigen's CHOLMOD wrapper (as newton_solver.cpp).
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include "softdrone/fem/supernodal_cholesky.hpp"

#include <cstring>

#include "softdrone/fem/serial_openmp_scope.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {

void SupernodalCholesky::analyze_ordered(const Eigen::SparseMatrix<double>& lower, bool allocate) {
  const SerialOpenMpScope serial;
  cholmod_common& c = cholmod();
  c.nmethods = 1;
  c.method[0].ordering = CHOLMOD_NATURAL;
  c.postorder = 0;
  analyzePattern(lower);
  if (!m_cholmodFactor || !m_cholmodFactor->is_super)
    throw ComputationError("CHOLMOD did not produce a supernodal analysis");
  if (allocate) allocate_values();
}

void SupernodalCholesky::allocate_values() {
  const SerialOpenMpScope serial;
  cholmod_common& c = cholmod();
  // Symbolic supernodal -> numeric supernodal LL^T: allocates L->x (xsize values) in place; the
  // factorisations then fill it without reallocating.
  if (!cholmod_change_factor(CHOLMOD_REAL, 1, 1, 1, 1, m_cholmodFactor, &c) || !m_cholmodFactor->x)
    throw ComputationError("CHOLMOD could not allocate the factor (" +
                           std::to_string(m_cholmodFactor->xsize) + " values)");
  std::memset(m_cholmodFactor->x, 0, m_cholmodFactor->xsize * sizeof(double));
}

Eigen::MatrixXd SupernodalCholesky::solve_triangular(int sys, const Eigen::MatrixXd& b) const {
  const SerialOpenMpScope serial;
  // CHOLMOD takes non-const arguments; it neither changes B nor the factor (CholmodBase's own
  // const solve() does the same).
  cholmod_common& c = const_cast<SupernodalCholesky*>(this)->cholmod();
  cholmod_dense rhs = Eigen::viewAsCholmod(const_cast<Eigen::MatrixXd&>(b));
  cholmod_dense* x = cholmod_solve(sys, m_cholmodFactor, &rhs, &c);
  if (!x) throw ComputationError("CHOLMOD could not solve with the factor");
  Eigen::MatrixXd result = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x),
                                                             static_cast<Eigen::Index>(x->nrow),
                                                             static_cast<Eigen::Index>(x->ncol));
  cholmod_free_dense(&x, &c);
  return result;
}

std::vector<int> fill_reducing_ordering(const Eigen::SparseMatrix<double>& lower,
                                        bool best_of_amd_and_metis) {
  const SerialOpenMpScope serial;
  cholmod_common c;
  cholmod_start(&c);
  c.print = 0;
  if (best_of_amd_and_metis) {
    c.nmethods = 2;
    c.method[0].ordering = CHOLMOD_AMD;
    c.method[1].ordering = CHOLMOD_METIS;
  }
  c.supernodal = CHOLMOD_SIMPLICIAL;
  cholmod_sparse a = Eigen::viewAsCholmod(lower.selfadjointView<Eigen::Lower>());
  cholmod_factor* ordering = cholmod_analyze(&a, &c);
  if (!ordering) {
    cholmod_finish(&c);
    throw ComputationError("CHOLMOD could not order the Hessian pattern");
  }
  const int* perm = static_cast<const int*>(ordering->Perm);
  std::vector<int> result(perm, perm + lower.rows());
  cholmod_free_factor(&ordering, &c);
  cholmod_finish(&c);
  return result;
}

}  // namespace softdrone
