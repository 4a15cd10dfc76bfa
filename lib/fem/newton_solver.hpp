#pragma once
// Newton's method for the quasi-static equilibrium of one FemModel, min_Y E(Y, l, X) (thesis
// (2.10)), with CHOLMOD: the symbolic analysis of the fixed Hessian pattern is done once and
// reused across iterations and solves. When the Hessian is not positive definite the iteration
// falls back to per-element PSD projection (and, if still singular, a diagonal shift). The
// backtracking line search never accepts an inverted element (det F <= 0) or a non-finite energy.
// With tendons the factorised matrix is K of H = K + U D U^T (LowRankHessian, thesis
// (6.15)-(6.17)) and H is solved by Sherman-Morrison-Woodbury (low_rank_tendons). A large
// factor is split in two halves and a separator that factorise on two threads (SchurCholesky,
// split_factorization_min_flops); the factor's storage is allocated once, with the analysis.
// Convergence: |grad E|_2 <= tolerance * load scale, where the load scale is the largest 2-norm
// of the external (gravity), tendon and pin forces at the iterate and the option force_floor
// (mu V^(2/3) if all vanish).
#include <Eigen/Cholesky>
#include <Eigen/CholmodSupport>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "fem/fem_model.hpp"
#include "fem/lower_gather.hpp"
#include "fem/schur_cholesky.hpp"
#include "fem/supernodal_cholesky.hpp"

namespace softdrone {

struct NewtonOptions {
  double tolerance = 1e-9;  // relative force residual
  int max_iterations = 100;
  int max_line_search_steps = 40;  // halvings of the step
  double armijo = 1e-4;            // sufficient-decrease constant
  // Inexact Newton with a lagged factor: while a CHOLMOD factor of an earlier Hessian (of this
  // or a previous solve) is at hand, the Newton system is first solved by conjugate gradients
  // preconditioned with it; only when that does not reach the forcing tolerance within the
  // budget (about a factorisation's worth of triangular solves), or meets negative curvature,
  // is the current Hessian factorised. false: factorise at every iteration (plain Newton).
  bool reuse_factorization = true;
  // N: the load scale of the convergence test is never below this. For a body whose loads are
  // tiny (a 1e-2 kg/m^3 gripper: 1e-5 N) the round-off of the pin springs (~1e-12 N per pin)
  // would otherwise sit above tolerance * load; 0 = no floor.
  double force_floor = 0.0;
  // A body solved alone (no enclosing parallel region, not on a body worker thread) whose factor
  // has at least threaded_factorization_min_flops flops is factorised with OpenBLAS on
  // omp_get_max_threads() threads (SerialOpenMpScope::Blas::threaded; CHOLMOD's own regions
  // stay serial). Meant for an idle machine (under load it is many times slower: OpenBLAS's
  // threads wait for each other; BENCHMARKS.md, "FEM, session 4"), and the factor, hence the
  // solution, then differs in the last bits between thread counts and from the same body solved
  // on a worker thread; false (default): every CHOLMOD call is single-threaded and results are
  // bitwise identical for any thread count.
  bool threaded_factorization = false;
  double threaded_factorization_min_flops = 1e9;  // smaller factors lose (BENCHMARKS.md)
  // Factorise H = K + U D U^T without the taut tendons' dense rank-one terms (6.15) (K on the
  // sparse low_rank_pattern, a 6.7 times cheaper factor for a Design 2 finger) and solve with H
  // exactly by Woodbury: H^-1 = K^-1 - W S^-1 W^T, V = U D^1/2, W = K^-1 V, S = I + V^T W (k
  // extra solves per factorisation). false: factorise H on the full pattern.
  bool low_rank_tendons = true;
  // A factor of at least this many flops (CHOLMOD's analysis) is computed as two halves and a
  // separator (SchurCholesky: METIS bisection, the halves factorised and solved on two threads
  // when the body is solved alone); smaller ones, and any whose bisection fails, by one CHOLMOD
  // factor. The choice depends on the pattern only, never on the thread count. inf: never.
  double split_factorization_min_flops = 5e8;
  bool is_valid(std::string* error = nullptr) const;
};

enum class SolveStatus { converged, max_iterations, line_search_failed, inverted_input };
const char* to_string(SolveStatus status);

struct SolveSummary {
  SolveStatus status = SolveStatus::max_iterations;
  double residual = 0.0;         // |grad E| / load scale at the returned configuration
  double load_scale = 0.0;       // N
  int iterations = 0;            // Newton steps taken
  int projected_iterations = 0;  // of which needed the PSD fallback
  int factorizations = 0;        // numeric CHOLMOD factorisations (the dominant cost)
  int pcg_iterations = 0;        // conjugate-gradient iterations with a lagged factor
  double solve_seconds = 0.0;
  bool converged() const { return status == SolveStatus::converged; }
  std::string report() const;  // one line
};

class NewtonSolver {
 public:
  // MODEL must outlive the solver; its loads (base, rest lengths) are set by the caller.
  NewtonSolver(const FemModel& model, const NewtonOptions& options = {});

