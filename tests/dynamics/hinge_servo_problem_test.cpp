// The hinge servos of the rigid comparator: derivatives against finite differences in the
// servo's linear and stalled ranges and off the unit circle, the torque law (stiffness near
// the command, the stall torque beyond), and a PSD projection that is PSD.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "softdrone/dynamics/hinge_servo_problem.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/io/input_error.hpp"
#include "support/problem_function.hpp"

namespace softdrone {
namespace {

HingeServoProblem two_hinges() {
  HingeServo a, b;
  a.stiffness = 8.0;
  a.max_torque = 0.5;
  b.stiffness = 3.0;
  b.max_torque = 2.0;
  HingeServoProblem p({a, b}, 1e3);
  p.set_commands(Eigen::Vector2d(0.3, -0.2));
  return p;
}

TEST(HingeServoProblem, DerivativesMatchFiniteDifferencesLinearAndStalled) {
  const HingeServoProblem p = two_hinges();
  // Hinge 0 stalled (0.4 rad from its command, past 0.5 / 8), hinge 1 in its linear range;
  // both a little off the unit circle.
  Eigen::VectorXd z = HingeServoProblem::unknowns(Eigen::Vector2d(0.7, -0.1));
  z.head<2>() *= 1.0 + 2e-3;
  z.tail<2>() *= 1.0 - 3e-3;
  DerivativeCheckOptions check;
  check.step = 1e-7;
  check.tolerance = 1e-6;
  const DerivativeCheckResult r = check_derivatives(test::as_scalar_function(p), z, check);
  EXPECT_TRUE(r.ok) << r.report();
}

TEST(HingeServoProblem, PullsWithItsStiffnessNearTheCommandAndAtMostItsStallTorque) {
  const HingeServoProblem p = two_hinges();
  // 0.02 rad short of each command: K sin(e) cos(e) toward it (dS/dtheta, S = K sin^2(e) / 2).
  const Eigen::VectorXd near = HingeServoProblem::unknowns(Eigen::Vector2d(0.28, -0.22));
  const Eigen::VectorXd t = p.torques(near);
  EXPECT_NEAR(t[0], 8.0 * std::sin(0.02) * std::cos(0.02), 1e-12);
  EXPECT_NEAR(t[1], 3.0 * std::sin(0.02) * std::cos(0.02), 1e-12);
  // 0.5 rad past hinge 0's command: stalled, tau cos(0.5) back (the servo acts on sin of the
  // error); hinge 1 past its linear range too (3 sin 0.8 > 2).
  const Eigen::VectorXd far = HingeServoProblem::unknowns(Eigen::Vector2d(0.8, 0.6));
  const Eigen::VectorXd tf = p.torques(far);
  EXPECT_NEAR(tf[0], -0.5 * std::cos(0.5), 1e-12);
  EXPECT_NEAR(tf[1], -2.0 * std::cos(0.8), 1e-12);
  // On the circle the orthogonality term is zero: the energy is the servos' alone.
  EXPECT_NEAR(p.energy(near), 0.5 * (8.0 + 3.0) * std::pow(std::sin(0.02), 2), 1e-14);
  EXPECT_NEAR(HingeServoProblem::angles(far)[1], 0.6, 1e-15);
}

TEST(HingeServoProblem, ProjectedHessianIsPsdInsideTheCircle) {
  const HingeServoProblem p = two_hinges();
  Eigen::VectorXd z = HingeServoProblem::unknowns(Eigen::Vector2d(0.3, 0.5)) * 0.9;
  LowRankHessian h;
  p.hessian(z, false, false, h);
  const Eigen::MatrixXd raw = Eigen::MatrixXd(h.k).selfadjointView<Eigen::Lower>();
  EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(raw).eigenvalues().minCoeff(), -1.0);
  p.hessian(z, true, false, h);
  const Eigen::MatrixXd projected = Eigen::MatrixXd(h.k).selfadjointView<Eigen::Lower>();
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(projected).eigenvalues().minCoeff(),
            -1e-9);
}

TEST(HingeServoProblem, RefusesInvalidServos) {
  HingeServo bad;
  bad.max_torque = 0.0;
  EXPECT_THROW(HingeServoProblem({bad}, 1.0), InputError);
  EXPECT_THROW(HingeServoProblem({}, 1.0), InputError);
  EXPECT_THROW(HingeServoProblem({HingeServo{}}, 0.0), InputError);
}

}  // namespace
}  // namespace softdrone
