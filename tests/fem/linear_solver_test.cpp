// The linear-solver layer of the Newton loop: every LinearSolver solves a box Hessian like a
// dense reference and refuses exactly the matrices that are not positive definite; Woodbury
// solves K + V V^T from K's factor; the Newton loop finds the same equilibrium on the dense
// solver as on the sparse one; a Hessian that no shift can factorise ends
// factorization_failed, not line_search_failed.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fem_test_util.hpp"
#include "softdrone/fem/dense_cholesky_solver.hpp"
#include "softdrone/fem/low_rank_update_solver.hpp"
#include "softdrone/fem/newton_loop.hpp"
#include "softdrone/fem/newton_solver.hpp"
#include "softdrone/fem/sparse_cholesky_solver.hpp"

namespace softdrone {
namespace {

// The normwise backward error |H x - B| / (|H| |x|) of a solve: ~1e-16 for a stable one,
// whatever H's condition number.
double backward_error(const Eigen::MatrixXd& h, const Eigen::MatrixXd& x,
                      const Eigen::MatrixXd& b) {
  return (h * x - b).norm() / (h.norm() * x.norm());
}

std::vector<std::function<std::unique_ptr<LinearSolver>()>> every_solver() {
  return {[] { return std::make_unique<CholmodSolver>(); },
          [] { return std::make_unique<SchurSplitSolver>(); },
          [] { return std::make_unique<SparseCholeskySolver>(0.0); },
          [] {
            return std::make_unique<SparseCholeskySolver>(std::numeric_limits<double>::infinity());
          },
          [] { return std::make_unique<DenseCholeskySolver>(); }};
}

TEST(LinearSolver, EveryImplementationSolvesLikeTheDenseReference) {
  const Eigen::SparseMatrix<double> h = test::stretched_box_hessian();
  const Eigen::MatrixXd full = test::dense_symmetric(h);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(h.rows(), 3);
  const Eigen::MatrixXd reference = full.llt().solve(b);
  for (const auto& make : every_solver()) {
    std::unique_ptr<LinearSolver> solver = make();
    solver->analyse(h);
    ASSERT_TRUE(solver->factorise(h)) << solver->name();
    const Eigen::MatrixXd x = solver->solve(b);
    EXPECT_LT(backward_error(full, x, b), 1e-14) << solver->name();
    EXPECT_LT((x - reference).norm() / reference.norm(), 1e-8) << solver->name();
    EXPECT_GT(solver->cost().flops, 0.0) << solver->name();
    EXPECT_GT(solver->cost().nonzeros, 0.0) << solver->name();
    // Refactorised with other values on the same pattern, the new factor replaces the old.
    const Eigen::SparseMatrix<double> scaled = 3.0 * h;
    ASSERT_TRUE(solver->factorise(scaled)) << solver->name();
    EXPECT_LT((3.0 * solver->solve(b) - x).norm() / x.norm(), 1e-10) << solver->name();
  }
}

TEST(LinearSolver, EveryImplementationRefusesAMatrixThatIsNotPositiveDefinite) {
  const Eigen::SparseMatrix<double> h = test::stretched_box_hessian();
  const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(test::dense_symmetric(h),
                                                                           Eigen::EigenvaluesOnly)
                                .eigenvalues()
                                .minCoeff();
  ASSERT_GT(lambda_min, 0.0);
  // H - 1.01 lambda_min I has one negative eigenvalue; H - 0.99 lambda_min I none.
  auto shifted = [&](double s) {
    Eigen::SparseMatrix<double> m = h;
    for (Eigen::Index c = 0; c < m.outerSize(); ++c) m.coeffRef(c, c) -= s * lambda_min;
    return m;
  };
  for (const auto& make : every_solver()) {
    std::unique_ptr<LinearSolver> solver = make();
    solver->analyse(h);
    EXPECT_FALSE(solver->factorise(shifted(1.01))) << solver->name();
    EXPECT_TRUE(solver->factorise(shifted(0.99))) << solver->name();
  }
}

TEST(LinearSolver, TheSparseChoiceSplitsExactlyTheFactorsAboveItsThreshold) {
  const Eigen::SparseMatrix<double> h = test::stretched_box_hessian();
  SparseCholeskySolver one(std::numeric_limits<double>::infinity());
  one.analyse(h);
  EXPECT_FALSE(one.splits());
  EXPECT_STREQ(one.name(), "cholmod");
  SparseCholeskySolver above(one.cost().flops);  // a one-factor cost at the threshold splits
  above.analyse(h);
  EXPECT_TRUE(above.splits());
  EXPECT_STREQ(above.name(), "schur_split");
  SparseCholeskySolver below(1.0001 * one.cost().flops);
  below.analyse(h);
  EXPECT_FALSE(below.splits());
}

TEST(LowRankUpdateSolver, SolvesKPlusVVTransposedFromKsFactor) {
  const Eigen::SparseMatrix<double> k = test::stretched_box_hessian();
  const Eigen::Index n = k.rows();
  const double scale = test::dense_symmetric(k).diagonal().maxCoeff();
  const Eigen::MatrixXd v = std::sqrt(scale) * Eigen::MatrixXd::Random(n, 3);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 2);
  const Eigen::MatrixXd h = test::dense_symmetric(k) + v * v.transpose();
  for (const auto& make : every_solver()) {
    LowRankUpdateSolver solver(make());
    solver.analyse(k);
    ASSERT_TRUE(solver.factorise(k, v)) << solver.k_solver().name();
    EXPECT_LT(backward_error(h, solver.solve(b), b), 1e-14) << solver.k_solver().name();
    // With no columns it is K's own solve.
    ASSERT_TRUE(solver.factorise(k, Eigen::MatrixXd(n, 0)));
    EXPECT_LT(backward_error(test::dense_symmetric(k), solver.solve(b), b), 1e-14);
  }
}

TEST(NewtonLoop, TheDenseSolverFindsTheSparseSolversEquilibrium) {
  // A small cantilever with a taut tendon: the dense solver takes the same loop, low-rank
  // tendons and lagged CG included.
  FemScene scene = test::box_scene({0.06, 0.01, 0.01}, {6, 1, 1}, true);
  scene.rest_lengths[0] = 0.055;
  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  model.set_base(Eigen::Isometry3d::Identity(), scene.gravity);
  model.set_rest_lengths(scene.rest_lengths);
  NewtonSolver sparse(model, scene.solver);
  NewtonSolver dense_loop(model, scene.solver,
                          [] { return std::make_unique<DenseCholeskySolver>(); });
  const SolveSummary a = sparse.solve(model.rest_positions());
  const SolveSummary b = dense_loop.solve(model.rest_positions());
  ASSERT_TRUE(a.converged()) << a.report();
  ASSERT_TRUE(b.converged()) << b.report();
  EXPECT_STREQ(dense_loop.linear_solver().name(), "dense");
  EXPECT_TRUE(dense_loop.factorizes_low_rank());
  const double motion = (sparse.positions() - model.rest_positions()).norm();
  EXPECT_GT(motion, 1e-4);
  EXPECT_LT((sparse.positions() - dense_loop.positions()).norm(), 1e-8 * motion);
  // Sensitivities agree too.
  EXPECT_LT((sparse.actuator_jacobian() - dense_loop.actuator_jacobian()).norm(),
            1e-6 * sparse.actuator_jacobian().norm());
}

// A small problem of the Newton loop's tests whose Hessian is a fixed matrix (lower triangle),
// without low-rank terms, loads of 1 N.
class FixedHessianProblem : public NewtonProblem {
 public:
  explicit FixedHessianProblem(Eigen::SparseMatrix<double> lower) : m_pattern(std::move(lower)) {
    m_pattern.makeCompressed();
  }
  int num_dofs() const override { return static_cast<int>(m_pattern.rows()); }
  double last_energy_magnitude() const override { return 1.0; }
  double energy_noise() const override { return 0.0; }
  void hessian(const Eigen::VectorXd&, bool, bool, LowRankHessian& h) const override {
    h.k = m_pattern;
    h.u.resize(m_pattern.rows(), 0);
    h.d.resize(0);
  }
  const Eigen::SparseMatrix<double>& hessian_pattern(bool) const override { return m_pattern; }
  bool has_low_rank_terms() const override { return false; }
  double load_scale(const Eigen::VectorXd&) const override { return 1.0; }
  double reference_force() const override { return 1.0; }