  // Minimises from INITIAL (3N). The result is positions() whatever the status.
  SolveSummary solve(const Eigen::VectorXd& initial);
  const Eigen::VectorXd& positions() const { return m_y; }
  const Eigen::VectorXd& gradient() const { return m_g; }
  const SolveSummary& summary() const { return m_summary; }
  const NewtonOptions& options() const { return m_options; }
  // A change of low_rank_tendons takes effect (a new symbolic analysis) at the next solve().
  void set_options(const NewtonOptions& options) { m_options = options; }
  // The pattern factorised: K's (low_rank_tendons, with tendons) or the full Hessian's.
  bool factorizes_low_rank() const { return m_low_rank; }
  // Whether the factor is split in two halves and a separator (split_factorization_min_flops).
  bool splits_factor() const { return m_split != nullptr; }
  // CHOLMOD's flop count and nnz(L) of the factor's symbolic analysis (both halves' and the
  // separator's when split).
  double factor_flops() const { return m_factor_flops; }
  double factor_nonzeros() const { return m_factor_nonzeros; }

  // dY/dl = -(d2E/dY2)^-1 d2E/dYdl (6.20)-(6.21) at the last converged solve (3N by #groups).
  // With reuse_factorization the linear systems are solved by CG preconditioned with the lagged
  // factor to a relative residual of 1e-12 (no factorisation); otherwise, or if CG meets
  // non-positive curvature, the exact Hessian is factorised. Throws ComputationError if the
  // last solve did not converge or that factorisation finds H not positive definite.
  Eigen::MatrixXd actuator_jacobian();
  // dC/dl = dC/dY dY/dl for DC_DY (3N) with one solve: lambda = H^-1 dC/dY, dC/dl = -B^T lambda.
  Eigen::VectorXd adjoint_gradient(const Eigen::VectorXd& dc_dy);
  // H^-1 RHS (3N by k) with H the exact Hessian at the last converged solve: CG with the lagged
  // factor to 1e-12, or a factorisation of H (which also proves H positive definite). Throws
  // ComputationError as actuator_jacobian().
  Eigen::MatrixXd solve_at_solution(const Eigen::MatrixXd& rhs);

