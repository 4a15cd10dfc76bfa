#include "softdrone/control/theorem2_bounds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

constexpr double pi = std::numbers::pi;

// A hand-worked case: m_L g / k_r = 1 and m g / k_v = 1.
PlanarParams unit_ratio() {
  PlanarParams p;
  p.gravity = 9.81;
  p.m_L = 0.1;
  p.k_r = 0.981;
  p.mass = 1.0;
  p.k_v = 9.81;
  return p;
}

TEST(Theorem2Bounds, HandWorkedUnitRatio) {
  const PlanarParams p = unit_ratio();
  EXPECT_NEAR(load_ratio(p), 1.0, 1e-15);
  EXPECT_NEAR(eta(p), 1.0 / std::sqrt(2.0), 1e-15);
  // theta_d = pi/3: atan((sqrt3/2) / (1 + 1/2)) = atan(1/sqrt3) = pi/6.
  const ThetaEqBounds b = theta_eq_bounds(p, pi / 3);
  EXPECT_NEAR(b.lower, pi / 6, 1e-15);
  EXPECT_NEAR(b.upper, pi / 3, 1e-15);
  EXPECT_NEAR(theta_eq_bounds(p, -pi / 3).lower, pi / 6, 1e-15);
  // (6.42): tight (sqrt3/2)/sqrt3 = 1/2; final eta sqrt3/2 = sqrt6/4.
  EXPECT_NEAR(er_eq_bound_tight(p, pi / 3), 0.5, 1e-15);
  EXPECT_NEAR(er_eq_bound(p, pi / 3), std::sqrt(6.0) / 4.0, 1e-15);
  // (6.61) with |e_vx| = 1, |s| = 1/2: (eta + 1/2) / (1/2) = 1 + sqrt2.
  EXPECT_NEAR(ev_stable(p, 1.0, 0.5), 1.0 + std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(ev_stable(p, -1.0, -0.5), 1.0 + std::sqrt(2.0), 1e-14);
  // (6.62): s = 0.1: 0.1 / (0.9 - 1/sqrt2); s = 0.5: 1 - s - eta < 0, no bound.
  EXPECT_NEAR(evx_stable(p, 0.1), 0.1 / (0.9 - 1.0 / std::sqrt(2.0)), 1e-14);
  EXPECT_TRUE(std::isinf(evx_stable(p, 0.5)));
  // (6.67): ((eta + 1/2) 1 + 1/2) / (1/2) = 2 + sqrt2.
  EXPECT_NEAR(evz_stable(p, 1.0, 0.5), 2.0 + std::sqrt(2.0), 1e-14);
  EXPECT_TRUE(std::isinf(ev_stable(p, 1.0, 1.0)));
  // At equilibrium (s = 0) the thresholds reduce to eta |e_vx|, 0 and eta |e_vx|.
  EXPECT_NEAR(ev_stable(p, 0.3, 0.0), 0.3 * eta(p), 1e-15);
  EXPECT_EQ(evx_stable(p, 0.0), 0.0);
}

TEST(Theorem2Bounds, RigidLoadThetaEqIsTheLowerBound) {
  for (double theta_d : {-1.2, -0.4, 0.05, 0.3, 1.0, 1.5}) {
    for (double m_L : {0.0, 0.02, 0.1, 0.5}) {
      PlanarParams p;
      p.m_L = m_L;
      const RigidLoad rigid(m_L, p.gravity);
      const ThetaEqResult r = solve_theta_eq(p, rigid, theta_d);
      ASSERT_TRUE(r.found);
      EXPECT_TRUE(r.in_theorem_interval);
      EXPECT_TRUE(r.stable);
      EXPECT_EQ(r.roots.size(), 1u);
      EXPECT_NEAR(std::abs(r.theta), theta_eq_bounds(p, theta_d).lower, 2e-15);
      EXPECT_GT(r.theta * theta_d, 0.0);  // (6.36)
      // The rigid load attains the tight bound of (6.42).
      EXPECT_NEAR(std::abs(std::sin(r.theta - theta_d)), er_eq_bound_tight(p, theta_d), 1e-14);
      EXPECT_LE(er_eq_bound_tight(p, theta_d), er_eq_bound(p, theta_d) + 1e-16);
    }
  }
}

TEST(Theorem2Bounds, MasslessSoftLoadReachesThetaD) {
  const PlanarParams p;
  const ScaledLoad none(p.m_L, 0.0, p.gravity);
  for (double theta_d : {-0.7, 0.0, 0.2}) {
    const ThetaEqResult r = solve_theta_eq(p, none, theta_d);
    ASSERT_TRUE(r.found);
    EXPECT_EQ(r.theta, theta_d);
  }
}

TEST(Theorem2Bounds, SoftLoadLiesBetweenTheBounds) {
  PlanarParams p;
  p.m_L = 0.3;
  for (double s : {0.1, 0.5, 0.9}) {
    const ScaledLoad load(p.m_L, s, p.gravity);
    const ThetaEqResult r = solve_theta_eq(p, load, 0.8);
    const ThetaEqBounds b = theta_eq_bounds(p, 0.8);
    ASSERT_TRUE(r.found);
    EXPECT_GT(r.theta, b.lower);
    EXPECT_LT(r.theta, b.upper);
    EXPECT_NEAR(load.torque(r.theta), p.k_r * std::sin(r.theta - 0.8), 1e-14);  // (6.35)
  }
  // s > 1 breaks (6.26) and pushes theta_eq below the lower bound of (6.39).
  const ScaledLoad heavy(p.m_L, 2.0, p.gravity);
  const ThetaEqResult r = solve_theta_eq(p, heavy, 0.8);
  ASSERT_TRUE(r.found);
  EXPECT_LT(r.theta, theta_eq_bounds(p, 0.8).lower);
  EXPECT_GT(std::abs(std::sin(r.theta - 0.8)), er_eq_bound(p, 0.8));
}

TEST(Theorem2Bounds, AssumptionCheckOnScaledLoads) {
  const double m_L = 0.05;
  const AssumptionCheck rigid = check_assumptions(RigidLoad(m_L));
  EXPECT_TRUE(rigid.holds);
  EXPECT_NEAR(rigid.margin_6_26, 0.0, 1e-12);
  EXPECT_NEAR(rigid.margin_6_27, 1.0, 1e-12);
  const AssumptionCheck soft = check_assumptions(ScaledLoad(m_L, 0.3));
  EXPECT_TRUE(soft.holds);
  EXPECT_NEAR(soft.margin_6_26, 0.7, 1e-12);
  EXPECT_NEAR(soft.margin_6_27, 0.3, 1e-12);
  EXPECT_NEAR(soft.margin, 0.3, 1e-12);
  EXPECT_LT(soft.max_odd_defect, 1e-15);
  const AssumptionCheck heavy = check_assumptions(ScaledLoad(m_L, 1.5));
  EXPECT_FALSE(heavy.holds);
  EXPECT_FALSE(heavy.holds_6_26);
  EXPECT_TRUE(heavy.holds_6_27);
  EXPECT_NEAR(heavy.margin, -0.5, 1e-12);
  EXPECT_TRUE(check_assumptions(ScaledLoad(m_L, 0.0)).holds);
}

TEST(Theorem2Bounds, LoadViolatingSignAssumptionIsReported) {
  // A load that pushes the quadrotor further from level for theta > 0.3 (sgn tau = sgn theta
  // there): (6.27) fails, and the check says where.
  std::vector<double> angles, torques;
  const double m_L = 0.05, g = standard_gravity;
  for (int i = -30; i <= 30; ++i) {
    const double theta = pi / 2 * i / 30.0;
    angles.push_back(theta);
    const double tau = theta > 0.3 ? 0.4 * m_L * g * std::sin(theta - 0.3) * 3.0
                                   : -0.5 * m_L * g * std::sin(theta);
    torques.push_back(tau);
  }
  const TableLoad table(angles, torques, m_L, g);
  const AssumptionCheck c = check_assumptions(table);
  EXPECT_FALSE(c.holds);
  EXPECT_FALSE(c.holds_6_27);
  EXPECT_LT(c.margin_6_27, -0.1);
  EXPECT_GT(c.worst_theta_6_27, 0.3);
  EXPECT_EQ(c.margin, std::min(c.margin_6_26, c.margin_6_27));
  // A torque at theta = 0 (an asymmetric load) fails both.
  const TableLoad offset({-1.0, 0.0, 1.0}, {0.1, 0.01, -0.1}, m_L, g);
  const AssumptionCheck o = check_assumptions(offset);
  EXPECT_FALSE(o.holds);
  EXPECT_NEAR(o.torque_at_zero, 0.01, 1e-15);
}

TEST(Theorem2Bounds, BadParametersGiveClearErrors) {
  PlanarParams p;
  p.k_r = 0.0;
  try {
    p.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("k_r"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("(0, inf)"), std::string::npos);
  }
  for (auto field :
       {&PlanarParams::k_v, &PlanarParams::k_omega, &PlanarParams::mass, &PlanarParams::inertia}) {
    PlanarParams q;
    q.*field = -1.0;
    EXPECT_THROW(q.validate(), InputError);
  }
  PlanarParams q;
  q.m_L = -0.1;
  EXPECT_THROW(q.validate(), InputError);
  EXPECT_THROW(theta_eq_bounds(PlanarParams{}, pi / 2), InputError);
  EXPECT_THROW(er_eq_bound(PlanarParams{}, -2.0), InputError);
  EXPECT_THROW(solve_theta_eq(PlanarParams{}, RigidLoad(0.02), 1.6), InputError);
}

}  // namespace
}  // namespace softdrone
