#pragma once
// Eigen's CHOLMOD supernodal LL^T (CholmodSupernodalLLT, lower triangle, CHOLMOD's int API) with
// access to CHOLMOD's factor, and its numeric storage allocated with the symbolic analysis.
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <vector>

namespace softdrone {

class SupernodalCholesky
    : public Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
 public:
  SupernodalCholesky() { cholmod().print = 0; }  // not-positive-definite is handled, not a warning
  // The symbolic analysis of LOWER's pattern (a lower triangle already in its fill-reducing
  // order: CHOLMOD's natural ordering, no postorder, so that it factorises the input as it is,
  // without transposing it twice per factorisation), then (ALLOCATE) allocate_values().
  // Single-threaded.
  void analyze_ordered(const Eigen::SparseMatrix<double>& lower, bool allocate = true);
  // The factor's values allocated and touched (on huge pages where the program asks SuiteSparse
  // for them, tools/runtime), so
  // that no factorisation page-faults its 8 nnz(L) bytes in: setup, once per pattern, like the
  // analysis (@pre analyze_ordered).
  void allocate_values();
  // L^-1 B (SYS = CHOLMOD_L) or L^-T B (CHOLMOD_Lt) with the last factorisation (numeric, in
  // the natural ordering of analyze_ordered: no permutation is applied). Single-threaded.
  Eigen::MatrixXd solve_triangular(int sys, const Eigen::MatrixXd& b) const;
  // CHOLMOD's factor (supernodal, LL^T once numeric); null before the analysis.
  const cholmod_factor* factor() const { return m_cholmodFactor; }
};

// CHOLMOD's fill-reducing ordering of the symmetric matrix with lower triangle LOWER, from a
// cheap simplicial analysis: row k of P H P^T is row result[k] of H, postordered. Its default
// strategy (AMD, METIS only when AMD's fill is high), or with BEST_OF_AMD_AND_METIS both and
// the one with the smaller factor. Single-threaded.
std::vector<int> fill_reducing_ordering(const Eigen::SparseMatrix<double>& lower,
                                        bool best_of_amd_and_metis = false);

}  // namespace softdrone
