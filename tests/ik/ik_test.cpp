// Objectives (2.6)-(2.8), the tendon coupling, and the tendon IK on the closed-form
// KinematicGripperModel (a known, smooth l -> Y).
#include <gtest/gtest.h>

#include <random>

#include "geometry/finger_design.hpp"
#include "ik/grasp_objective.hpp"
#include "ik/kinematic_gripper_model.hpp"
#include "ik/tendon_coupling.hpp"
#include "ik/tendon_ik.hpp"
#include "optim/gradient_check.hpp"

namespace softdrone::ik {
namespace {

FingerDesign design2() {
  return load_finger_design(SOFTDRONE_SOURCE_DIR "/geometry/design2.json");
}

Eigen::Vector4d thesis_lengths() {
  return Eigen::Vector4d(0.190, 0.190, 0.208, 0.208);
}

IkProblem make_problem(const FingerDesign& d, IkObjective objective, const Eigen::Vector3d& o) {
  IkProblem p;
  p.objective = objective;
  p.target = o;
  p.initial_rest_lengths = thesis_lengths();
  p.lower = Eigen::Vector4d::Constant(d.tendons.rest_length_min);
  p.upper = Eigen::Vector4d::Constant(d.tendons.rest_length_max);
  return p;
}

Eigen::MatrixXd random_tips(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  Eigen::MatrixXd y(4, 3);
  for (Eigen::Index i = 0; i < y.size(); ++i) y.data()[i] = u(rng);
  return y;
}

TEST(Objective, GradientsMatchFiniteDifferences) {
  std::mt19937 rng(7);
  const Eigen::Vector3d o(0.01, -0.02, -0.15);
  for (IkObjective c : {IkObjective::grasp, IkObjective::approach_c1, IkObjective::approach_c2}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::MatrixXd y0 = random_tips(rng);
      const optim::Objective f = [&](const Eigen::VectorXd& v, Eigen::VectorXd* g) {
        const Eigen::MatrixXd y = Eigen::Map<const Eigen::MatrixXd>(v.data(), 4, 3);
        Eigen::MatrixXd d;
        const double value = fingertip_objective(c, y, o, g ? &d : nullptr);
        if (g) *g = Eigen::Map<const Eigen::VectorXd>(d.data(), 12);
        return value;
      };
      const auto check =
          optim::check_gradient(f, Eigen::Map<const Eigen::VectorXd>(y0.data(), 12), 1e-6);
      EXPECT_TRUE(check.passed(1e-7)) << to_string(c) << " error " << check.relative_error;
    }
  }
}

TEST(Objective, ClosedFormValues) {
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(4, 3);
  y.row(0) << 1, 0, 0;
  y.row(1) << 0, 2, 0;
  y.row(2) << 0, 0, 3;
  y.row(3) << 1, 1, 0;
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  EXPECT_DOUBLE_EQ(fingertip_objective(IkObjective::grasp, y, o), 1 + 4 + 9 + 2);
  EXPECT_DOUBLE_EQ(fingertip_objective(IkObjective::approach_c1, y, o), -(1 + 4 + 9 + 2));
  // |(1,0,0) x (0,2,0)|^2 = 4, |(0,0,3) x (1,1,0)|^2 = |(-3, 3, 0)|^2 = 18
  EXPECT_DOUBLE_EQ(fingertip_objective(IkObjective::approach_c2, y, o), -(4.0 + 18.0));
  EXPECT_THROW(objective_from_string("approach"), std::invalid_argument);
  for (const auto& name : objective_names())
    EXPECT_EQ(to_string(objective_from_string(name)), name);
}

TEST(Coupling, ThesisDefaultGroups) {
  const TendonCoupling c = TendonCoupling::thesis_default(4);
  ASSERT_EQ(c.num_tendons(), 16);
  ASSERT_EQ(c.num_groups(), 4);
  // Finger 0 flexors -> 0, extensors -> 2; finger 3 flexors -> 1, extensors -> 3.
  EXPECT_EQ(c.group(0), 0);
  EXPECT_EQ(c.group(1), 0);
  EXPECT_EQ(c.group(2), 2);
  EXPECT_EQ(c.group(5), 0);
  EXPECT_EQ(c.group(8), 1);
  EXPECT_EQ(c.group(15), 3);
  const Eigen::VectorXd l = c.expand(thesis_lengths());
  EXPECT_DOUBLE_EQ(l[0], 0.190);
  EXPECT_DOUBLE_EQ(l[14], 0.208);
  // reduce is the transpose of expand.
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  Eigen::VectorXd g(16), x(4);
  for (auto& v : g) v = n(rng);
  for (auto& v : x) v = n(rng);
  EXPECT_NEAR(c.expand(x).dot(g), x.dot(c.reduce(g)), 1e-12);
  EXPECT_TRUE((c.matrix() * x).isApprox(c.expand(x)));
  EXPECT_THROW(TendonCoupling::from_groups({0, 2}), std::invalid_argument);
}

TEST(KinematicModel, AdjointMatchesFiniteDifferenceJacobian) {
  const FingerDesign d = design2();
  KinematicGripperModel model(d, TendonCoupling::thesis_default(4));
  BaseState base;
  base.pose.translation() << 0.3, -0.1, 1.2;
  base.pose.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d(0.3, 1, 0.1).normalized()).matrix();
  const optim::VectorFunction tips = [&](const Eigen::VectorXd& l, Eigen::VectorXd& v,
                                         Eigen::MatrixXd* j) {
    model.solve(l, base);
    const Eigen::MatrixXd y = model.fingertips().transpose();  // 3 by F, so v is node-major
    v = Eigen::Map<const Eigen::VectorXd>(y.data(), y.size());
    if (j) *j = model.jacobian();
  };
  const auto check = optim::check_jacobian(tips, thesis_lengths(), 1e-6);
  EXPECT_TRUE(check.passed(1e-6)) << check.relative_error;
  // Shortening the flexors of fingers 0, 1 closes fingers 0, 1 only.
  model.solve(thesis_lengths(), base);
  const Eigen::VectorXd before = model.bend_angles();
  Eigen::Vector4d shorter = thesis_lengths();
  shorter[0] -= 0.005;
  model.solve(shorter, base);
  EXPECT_GT(model.bend_angles()[0], before[0]);
  EXPECT_GT(model.bend_angles()[1], before[1]);
  EXPECT_DOUBLE_EQ(model.bend_angles()[2], before[2]);
}