 private:
  Eigen::SparseMatrix<double> m_pattern;
};

Eigen::SparseMatrix<double> lower_matrix(int n,
                                         const std::vector<Eigen::Triplet<double>>& entries) {
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

// E = |y|^2 / 2 with a "Hessian" [1 1e6; 1e6 1] that neither the PSD projection (the problem
// ignores it) nor the loop's diagonal shifts (at most 10 max|diag|) make positive definite.
class IndefiniteHessianProblem : public FixedHessianProblem {
 public:
  IndefiniteHessianProblem()
      : FixedHessianProblem(lower_matrix(2, {{0, 0, 1.0}, {1, 0, 1e6}, {1, 1, 1.0}})) {}
  double energy(const Eigen::VectorXd& y) const override { return 0.5 * y.squaredNorm(); }
  double gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const override {
    g = y;
    return energy(y);
  }
  bool admissible(const Eigen::VectorXd&) const override { return true; }
};

TEST(NewtonLoop, AHessianThatCannotBeFactorisedEndsFactorizationFailed) {
  const IndefiniteHessianProblem problem;
  for (const auto& make : every_solver()) {
    if (std::string(make()->name()) == "schur_split") continue;  // a 2 x 2 graph has no bisection
    NewtonLoop loop(problem, {}, make);
    const SolveSummary s = loop.solve(Eigen::Vector2d(1.0, 2.0));
    EXPECT_EQ(s.status, SolveStatus::factorization_failed) << s.report();
    EXPECT_STREQ(to_string(s.status), "factorization_failed");
    EXPECT_GT(s.factorizations, 2);  // the plain, projected and shifted attempts
  }
}

// E = |y - 2|^2 / 2 in 1D, but only y <= 0 is admissible until prepare() has seen a state
// beyond 0 (a contact candidate missing there): the loop's first step meets only inadmissible
// trials; gathered again along the step, the pattern widens and the iteration is repeated.
class MissingCandidateProblem : public FixedHessianProblem {
 public:
  MissingCandidateProblem() : FixedHessianProblem(lower_matrix(1, {{0, 0, 1.0}})) {}
  double energy(const Eigen::VectorXd& y) const override {
    if (!m_widened && y[0] > 0.0) return std::numeric_limits<double>::infinity();
    return 0.5 * (y[0] - 2.0) * (y[0] - 2.0);
  }
  double gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const override {
    g = Eigen::VectorXd::Constant(1, y[0] - 2.0);
    return energy(y);
  }
  bool admissible(const Eigen::VectorXd& y) const override { return std::isfinite(energy(y)); }
  void prepare(const Eigen::VectorXd& y) const override {
    if (m_widened || !(y[0] > 0.0) || !m_can_widen) return;
    m_widened = true;
    ++m_version;
  }
  int pattern_version() const override { return m_version; }
  bool m_can_widen = true;

 private:
  mutable bool m_widened = false;
  mutable int m_version = 0;
};

TEST(NewtonLoop, CandidatesGatheredAlongAFailedStepLetTheIterationGoOn) {
  MissingCandidateProblem problem;
  NewtonLoop loop(problem, {});
  const SolveSummary s = loop.solve(Eigen::VectorXd::Zero(1));
  ASSERT_TRUE(s.converged()) << s.report();
  EXPECT_NEAR(loop.positions()[0], 2.0, 1e-9);
  // A problem whose pattern does not widen there still ends honestly.
  MissingCandidateProblem fixed;
  fixed.m_can_widen = false;
  NewtonLoop plain(fixed, {});
  EXPECT_EQ(plain.solve(Eigen::VectorXd::Zero(1)).status, SolveStatus::line_search_failed);
}

}  // namespace
}  // namespace softdrone
