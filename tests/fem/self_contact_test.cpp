// Self-contact (lib/softdrone/fem/self_contact_energy.hpp): derivatives against finite differences
// at seeded random configurations, zero energy and force while the faces are apart, a repelling
// force when they interpenetrate, invariance under rigid motions, PSD projection.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

#include "fem_test_util.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/newton_solver.hpp"
#include "softdrone/fem/self_contact_energy.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"
#include "softdrone/mesh/surface_topology.hpp"

namespace softdrone {
namespace {

using Vector12d = Eigen::Matrix<double, 12, 1>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;

// Two facing square plates of 2 x 2 triangles (edge 10 mm): the first at z = 0 with its
// outward normal +z, the second at z = GAP with its outward normal -z (nodes 9..17).
struct Plates {
  Eigen::MatrixXd nodes;
  std::vector<FacingSurfaces> surfaces;
};

Plates plates(double gap) {
  Plates p;
  p.nodes.resize(18, 3);
  for (int s = 0; s < 2; ++s)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) p.nodes.row(9 * s + 3 * j + i) << 0.01 * i, 0.01 * j, s * gap;
  FacingSurfaces f;
  f.name = "plates";
  f.first.resize(8, 3);
  f.second.resize(8, 3);
  int k = 0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i, k += 2) {
      const int a = 3 * j + i, b = a + 1, c = a + 4, d = a + 3;
      f.first.row(k) << a, b, c;  // counter-clockwise from +z
      f.first.row(k + 1) << a, c, d;
      f.second.row(k) << 9 + a, 9 + c, 9 + b;  // counter-clockwise from -z
      f.second.row(k + 1) << 9 + a, 9 + d, 9 + c;
    }
  p.surfaces.push_back(f);
  return p;
}

using test::flat;

// Local coordinates of element E at global positions Y.
Vector12d local(const SelfContactEnergy& energy, int e, const Eigen::VectorXd& y) {
  Vector12d x;
  const auto nodes = energy.element_nodes(e);
  for (int a = 0; a < 4; ++a)
    x.segment<3>(3 * a) = y.segment<3>(3 * nodes[static_cast<std::size_t>(a)]);
  return x;
}

// Total energy and gradient (3N) over all pairs.
double total(const SelfContactEnergy& energy, const Eigen::VectorXd& y, Eigen::VectorXd* g) {
  double sum = 0.0;
  if (g) g->setZero(y.size());
  for (int e = 0; e < energy.num_elements(); ++e) {
    Vector12d x = local(energy, e, y), ge;
    sum += energy.element_eval(e, x.data(), ge.data(), nullptr, false);
    if (g) {
      const auto nodes = energy.element_nodes(e);
      for (int a = 0; a < 4; ++a)
        g->segment<3>(3 * nodes[static_cast<std::size_t>(a)]) += ge.segment<3>(3 * a);
    }
  }
  return sum;
}

ScalarFunction element_function(const SelfContactEnergy& term, bool project = false) {
  return [&term, project](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    if (g) g->resize(x.size());
    if (h) h->resize(x.size(), x.size());
    return term.element_eval(0, x.data(), g ? g->data() : nullptr, h ? h->data() : nullptr,
                             project);
  };
}

// A node at signed distance D from the triangle (0,0,0), (L,0,0), (0,L,0) (outward +z), whose
// projection has barycentric coordinates (l0, l1, 1 - l0 - l1), then rigidly moved.
Vector12d pair_configuration(double d, double l0, double l1, unsigned seed) {
  const double length = 0.01;
  const Eigen::Vector3d a(0, 0, 0), b(length, 0, 0), c(0, length, 0);
  const Eigen::Vector3d q = l0 * a + l1 * b + (1.0 - l0 - l1) * c;
  Vector12d x;
  x << q + Eigen::Vector3d(0, 0, d), a, b, c;
  x = test::perturbed(x, 2e-4, seed);  // a non-trivial (skewed) triangle and offset
  const Eigen::Matrix3d r = test::random_rotation(seed);
  for (int k = 0; k < 4; ++k)
    x.segment<3>(3 * k) = r * x.segment<3>(3 * k) + Eigen::Vector3d(0.1, -0.2, 0.3);
  return x;
}

