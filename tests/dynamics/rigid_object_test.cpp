// The rigid object as an affine body on the ground: derivatives against finite differences,
// the kinetic energy of a rigid motion, a dropped sphere coming to rest without sinking, and a
// box on an incline sticking below tan(theta) = mu and sliding at g (sin - mu cos) above it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "softdrone/dynamics/rigid_object_problem.hpp"
#include "softdrone/dynamics/time_stepper.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/io/input_error.hpp"
#include "support/problem_function.hpp"

namespace softdrone {
namespace {

Vector12d tilted_pose(double height, double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.01, -0.02, height);
  return affine_coordinates(pose);
}

RigidShape shape_of(ShapeKind kind) {
  RigidShape s;
  s.kind = kind;
  s.dimensions =
      kind == ShapeKind::sphere ? Eigen::Vector3d(0.03, 0, 0) : Eigen::Vector3d(0.03, 0.02, 0.025);
  return s;
}

class RigidObjectShape : public ::testing::TestWithParam<ShapeKind> {};

TEST_P(RigidObjectShape, DerivativesWithBarrierAndFrictionMatchFiniteDifferences) {
  const AffineBody body = AffineBody::from_density(shape_of(GetParam()), 500.0);
  BarrierContactOptions contact;
  contact.distance = 5e-3;
  RigidObjectProblem problem(body, contact);
  // Low and tilted so that some support points are inside the barrier distance.
  const double lowest = GetParam() == ShapeKind::sphere ? 0.03 : 0.02;
  Vector12d q = tilted_pose(lowest + 2e-3, 0.3, {1.0, 0.4, 0.0});
  if (GetParam() != ShapeKind::sphere) {
    const std::vector<double> gaps = problem.ground_gaps(q);
    q[2] += 2e-3 - *std::min_element(gaps.begin(), gaps.end());  // the lowest 2 mm above
  }
  problem.lag_friction(q, 0.01);
  Vector12d moved = q;
  moved.head<3>() += Eigen::Vector3d(3e-6, -2e-6, 1e-4);    // slipping, above eps_v h = 1e-5
  for (int i = 3; i < 12; ++i) moved[i] *= 1.0 + 1e-6 * i;  // and a little strain
  DerivativeCheckOptions check;
  check.step = 1e-8;
  check.tolerance = 2e-5;
  const DerivativeCheckResult r =
      check_derivatives(test::as_scalar_function(problem), moved, check);
  EXPECT_TRUE(r.ok) << r.report();
  EXPECT_GT(problem.ground_force(moved), 0.0);
  // The projected Hessian is PSD.
  LowRankHessian h;
  problem.hessian(moved, true, false, h);
  const Eigen::MatrixXd full = Eigen::MatrixXd(h.k).selfadjointView<Eigen::Lower>();
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(full).eigenvalues().minCoeff(),
            -1e-9 * full.norm());
}

TEST_P(RigidObjectShape, KineticEnergyOfARigidMotionIsTranslationalPlusRotational) {
  const AffineBody body = AffineBody::from_density(shape_of(GetParam()), 800.0);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d v(0.3, -0.2, 0.5), omega(1.5, -0.4, 2.0);  // world frame
  Vector12d qdot;
  qdot.head<3>() = v;
  const Eigen::Matrix3d a_dot = (Eigen::Matrix3d() << 0, -omega.z(), omega.y(), omega.z(), 0,
                                 -omega.x(), -omega.y(), omega.x(), 0)
                                    .finished() *
                                r;
  for (int c = 0; c < 3; ++c) qdot.segment<3>(3 + 3 * c) = a_dot.col(c);
  const double kinetic = 0.5 * qdot.dot(body.mass_matrix() * qdot);
  const Eigen::Matrix3d world_inertia = r * body.inertia * r.transpose();
  const double expected =
      0.5 * body.mass * v.squaredNorm() + 0.5 * omega.dot(world_inertia * omega);
  EXPECT_NEAR(kinetic, expected, 1e-12 * expected);
}

INSTANTIATE_TEST_SUITE_P(Shapes, RigidObjectShape,
                         ::testing::Values(ShapeKind::sphere, ShapeKind::box, ShapeKind::cylinder),
                         [](const auto& p) { return std::string(to_string(p.param)); });

struct Trajectory {
  std::vector<double> min_gap, speed;
  Vector12d q;
};

// Steps PROBLEM's object from Q0 at rest over DURATION with step H (backward Euler).
Trajectory run(RigidObjectProblem& problem, const Vector12d& q0, double h, double duration) {
  TimeStepper stepper(problem, problem.mass_lower(), {});
  stepper.reset({q0, Eigen::VectorXd::Zero(12)});
  Trajectory t;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int n = 0; n < steps; ++n) {
    problem.lag_friction(stepper.state().y, h);
    const StepReport r = stepper.step(h);
    EXPECT_TRUE(r.solve.converged()) << "step " << n << ": " << r.solve.report();
    if (!r.solve.converged()) break;
    const std::vector<double> gaps = problem.ground_gaps(stepper.state().y);
    t.min_gap.push_back(*std::min_element(gaps.begin(), gaps.end()));
    t.speed.push_back(stepper.state().v.head<3>().norm());
  }
  t.q = stepper.state().y;
  return t;
}

