// Newton with CHOLMOD: convergence (checked by the residual recomputed here), the clamped
// cantilever against beam theory, honest statuses, warm starts, parallel bodies and threads.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <string>

#include "fem_test_util.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

using test::residual_of;

TEST(Newton, ClampedCantileverUnderSmallGravityMatchesBeamTheory) {
  // The benchmark beam: 0.2 x 0.02 x 0.025 m, 40 x 4 x 5 cells, six tets per cell, Dragon
  // Skin 30, clamped at x = 0; gravity scaled down 100x so the deflection is small (0.2 % of L).
  const double length = 0.2, width = 0.02, height = 0.025;
  FemScene scene = test::box_scene({length, width, height}, {40, 4, 5});
  scene.gravity = Eigen::Vector3d(0.0, 0.0, -0.0981);
  // With a load this small the force round-off floor (~1e-16 |y| / h mu A per element, summed)
  // is ~1e-8 of the load: ask for 1e-7 here (the full-gravity solve below reaches 1e-9).
  scene.solver.tolerance = 1e-7;
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(Eigen::VectorXd());
  ASSERT_TRUE(s.converged()) << s.report();
  EXPECT_LE(residual_of(solver, 0), 1e-7);
  // Euler-Bernoulli w L^4 / (8 E I) plus Timoshenko shear w L^2 / (2 k G A), k = 5/6.
  const double e = 1e6, g_mod = 4e5, area = width * height,
               inertia = width * std::pow(height, 3) / 12;
  const double w = 1000.0 * 0.0981 * area;  // N/m
  const double expected = w * std::pow(length, 4) / (8 * e * inertia) +
                          w * length * length / (2 * 5.0 / 6.0 * g_mod * area);
  const Eigen::MatrixXd y = solver.positions(), rest = solver.rest_positions();
  const int tip = solver.fingertips()[0];
  const double deflection = rest(tip, 2) - y(tip, 2);
  // Linear tets lock in bending: this mesh gives 86 % of the beam formula, and the error falls
  // with refinement (docs/fem.md, "Cantilever"): require agreement within 15 %, and stiffer.
  EXPECT_NEAR(deflection / expected, 1.0, 0.15)
      << "deflection " << deflection << " expected " << expected;
  EXPECT_LT(deflection, expected);
  // The full-gravity solve converges too (large deflection, 19 % of L).
  scene.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  scene.solver.tolerance = 1e-9;
  EquilibriumSolver full(scene);
  const SolveSummary s2 = full.solve(Eigen::VectorXd());
  ASSERT_TRUE(s2.converged()) << s2.report();
  EXPECT_LE(residual_of(full, 0), 1e-9);
  EXPECT_GT(full.model(0).min_volume_ratio(test::flat(full.positions())), 0.0);
}

TEST(Newton, StatusesAreHonest) {
  FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 1, 1}, true);
  scene.solver.max_iterations = 1;
  scene.solver.continuation = false;  // the plain Newton solve (continuation: its own tests)
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(Eigen::VectorXd::Constant(1, 0.09));  // 10 mm pull
  EXPECT_EQ(s.status, SolveStatus::max_iterations) << s.report();
  EXPECT_GT(s.residual, 1e-9);
  EXPECT_THROW(solver.actuator_jacobian(), ComputationError);
  // An inverted warm start is refused, not "solved".
  Eigen::MatrixXd inverted = solver.rest_positions();
  inverted.col(0) *= -1.0;
  const SolveSummary s2 =
      solver.solve(Eigen::VectorXd::Constant(1, 0.09), Eigen::Isometry3d::Identity(), &inverted);
  EXPECT_EQ(s2.status, SolveStatus::inverted_input);
  EXPECT_STREQ(to_string(s2.status), "inverted_input");
}

