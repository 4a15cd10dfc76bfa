// EquilibriumSolver's continuation (fem/equilibrium_continuation.hpp): a body whose direct Newton
// solve gives up is continued in the rest lengths and loads to the same equilibrium the direct
// solve finds with a full budget; the summary says how; the time limit ends a solve honestly.
#include <gtest/gtest.h>

#include <chrono>

#include "fem_test_util.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// A 10 cm finger-like box under gravity with one tendon along its bottom edge, pulled 15 %:
// the direct Newton solve from rest needs more than two iterations.
FemScene pulled_box(int max_iterations, bool continuation) {
  FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 1, 1}, true);
  scene.bodies[0].tendons[0].stiffness = 1e4;
  scene.solver.max_iterations = max_iterations;
  scene.solver.continuation = continuation;
  return scene;
}

const Eigen::VectorXd kPulled = Eigen::VectorXd::Constant(1, 0.085);

using test::flat;

TEST(Continuation, AStalledDirectSolveIsContinuedToTheDirectSolvesEquilibrium) {
  EquilibriumSolver reference(pulled_box(100, false));
  const SolveSummary direct = reference.solve(kPulled);
  ASSERT_TRUE(direct.converged()) << direct.report();
  ASSERT_GT(direct.iterations, 2);
  EXPECT_FALSE(direct.continued());
  EXPECT_EQ(direct.continuation_steps, 0);

  // Two direct iterations are not enough; the homotopy from the rest state gets there.
  EquilibriumSolver solver(pulled_box(2, true));
  const SolveSummary s = solver.solve(kPulled);
  ASSERT_TRUE(s.converged()) << s.report();
  EXPECT_TRUE(s.continued());
  EXPECT_GT(s.continuation_steps, 1);
  EXPECT_LE(test::residual_of(solver, 0), 1e-9);
  EXPECT_LT((solver.positions() - reference.positions()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_GT(solver.model(0).min_volume_ratio(flat(solver.positions())), 0.0);
  EXPECT_NE(s.report().find("continued in"), std::string::npos) << s.report();
  // The model carries the target rest length afterwards.
  EXPECT_DOUBLE_EQ(solver.model(0).rest_lengths()[0], kPulled[0]);

  // Without continuation the same budget ends honestly unconverged.
  EquilibriumSolver plain(pulled_box(2, false));
  EXPECT_EQ(plain.solve(kPulled).status, SolveStatus::max_iterations);
}

TEST(Continuation, ContinuesFromTheLastEquilibriumWhenItIsNearer) {
  EquilibriumSolver solver(pulled_box(100, true));
  ASSERT_TRUE(solver.solve(Eigen::VectorXd::Constant(1, 0.086)).converged());
  const Eigen::MatrixXd near = solver.positions();
  NewtonOptions options = solver.options();
  options.max_iterations = 1;
  solver.set_options(options);
  // A rest-state start (no warm start) with one direct iteration: continued from the solved
  // state 1 mm away, not from rest 15 mm away, so a single step or two suffice.
  const SolveSummary s = solver.solve(kPulled);
  ASSERT_TRUE(s.converged()) << s.report();
  EXPECT_TRUE(s.continued());
  EXPECT_LE(s.continuation_steps, 2) << s.report();
  EXPECT_LE(test::residual_of(solver, 0), 1e-9);
  EquilibriumSolver reference(pulled_box(100, false));
  ASSERT_TRUE(reference.solve(kPulled).converged());
  EXPECT_LT((solver.positions() - reference.positions()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_GT((near - reference.positions()).cwiseAbs().maxCoeff(), 1e-5);  // a real change
}

// A path that does not finish (here cancelled half way) leaves its furthest state: the next
// solve of the same problem goes on from there instead of walking the path again from rest.
TEST(Continuation, AnUnfinishedPathIsResumedByTheNextSolve) {
  int polls = 0;
  int cancel_at = -1;  // never
  NewtonOptions options = pulled_box(2, true).solver;
  options.cancel = [&] { return ++polls == cancel_at || (cancel_at >= 0 && polls > cancel_at); };

  EquilibriumSolver fresh(pulled_box(2, true));
  fresh.set_options(options);
  const SolveSummary whole = fresh.solve(kPulled);
  ASSERT_TRUE(whole.converged()) << whole.report();
  ASSERT_GE(whole.continuation_steps, 4) << whole.report();
  const int all_polls = polls;

  EquilibriumSolver solver(pulled_box(2, true));
  polls = 0;
  cancel_at = (2 * all_polls) / 3;
  solver.set_options(options);
  EXPECT_EQ(solver.solve(kPulled).status, SolveStatus::cancelled);
  cancel_at = -1;
  const SolveSummary resumed = solver.solve(kPulled);
  ASSERT_TRUE(resumed.converged()) << resumed.report();
  EXPECT_TRUE(resumed.continued());
  EXPECT_LT(resumed.continuation_steps, whole.continuation_steps) << resumed.report();
  EXPECT_LE(test::residual_of(solver, 0), 1e-9);
  EXPECT_LT((solver.positions() - fresh.positions()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Continuation, GravityAndABaseRotationAreContinuedToo) {
  // The loads alone differ from the rest state: rotated base, gravity along the box.
  FemScene scene = pulled_box(1, true);
  EquilibriumSolver solver(scene);
  const Eigen::Isometry3d pose(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  solver.set_body_acceleration(Eigen::Vector3d(0, 0, 30.0));  // g - a = -39.81 z
  const SolveSummary s = solver.solve(kPulled, pose);
  ASSERT_TRUE(s.converged()) << s.report();
  EXPECT_LE(test::residual_of(solver, 0), 1e-9);
  scene.solver.max_iterations = 100;
  scene.solver.continuation = false;
  EquilibriumSolver reference(scene);
  reference.set_body_acceleration(Eigen::Vector3d(0, 0, 30.0));
  ASSERT_TRUE(reference.solve(kPulled, pose).converged());
  EXPECT_LT((solver.positions() - reference.positions()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Continuation, TheTimeLimitEndsASolveWithItsOwnStatus) {
  FemScene scene = pulled_box(100, true);
  scene.solver.time_limit_s = 1e-9;
  EquilibriumSolver solver(scene);
  const auto start = std::chrono::steady_clock::now();
  const SolveSummary s = solver.solve(kPulled);
  EXPECT_EQ(s.status, SolveStatus::time_limit) << s.report();
  EXPECT_STREQ(to_string(s.status), "time_limit");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
  EXPECT_THROW(solver.actuator_jacobian(), ComputationError);
  NewtonOptions bad = scene.solver;
  bad.time_limit_s = 0.0;
  EXPECT_THROW(solver.set_options(bad), InputError);
}

}  // namespace
}  // namespace softdrone
