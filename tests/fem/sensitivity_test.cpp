// The actuator Jacobian dY/dl (6.20)-(6.21) and the adjoint gradient dC/dl against central
// finite differences of the whole equilibrium map l -> Y(l).
#include <gtest/gtest.h>

#include "fem_test_util.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"

namespace softdrone {
namespace {

using test::flat;

FemScene two_tendon_scene() {
  // Two tendons (bottom and top rows) in two groups, under gravity: both taut.
  FemScene scene = test::box_scene({0.1, 0.01, 0.012}, {10, 1, 2}, true, 0);
  FemScene top = test::box_scene({0.1, 0.01, 0.012}, {10, 1, 2}, true, 2);
  Tendon t = top.bodies[0].tendons[0];
  t.group = 1;
  scene.bodies[0].tendons.push_back(t);
  scene.num_groups = 2;
  scene.solver.tolerance = 1e-11;  // above the round-off floor (~1e-12 here)
  return scene;
}

TEST(Sensitivity, ActuatorJacobianMatchesFiniteDifferencesOfTheEquilibrium) {
  EquilibriumSolver solver(two_tendon_scene());
  const Eigen::Vector2d l(0.096, 0.0985);
  ASSERT_TRUE(solver.solve(l).converged()) << solver.summary().report();
  ASSERT_GT(solver.tendon_tensions().minCoeff(), 0.0);  // both taut: away from the kink
  const Eigen::MatrixXd y0 = solver.positions();
  const Eigen::MatrixXd j = solver.actuator_jacobian();
  const double h = 1e-6;
  for (int g = 0; g < 2; ++g) {
    Eigen::Vector2d lp = l, lm = l;
    lp[g] += h;
    lm[g] -= h;
    ASSERT_TRUE(solver.solve(lp, Eigen::Isometry3d::Identity(), &y0).converged());
    const Eigen::VectorXd yp = flat(solver.positions());
    ASSERT_TRUE(solver.solve(lm, Eigen::Isometry3d::Identity(), &y0).converged());
    const Eigen::VectorXd ym = flat(solver.positions());
    const Eigen::VectorXd fd = (yp - ym) / (2 * h);
    EXPECT_LT((j.col(g) - fd).norm(), 1e-5 * fd.norm()) << "group " << g;
    EXPECT_GT(fd.norm(), 0.1);
  }
}

TEST(Sensitivity, AdjointGradientMatchesFiniteDifferencesOfTheObjective) {
  EquilibriumSolver solver(two_tendon_scene());
  const Eigen::Vector2d l(0.096, 0.0985);
  const int tip = 0;
  const Eigen::Vector3d target(0.09, 0.005, -0.02);
  auto objective = [&](const Eigen::MatrixXd& y) {
    return (y.row(solver.fingertips()[tip]).transpose() - target).squaredNorm();
  };
  ASSERT_TRUE(solver.solve(l).converged());
  const Eigen::MatrixXd y0 = solver.positions();
  Eigen::VectorXd dc_dy = Eigen::VectorXd::Zero(3 * solver.num_nodes());
  dc_dy.segment<3>(3 * solver.fingertips()[tip]) =
      2.0 * (y0.row(solver.fingertips()[tip]).transpose() - target);
  const Eigen::VectorXd adjoint = solver.adjoint_gradient(dc_dy);
  // The adjoint agrees with dC/dY dY/dl from the Jacobian ...
  const Eigen::VectorXd via_jacobian = solver.actuator_jacobian().transpose() * dc_dy;
  EXPECT_LT((adjoint - via_jacobian).norm(), 1e-10 * adjoint.norm());
  // ... and with finite differences of l -> C(Y(l)).
  const double h = 1e-6;
  Eigen::Vector2d fd;
  for (int g = 0; g < 2; ++g) {
    Eigen::Vector2d lp = l, lm = l;
    lp[g] += h;
    lm[g] -= h;
    ASSERT_TRUE(solver.solve(lp, Eigen::Isometry3d::Identity(), &y0).converged());
    const double cp = objective(solver.positions());
    ASSERT_TRUE(solver.solve(lm, Eigen::Isometry3d::Identity(), &y0).converged());
    fd[g] = (cp - objective(solver.positions())) / (2 * h);
  }
  EXPECT_LT((adjoint - fd).norm(), 1e-5 * fd.norm())
      << adjoint.transpose() << " vs " << fd.transpose();
}

}  // namespace
}  // namespace softdrone