TEST(TendonIk, ObjectiveGradientByAdjointMatchesFiniteDifferences) {
  const FingerDesign d = design2();
  KinematicGripperModel model(d, TendonCoupling::thesis_default(4));
  for (IkObjective c : {IkObjective::grasp, IkObjective::approach_c1, IkObjective::approach_c2}) {
    IkProblem p = make_problem(d, c, Eigen::Vector3d(0.05, 0.01, -0.18));
    p.base.pose.translation() << -0.1, 0.0, 0.02;
    const optim::Objective f = [&](const Eigen::VectorXd& l, Eigen::VectorXd* g) {
      return ik_objective(model, p, l, g);
    };
    const auto check = optim::check_gradient(f, thesis_lengths(), 1e-7);
    EXPECT_TRUE(check.passed(1e-6)) << to_string(c) << " " << check.relative_error;
  }
}

class IkMethods : public ::testing::TestWithParam<optim::Method> {};

TEST_P(IkMethods, ConvergesWithSmallProjectedGradientInsideBounds) {
  const FingerDesign d = design2();
  KinematicGripperModel model(d, TendonCoupling::thesis_default(4));
  for (IkObjective c : {IkObjective::grasp, IkObjective::approach_c1, IkObjective::approach_c2}) {
    const IkProblem p = make_problem(d, c, Eigen::Vector3d(0.04, 0.0, -0.2));
    IkOptions o;
    o.method = GetParam();
    const IkResult r = solve_tendon_ik(model, p, o);
    SCOPED_TRACE(r.brief_report());
    EXPECT_TRUE(r.converged());
    EXPECT_LT(r.objective, r.initial_objective);
    EXPECT_TRUE((r.rest_lengths.array() >= p.lower.array()).all());
    EXPECT_TRUE((r.rest_lengths.array() <= p.upper.array()).all());
    // The KKT error recomputed independently of the solver.
    optim::Problem check;
    check.x0 = r.rest_lengths;
    check.lower = p.lower;
    check.upper = p.upper;
    check.objective = [&](const Eigen::VectorXd& l, Eigen::VectorXd* g) {
      return ik_objective(model, p, l, g);
    };
    const double scale = std::abs(r.initial_objective) + 1e-12;
    EXPECT_LT(optim::kkt_error(check, r.rest_lengths) / scale, 1e-3);
    EXPECT_GT(r.solves, 0);
    EXPECT_EQ(r.fingertips.rows(), 4);
  }
}