TEST(SelfContact, ScalesFollowTheEdgeLengthAndYoungsModulus) {
  const Plates p = plates(0.01);
  const SelfContactEnergy energy(p.nodes, p.surfaces, 1e6);
  // Mean edge: each triangle has two 10 mm legs and a 14.1 mm diagonal.
  EXPECT_NEAR(energy.edge_length(), 0.01 * (2.0 + std::sqrt(2.0)) / 3.0, 1e-15);
  EXPECT_NEAR(energy.margin(), 0.125 * energy.edge_length(), 1e-15);
  EXPECT_NEAR(energy.stiffness(), 10.0 * 1e6 / 0.125, 1e-6);
  // Every node of one plate against every triangle of the other: 2 x 9 x 8 pairs.
  EXPECT_EQ(energy.num_elements(), 144);
}

TEST(SelfContact, DerivativesMatchFiniteDifferencesAtRandomConfigurations) {
  const Plates p = plates(0.01);
  const SelfContactEnergy energy(p.nodes, p.surfaces, 1e6);
  const double m = energy.margin();
  DerivativeCheckOptions options;
  options.step = 1e-8;  // m, against a margin of 1.4 mm and a 10 mm triangle
  struct Case {
    double d, l0, l1;
  };
  // Inside, inside the edge blend, near a vertex, interpenetrated (d < 0).
  const std::vector<Case> cases = {{0.5 * m, 0.3, 0.3},   {0.2 * m, 0.5, -0.05},
                                   {0.7 * m, 0.95, 0.03}, {-0.4 * m, 0.2, 0.45},
                                   {0.9 * m, 0.06, 0.08}, {-1.5 * m, 0.4, 0.4}};
  int checked = 0;
  for (const Case& c : cases)
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const Vector12d x = pair_configuration(c.d, c.l0, c.l1, seed);
      ASSERT_GT(energy.element_eval(0, x.data(), nullptr, nullptr, false), 0.0);
      const DerivativeCheckResult r = check_derivatives(element_function(energy), x, options);
      EXPECT_TRUE(r.ok) << "d/m " << c.d / m << " seed " << seed << ": " << r.report();
      ++checked;
    }
  EXPECT_EQ(checked, 30);
}

TEST(SelfContact, ValueAgreesWithTheClosedFormInsideTheTriangle) {
  const Plates p = plates(0.01);
  const SelfContactEnergy energy(p.nodes, p.surfaces, 1e6);
  const double m = energy.margin(), k = energy.stiffness();
  // Unperturbed, away from the blend: E = k/3 (m - d)^3 exactly; the force is along the normal.
  Vector12d x;
  x << 0.002, 0.003, 0.4 * m, 0, 0, 0, 0.01, 0, 0, 0, 0.01, 0;
  Vector12d g;
  const double e = energy.element_eval(0, x.data(), g.data(), nullptr, false);
  EXPECT_NEAR(e, k / 3.0 * std::pow(0.6 * m, 3), 1e-12 * e);
  EXPECT_NEAR(g[2], -k * std::pow(0.6 * m, 2), 1e-9 * std::abs(g[2]));
  EXPECT_NEAR(g[0], 0.0, 1e-12 * std::abs(g[2]));
}

TEST(SelfContact, ZeroEnergyAndForceWhileApart) {
  for (double gap : {0.01, 0.002}) {
    const Plates p = plates(0.01);
    const SelfContactEnergy energy(p.nodes, p.surfaces, 1e6);
    ASSERT_LT(energy.margin(), gap);
    Eigen::MatrixXd moved = p.nodes;
    moved.bottomRows(9).col(2).setConstant(gap);  // the second plate closer, still beyond margin
    Eigen::VectorXd g;
    EXPECT_EQ(total(energy, flat(moved), &g), 0.0);
    EXPECT_EQ(g.norm(), 0.0);
    EXPECT_EQ(energy.state(flat(moved)).active_pairs, 0);
  }
  // Just beyond the margin too (the penalty starts at d = margin with zero value and slope).
  const Plates p = plates(0.01);
  const SelfContactEnergy energy(p.nodes, p.surfaces, 1e6);
  Eigen::MatrixXd moved = p.nodes;
  moved.bottomRows(9).col(2).setConstant(1.0001 * energy.margin());
  Eigen::VectorXd g;
  EXPECT_EQ(total(energy, flat(moved), &g), 0.0);
  EXPECT_EQ(g.norm(), 0.0);
}

