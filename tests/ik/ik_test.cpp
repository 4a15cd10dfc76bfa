// Objectives (2.6)-(2.8), the tendon coupling, and the tendon IK on the closed-form
// KinematicGripperModel (a known, smooth l -> Y).
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <tuple>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/ik/grasp_objective.hpp"
#include "softdrone/ik/kinematic_gripper_model.hpp"
#include "softdrone/ik/tendon_coupling.hpp"
#include "softdrone/ik/tendon_ik.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/optim/gradient_check.hpp"

namespace softdrone::ik {
namespace {

FingerDesign design2() {
  return load_finger_design(SOFTDRONE_SOURCE_DIR "/geometry/design2.json");
}

// The thesis' calibrated lengths (Sec. 4.2): extensors (groups 0, 1) 190 mm, flexors 208 mm.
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
  EXPECT_THROW(objective_from_string("approach"), InputError);
  for (const auto& name : objective_names())
    EXPECT_EQ(to_string(objective_from_string(name)), name);
}

TEST(Coupling, ThesisDefaultGroups) {
  const TendonCoupling c = TendonCoupling::thesis_default(4);
  ASSERT_EQ(c.num_tendons(), 16);
  ASSERT_EQ(c.num_groups(), 4);
  // The thesis' numbering (Sec. 4.2): per finger the tendons are flexor, flexor, extensor,
  // extensor; finger 0's flexors -> 2, extensors -> 0; finger 3's flexors -> 3, extensors -> 1.
  EXPECT_EQ(c.group(0), 2);
  EXPECT_EQ(c.group(1), 2);
  EXPECT_EQ(c.group(2), 0);
  EXPECT_EQ(c.group(3), 0);
  EXPECT_EQ(c.group(5), 2);
  EXPECT_EQ(c.group(8), 3);
  EXPECT_EQ(c.group(14), 1);
  EXPECT_EQ(c.group(15), 1);
  // Calibrated {190, 190, 208, 208} mm: extensors 190, flexors 208.
  const Eigen::VectorXd l = c.expand(thesis_lengths());
  EXPECT_DOUBLE_EQ(l[0], 0.208);
  EXPECT_DOUBLE_EQ(l[2], 0.190);
  EXPECT_DOUBLE_EQ(l[14], 0.190);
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
  // Shortening the flexors of fingers 0, 1 (group 2) closes fingers 0, 1 only.
  model.solve(thesis_lengths(), base);
  const Eigen::VectorXd before = model.bend_angles();
  Eigen::Vector4d shorter = thesis_lengths();
  shorter[2] -= 0.005;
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

class IkMethods : public ::testing::TestWithParam<std::tuple<optim::Method, IkStrategy>> {};

TEST_P(IkMethods, ConvergesWithSmallProjectedGradientInsideBounds) {
  const FingerDesign d = design2();
  KinematicGripperModel model(d, TendonCoupling::thesis_default(4));
  for (IkObjective c : {IkObjective::grasp, IkObjective::approach_c1, IkObjective::approach_c2}) {
    const IkProblem p = make_problem(d, c, Eigen::Vector3d(0.04, 0.0, -0.2));
    IkOptions o;
    o.method = std::get<0>(GetParam());
    o.strategy = std::get<1>(GetParam());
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

INSTANTIATE_TEST_SUITE_P(
    Ik, IkMethods,
    ::testing::Combine(::testing::Values(optim::Method::ipopt, optim::Method::nlopt_lbfgs,
                                         optim::Method::gradient_descent),
                       ::testing::Values(IkStrategy::trust_region, IkStrategy::direct)));

TEST(TendonIk, ThreeSolversAgreeOnTheObjective) {
  const FingerDesign d = design2();
  KinematicGripperModel model(d, TendonCoupling::thesis_default(4));
  for (IkObjective c : {IkObjective::grasp, IkObjective::approach_c2}) {
    const IkProblem p = make_problem(d, c, Eigen::Vector3d(0.03, 0.0, -0.19));
    double reference = 0.0;
    bool first = true;
    for (IkStrategy strategy : {IkStrategy::trust_region, IkStrategy::direct}) {
      for (optim::Method m :
           {optim::Method::ipopt, optim::Method::nlopt_lbfgs, optim::Method::gradient_descent}) {
        IkOptions o;
        o.method = m;
        o.strategy = strategy;
        const IkResult r = solve_tendon_ik(model, p, o);
        SCOPED_TRACE(r.brief_report());
        ASSERT_TRUE(r.converged());
        if (first) {
          reference = r.objective;
          first = false;
        } else {
          EXPECT_NEAR(r.objective, reference, 0.01 * std::abs(reference) + 1e-12);
        }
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
  // Straight fingers at the start (the stand-in's calibrated lengths curl it 2.2 rad, from where
  // the nearest optimum curls the leading pair past 180 degrees, swinging its tips away from
  // the target: a local optimum of the stand-in with no physical counterpart). Opening, the
  // farthest tip positions are about 2.1 rad (leading) and 1.6 rad (trailing) open.
  p.initial_rest_lengths = Eigen::Vector4d::Constant(0.2);
  for (IkStrategy strategy : {IkStrategy::trust_region, IkStrategy::direct}) {
    IkOptions o;
    o.strategy = strategy;
    const IkResult r = solve_tendon_ik(model, p, o);
    SCOPED_TRACE(r.brief_report());
    ASSERT_TRUE(r.converged());
    model.solve(r.rest_lengths, p.base);
    const Eigen::Vector4d theta = model.bend_angles();
    const bool leading_more_open = theta[0] < theta[2] && theta[1] < theta[3];
    EXPECT_TRUE(leading_more_open)
        << "bend angles (rad) " << theta.transpose() << "\nl* " << r.rest_lengths.transpose();
  }
}

// The stand-in tests' grasp: the target below the palm, from taut flexors (190 mm) and slack
// extensors (208 mm).
IkProblem flexor_grasp_problem(const FingerDesign& d) {
  IkProblem p = make_problem(d, IkObjective::grasp, Eigen::Vector3d(0.0, 0.0, -0.12));
  p.initial_rest_lengths = Eigen::Vector4d(0.208, 0.208, 0.190, 0.190);
  return p;
}

// P's optimum on the smooth stand-in (an equilibrium everywhere).
IkResult smooth_optimum(const FingerDesign& d, const IkProblem& p) {
  KinematicGripperModel smooth(d, TendonCoupling::thesis_default(4));
  return solve_tendon_ik(smooth, p, {});
}

// The stand-in without an equilibrium where a flexor group (2, 3) is shorter than FAIL_BELOW, as
// the FEM gripper has none when a finger is pulled past its range (no self-contact yet).
class PartlySolvableModel : public FingertipModel {
 public:
  PartlySolvableModel(const FingerDesign& d, double fail_below)
      : m_inner(d, TendonCoupling::thesis_default(4)), m_fail_below(fail_below) {}
  int num_rest_lengths() const override { return m_inner.num_rest_lengths(); }
  int num_fingertips() const override { return m_inner.num_fingertips(); }
  bool solve(const Eigen::VectorXd& l, const BaseState& base) override {
    m_ok = l[2] >= m_fail_below && l[3] >= m_fail_below && m_inner.solve(l, base);
    if (!m_ok) ++m_failed;
    return m_ok;
  }
  Eigen::MatrixXd fingertips() const override {
    if (!m_ok) throw std::logic_error("no equilibrium");
    return m_inner.fingertips();
  }
  Eigen::VectorXd adjoint_gradient(const Eigen::MatrixXd& dc) override {
    if (!m_ok) throw std::logic_error("no equilibrium");
    return m_inner.adjoint_gradient(dc);
  }
  Eigen::MatrixXd fingertip_jacobian() override {
    if (!m_ok) throw std::logic_error("no equilibrium");
    return m_inner.fingertip_jacobian();
  }
  int equilibrium_solves() const override { return m_inner.equilibrium_solves() + m_failed; }
  std::string last_error() const override { return m_ok ? "" : "flexor below the solvable range"; }
  VtuGrid grid() override { return m_inner.grid(); }
  int failed() const { return m_failed; }

 private:
  KinematicGripperModel m_inner;
  double m_fail_below;
  bool m_ok = false;
  int m_failed = 0;
};

TEST(TendonIk, TrialsWithoutEquilibriumAreSteppedAround) {
  // The grasp optimum of the stand-in (flexors shortened) lies inside the solvable region; the
  // region ends between it and the lower travel bound that a long first step would reach.
  const FingerDesign d = design2();
  const IkProblem p = flexor_grasp_problem(d);
  const IkResult reference = smooth_optimum(d, p);
  ASSERT_TRUE(reference.converged()) << reference.brief_report();
  const double optimum_flexor = std::min(reference.rest_lengths[2], reference.rest_lengths[3]);
  ASSERT_LT(optimum_flexor, 0.19 - 0.005) << "the test needs the flexors to shorten";
  const double fail_below = optimum_flexor - 0.003;
  ASSERT_GT(fail_below, p.lower[2] + 0.005);
  for (IkStrategy strategy : {IkStrategy::trust_region, IkStrategy::direct}) {
    for (optim::Method m :
         {optim::Method::ipopt, optim::Method::nlopt_lbfgs, optim::Method::gradient_descent}) {
      PartlySolvableModel model(d, fail_below);
      IkOptions o;
      o.method = m;
      o.strategy = strategy;
      const IkResult r = solve_tendon_ik(model, p, o);
      SCOPED_TRACE(r.brief_report());
      EXPECT_TRUE(r.converged());
      EXPECT_EQ(r.failed_trials, model.failed());
      EXPECT_NEAR(r.objective, reference.objective, 1e-3 * std::abs(reference.objective));
      EXPECT_GE(r.rest_lengths[2], fail_below);
    }
  }
}

TEST(TendonIk, OptimumBeyondTheSolvableRegionStopsAtItsEdgeHonestly) {
  const FingerDesign d = design2();
  const IkProblem p = flexor_grasp_problem(d);
  for (IkStrategy strategy : {IkStrategy::trust_region, IkStrategy::direct}) {
    for (optim::Method m :
         {optim::Method::ipopt, optim::Method::nlopt_lbfgs, optim::Method::gradient_descent}) {
      PartlySolvableModel model(d, 0.187);
      IkOptions o;
      o.method = m;
      o.strategy = strategy;
      const IkResult r = solve_tendon_ik(model, p, o);
      SCOPED_TRACE(r.brief_report());
      EXPECT_NE(r.status, IkStatus::equilibrium_failed);  // l* itself has an equilibrium
      EXPECT_GE(r.rest_lengths[2], 0.187);
      EXPECT_LT(r.objective, r.initial_objective);
      EXPECT_GT(model.failed(), 0);
      ASSERT_EQ(r.fingertips.rows(), 4);
      // The trust region names the edge; it is then usable, not converged.
      if (strategy == IkStrategy::trust_region) {
        EXPECT_EQ(r.status, IkStatus::solvable_edge);
        EXPECT_FALSE(r.converged());
        EXPECT_TRUE(r.usable());
        EXPECT_LT(r.rest_lengths[2], 0.187 + 2 * o.edge_tolerance_m);
      }
    }
  }
}

// A stand-in whose capped trial solves give up where the flexors (groups 2, 3) are below
// TRIAL_LIMIT, as FEM trial solves without continuation do far from a known equilibrium; a solve
// with full effort (trial mode off) succeeds everywhere.
class TrialFragileModel : public PartlySolvableModel {
 public:
  TrialFragileModel(const FingerDesign& d, double trial_limit)
      : PartlySolvableModel(d, 0.0), m_limit(trial_limit) {}
  void set_trial_mode(bool on) override { m_trial = on; }
  bool solve(const Eigen::VectorXd& l, const BaseState& base) override {
    if (m_trial && (l[2] < m_limit || l[3] < m_limit)) {
      ++m_gave_up;
      return PartlySolvableModel::solve(Eigen::Vector4d::Constant(-1.0), base);  // fails
    }
    return PartlySolvableModel::solve(l, base);
  }
  int gave_up() const { return m_gave_up; }

 private:
  double m_limit;
  bool m_trial = false;
  int m_gave_up = 0;
};

TEST(TendonIk, ATrialGivenUpNearTheOptimumIsSolvedInFullBeforeAnEdgeIsDeclared) {
  const FingerDesign d = design2();
  const IkProblem p = flexor_grasp_problem(d);
  const IkResult reference = smooth_optimum(d, p);
  ASSERT_TRUE(reference.converged()) << reference.brief_report();
  const double optimum_flexor = std::min(reference.rest_lengths[2], reference.rest_lengths[3]);
  TrialFragileModel model(d, optimum_flexor + 0.003);
  const IkResult r = solve_tendon_ik(model, p, {});
  SCOPED_TRACE(r.brief_report());
  EXPECT_GT(model.gave_up(), 0);                 // the trials did give up there
  EXPECT_NE(r.status, IkStatus::solvable_edge);  // but the full solves found the equilibria
  EXPECT_TRUE(r.converged());
  EXPECT_NEAR(r.objective, reference.objective, 1e-3 * std::abs(reference.objective));
}

TEST(TendonIk, NoEquilibriumAtTheStartIsReported) {
  const FingerDesign d = design2();
  const IkProblem p = flexor_grasp_problem(d);
  for (IkStrategy strategy : {IkStrategy::trust_region, IkStrategy::direct}) {
    for (optim::Method m :
         {optim::Method::ipopt, optim::Method::nlopt_lbfgs, optim::Method::gradient_descent}) {
      PartlySolvableModel model(d, 0.195);  // the start's flexors are 0.190 m
      IkOptions o;
      o.method = m;
      o.strategy = strategy;
      const IkResult r = solve_tendon_ik(model, p, o);
      EXPECT_EQ(r.status, IkStatus::equilibrium_failed) << r.brief_report();
      EXPECT_FALSE(r.converged());
      EXPECT_FALSE(r.usable());
      EXPECT_NE(r.summary.message.find("initial rest lengths"), std::string::npos)
          << r.summary.message;
      EXPECT_EQ(r.rest_lengths, p.initial_rest_lengths);
    }
  }
}

TEST(TendonIk, InvalidOptionsAreRejected) {
  const FingerDesign d = design2();
  KinematicGripperModel model(d, TendonCoupling::thesis_default(4));
  const IkProblem p = make_problem(d, IkObjective::grasp, Eigen::Vector3d(0.0, 0.0, -0.12));
  IkOptions o;
  o.trust_radius_m = 0.0;
  EXPECT_THROW(solve_tendon_ik(model, p, o), std::invalid_argument);
  EXPECT_THROW(ik_strategy_from_string("newton"), InputError);
  EXPECT_EQ(ik_strategy_from_string(to_string(IkStrategy::direct)), IkStrategy::direct);
}

TEST(TendonIk, MaxIterationsIsReportedNotHidden) {
  const FingerDesign d = design2();
  KinematicGripperModel model(d, TendonCoupling::thesis_default(4));
  const IkProblem p = make_problem(d, IkObjective::grasp, Eigen::Vector3d(0.0, 0.0, -0.2));
  for (IkStrategy strategy : {IkStrategy::trust_region, IkStrategy::direct}) {
    IkOptions o;
    o.method = optim::Method::gradient_descent;
    o.strategy = strategy;
    o.max_iterations = 1;
    o.gradient_tolerance = 1e-12;
    const IkResult r = solve_tendon_ik(model, p, o);
    EXPECT_EQ(r.status_name(), "max_iterations") << r.brief_report();
    EXPECT_FALSE(r.converged());
  }
}

}  // namespace
}  // namespace softdrone::ik
