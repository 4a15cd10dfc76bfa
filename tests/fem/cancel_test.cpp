// NewtonOptions::cancel: polled before every Newton iteration, it ends a solve with status
// cancelled, in the direct solve and in the continuation alike; the solver stays usable.
#include <gtest/gtest.h>

#include <atomic>

#include "fem_test_util.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"

namespace softdrone {
namespace {

// The pulled box of continuation_test.cpp: the direct solve from rest needs several iterations.
FemScene pulled_box(int max_iterations) {
  FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 1, 1}, true);
  scene.bodies[0].tendons[0].stiffness = 1e4;
  scene.solver.max_iterations = max_iterations;
  return scene;
}

const Eigen::VectorXd kPulled = Eigen::VectorXd::Constant(1, 0.085);

// A hook that asks to stop at its POLLS-th call (counted in CALLS).
std::function<bool()> cancel_at(int polls, std::shared_ptr<std::atomic<int>> calls) {
  return [polls, calls] { return ++*calls >= polls; };
}

TEST(Cancel, EndsTheDirectSolveBeforeTheIterationItIsPolledFor) {
  FemScene scene = pulled_box(100);
  auto calls = std::make_shared<std::atomic<int>>(0);
  scene.solver.cancel = cancel_at(3, calls);
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(kPulled);
  EXPECT_EQ(s.status, SolveStatus::cancelled) << s.report();
  EXPECT_STREQ(to_string(s.status), "cancelled");
  EXPECT_EQ(s.iterations, 2);
  EXPECT_EQ(calls->load(), 3);
  EXPECT_FALSE(s.continued());  // given up, not continued

  // Usable afterwards: without the hook the same solver converges to the reference.
  NewtonOptions options = solver.options();
  options.cancel = {};
  solver.set_options(options);
  ASSERT_TRUE(solver.solve(kPulled).converged());
  EquilibriumSolver reference(pulled_box(100));
  ASSERT_TRUE(reference.solve(kPulled).converged());
  EXPECT_LT((solver.positions() - reference.positions()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Cancel, EndsTheContinuationToo) {
  // Two direct iterations stall into the continuation, which the hook then stops.
  FemScene scene = pulled_box(2);
  EquilibriumSolver plain(scene);
  const SolveSummary continued = plain.solve(kPulled);
  ASSERT_TRUE(continued.converged() && continued.continued()) << continued.report();
  auto calls = std::make_shared<std::atomic<int>>(0);
  scene.solver.cancel = cancel_at(continued.iterations, calls);
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(kPulled);
  EXPECT_EQ(s.status, SolveStatus::cancelled) << s.report();
  EXPECT_LT(s.iterations, continued.iterations);
  EXPECT_EQ(calls->load(), continued.iterations);
}

}  // namespace
}  // namespace softdrone
