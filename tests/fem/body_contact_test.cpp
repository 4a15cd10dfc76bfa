// Contact between bodies (lib/softdrone/fem/point_triangle_penalty.hpp, body_contact_energy.hpp,
// coupled_bodies_problem.hpp and EquilibriumSolver's coupled solve): the point-triangle kernel
// against closed-form distances and finite differences in each of its seven regions; candidates,
// activity and penetration of two boxes; the coupled problem's derivatives; and two beams bent
// into each other by their tendons, which pass through each other without the contact and meet
// with it, the contact forces balancing and the actuator Jacobian matching finite differences.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "fem_test_util.hpp"
#include "softdrone/fem/body_contact_energy.hpp"
#include "softdrone/fem/coupled_bodies_problem.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/point_triangle_penalty.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"

namespace softdrone {
namespace {

using test::flat;
using Vector12d = Eigen::Matrix<double, 12, 1>;

// The triangle a = 0, b = (10, 0, 0) mm, c = (0, 10, 0) mm and a point P.
Vector12d pair_at(const Eigen::Vector3d& p) {
  Vector12d x;
  x << p, 0, 0, 0, 0.01, 0, 0, 0, 0.01, 0;
  return x;
}

TEST(PointTrianglePenalty, DistanceAndFeatureMatchClosedForms) {
  struct Case {
    Eigen::Vector3d p;
    TriangleFeature feature;
    double distance;
  };
  const std::array<Case, 7> cases = {{
      {{0.002, 0.002, 0.001}, TriangleFeature::face, 0.001},
      {{0.002, 0.002, -0.0015}, TriangleFeature::face, 0.0015},
      {{-0.001, -0.001, 0.001}, TriangleFeature::vertex_a, std::sqrt(3.0) * 0.001},
      {{0.012, -0.001, 0.0}, TriangleFeature::vertex_b, std::sqrt(5.0) * 0.001},
      {{-0.001, 0.012, 0.0}, TriangleFeature::vertex_c, std::sqrt(5.0) * 0.001},
      {{0.005, -0.001, 0.001}, TriangleFeature::edge_ab, std::sqrt(2.0) * 0.001},
      {{0.006, 0.006, 0.0}, TriangleFeature::edge_bc, std::sqrt(2.0) * 0.001},
  }};
  for (const Case& c : cases) {
    const Vector12d x = pair_at(c.p);
    EXPECT_EQ(closest_triangle_feature(x.data()), c.feature) << c.p.transpose();
    EXPECT_NEAR(point_triangle_distance(x.data()), c.distance, 1e-15) << c.p.transpose();
  }
  const Vector12d x = pair_at({-0.001, 0.005, 0.0});
  EXPECT_EQ(closest_triangle_feature(x.data()), TriangleFeature::edge_ca);
  EXPECT_NEAR(point_triangle_distance(x.data()), 0.001, 1e-15);
}

TEST(PointTrianglePenalty, DerivativesMatchFiniteDifferencesInEveryRegion) {
  const double margin = 0.003, k = 1e6;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.0004, 0.0004);
  // One point per region (face above and below, three vertices, three edges), each perturbed,
  // with the triangle's vertices perturbed too.
  const std::array<Eigen::Vector3d, 8> points = {{{0.002, 0.002, 0.001},
                                                  {0.003, 0.002, -0.0012},
                                                  {-0.001, -0.001, 0.001},
                                                  {0.0115, -0.0008, 0.0005},
                                                  {-0.0008, 0.0115, -0.0005},
                                                  {0.005, -0.0012, 0.0008},
                                                  {0.0062, 0.0062, 0.0004},
                                                  {-0.0012, 0.005, -0.0006}}};
  int checked = 0;
  for (const Eigen::Vector3d& p : points) {
    Vector12d x0 = pair_at(p);
    for (int i = 0; i < 12; ++i) x0[i] += u(rng);
    const TriangleFeature feature = closest_triangle_feature(x0.data());
    const ScalarFunction f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
      Vector12d gl;
      Eigen::Matrix<double, 12, 12> hl;
      const double e = point_triangle_penalty(x.data(), margin, k, g ? gl.data() : nullptr,
                                              h ? hl.data() : nullptr, false);
      if (g) *g = gl;
      if (h) *h = hl;
      return e;
    };
    DerivativeCheckOptions o;
    o.step = 1e-8;
    o.tolerance = 1e-5;
    const DerivativeCheckResult r = check_derivatives(f, x0, o);
    EXPECT_TRUE(r.ok) << static_cast<int>(feature) << ": " << r.report();
    // The step must not leave the region: the Hessian jumps between regions.
    EXPECT_GT(f(x0, nullptr, nullptr), 0.0);
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

TEST(PointTrianglePenalty, ZeroBeyondTheMarginAndRepelling) {
  const double margin = 0.002, k = 1e6;
  Vector12d g;
  const Vector12d far = pair_at({0.002, 0.002, 0.0025});
  EXPECT_EQ(point_triangle_penalty(far.data(), margin, k, g.data(), nullptr, false), 0.0);
  EXPECT_EQ(g.norm(), 0.0);
  const Vector12d near = pair_at({0.002, 0.002, 0.001});
  const double e = point_triangle_penalty(near.data(), margin, k, g.data(), nullptr, false);
  EXPECT_NEAR(e, k / 3.0 * 1e-9, 1e-18);
  // The force -g on the point pushes it away (+z), the triangle's forces balance it.
  EXPECT_NEAR(-g[2], k * 1e-6, 1e-9);
  EXPECT_NEAR(g.segment<3>(0).norm(), std::abs(g[2]), 1e-12);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int a = 0; a < 4; ++a) sum += g.segment<3>(3 * a);
  EXPECT_LT(sum.norm(), 1e-12 * g.norm());
}

// Two boxes of 20 x 10 x 10 mm (4 x 2 x 2 cells), the second GAP above the first.
BodyContactEnergy two_boxes(double gap, Eigen::VectorXd& y) {
  const TetMesh box = structured_box_mesh({0.02, 0.01, 0.01}, {4, 2, 2});
  TetMesh upper = box;
  upper.nodes.col(2).array() += 0.01 + gap;
  const int n = static_cast<int>(box.nodes.rows());
  Eigen::MatrixXd all(2 * n, 3);
  all << box.nodes, upper.nodes;
  y = flat(all);
  return BodyContactEnergy({box, upper}, {0, n, 2 * n}, 1e5);
}

TEST(BodyContactEnergy, CandidatesActivityAndPenetrationOfTwoBoxes) {
  Eigen::VectorXd y;
  BodyContactEnergy apart = two_boxes(0.004, y);
  // Every boundary triangle of the structured box has two 5 mm edges and a 5 sqrt(2) diagonal.
  EXPECT_NEAR(apart.margin(), 0.125 * (0.010 + 0.005 * std::sqrt(2.0)) / 3.0, 1e-15);
  EXPECT_FALSE(apart.touching(y));
  apart.add_candidates(y, 0.005);
  EXPECT_GT(apart.num_elements(), 0);  // within 5 mm
  std::vector<int> active;
  apart.active_elements(y, active);
  EXPECT_TRUE(active.empty());
  EXPECT_EQ(apart.penetrating_nodes(y), 0);
  // Candidates only ever grow until cleared, and never pair a body with itself.
  const int before = apart.num_elements();
  EXPECT_FALSE(apart.add_candidates(y, 0.005));
  EXPECT_EQ(apart.num_elements(), before);
  const int n = static_cast<int>(y.size() / 6);
  for (int e = 0; e < apart.num_elements(); ++e) {
    const auto nodes = apart.element_nodes(e);
    EXPECT_NE(nodes[0] < n, nodes[1] < n);
  }
  apart.clear_candidates();
  EXPECT_EQ(apart.num_elements(), 0);

  BodyContactEnergy near = two_boxes(0.5 * apart.margin(), y);
  EXPECT_TRUE(near.touching(y));
  near.add_candidates(y, near.candidate_radius());
  const BodyContactState s = near.state(y);
  EXPECT_GT(s.active_pairs, 0);
  EXPECT_NEAR(s.min_distance, 0.5 * near.margin(), 1e-12);
  EXPECT_EQ(s.penetrating_nodes, 0);

  // The upper box pushed 2 mm into the lower: its bottom nodes are inside the lower's tets.
  BodyContactEnergy overlapping = two_boxes(-0.002, y);
  EXPECT_TRUE(overlapping.touching(y));
  // The facing layers (5 x 3 nodes each) are inside the other box or on its side faces.
  EXPECT_EQ(overlapping.penetrating_nodes(y), 2 * 15);
}

// The contact force each body gets: minus the gradient of its own energy at the answer.
Eigen::Vector3d contact_force_on(const EquilibriumSolver& solver, int body) {
  const FemModel& model = solver.model(body);
  const int offset = solver.body_offsets()[static_cast<std::size_t>(body)];
  const Eigen::VectorXd v = flat(solver.positions().middleRows(offset, model.num_nodes()));
  Eigen::VectorXd g;
  model.gradient(v, g);
  // At the coupled answer grad E_body = -grad E_contact on the body's nodes: the sum of the
  // body's own gradient is the contact force on it.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < g.size() / 3; ++i) f += g.segment<3>(3 * i);
  return f;
}

TEST(FacingBeams, PassThroughEachOtherWithoutContactAndMeetWithIt) {
  const double gap = 0.004, pulled = 0.094;
  FemScene scene = test::facing_beams(gap);
  const Eigen::VectorXd lengths = Eigen::VectorXd::Constant(1, pulled);

  scene.finger_contact.enabled = false;
  EquilibriumSolver free_solver(scene);
  ASSERT_TRUE(free_solver.solve(lengths).converged());
  EXPECT_FALSE(free_solver.solved_in_contact());
  // Without contact the beams pass into each other: their tips' mid-planes are closer than the
  // 20 mm thickness, and boundary nodes of one are inside the other.
  const Eigen::MatrixXd free_tips = free_solver.fingertip_positions();
  ASSERT_LT(free_tips(1, 2) - free_tips(0, 2), 0.015) << free_tips;
  const int n = free_solver.model(0).num_nodes();
  const BodyContactEnergy test({free_solver.model(0).body().mesh, free_solver.model(1).body().mesh},
                               {0, n, 2 * n}, scene.material.youngs_modulus);
  EXPECT_GT(test.penetrating_nodes(flat(free_solver.positions())), 0);

  scene.finger_contact.enabled = true;
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(lengths);
  ASSERT_TRUE(s.converged()) << s.report();
  EXPECT_TRUE(solver.solved_in_contact());
  const BodyContactState c = solver.contact_state();
  EXPECT_GT(c.active_pairs, 0);
  EXPECT_EQ(c.penetrating_nodes, 0);
  EXPECT_GT(c.min_distance, 0.0);
  const Eigen::MatrixXd tips = solver.fingertip_positions();
  EXPECT_GT(tips(1, 2) - tips(0, 2), 0.02 - 0.002) << tips;
  EXPECT_EQ(test.penetrating_nodes(flat(solver.positions())), 0);
  // The per-node gaps (the VTU's finger_contact_gap): the margin away from the contact, the
  // closest pair's distance at it.
  const Eigen::VectorXd gaps = solver.contact_gaps();
  ASSERT_EQ(gaps.size(), solver.num_nodes());
  EXPECT_DOUBLE_EQ(gaps.minCoeff(), c.min_distance);
  EXPECT_DOUBLE_EQ(gaps.maxCoeff(), c.margin);
  EXPECT_EQ(free_solver.contact_gaps().size(), 0);  // no body contact in that scene
  // The beams press on each other: equal and opposite contact forces, pushing them apart
  // (the lower down, the upper up), and every body in equilibrium with them.
  const Eigen::Vector3d f0 = contact_force_on(solver, 0), f1 = contact_force_on(solver, 1);
  EXPECT_LT(f0.z(), 0.0);
  EXPECT_GT(f1.z(), 0.0);
  EXPECT_LT((f0 + f1).norm(), 1e-6 * f0.norm()) << f0.transpose() << " / " << f1.transpose();
  EXPECT_GT(f0.norm(), 1e-3 * solver.tendon_tensions().maxCoeff());
}

TEST(FacingBeams, ActuatorJacobianInContactMatchesFiniteDifferences) {
  FemScene scene = test::facing_beams(0.004);
  scene.solver.tolerance = 1e-11;
  EquilibriumSolver solver(scene);
  const double l = 0.094, h = 2e-5;
  ASSERT_TRUE(solver.solve(Eigen::VectorXd::Constant(1, l)).converged());
  ASSERT_TRUE(solver.solved_in_contact());
  const Eigen::MatrixXd start = solver.positions();
  const Eigen::VectorXd j = solver.actuator_jacobian().col(0);
  // Warm-started from the coupled equilibrium, the touching pair is solved together at once
  // (not first alone into each other): a direct Newton solve, still in contact.
  const SolveSummary near =
      solver.solve(Eigen::VectorXd::Constant(1, l + h), Eigen::Isometry3d::Identity(), &start);
  ASSERT_TRUE(near.converged()) << near.report();
  EXPECT_EQ(near.continuation_steps, 0);
  EXPECT_TRUE(solver.solved_in_contact());
  const Eigen::VectorXd plus = flat(solver.positions());
  ASSERT_TRUE(
      solver.solve(Eigen::VectorXd::Constant(1, l - h), Eigen::Isometry3d::Identity(), &start)
          .converged());
  ASSERT_TRUE(solver.solved_in_contact());
  const Eigen::VectorXd fd = (plus - flat(solver.positions())) / (2.0 * h);
  EXPECT_LT((j - fd).norm(), 2e-3 * fd.norm()) << j.norm() << " vs " << fd.norm();
}

TEST(CoupledBodiesProblem, DirectionalDerivativesMatchFiniteDifferencesInContact) {
  FemScene scene = test::facing_beams(0.004);
  EquilibriumSolver solver(scene);
  ASSERT_TRUE(solver.solve(Eigen::VectorXd::Constant(1, 0.094)).converged());
  ASSERT_TRUE(solver.solved_in_contact());
  // A problem of its own over the solver's models, near the contact answer (perturbed by 20 um,
  // so that the gradient is not the equilibrium's zero).
  std::vector<FemModel*> models;
  for (int b = 0; b < solver.num_bodies(); ++b)
    models.push_back(const_cast<FemModel*>(&solver.model(b)));
  const CoupledBodiesProblem problem(models, scene.material.youngs_modulus, scene.finger_contact);
  const Eigen::VectorXd y = test::perturbed(flat(solver.positions()), 2e-5, 3);
  problem.prepare(y);
  ASSERT_GT(problem.contact().state(y).active_pairs, 0);
  ASSERT_TRUE(problem.admissible(y));
  Eigen::VectorXd g;
  problem.gradient(y, g);
  LowRankHessian lr;
  problem.hessian(y, false, true, lr);
  // Directional central differences along seeded random directions: E against g . v, and g
  // against H v (H = K + U D U^T).
  const double h = 1e-8;
  for (unsigned seed = 0; seed < 6; ++seed) {
    Eigen::VectorXd v = test::perturbed(Eigen::VectorXd::Zero(y.size()), 1.0, 10 + seed);
    v /= v.norm();
    Eigen::VectorXd gp, gm;
    const double ep = problem.gradient(y + h * v, gp), em = problem.gradient(y - h * v, gm);
    const double slope = g.dot(v), fd_slope = (ep - em) / (2.0 * h);
    EXPECT_NEAR(slope, fd_slope, 1e-5 * g.norm()) << seed;
    const Eigen::VectorXd hv = lr.k.selfadjointView<Eigen::Lower>() * v +
                               lr.u * (lr.d.asDiagonal() * (lr.u.transpose() * v));
    const Eigen::VectorXd fd_hv = (gp - gm) / (2.0 * h);
    EXPECT_LT((hv - fd_hv).norm(), 1e-5 * hv.norm()) << seed;
  }
  // The contact's share: without it the gradient differs by the contact forces.
  EXPECT_GT(problem.contact().state(y).energy, 0.0);
}

TEST(FingerContact, OffForBodiesThatOverlapAtRest) {
  FemScene scene = test::facing_beams(-0.002);  // the beams overlap by 2 mm at rest
  EquilibriumSolver solver(scene);
  ASSERT_TRUE(solver.solve(Eigen::VectorXd::Constant(1, 0.099)).converged());
  EXPECT_FALSE(solver.solved_in_contact());
}

}  // namespace
}  // namespace softdrone