TEST(SelfContact, InterpenetratingFacesArePushedApartWithBalancedForces) {
  const Plates p = plates(0.01);
  const SelfContactEnergy energy(p.nodes, p.surfaces, 1e6);
  Eigen::MatrixXd moved = p.nodes;
  // The second plate 0.3 margins *below* the first (passed through), slightly tilted.
  for (int i = 9; i < 18; ++i) moved(i, 2) = -0.3 * energy.margin() + 1e-5 * moved(i, 0);
  const Eigen::VectorXd y = flat(moved);
  Eigen::VectorXd g;
  const double e = total(energy, y, &g);
  EXPECT_GT(e, 0.0);
  EXPECT_GT(energy.state(y).active_pairs, 0);
  EXPECT_LT(energy.state(y).min_distance, 0.0);
  // Force -g: the first plate is pushed down (-z), the second up (+z), i.e. back apart.
  double first = 0.0, second = 0.0;
  for (int i = 0; i < 9; ++i) first -= g[3 * i + 2];
  for (int i = 9; i < 18; ++i) second -= g[3 * i + 2];
  EXPECT_LT(first, 0.0);
  EXPECT_GT(second, 0.0);
  // Internal forces: zero resultant and zero moment (a consequence of rigid invariance).
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < 18; ++i) {
    force += g.segment<3>(3 * i);
    moment += y.segment<3>(3 * i).cross(g.segment<3>(3 * i));
  }
  EXPECT_LT(force.norm(), 1e-9 * g.norm());
  EXPECT_LT(moment.norm(), 1e-9 * g.norm() * 0.02);
  // Pushing the faces apart lowers the energy: the force is repelling.
  Eigen::MatrixXd apart = moved;
  apart.bottomRows(9).col(2).array() += 0.1 * energy.margin();
  EXPECT_LT(total(energy, flat(apart), nullptr), e);
}

TEST(SelfContact, InvariantUnderRigidMotions) {
  const Plates p = plates(0.01);
  const SelfContactEnergy energy(p.nodes, p.surfaces, 1e6);
  Eigen::MatrixXd moved = p.nodes;
  for (int i = 9; i < 18; ++i) moved(i, 2) = 0.5 * energy.margin();
  const Eigen::VectorXd y = test::perturbed(flat(moved), 1e-4, 7);
  Eigen::VectorXd g;
  const double e = total(energy, y, &g);
  ASSERT_GT(e, 0.0);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::Matrix3d r = test::random_rotation(seed);
    const Eigen::Vector3d t(0.3, -0.1, 0.05 * seed);
    Eigen::VectorXd z(y.size());
    for (int i = 0; i < 18; ++i) z.segment<3>(3 * i) = r * y.segment<3>(3 * i) + t;
    Eigen::VectorXd gz;
    EXPECT_NEAR(total(energy, z, &gz), e, 1e-10 * e);
    for (int i = 0; i < 18; ++i)
      EXPECT_LT((gz.segment<3>(3 * i) - r * g.segment<3>(3 * i)).norm(), 1e-8 * g.norm());
  }
}

TEST(SelfContact, ProjectedHessianIsPositiveSemiDefinite) {
  const Plates p = plates(0.01);
  const SelfContactEnergy energy(p.nodes, p.surfaces, 1e6);
  int indefinite = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Vector12d x = pair_configuration(0.3 * energy.margin(), 0.6, -0.04, seed);
    Matrix12d h, hp;
    energy.element_eval(0, x.data(), nullptr, h.data(), false);
    energy.element_eval(0, x.data(), nullptr, hp.data(), true);
    const double lo = Eigen::SelfAdjointEigenSolver<Matrix12d>(h).eigenvalues().minCoeff();
    const double lo_p = Eigen::SelfAdjointEigenSolver<Matrix12d>(hp).eigenvalues().minCoeff();
    indefinite += lo < -1e-9 * h.norm();
    EXPECT_GT(lo_p, -1e-9 * hp.norm());
    EXPECT_LT((hp - hp.transpose()).norm(), 1e-12 * hp.norm());
  }
  EXPECT_GT(indefinite, 0);  // the exact Hessian (curvature of d) is indefinite: projection matters
}