 private:
  // Orders and analyses K's pattern (LOW_RANK) or H's, and sets up the gather into m_hp.
  void analyse(bool low_rank);
  bool wants_low_rank() const {
    return m_options.low_rank_tendons && !m_model.body().tendons.empty();
  }
  double load_scale(const Eigen::VectorXd& y) const;
  // m_h at m_y (PSD-projected on request), then permute_hessian().
  void assemble_hessian(bool project_psd);
  // m_hp = lower triangle of P m_h.k P^T (values gathered, no CHOLMOD transpose), m_vp = P U D^1/2.
  void permute_hessian();
  // P v and P^T v for 3N vectors (rows of a matrix).
  Eigen::MatrixXd to_permuted(const Eigen::MatrixXd& v) const;
  Eigen::MatrixXd from_permuted(const Eigen::MatrixXd& v) const;
  bool factorize(const Eigen::SparseMatrix<double>& h);
  // Whether factorize() lets OpenBLAS use several threads (see threaded_factorization).
  bool threaded_blas() const;
  // F^-1 RHS with the current factor F of P H P^T (RHS permuted); each CHOLMOD solve is
  // single-threaded (OpenBLAS's 2-thread dgemv in CHOLMOD's supernodal solve would change its
  // bits with the thread count), a split factor's halves run on two threads.
  Eigen::VectorXd factor_solve(const Eigen::VectorXd& rhs) const;
  Eigen::MatrixXd factor_solve(const Eigen::MatrixXd& rhs) const;
  // Factorises KP (P K P^T, possibly projected or shifted) and sets up the Woodbury terms with
  // the current m_vp: the factor then stands for KP + m_vp m_vp^T. False unless K and the
  // capacitance matrix S are positive definite.
  bool factorize_with_tendons(const Eigen::SparseMatrix<double>& kp);
  // (K_f + V_f V_f^T)^-1 RP for the factorised K_f, V_f (permuted vectors, Woodbury).
  Eigen::MatrixXd solve_with_factor(const Eigen::MatrixXd& rp) const;
  // Factorises m_h at m_y (with the PSD fallbacks; EXACT: none was needed, else m_hp keeps the
  // exact values and the factor is of the projected or shifted matrix); false if all fail.
  bool factorize_newton_hessian(SolveSummary& s, bool& exact);
  // Solves H x = RHS (H = m_h, applied as P^T (m_hp + m_vp m_vp^T) P) to RELATIVE_TOLERANCE by CG
  // preconditioned with the current (lagged) factor (solve_with_factor) within BUDGET iterations
  // (counted into ITERATIONS); false if the budget runs out or the curvature is not positive.
  bool preconditioned_cg(const Eigen::VectorXd& rhs, double relative_tolerance, int budget,
                         Eigen::VectorXd& x, int& iterations) const;
  void factorize_at_solution();

  const FemModel& m_model;
  NewtonOptions m_options;
  // CHOLMOD factorises the lower triangle of P H P^T in the natural ordering, P its own
  // fill-reducing ordering of H's pattern (found once): given H and P it would transpose the
  // matrix twice before every factorisation.
  SupernodalCholesky m_llt;
  // Set when the factor is split (split_factorization_min_flops): factorize() and
  // factor_solve() then use it instead of m_llt.
  std::unique_ptr<SchurCholesky> m_split;
  // H = m_h.k + m_h.u diag(m_h.d) m_h.u^T: K (low rank) or H itself with no columns in u.
  LowRankHessian m_h;    // k: the lower triangle on the model's pattern
  LowerGather m_hp;      // lower triangle of P K P^T, gathered from m_h.k
  Eigen::MatrixXd m_vp;  // P U D^1/2 of m_h
  // Woodbury terms of the factor: V_f = m_vp when factorised, W = K_f^-1 V_f, S = I + V_f^T W.
  Eigen::MatrixXd m_factor_v, m_factor_w;
  Eigen::LLT<Eigen::MatrixXd> m_capacitance;
  bool m_low_rank = false;         // m_h.k is K on the model's low_rank_pattern()
  double m_factor_nonzeros = 0.0;  // nnz(L) of CHOLMOD's analysis
  std::vector<int> m_perm;         // row k of P H P^T is row m_perm[k] of H
  Eigen::VectorXd m_y, m_g;
  SolveSummary m_summary;
  bool m_factor_at_solution = false;  // m_llt holds the exact Hessian at m_y
  bool m_have_factor = false;         // m_llt holds a factor of some SPD (projected) Hessian
  bool m_h_at_solution = false;       // m_h is the exact Hessian at m_y
  double m_factor_flops = 0.0;        // of one numeric factorisation (CHOLMOD's analysis)
  int m_pcg_budget = 0;               // CG iterations worth about one factorisation
  double m_energy_noise = 0.0;        // J: absolute round-off of the elastic energy sum
};

}  // namespace softdrone