INSTANTIATE_TEST_SUITE_P(Ik, IkMethods,
                         ::testing::Values(optim::Method::ipopt, optim::Method::nlopt_lbfgs,
                                           optim::Method::gradient_descent));

TEST(TendonIk, ThreeSolversAgreeOnTheObjective) {
  const FingerDesign d = design2();
  KinematicGripperModel model(d, TendonCoupling::thesis_default(4));
  for (IkObjective c : {IkObjective::grasp, IkObjective::approach_c2}) {
    const IkProblem p = make_problem(d, c, Eigen::Vector3d(0.03, 0.0, -0.19));
    double reference = 0.0;
    for (optim::Method m :
         {optim::Method::ipopt, optim::Method::nlopt_lbfgs, optim::Method::gradient_descent}) {
      IkOptions o;
      o.method = m;
      const IkResult r = solve_tendon_ik(model, p, o);
      SCOPED_TRACE(r.brief_report());
      ASSERT_TRUE(r.converged());
      if (m == optim::Method::ipopt) {
        reference = r.objective;
      } else {
        EXPECT_NEAR(r.objective, reference, 0.01 * std::abs(reference) + 1e-12);
      }
    }
  }
}

TEST(TendonIk, C2OpensTheLeadingPairMoreThanTheTrailingPair) {
  // The drone flies towards +x, so fingers 0, 1 (on the +x palm edge) lead; the target is ahead
  // of the drone (Fig. 2-2).
  const FingerDesign d = design2();
  KinematicGripperModel model(d, TendonCoupling::thesis_default(4));
  IkProblem p = make_problem(d, IkObjective::approach_c2, Eigen::Vector3d(0.12, 0.0, -0.2));
  const IkResult r = solve_tendon_ik(model, p, {});
  SCOPED_TRACE(r.brief_report());
  ASSERT_TRUE(r.converged());
  model.solve(r.rest_lengths, p.base);
  const Eigen::Vector4d theta = model.bend_angles();
  const bool leading_more_open = theta[0] < theta[2] && theta[1] < theta[3];
  EXPECT_TRUE(leading_more_open) << "bend angles (rad) " << theta.transpose();
}

TEST(TendonIk, MaxIterationsIsReportedNotHidden) {
  const FingerDesign d = design2();
  KinematicGripperModel model(d, TendonCoupling::thesis_default(4));
  const IkProblem p = make_problem(d, IkObjective::grasp, Eigen::Vector3d(0.0, 0.0, -0.2));
  IkOptions o;
  o.method = optim::Method::gradient_descent;
  o.max_iterations = 1;
  o.gradient_tolerance = 1e-12;
  const IkResult r = solve_tendon_ik(model, p, o);
  EXPECT_EQ(r.status, "max_iterations");
  EXPECT_FALSE(r.converged());
}

}  // namespace
}  // namespace softdrone::ik
