// Problems side by side (StackedProblem) and the contact node maps of reduced fingers: the
// stacked derivatives against finite differences, a stacked solve equal to the separate ones,
// and a reduced node map's positions and Jacobians in a moved frame.
#include <gtest/gtest.h>

#include <random>

#include "dynamics_test_util.hpp"
#include "softdrone/dynamics/contact_nodes.hpp"
#include "softdrone/dynamics/stacked_problem.hpp"
#include "softdrone/fem/newton_loop.hpp"
#include "support/problem_function.hpp"

namespace softdrone {
namespace {

TEST(StackedProblem, DerivativesAndSolveAreThoseOfItsParts) {
  test::BeamModel a = test::beam_model({3, 1, 1}, true, {0.0, 0.0, -9.81}, true);
  a.model->set_rest_lengths(Eigen::VectorXd::Constant(1, 0.19));
  test::BeamModel b = test::beam_model({2, 1, 1}, false, {0.0, 0.0, -9.81});
  const StackedProblem stacked({a.problem.get(), b.problem.get()});
  ASSERT_EQ(stacked.num_dofs(), a.model->num_dofs() + b.model->num_dofs());
  Eigen::VectorXd y(stacked.num_dofs());
  y << test::perturbed(a.model->rest_positions(), 1e-4, 1),
      test::perturbed(b.model->rest_positions(), 1e-4, 2);
  EXPECT_NEAR(stacked.energy(y),
              a.problem->energy(y.head(a.model->num_dofs())) +
                  b.problem->energy(y.tail(b.model->num_dofs())),
              1e-12);
  DerivativeCheckOptions check;
  check.step = 1e-7;
  check.tolerance = 1e-5;
  const DerivativeCheckResult r = check_derivatives(test::as_scalar_function(stacked), y, check);
  EXPECT_TRUE(r.ok) << r.report();
  // Solved together (low-rank tendon columns stacked) = solved apart.
  NewtonLoop together(stacked), alone_a(*a.problem), alone_b(*b.problem);
  Eigen::VectorXd start(stacked.num_dofs());
  start << a.model->rest_positions(), b.model->rest_positions();
  ASSERT_TRUE(together.solve(start).converged());
  ASSERT_TRUE(alone_a.solve(a.model->rest_positions()).converged());
  ASSERT_TRUE(alone_b.solve(b.model->rest_positions()).converged());
  EXPECT_LT((together.positions().head(a.model->num_dofs()) - alone_a.positions()).norm(), 1e-9);
  EXPECT_LT((together.positions().tail(b.model->num_dofs()) - alone_b.positions()).norm(), 1e-9);
}

TEST(ReducedNodeMap, PlacesNodesThroughTheBasisInTheMovedFrame) {
  const int n = 5, r = 3, offset = 7;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd rest(3 * n);
  Eigen::MatrixXd basis(3 * n, r);
  for (Eigen::Index i = 0; i < rest.size(); ++i) rest[i] = u(rng);
  for (Eigen::Index i = 0; i < basis.size(); ++i) basis.data()[i] = u(rng);
  ReducedNodeMap map({1, 4}, rest, basis, offset);
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix();
  frame.translation() = Eigen::Vector3d(0.3, -0.1, 2.0);
  map.set_frame(frame);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(offset + r + 2);
  z.segment(offset, r) << 0.1, -0.2, 0.05;
  const Eigen::Vector3d expected =
      frame * Eigen::Vector3d(rest.segment<3>(12) + basis.middleRows(12, 3) * z.segment(offset, r));
  EXPECT_LT((map.position(1, z) - expected).norm(), 1e-14);
  ASSERT_EQ(map.unknowns(1).size(), static_cast<std::size_t>(r));
  for (int k = 0; k < r; ++k) {
    Eigen::VectorXd dz = z;
    dz[offset + k] += 1e-6;
    const Eigen::Vector3d fd = (map.position(0, dz) - map.position(0, z)) / 1e-6;
    EXPECT_LT((fd - map.jacobian(0).col(k)).norm(), 1e-8);
  }
  const PositionNodeMap plain({2}, 0);
  const CombinedNodeMap both({&plain, &map});
  ASSERT_EQ(both.num_nodes(), 3);
  EXPECT_EQ(both.position(0, z), z.segment<3>(6));
  EXPECT_LT((both.position(2, z) - expected).norm(), 1e-14);
}

}  // namespace
}  // namespace softdrone