TEST(SelfContact, PairsTooCloseAtRestAreLeftOutAndOptionsAreValidated) {
  // Plates only 1.5 margins apart at rest (as near a cutout apex): no pairs, zero energy.
  const Plates far = plates(0.01);
  const double margin = SelfContactEnergy(far.nodes, far.surfaces, 1e6).margin();
  const Plates near = plates(1.5 * margin);
  const SelfContactEnergy energy(near.nodes, near.surfaces, 1e6);
  EXPECT_EQ(energy.num_elements(), 0);
  ContactOptions bad;
  bad.margin_scale = 1.5;
  EXPECT_THROW(SelfContactEnergy(far.nodes, far.surfaces, 1e6, bad), InputError);
  bad = {};
  bad.stiffness_scale = 0.0;
  EXPECT_THROW(SelfContactEnergy(far.nodes, far.surfaces, 1e6, bad), InputError);
  std::vector<FacingSurfaces> out_of_range = far.surfaces;
  out_of_range[0].first(0, 0) = 18;
  EXPECT_THROW(SelfContactEnergy(far.nodes, out_of_range, 1e6), InputError);
}

// Two 20 x 10 x 10 mm blocks of CELLS side by side along x, GAP apart, each pinned at its outer
// end; the facing faces x = 0.02 (outward +x) and x = 0.02 + GAP (-x) can touch.
FemBody two_blocks(double gap, const Eigen::Vector3i& cells) {
  const TetMesh block = structured_box_mesh({0.02, 0.01, 0.01}, cells);
  FemBody body;
  const auto n = block.nodes.rows();
  body.mesh.nodes.resize(2 * n, 3);
  body.mesh.nodes.topRows(n) = block.nodes;
  body.mesh.nodes.bottomRows(n) = block.nodes;
  body.mesh.nodes.bottomRows(n).col(0).array() += 0.02 + gap;
  body.mesh.tets.resize(2 * block.tets.rows(), 4);
  body.mesh.tets.topRows(block.tets.rows()) = block.tets;
  body.mesh.tets.bottomRows(block.tets.rows()) = block.tets.array() + static_cast<int>(n);
  const TriMesh boundary = boundary_surface(body.mesh);
  std::vector<Eigen::Vector3i> first, second;
  for (Eigen::Index f = 0; f < boundary.faces.rows(); ++f) {
    bool at_a = true, at_b = true;
    for (int k = 0; k < 3; ++k) {
      const double x = body.mesh.nodes(boundary.faces(f, k), 0);
      at_a = at_a && std::abs(x - 0.02) < 1e-12;
      at_b = at_b && std::abs(x - 0.02 - gap) < 1e-12;
    }
    if (at_a) first.push_back(boundary.faces.row(f).transpose());
    if (at_b) second.push_back(boundary.faces.row(f).transpose());
  }
  FacingSurfaces facing;
  facing.name = "gap";
  facing.first.resize(static_cast<Eigen::Index>(first.size()), 3);
  facing.second.resize(static_cast<Eigen::Index>(second.size()), 3);
  for (std::size_t k = 0; k < first.size(); ++k)
    facing.first.row(static_cast<Eigen::Index>(k)) = first[k].transpose();
  for (std::size_t k = 0; k < second.size(); ++k)
    facing.second.row(static_cast<Eigen::Index>(k)) = second[k].transpose();
  body.contact_surfaces.push_back(facing);
  for (Eigen::Index i = 0; i < body.mesh.nodes.rows(); ++i) {
    const double x = body.mesh.nodes(i, 0);
    if (x < 1e-12 || x > 0.04 + gap - 1e-12) body.pins.push_back(static_cast<int>(i));
  }
  body.fingertips = {0};
  return body;
}

TEST(SelfContact, AssembledModelDerivativesMatchFiniteDifferencesWhileInContact) {
  const FemBody body = two_blocks(0.01, {2, 1, 1});
  ASSERT_EQ(body.contact_surfaces[0].first.rows(), 2);  // one quad face, two triangles
  FemModel model(body, Material{}, 1e6, 0);
  ASSERT_NE(model.self_contact(), nullptr);
  EXPECT_EQ(model.self_contact()->num_elements(), 2 * 4 * 2);
  // The second block moved to 0.4 margins from the first, and everything perturbed.
  const double margin = model.self_contact()->margin();
  Eigen::VectorXd y = model.rest_positions();
  for (int i = 0; i < model.num_nodes(); ++i)
    if (y[3 * i] > 0.025) y[3 * i] -= 0.01 - 0.4 * margin;
  y = test::perturbed(y, 0.05 * margin, 3);
  ASSERT_GT(model.self_contact()->state(y).active_pairs, 0);
  const ScalarFunction f = test::model_energy_function(model);
  DerivativeCheckOptions options;
  options.step = 1e-8;
  const DerivativeCheckResult r = check_derivatives(f, y, options);
  EXPECT_TRUE(r.ok) << r.report();
  // The contact energy is part of the model's: with contact disabled the energy drops by it.
  ContactOptions off;
  off.enabled = false;
  FemModel without(body, Material{}, 1e6, 0, off);
  EXPECT_EQ(without.self_contact(), nullptr);
  EXPECT_GT(model.self_contact()->state(y).energy, 0.0);
  EXPECT_NEAR(model.energy(y) - without.energy(y), model.self_contact()->state(y).energy,
              1e-9 * model.energy(y));
}

