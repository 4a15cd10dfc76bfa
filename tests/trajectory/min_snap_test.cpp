#include "softdrone/trajectory/min_snap.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

Waypoint make_waypoint(double t, const Eigen::Vector3d& p, bool rest, int r = 4) {
  Waypoint w;
  w.t = t;
  w.fixed.assign(static_cast<std::size_t>(r), {});
  for (int k = 0; k < 3; ++k) w.fixed[0][static_cast<std::size_t>(k)] = p(k);
  if (rest) {
    for (int d = 1; d < r; ++d) {
      for (int k = 0; k < 4; ++k)
        w.fixed[static_cast<std::size_t>(d)][static_cast<std::size_t>(k)] = 0.0;
    }
    w.fixed[0][3] = 0.0;
  }
  return w;
}

// A grasp-like problem: rest start, a grasp point with fixed velocity (and acceleration),
// two more waypoints, rest end; uneven segment times.
MinSnapProblem grasp_problem() {
  MinSnapProblem p;
  p.waypoints.push_back(make_waypoint(0.0, {0.0, 0.0, 1.5}, true));
  p.waypoints.push_back(make_waypoint(1.3, {0.6, 0.2, 1.2}, false));
  Waypoint grasp = make_waypoint(2.1, {1.2, 0.0, 0.6}, false);
  grasp.fixed[1] = {0.5, 0.0, -0.125, std::nullopt};  // thesis Fig. 4-4 grasp velocity
  grasp.fixed[2] = {0.0, 0.0, 0.0, std::nullopt};
  grasp.fixed[0][3] = 0.3;
  p.waypoints.push_back(grasp);
  p.waypoints.push_back(make_waypoint(3.6, {2.0, -0.3, 1.0}, false));
  p.waypoints.push_back(make_waypoint(5.0, {2.5, 0.0, 1.2}, true));
  p.waypoints.back().fixed[0][3] = 1.0;
  return p;
}

double output_cost(const Eigen::MatrixXd& q, const Eigen::VectorXd& c) {
  return c.dot(q * c);
}

Eigen::VectorXd stacked(const PiecewisePolynomial& traj, int output) {
  const int n1 = traj.degree() + 1;
  Eigen::VectorXd c(traj.segments() * n1);
  for (int i = 0; i < traj.segments(); ++i) {
    c.segment(i * n1, n1) = traj.coefficients()[static_cast<std::size_t>(i)].col(output);
  }
  return c;
}

TEST(MinSnap, MeetsAllConstraintsAndMatchesKkt) {
  for (int degree : {7, 9}) {
    MinSnapProblem p = grasp_problem();
    p.degree = degree;
    for (auto& w : p.waypoints) w.fixed.resize(static_cast<std::size_t>(p.shared_derivatives()));
    for (auto* w : {&p.waypoints.front(), &p.waypoints.back()}) {
      for (int d = 4; d < p.shared_derivatives(); ++d) {
        for (int k = 0; k < 4; ++k)
          w->fixed[static_cast<std::size_t>(d)][static_cast<std::size_t>(k)] = 0.0;
      }
    }
    const MinSnapResult a = solve_min_snap(p);
    const MinSnapResult b = solve_min_snap(p, MinSnapMethod::kkt);
    EXPECT_LT(a.constraint_residual, 1e-9) << degree;
    EXPECT_LT(b.constraint_residual, 1e-9) << degree;
    EXPECT_NEAR(a.snap_cost, b.snap_cost, 1e-8 * a.snap_cost) << degree;
    for (double t = 0.0; t <= 5.0; t += 0.37) {
      EXPECT_LT((a.trajectory.evaluate(t) - b.trajectory.evaluate(t)).norm(), 1e-8);
    }
    // The residual is also checked from the evaluated trajectory, independently of the solve.
    EXPECT_LT(constraint_residual(p, a.trajectory), 1e-9);
    // Optimality (Euler-Lagrange): free derivatives make their dual derivatives continuous.
    if (degree == 7) {
      EXPECT_LT(a.free_derivative_jump, 1e-6 * std::max(1.0, a.snap_cost));
    }
  }
}

TEST(MinSnap, NoFeasiblePerturbationLowersTheCost) {
  const MinSnapProblem p = grasp_problem();
  const MinSnapResult res = solve_min_snap(p);
  const Eigen::MatrixXd q = snap_cost_matrix(p);
  std::mt19937 rng(42);
  std::normal_distribution<double> normal;
  for (int o = 0; o < kFlatOutputs; ++o) {
    Eigen::MatrixXd a;
    Eigen::VectorXd b;
    constraint_system(p, o, a, b);
    const Eigen::VectorXd c = stacked(res.trajectory, o);
    ASSERT_LT((a * c - b).cwiseAbs().maxCoeff(), 1e-9);
    const Eigen::MatrixXd null = Eigen::FullPivLU<Eigen::MatrixXd>(a).kernel();
    ASSERT_GT(null.cols(), 0);
    // Projected gradient vanishes...
    const Eigen::VectorXd g = null.transpose() * (2.0 * q * c);
    EXPECT_LT(g.norm(), 1e-7 * std::max(1.0, (q * c).norm() * null.norm()));
    // ...and random feasible perturbations of any size raise the cost.
    const double base = output_cost(q, c);
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd z(null.cols());
      for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = normal(rng);
      const Eigen::VectorXd dc = null * z * std::pow(10.0, -(trial % 6));
      const Eigen::VectorXd c2 = c + dc;
      EXPECT_LT((a * c2 - b).cwiseAbs().maxCoeff(), 1e-7);
      EXPECT_GT(output_cost(q, c2), base) << "output " << o << " trial " << trial;
    }
  }
}