TEST(RigidObject, ADroppedSphereComesToRestOnTheGroundWithoutSinking) {
  const AffineBody body = AffineBody::from_density(shape_of(ShapeKind::sphere), 1000.0);
  BarrierContactOptions contact;
  RigidObjectProblem problem(body, contact);
  const Trajectory t = run(problem, tilted_pose(0.03 + 0.05, 0.0, {0, 0, 1}), 0.005, 1.0);
  ASSERT_EQ(t.min_gap.size(), 200u);
  // Never touched (the barrier is infinite at contact); settled inside the barrier distance.
  EXPECT_GT(*std::min_element(t.min_gap.begin(), t.min_gap.end()), 0.0);
  EXPECT_LT(t.min_gap.back(), contact.distance);
  EXPECT_LT(t.speed.back(), 1e-3);
  // The barrier carries the weight at rest.
  EXPECT_NEAR(problem.ground_force(t.q), body.mass * 9.81, 1e-3 * body.mass * 9.81);
}

TEST(RigidObject, ABoxThrownAtTheGroundAt5MetresPerSecondStopsAboveIt) {
  // 5 cm per step against a 1 mm barrier: the collision filter of the line search and the
  // infinite barrier at contact keep every accepted state above the ground.
  const AffineBody body = AffineBody::from_density(shape_of(ShapeKind::box), 1000.0);
  RigidObjectProblem problem(body, {});
  TimeStepper stepper(problem, problem.mass_lower(), {});
  Eigen::VectorXd v = Eigen::VectorXd::Zero(12);
  v[2] = -5.0;
  stepper.reset({tilted_pose(0.025 + 0.03, 0.2, {1, 1, 0}), v});
  double lowest = 1.0;
  for (int n = 0; n < 50; ++n) {
    problem.lag_friction(stepper.state().y, 0.01);
    ASSERT_TRUE(stepper.step(0.01).solve.converged()) << "step " << n;
    const std::vector<double> gaps = problem.ground_gaps(stepper.state().y);
    lowest = std::min(lowest, *std::min_element(gaps.begin(), gaps.end()));
  }
  EXPECT_GT(lowest, 0.0);
  EXPECT_LT(stepper.state().v.head<3>().norm(), 0.05);
}

// The distance a box slides down a slope of THETA in DURATION with friction MU.
double slide_on_incline(double theta, double mu, double duration) {
  const AffineBody body = AffineBody::from_density(shape_of(ShapeKind::box), 1000.0);
  BarrierContactOptions contact;
  contact.friction = mu;
  RigidObjectProblem problem(body, contact);
  // Settled on level ground first, then the slope as gravity tilted about y: downhill is +x.
  const Trajectory settled =
      run(problem, tilted_pose(0.025 + 0.5 * contact.distance, 0.0, {0, 0, 1}), 0.005, 0.5);
  problem.set_gravity(9.81 * Eigen::Vector3d(std::sin(theta), 0.0, -std::cos(theta)));
  const Trajectory t = run(problem, settled.q, 0.005, duration);
  return t.q[0] - settled.q[0];
}

TEST(RigidObject, ABoxOnAnInclineSticksBelowTheFrictionAngleAndSlidesAboveIt) {
  const double mu = 0.5, duration = 0.5, slip_velocity = BarrierContactOptions{}.slip_velocity;
  const double stick = slide_on_incline(std::atan(0.8 * mu), mu, duration);
  // Stuck: the smoothed friction holds the weight's slope component mu lambda f1(|u|) at
  // f1 = tan(theta) / mu = 0.8, i.e. a creep at eps_v (1 - sqrt(1 - 0.8)) below the slip velocity.
  const double creep = slip_velocity * (1.0 - std::sqrt(1.0 - 0.8)) * duration;
  EXPECT_NEAR(stick / creep, 1.0, 0.1) << stick << " m vs " << creep << " m";
  EXPECT_LT(stick, slip_velocity * duration);
  const double theta = std::atan(1.2 * mu);
  const double slide = slide_on_incline(theta, mu, duration);
  const double expected =
      0.5 * 9.81 * (std::sin(theta) - mu * std::cos(theta)) * duration * duration;
  EXPECT_NEAR(slide / expected, 1.0, 0.05) << slide << " m vs " << expected << " m";
}

TEST(RigidObject, RefusesBadShapesMassesAndContacts) {
  RigidShape bad;
  bad.kind = ShapeKind::box;
  bad.dimensions = Eigen::Vector3d(0.01, 0.0, 0.01);
  EXPECT_THROW(AffineBody::from_density(bad, 1000.0), InputError);
  AffineBody body = AffineBody::from_density(shape_of(ShapeKind::box), 1000.0);
  body.inertia = Eigen::Vector3d(1.0, 0.1, 0.1).asDiagonal();  // not a solid's
  EXPECT_THROW(RigidObjectProblem(body, {}), InputError);
  BarrierContactOptions contact;
  contact.friction = -0.1;
  EXPECT_THROW(
      RigidObjectProblem(AffineBody::from_density(shape_of(ShapeKind::box), 1000.0), contact),
      InputError);
  EXPECT_THROW(shape_kind_from_string("cone", "object.shape"), InputError);
}

}  // namespace
}  // namespace softdrone
