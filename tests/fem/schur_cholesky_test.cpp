// SchurCholesky, the two-halves-and-a-separator factorisation of the Newton solver's large
// factors: its solves equal CHOLMOD's of the whole matrix, it refuses exactly the matrices that
// are not positive definite (in a half, or only in the Schur complement), its bits do not depend
// on the thread count, and Newton with the split finds the equilibrium without it.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <set>

#include "fem_test_util.hpp"
#include "softdrone/fem/newton_solver.hpp"
#include "softdrone/fem/schur_cholesky.hpp"

namespace softdrone {
namespace {

TEST(SchurCholesky, SplitsTheGraphAndSolvesLikeOneFactor) {
  const Eigen::SparseMatrix<double> h = test::stretched_box_hessian();
  const int n = static_cast<int>(h.rows());
  SchurCholesky split(h);
  // A separator across the beam (a node layer or so, 3 x 4 nodes = 36 rows), two real halves.
  EXPECT_GT(split.separator_size(), 0);
  EXPECT_LT(split.separator_size(), n / 10);
  EXPECT_GT(split.half_size(0), n / 4);
  EXPECT_GT(split.half_size(1), n / 4);
  EXPECT_EQ(split.half_size(0) + split.half_size(1) + split.separator_size(), n);
  ASSERT_TRUE(split.factorize(h));
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 3);
  const Eigen::MatrixXd x = split.solve(b);
  const Eigen::MatrixXd full = test::dense_symmetric(h);
  EXPECT_LT((full * x - b).norm() / b.norm(), 1e-11);
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> reference(h);
  ASSERT_EQ(reference.info(), Eigen::Success);
  EXPECT_LT((x - reference.solve(b)).norm() / x.norm(), 1e-10);
  // A second factorisation with other values on the same pattern replaces the first.
  Eigen::SparseMatrix<double> scaled = 3.0 * h;
  ASSERT_TRUE(split.factorize(scaled));
  EXPECT_LT((3.0 * split.solve(b) - x).norm() / x.norm(), 1e-12);
}

TEST(SchurCholesky, RefusesExactlyTheMatricesThatAreNotPositiveDefinite) {
  const Eigen::SparseMatrix<double> h = test::stretched_box_hessian();
  SchurCholesky split(h);
  const std::vector<int>& sep = split.separator();
  const std::set<int> in_separator(sep.begin(), sep.end());
  // Shifting S (the separator's diagonal) by -mu leaves the halves' interiors alone: H - mu P_S
  // is positive definite iff T - mu I is, T = S - C' H_II^-1 C the Schur complement. Each half
  // holds S - C_h' A_h^-1 C_h >= T, so for mu just above lambda_min(T) the halves still
  // factorise and only T fails.
  const Eigen::MatrixXd full = test::dense_symmetric(h);
  const int n = static_cast<int>(h.rows()), ns = split.separator_size();
  std::vector<int> interior;
  for (int i = 0; i < n; ++i)
    if (!in_separator.count(i)) interior.push_back(i);
  const Eigen::MatrixXd hii = full(interior, interior), c = full(interior, sep);
  const Eigen::MatrixXd t = full(sep, sep) - c.transpose() * hii.llt().solve(c);
  const double lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(t).eigenvalues()[0];
  ASSERT_GT(lambda, 0.0);
  auto shifted = [&](double mu) {
    Eigen::SparseMatrix<double> m = h;
    for (int col = 0; col < n; ++col)
      if (in_separator.count(col)) m.coeffRef(col, col) -= mu;
    return m;
  };
  for (double factor : {0.999, 1.001}) {
    const Eigen::SparseMatrix<double> m = shifted(factor * lambda);
    const bool positive_definite =
        Eigen::LLT<Eigen::MatrixXd>(test::dense_symmetric(m)).info() == Eigen::Success;
    EXPECT_EQ(positive_definite, factor < 1.0);
    EXPECT_EQ(split.factorize(m), positive_definite) << "mu = " << factor << " lambda_min(T)";
  }
  ASSERT_EQ(ns, static_cast<int>(sep.size()));
  // A negative pivot inside a half fails that half.
  Eigen::SparseMatrix<double> m = h;
  m.coeffRef(interior[0], interior[0]) = -1.0;
  EXPECT_FALSE(split.factorize(m));
  // And the factor is usable again after the refusals.
  ASSERT_TRUE(split.factorize(h));
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(n);
  EXPECT_LT((full * split.solve(b) - b).norm() / b.norm(), 1e-11);
}

TEST(SchurCholesky, GivesTheSameBitsOnOneThreadAndOnTwo) {
  const Eigen::SparseMatrix<double> h = test::stretched_box_hessian();
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(h.rows(), 2);
  const int threads = omp_get_max_threads();
  Eigen::MatrixXd x[2];
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
    EXPECT_EQ(SchurCholesky::runs_parallel(), t == 2);
    SchurCholesky split(h);
    ASSERT_TRUE(split.factorize(h));
    x[t - 1] = split.solve(b);
  }
  omp_set_num_threads(threads);
  EXPECT_TRUE((x[0].array() == x[1].array()).all());
}

TEST(SchurCholesky, NewtonWithTheSplitFindsTheEquilibriumWithoutIt) {
  FemScene scene = test::box_scene({0.2, 0.02, 0.025}, {20, 2, 3});
  scene.solver.tolerance = 1e-10;
  const FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 0);
  Eigen::VectorXd y[2];
  for (int split = 0; split < 2; ++split) {
    NewtonOptions options = scene.solver;
    options.split_factorization_min_flops = split ? 0.0 : std::numeric_limits<double>::infinity();
    NewtonSolver solver(model, options);
    EXPECT_EQ(solver.splits_factor(), split == 1);
    const SolveSummary s = solver.solve(model.rest_positions());
    ASSERT_TRUE(s.converged()) << s.report();
    EXPECT_GT(s.factorizations, 0);
    y[split] = solver.positions();
    // dY/dl-style solves at the solution go through the same factor.
    const Eigen::VectorXd g = Eigen::VectorXd::Ones(model.num_dofs());
    const Eigen::VectorXd lambda = solver.solve_at_solution(g);
    Eigen::SparseMatrix<double> h;
    model.hessian(solver.positions(), false, h);
    EXPECT_LT((test::dense_symmetric(h) * lambda - g).norm() / g.norm(), 1e-9);
  }
  const Eigen::VectorXd sag = y[0] - model.rest_positions();
  EXPECT_GT(sag.cwiseAbs().maxCoeff(), 1e-3);  // a real deflection
  EXPECT_LT((y[1] - y[0]).norm() / sag.norm(), 1e-8);
}

}  // namespace
}  // namespace softdrone