TEST(MinSnap, RestToRestSegmentMatchesClosedForm) {
  MinSnapProblem p;
  const double duration = 2.5;
  const Eigen::Vector3d p0(0.2, -1.0, 1.0), p1(1.7, 0.5, 0.4);
  p.waypoints = {make_waypoint(1.0, p0, true), make_waypoint(1.0 + duration, p1, true)};
  const MinSnapResult res = solve_min_snap(p);
  // The degree-7 rest-to-rest minimum-snap polynomial: s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6
  // - 20 tau^7 (the unique one with s(0)=0, s(1)=1 and derivatives 1..3 zero at both ends).
  const Eigen::Matrix<double, 8, 1> s =
      (Eigen::Matrix<double, 8, 1>() << 0, 0, 0, 0, 35, -84, 70, -20).finished();
  for (double tau = 0.0; tau <= 1.0; tau += 0.05) {
    double val = 0.0, vel = 0.0;
    for (int k = 0; k < 8; ++k) {
      val += s(k) * std::pow(tau, k);
      if (k > 0) vel += k * s(k) * std::pow(tau, k - 1);
    }
    const double t = 1.0 + tau * duration;
    EXPECT_LT((res.trajectory.evaluate(t).head<3>() - (p0 + val * (p1 - p0))).norm(), 1e-10);
    EXPECT_LT((res.trajectory.evaluate(t, 1).head<3>() - vel / duration * (p1 - p0)).norm(), 1e-9);
  }
  // Snap cost: |p1 - p0|^2 T^-7 integral_0^1 (s'''')^2, integrated exactly.
  Eigen::Matrix<double, 4, 1> s4;  // s'''' = 840 - 10080 tau + 25200 tau^2 - 16800 tau^3
  s4 << 840, -10080, 25200, -16800;
  double integral = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) integral += s4(i) * s4(j) / (i + j + 1);
  }
  EXPECT_NEAR(res.snap_cost, (p1 - p0).squaredNorm() * integral / std::pow(duration, 7),
              1e-9 * res.snap_cost);
}

TEST(MinSnap, DerivativesMatchFiniteDifferences) {
  const MinSnapResult res = solve_min_snap(grasp_problem());
  const double h = 1e-5;
  for (double t : {0.4, 1.0, 1.7, 2.9, 4.4}) {
    for (int d = 1; d <= 4; ++d) {
      const Eigen::Vector4d fd =
          (res.trajectory.evaluate(t + h, d - 1) - res.trajectory.evaluate(t - h, d - 1)) / (2 * h);
      const Eigen::Vector4d an = res.trajectory.evaluate(t, d);
      EXPECT_LT((fd - an).norm(), 1e-5 * std::max(1.0, an.norm())) << "t " << t << " d " << d;
    }
  }
  // Outside the range the trajectory holds its end point.
  EXPECT_LT((res.trajectory.evaluate(9.0) - res.trajectory.evaluate(5.0)).norm(), 1e-12);
  EXPECT_EQ(res.trajectory.evaluate(9.0, 1).norm(), 0.0);
}

TEST(MinSnap, TimeAllocationKeepsTotalAndLowersCost) {
  const MinSnapProblem p = grasp_problem();
  const MinSnapProblem q = allocate_times(p, 20);
  EXPECT_DOUBLE_EQ(q.waypoints.front().t, p.waypoints.front().t);
  EXPECT_DOUBLE_EQ(q.waypoints.back().t, p.waypoints.back().t);
  for (std::size_t i = 1; i < q.waypoints.size(); ++i)
    EXPECT_GT(q.waypoints[i].t, q.waypoints[i - 1].t);
  const MinSnapResult a = solve_min_snap(p), b = solve_min_snap(q);
  EXPECT_LT(b.snap_cost, a.snap_cost);
  EXPECT_LT(b.constraint_residual, 1e-9);
}

TEST(MinSnap, BadProblemsGiveClearErrors) {
  MinSnapProblem p = grasp_problem();
  p.waypoints[2].t = p.waypoints[1].t;  // repeated time
  try {
    solve_min_snap(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("waypoints[2].t"), std::string::npos) << e.what();
  }
  MinSnapProblem even = grasp_problem();
  even.degree = 8;
  EXPECT_THROW(solve_min_snap(even), InputError);
  // Free ends (only positions fixed on one segment): snap cost has a null space of cubics.
  MinSnapProblem free_ends;
  free_ends.waypoints = {make_waypoint(0.0, {0, 0, 0}, false),
                         make_waypoint(1.0, {1, 0, 0}, false)};
  try {
    solve_min_snap(free_ends);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unique"), std::string::npos) << e.what();
  }
  EXPECT_THROW(solve_min_snap(free_ends, MinSnapMethod::kkt), InputError);
  // A derivative the degree cannot share.
  MinSnapProblem high = grasp_problem();
  high.waypoints[1].fixed.resize(5);
  high.waypoints[1].fixed[4][0] = 1.0;
  EXPECT_THROW(solve_min_snap(high), InputError);
}

}  // namespace
}  // namespace softdrone