TEST(Newton, StrongTendonPullConvergesWithoutInvertingAndWarmStartsHelp) {
  FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 1, 1}, true);
  scene.bodies[0].tendons[0].stiffness = 1e4;
  EquilibriumSolver solver(scene);
  const SolveSummary cold = solver.solve(Eigen::VectorXd::Constant(1, 0.085));  // 15 % pull
  ASSERT_TRUE(cold.converged()) << cold.report();
  EXPECT_LE(residual_of(solver, 0), 1e-9);
  const Eigen::MatrixXd y = solver.positions();
  Eigen::VectorXd v = test::flat(y);
  EXPECT_GT(solver.model(0).min_volume_ratio(v), 0.0);
  EXPECT_GT(solver.tendon_tensions()[0], 0.0);
  // The finger curls towards the tendon side (z = 0): the tip moves down.
  EXPECT_LT(y(solver.fingertips()[0], 2),
            solver.rest_positions()(solver.fingertips()[0], 2) - 0.005);
  const SolveSummary warm =
      solver.solve(Eigen::VectorXd::Constant(1, 0.0851), Eigen::Isometry3d::Identity(), &y);
  ASSERT_TRUE(warm.converged()) << warm.report();
  EXPECT_LT(warm.iterations, cold.iterations);
}

TEST(Newton, BasePoseMovesTheWholeEquilibriumRigidlyWhenGravityRotatesWithIt) {
  FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 1, 1}, true);
  EquilibriumSolver solver(scene);
  ASSERT_TRUE(solver.solve(Eigen::VectorXd::Constant(1, 0.095)).converged());
  const Eigen::MatrixXd y0 = solver.positions();
  const Eigen::Matrix3d r = test::random_rotation(4);
  const Eigen::Isometry3d pose = Eigen::Translation3d(0.3, -0.1, 2.0) * Eigen::Isometry3d(r);
  solver.set_body_acceleration(Eigen::Vector3d(0, 0, -9.81) - r * Eigen::Vector3d(0, 0, -9.81));
  ASSERT_TRUE(solver.solve(Eigen::VectorXd::Constant(1, 0.095), pose).converged());
  const Eigen::MatrixXd y1 = solver.positions();
  const Eigen::MatrixXd expected =
      ((y0 * r.transpose()).rowwise() + pose.translation().transpose());
  EXPECT_LT((y1 - expected).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Newton, IndependentBodiesSolvedTogetherMatchSeparateSolves) {
  FemScene a = test::box_scene({0.1, 0.01, 0.01}, {10, 1, 1}, true);
  FemScene b = test::box_scene({0.08, 0.01, 0.012}, {8, 1, 2}, true);
  FemScene both = a;
  both.bodies.push_back(b.bodies[0]);
  const Eigen::VectorXd l = Eigen::VectorXd::Constant(1, 0.075);
  EquilibriumSolver sa(a), sb(b), sab(both);
  ASSERT_TRUE(sa.solve(l).converged());
  ASSERT_TRUE(sb.solve(l).converged());
  ASSERT_TRUE(sab.solve(l).converged());
  const Eigen::MatrixXd y = sab.positions();
  // Bodies solved together run on worker threads with serial OpenMP regions; the arithmetic is
  // the same as a separate solve's, so the answers agree to the last bit.
  EXPECT_EQ((y.topRows(sa.num_nodes()) - sa.positions()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((y.bottomRows(sb.num_nodes()) - sb.positions()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(sab.fingertips()[1], sa.num_nodes() + sb.fingertips()[0]);
  EXPECT_EQ(sab.tendon_tensions().size(), 2);
}

TEST(Newton, AWarmStartAtTheSolutionCostsNoFactorisationAndOptionsChangeInPlace) {
  FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 1, 1}, true);
  const Eigen::VectorXd l = Eigen::VectorXd::Constant(1, 0.08);
  EquilibriumSolver solver(scene);
  const SolveSummary first = solver.solve(l);
  ASSERT_TRUE(first.converged()) << first.report();
  EXPECT_GT(first.factorizations, 0);
  const Eigen::MatrixXd y = solver.positions();
  const SolveSummary again = solver.solve(l, Eigen::Isometry3d::Identity(), &y);
  ASSERT_TRUE(again.converged());
  EXPECT_EQ(again.iterations, 0);
  EXPECT_EQ(again.factorizations, 0);
  // A tighter tolerance than the round-off floor fails honestly; loosening it in place works.
  NewtonOptions options = solver.options();
  options.tolerance = 1e-17;
  options.max_iterations = 5;
  options.continuation = false;  // a path would end at the same floor (stalled)
  solver.set_options(options);
  EXPECT_EQ(solver.solve(l).status, SolveStatus::max_iterations);
  options.tolerance = 1e-9;
  options.max_iterations = 100;
  solver.set_options(options);
  EXPECT_TRUE(solver.solve(l).converged());
  options.tolerance = -1.0;
  EXPECT_THROW(solver.set_options(options), InputError);
}

TEST(Newton, TheForceFloorSetsTheLoadScaleOfAnAlmostUnloadedBody) {
  FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 1, 1});
  scene.material.density = 1e-2;   // 1e-8 N of weight per node
  scene.solver.force_floor = 0.1;  // N; the pin springs' round-off alone is ~1e-12 N
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(Eigen::VectorXd());
  ASSERT_TRUE(s.converged()) << s.report();
  EXPECT_DOUBLE_EQ(s.load_scale, 0.1);
  EXPECT_LE(s.residual, 1e-9);
  // Recomputed: the force left is at most tolerance * floor (N), far below the weight scale.
  const FemModel& model = solver.model(0);
  Eigen::VectorXd y(model.num_dofs()), g;
  const Eigen::MatrixXd p = solver.positions();
  for (int i = 0; i < model.num_nodes(); ++i) y.segment<3>(3 * i) = p.row(i).transpose();
  model.gradient(y, g);
  EXPECT_LE(g.norm(), 1e-9 * 0.1);
}

