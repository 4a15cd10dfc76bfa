#include "softdrone/control/planar_simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "softdrone/control/planar_quadrotor.hpp"

namespace softdrone {
namespace {

PlanarParams preprototype() {
  PlanarParams p;
  p.k_v = 5.6;
  p.k_r = 8.81;
  p.k_omega = 2.54;
  p.mass = 1.0;
  p.inertia = 0.08;
  p.m_L = 0.05;
  return p;
}

PlanarParams real_gains() {
  PlanarParams p;
  p.k_v = 6.0;
  p.k_r = 80.0;
  p.k_omega = 1.0;
  p.mass = 1.9;
  p.inertia = 0.08;
  p.m_L = 0.05;
  return p;
}

SimulationOptions short_run(double duration) {
  SimulationOptions o;
  o.duration = duration;
  return o;
}

TEST(PlanarSimulation, AttitudeLyapunovDecreasesAndConvergesToThetaEq) {
  for (const PlanarParams& p : {preprototype(), real_gains()}) {
    for (double s : {0.0, 0.5, 1.0}) {
      const ScaledLoad load(p.m_L, s, p.gravity);
      const double theta_d = 0.4;
      const PlanarClosedLoop loop(p, load, PlanarLoop::attitude, theta_d);
      const PlanarSimulation sim = simulate_planar(loop, {-0.3, 0.5, 0.0, 0.0}, short_run(12.0));
      ASSERT_EQ(sim.status, PlanarStatus::ok);
      EXPECT_TRUE(sim.v_monotone) << "k_r " << p.k_r << " s " << s;
      EXPECT_EQ(sim.total_violations(), 0);
      EXPECT_LE(sim.v_max_increase, sim.v_tolerance);
      // V_theta' = -k_Omega e_Omega^2 (6.34) integrated: V(t) + int k_Omega e^2 = V(0).
      EXPECT_LT(sim.energy_residual, 1e-8);
      EXPECT_LT(sim.rate_residual_634, 1e-8);
      const double theta_eq = solve_theta_eq(p, load, theta_d).theta;
      EXPECT_NEAR(sim.samples.back().state.theta, theta_eq, 1e-7);
      // V_theta at each sample is non-increasing to the tolerance.
      for (std::size_t i = 1; i < sim.samples.size(); ++i) {
        ASSERT_LE(sim.samples[i].v_theta, sim.samples[i - 1].v_theta + sim.v_tolerance);
      }
    }
  }
}

TEST(PlanarSimulation, RateMatchesMinusKOmegaEOmegaSquared) {
  // Differentiate the recorded V_theta by central differences and compare with (6.34).
  const PlanarParams p = preprototype();
  const RigidLoad load(p.m_L, p.gravity);
  const PlanarClosedLoop loop(p, load, PlanarLoop::attitude, 0.3);
  SimulationOptions o = short_run(2.0);
  o.max_step = 1e-3;
  const PlanarSimulation sim = simulate_planar(loop, {-0.2, 0.0, 0.0, 0.0}, o);
  ASSERT_EQ(sim.status, PlanarStatus::ok);
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < sim.samples.size(); ++i) {
    const auto& a = sim.samples[i - 1];
    const auto& b = sim.samples[i];
    const auto& c = sim.samples[i + 1];
    if (std::abs((c.t - b.t) - (b.t - a.t)) > 1e-9) continue;
    const double fd = (c.v_theta - a.v_theta) / (c.t - a.t);
    const double rate = -p.k_omega * b.e_omega * b.e_omega;
    worst = std::max(worst, std::abs(fd - rate));
  }
  EXPECT_LT(worst, 1e-3);
}

TEST(PlanarSimulation, WrongLoadEnergyFailsTheBalance) {
  // A model whose energy does not integrate its torque must fail the energy balance: the check
  // is not vacuous.
  class Inconsistent final : public LoadTorque {
   public:
    Inconsistent() : LoadTorque(standard_gravity) {}
    double torque(double theta) const override { return -0.5 * std::sin(theta); }
    double energy(double) const override { return 0.0; }
    double first_moment() const override { return 0.05; }
    std::string describe() const override { return "inconsistent"; }
  };
  const Inconsistent load;
  const PlanarClosedLoop loop(preprototype(), load, PlanarLoop::attitude, 0.4);
  const PlanarSimulation sim = simulate_planar(loop, {-0.3, 0.0, 0.0, 0.0}, short_run(5.0));
  EXPECT_GT(sim.energy_residual, 1e-3);
}

TEST(PlanarSimulation, CoupledLoopConvergesAndThresholdsHold) {
  for (const PlanarParams& p : {preprototype(), real_gains()}) {
    const ScaledLoad load(p.m_L, 0.6, p.gravity);
    const PlanarClosedLoop loop(p, load, PlanarLoop::coupled);
    const double evx0 = velocity_error_for_theta_d(p, 0.4);
    const PlanarEvaluation e0 = loop.evaluate({0.0, 0.0, evx0, 0.0});
    EXPECT_NEAR(e0.theta_d, 0.4, 1e-14);  // (6.47) inverted
    const PlanarSimulation sim = simulate_planar(loop, {0.1, 0.0, evx0, -0.5}, short_run(15.0));
    ASSERT_EQ(sim.status, PlanarStatus::ok);
    EXPECT_LT(sim.energy_residual, 1e-7);
    const PlanarSample& f = sim.samples.back();
    EXPECT_LT(std::hypot(f.state.evx, f.state.evz), 1e-4);
    EXPECT_NEAR(f.state.theta, 0.0, 1e-4);
    EXPECT_EQ(sim.violation_counts.count("ev_stable"), 0u);
    EXPECT_EQ(sim.violation_counts.count("er_bound"), 0u);
    EXPECT_EQ(sim.violation_counts.count("evz_stable"), 0u);
  }
}

TEST(PlanarSimulation, ThetaDRateMatchesFiniteDifference) {
  // theta_d' and theta_d'' are analytic; compare with differences along the coupled flow.
  const PlanarParams p = preprototype();
  const RigidLoad load(p.m_L, p.gravity);
  const PlanarClosedLoop loop(p, load, PlanarLoop::coupled);
  const PlanarState s{0.2, -0.4, 0.8, 0.3};
  const PlanarEvaluation e = loop.evaluate(s);
  const double h = 1e-6;
  auto advance = [&](double dt) {
    const PlanarEvaluation a = loop.evaluate(s);
    PlanarState q = s;
    q.theta += dt * s.omega + 0.5 * dt * dt * a.omega_dot;
    q.omega += dt * a.omega_dot;
    q.evx += dt * a.evx_dot;
    q.evz += dt * a.evz_dot;
    return loop.evaluate(q);
  };
  const PlanarEvaluation plus = advance(h), minus = advance(-h);
  EXPECT_NEAR((plus.theta_d - minus.theta_d) / (2 * h), e.theta_d_dot, 1e-6);
  EXPECT_NEAR((plus.theta_d_dot - minus.theta_d_dot) / (2 * h), e.theta_d_ddot,
              1e-4 * std::max(1.0, std::abs(e.theta_d_ddot)));
}

TEST(PlanarSimulation, LeavingTheModelIsReported) {
  // A strongly destabilising load (tau = +3 m_L g sin theta, breaking (6.27)) with weak gains:
  // theta runs away past the table; the run stops with an honest status.
  PlanarParams p = preprototype();
  p.k_r = 0.1;
  p.m_L = 0.5;
  std::vector<double> angles, torques;
  for (int i = -10; i <= 10; ++i) {
    angles.push_back(0.1 * i);
    torques.push_back(3.0 * p.m_L * p.gravity * std::sin(0.1 * i));
  }
  const TableLoad table(angles, torques, p.m_L, p.gravity);
  const PlanarClosedLoop loop(p, table, PlanarLoop::attitude, 0.2);
  const PlanarSimulation sim = simulate_planar(loop, {0.0, 0.0, 0.0, 0.0}, short_run(10.0));
  EXPECT_EQ(sim.status, PlanarStatus::left_domain);
  EXPECT_FALSE(check_assumptions(table).holds_6_27);
}

}  // namespace
}  // namespace softdrone