TEST(SelfContact, NewtonStopsAStretchedBlockAtTheOtherInsteadOfPassingThrough) {
  // The first block is held entirely; the second hangs from its far end under a strong
  // gravity along -x that would stretch its free face 4-5 mm, across the 3 mm gap.
  FemBody body = two_blocks(0.003, {2, 2, 2});
  for (int i = 0; i < static_cast<int>(body.mesh.nodes.rows()); ++i)
    if (body.mesh.nodes(i, 0) < 0.0201) body.pins.push_back(i);
  std::sort(body.pins.begin(), body.pins.end());
  body.pins.erase(std::unique(body.pins.begin(), body.pins.end()), body.pins.end());
  int centre = -1;  // the free face's centre node
  for (int i = 0; i < static_cast<int>(body.mesh.nodes.rows()); ++i)
    if ((body.mesh.nodes.row(i) - Eigen::RowVector3d(0.023, 0.005, 0.005)).norm() < 1e-12)
      centre = i;
  ASSERT_GE(centre, 0);
  const Eigen::Vector3d gravity(-2.25e4, 0.0, 0.0);
  for (const bool contact : {true, false}) {
    ContactOptions options;
    options.enabled = contact;
    FemModel model(body, Material{}, 1e6, 0, options);
    model.set_base(Eigen::Isometry3d::Identity(), gravity);
    NewtonSolver solver(model);
    const SolveSummary s = solver.solve(model.rest_positions());
    ASSERT_TRUE(s.converged()) << s.report();
    const Eigen::VectorXd& y = solver.positions();
    EXPECT_GT(model.min_volume_ratio(y), 0.0);
    const double face_gap = y[3 * centre] - 0.02;  // the held face stays at x = 0.02
    if (contact) {
      // Stopped in front of the face, in the penalty's range: 0 < d < margin.
      const SelfContactState state = model.self_contact()->state(y);
      EXPECT_GT(state.active_pairs, 0);
      EXPECT_GT(state.min_distance, 0.0);
      EXPECT_LT(state.min_distance, model.self_contact()->margin());
      EXPECT_GT(face_gap, 0.0);
      EXPECT_LT(face_gap, model.self_contact()->margin());
    } else {
      EXPECT_LT(face_gap, -0.5e-3);  // passed through the held block
    }
  }
}

// near_pairs is a conservative candidate list: whatever moves each node by at most delta from
// the reference, every pair active afterwards was near at the reference (margin + 2 delta);
// and far plates have no near pairs.
TEST(SelfContact, NearPairsContainEveryPairActiveAfterMovesBelowTheSlack) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const double gap : {0.0005, 0.0015, 0.003, -0.0004}) {
    const Plates p = plates(0.01);
    const SelfContactEnergy energy(p.nodes, p.surfaces, 1e6);
    const double delta = 0.6e-3;
    Eigen::MatrixXd reference = p.nodes;
    reference.bottomRows(9).col(2).setConstant(gap);
    std::vector<int> near, active;
    energy.near_pairs(flat(reference), energy.margin() + 2.0 * delta, near);
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::MatrixXd moved = reference;
      for (Eigen::Index i = 0; i < moved.rows(); ++i) {
        Eigen::Vector3d step(unit(rng), unit(rng), unit(rng));
        moved.row(i) += (delta * std::abs(unit(rng)) / step.norm()) * step.transpose();
      }
      energy.active_elements(flat(moved), active);
      for (int e : active)
        EXPECT_TRUE(std::binary_search(near.begin(), near.end(), e))
            << "gap " << gap << ": pair " << e << " active after the move, not near before";
    }
  }
  const Plates far = plates(0.01);
  const SelfContactEnergy energy(far.nodes, far.surfaces, 1e6);
  std::vector<int> near;
  energy.near_pairs(flat(far.nodes), energy.margin() + 1e-3, near);  // plates 10 mm apart
  EXPECT_TRUE(near.empty());
}

}  // namespace
}  // namespace softdrone