TEST(Newton, ParallelBodiesGiveTheSameBitsForAnyThreadCount) {
  FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 1, 2}, true);
  for (int copy = 1; copy < 4; ++copy) {  // four bodies, three of them rotated on the base
    FemBody body = scene.bodies[0];
    const Eigen::Matrix3d r = test::random_rotation(static_cast<unsigned>(copy));
    body.mesh.nodes = body.mesh.nodes * r.transpose();
    scene.bodies.push_back(body);
  }
  const Eigen::VectorXd l = Eigen::VectorXd::Constant(1, 0.08);
  auto run = [&](int threads, Eigen::MatrixXd& y, Eigen::VectorXd& adjoint) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    EquilibriumSolver solver(scene);
    const bool converged = solver.solve(l).converged();
    y = solver.positions();
    adjoint = solver.adjoint_gradient(Eigen::VectorXd::Ones(3 * solver.num_nodes()));
    omp_set_num_threads(saved);
    return converged;
  };
  Eigen::MatrixXd y1, y2;
  Eigen::VectorXd a1, a2;
  ASSERT_TRUE(run(1, y1, a1));
  ASSERT_TRUE(run(2, y2, a2));
  EXPECT_EQ((y1 - y2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((a1 - a2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(a1.norm(), 0.0);
}

// One body solved on its own, with 1 and 2 threads: positions and a Hessian solve at the
// equilibrium. The block's cross-section of 6 x 6 cells gives supernodes large enough for
// OpenBLAS to split the dgemv of CHOLMOD's triangular solves over 2 threads, which changed the
// last bits when those solves ran outside a SerialOpenMpScope.
struct SingleBodyRun {
  Eigen::MatrixXd y;
  Eigen::MatrixXd h_inverse_rhs;
  SolveSummary summary;
};

SingleBodyRun solve_block(int threads, const NewtonOptions& options) {
  FemScene scene = test::box_scene({0.04, 0.03, 0.03}, {8, 6, 6});
  scene.solver = options;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  EquilibriumSolver solver(scene);
  SingleBodyRun run;
  run.summary = solver.solve(Eigen::VectorXd());
  run.y = solver.positions();
  run.h_inverse_rhs = solver.solve_hessian(0, Eigen::MatrixXd::Ones(3 * solver.num_nodes(), 1));
  omp_set_num_threads(saved);
  return run;
}

TEST(Newton, ASingleBodyGivesTheSameBitsForAnyThreadCount) {
  const SingleBodyRun one = solve_block(1, NewtonOptions{});
  const SingleBodyRun two = solve_block(2, NewtonOptions{});
  ASSERT_TRUE(one.summary.converged()) << one.summary.report();
  ASSERT_TRUE(two.summary.converged()) << two.summary.report();
  EXPECT_EQ((one.y - two.y).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((one.h_inverse_rhs - two.h_inverse_rhs).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(one.h_inverse_rhs.norm(), 0.0);
}

}  // namespace
}  // namespace softdrone
