// Every energy term against central finite differences with the shared derivative checker, at
// seeded random non-trivial configurations; and a deliberately wrong derivative must fail it.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "fem_test_util.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/gravity_energy.hpp"
#include "softdrone/fem/neo_hookean_energy.hpp"
#include "softdrone/fem/pin_energy.hpp"
#include "softdrone/fem/tendon_anchor_energy.hpp"
#include "softdrone/fem/tendon_energy.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"

namespace softdrone {
namespace {

ScalarFunction element_function(const ElementEnergy& term, int e, bool project = false) {
  return [&term, e, project](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    if (g) g->resize(x.size());
    if (h) h->resize(x.size(), x.size());
    return term.element_eval(e, x.data(), g ? g->data() : nullptr, h ? h->data() : nullptr,
                             project);
  };
}

TetMesh one_tet() {
  TetMesh m;
  m.nodes.resize(4, 3);
  m.nodes << 0.0, 0.0, 0.0, 0.01, 0.001, 0.0, 0.002, 0.012, 0.001, 0.001, 0.002, 0.009;
  m.tets.resize(1, 4);
  m.tets << 0, 1, 2, 3;
  return m;
}

using test::flat;

TEST(DerivativeChecker, AcceptsExactDerivativesOfAQuadraticAndRejectsAWrongOne) {
  const Eigen::Matrix3d a = (Eigen::Matrix3d() << 3, 1, 0, 1, 2, 0.5, 0, 0.5, 4).finished();
  auto exact = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    if (g) *g = a * x + Eigen::Vector3d(std::cos(x[0]), 0, 0);
    if (h) *h = a, (*h)(0, 0) -= std::sin(x[0]);
    return 0.5 * x.dot(a * x) + std::sin(x[0]);
  };
  const Eigen::Vector3d x0(0.3, -0.7, 1.1);
  EXPECT_TRUE(check_derivatives(exact, x0).ok) << check_derivatives(exact, x0).report();
  // Wrong by a 1e-3 relative amount in one gradient entry: must fail.
  auto wrong_gradient = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    const double e = exact(x, g, h);
    if (g) (*g)[1] *= 1.001;
    return e;
  };
  const DerivativeCheckResult r = check_derivatives(wrong_gradient, x0);
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.gradient_error, 1e-5);
  // Wrong Hessian (a missing term) with a right gradient: must fail too.
  auto wrong_hessian = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    const double e = exact(x, g, h);
    if (h) (*h)(0, 0) += std::sin(x[0]);
    return e;
  };
  EXPECT_FALSE(check_derivatives(wrong_hessian, x0).ok);
}

TEST(NeoHookean, DerivativesMatchFiniteDifferencesAtRandomDeformations) {
  const TetMesh mesh = one_tet();
  const NeoHookeanEnergy energy(mesh, Material{});
  const Eigen::VectorXd rest = flat(mesh.nodes);
  DerivativeCheckOptions options;
  options.step = 1e-7;  // m, on a 1 cm tet
  for (unsigned seed = 1; seed <= 20; ++seed) {
    // A rotation, a finite stretch/shear (up to 30 %), and a translation: non-trivial F.
    const Eigen::Matrix3d r = test::random_rotation(seed);
    Eigen::VectorXd x = test::perturbed(rest, 3e-3, seed);
    for (int a = 0; a < 4; ++a)
      x.segment<3>(3 * a) = r * x.segment<3>(3 * a) + Eigen::Vector3d(0.1, -0.2, 0.3);
    ASSERT_GT(energy.deformation_gradient(0, x.data()).determinant(), 0.0);
    const DerivativeCheckResult result = check_derivatives(element_function(energy, 0), x, options);
    EXPECT_TRUE(result.ok) << "seed " << seed << ": " << result.report();
  }
}

TEST(NeoHookean, InvertedElementHasInfiniteEnergy) {
  const TetMesh mesh = one_tet();
  const NeoHookeanEnergy energy(mesh, Material{});
  Eigen::VectorXd x = flat(mesh.nodes);
  x[11] = -x[11];  // reflect node 3 through the z = 0 plane
  EXPECT_TRUE(std::isinf(energy.element_eval(0, x.data(), nullptr, nullptr, false)));
}

TEST(NeoHookean, ProjectedHessianIsPositiveSemiDefiniteAndExactOneCanBeIndefinite) {
  const TetMesh mesh = one_tet();
  const NeoHookeanEnergy energy(mesh, Material{});
  Eigen::VectorXd x = flat(mesh.nodes);
  // Strong compression along x makes the exact Hessian indefinite.
  for (int a = 0; a < 4; ++a) x[3 * a] *= 0.3;
  Eigen::Matrix<double, 12, 12> h, hp;
  energy.element_eval(0, x.data(), nullptr, h.data(), false);
  energy.element_eval(0, x.data(), nullptr, hp.data(), true);
  const double min_exact =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>>(h).eigenvalues().minCoeff();
  const double min_projected =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>>(hp).eigenvalues().minCoeff();
  EXPECT_LT(min_exact, 0.0);
  EXPECT_GT(min_projected, -1e-9 * hp.norm());
  EXPECT_NEAR((hp - hp.transpose()).norm(), 0.0, 1e-9 * hp.norm());
}

TEST(NeoHookean, LameParametersOfDragonSkin30) {
  const Material m;  // E = 1 MPa, nu = 0.25 (thesis Sec. 4.1.2)
  EXPECT_DOUBLE_EQ(m.mu(), 4.0e5);
  EXPECT_DOUBLE_EQ(m.lambda(), 4.0e5);
  std::string error;
  EXPECT_FALSE((Material{0.0, 0.25, 1000.0}.is_valid(&error)));
  EXPECT_FALSE((Material{1e6, 0.5, 1000.0}.is_valid(&error)));
  EXPECT_FALSE((Material{1e6, -1.0, 1000.0}.is_valid(&error)));
  EXPECT_TRUE((Material{1e6, -0.5, 1000.0}.is_valid(&error)));
}

TEST(Tendon, LawIsC2AtTheBlendEndsAndMatchesTheThesisBranches) {
  const double k = 7.0, eps = 0.01;
  for (double g0 : {-eps, eps}) {
    const TendonLaw below = tendon_law(g0 - 1e-12, k, eps), above = tendon_law(g0 + 1e-12, k, eps);
    EXPECT_NEAR(below.energy, above.energy, 1e-10);
    EXPECT_NEAR(below.tension, above.tension, 1e-9);
    EXPECT_NEAR(below.tension_derivative, above.tension_derivative, 1e-8);
  }
  EXPECT_DOUBLE_EQ(tendon_law(0.05, k, 0.0).energy, k * 0.05 * 0.05);  // eps = 0: k max(g,0)^2
  EXPECT_DOUBLE_EQ(tendon_law(-0.05, k, 0.0).energy, 0.0);
  EXPECT_DOUBLE_EQ(tendon_law(0.05, k, eps).energy, k * 0.05 * 0.05 + k * eps * eps / 3.0);
}

TEST(Tendon, DerivativesMatchFiniteDifferencesTautBlendedAndWithoutSmoothing) {
  // A 5-via-point tendon along a bent path, 0.1 m long.
  Eigen::MatrixXd nodes(5, 3);
  nodes << 0.1, 0, 0, 0.075, 0.003, 0.002, 0.05, 0.001, 0.004, 0.025, -0.002, 0.001, 0, 0, 0;
  for (double smoothing : {0.0, 0.004}) {
    Tendon t;
    t.nodes = {0, 1, 2, 3, 4};
    t.stiffness = 1e3;
    t.smoothing = smoothing;
    TendonEnergy energy({t});
    const Eigen::VectorXd x0 = flat(nodes);
    const double length = energy.routed_length(0, x0.data());
    // gamma = +5 mm (taut), +1 mm (inside the blend when smoothing = 4 mm), -1 mm (blend / slack).
    for (double gamma : {0.005, 0.001, -0.001}) {
      energy.set_rest_lengths(Eigen::VectorXd::Constant(1, length - gamma));
      for (unsigned seed = 1; seed <= 5; ++seed) {
        const Eigen::VectorXd x = test::perturbed(x0, 2e-4, seed);
        DerivativeCheckOptions options;
        options.step = 1e-7;
        const DerivativeCheckResult r = check_derivatives(element_function(energy, 0), x, options);
        EXPECT_TRUE(r.ok) << "eps " << smoothing << " gamma " << gamma << " seed " << seed << ": "
                          << r.report();
      }
    }
  }
}

TEST(PinAndGravity, DerivativesMatchFiniteDifferences) {
  PinEnergy pins({0}, 2.5e4);
  pins.set_targets((Eigen::MatrixXd(1, 3) << 0.01, -0.02, 0.03).finished());
  GravityEnergy gravity(Eigen::VectorXd::Constant(1, 0.02));
  gravity.set_gravity(Eigen::Vector3d(0.3, -1.0, -9.81), Eigen::MatrixXd::Zero(1, 3));
  const Eigen::VectorXd x = test::perturbed(Eigen::Vector3d(0.01, 0.0, 0.02), 0.01, 3);
  DerivativeCheckOptions options;
  options.step = 1e-6;
  EXPECT_TRUE(check_derivatives(element_function(pins, 0), x, options).ok);
  EXPECT_TRUE(check_derivatives(element_function(gravity, 0), x, options).ok);
  // The pin force is -kappa (y - x) (6.18 as the quadratic spring).
  Eigen::Vector3d g;
  pins.element_eval(0, x.data(), g.data(), nullptr, false);
  EXPECT_TRUE(g.isApprox(2.5e4 * (x - Eigen::Vector3d(0.01, -0.02, 0.03))));
}

// A tendon anchor on a structured box: centred weights, finite-difference derivatives at a
// random deformation, zero energy at rest and under rigid motions, a PSD Hessian.
TEST(TendonAnchor, IsCentredOnItsAttachmentAndItsDerivativesMatchFiniteDifferences) {
  const TetMesh box = structured_box_mesh({0.02, 0.02, 0.02}, {2, 2, 2});
  const int attachment = 1 + 3 * (1 + 3 * 1);  // the centre node
  const TendonAnchor a = anchor_around(box.nodes, box.tets, attachment, 0.0105);
  ASSERT_EQ(a.nodes.size(), 6u);  // the six face centres 10 mm away
  double total = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    total += a.weights[i];
    centre += a.weights[i] * box.nodes.row(a.nodes[i]).transpose();
  }
  EXPECT_NEAR(total, 1.0, 1e-14);
  EXPECT_LT((centre - box.nodes.row(attachment).transpose()).norm(), 1e-15);
  // Closer than any node: the nodes of its own tets instead, at most a cell diagonal away.
  const TendonAnchor ring = anchor_around(box.nodes, box.tets, attachment, 0.005);
  EXPECT_GT(ring.nodes.size(), a.nodes.size());
  for (const int n : ring.nodes)
    EXPECT_LE((box.nodes.row(n) - box.nodes.row(attachment)).norm(), std::sqrt(3.0) * 0.01 + 1e-12);

  const TendonAnchorEnergy energy({a}, 3.0e4);
  const auto nodes = energy.element_nodes(0);
  Eigen::VectorXd rest(3 * static_cast<Eigen::Index>(nodes.size()));
  for (std::size_t k = 0; k < nodes.size(); ++k)
    rest.segment<3>(3 * static_cast<Eigen::Index>(k)) = box.nodes.row(nodes[k]).transpose();
  EXPECT_NEAR(energy.element_eval(0, rest.data(), nullptr, nullptr, false), 0.0, 1e-20);
  const Eigen::Matrix3d r = test::random_rotation(4);
  Eigen::VectorXd moved(rest.size());
  for (Eigen::Index k = 0; k < rest.size() / 3; ++k)
    moved.segment<3>(3 * k) = r * rest.segment<3>(3 * k) + Eigen::Vector3d(0.3, -0.1, 0.2);
  EXPECT_NEAR(energy.element_eval(0, moved.data(), nullptr, nullptr, false), 0.0, 1e-15);
  const Eigen::VectorXd x = test::perturbed(rest, 2e-3, 9);
  DerivativeCheckOptions options;
  options.step = 1e-7;
  const DerivativeCheckResult result = check_derivatives(element_function(energy, 0), x, options);
  EXPECT_TRUE(result.ok) << result.report();
  Eigen::MatrixXd h(x.size(), x.size());
  energy.element_eval(0, x.data(), nullptr, h.data(), false);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(h).eigenvalues().minCoeff(), -1e-9);
}

TEST(FemModel, AssembledDerivativesMatchFiniteDifferences) {
  // The whole model (mesh + taut tendon + pins + gravity) on a small beam: checks assembly.
  FemScene scene = test::box_scene({0.04, 0.01, 0.01}, {4, 1, 1}, true);
  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  model.set_base(Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.2, 0.3)), {0.0, 0.0, -9.81});
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, 0.039));
  const Eigen::VectorXd y = test::perturbed(model.rest_positions(), 5e-4, 11);
  const ScalarFunction f = test::model_energy_function(model);
  DerivativeCheckOptions options;
  options.step = 1e-7;
  const DerivativeCheckResult r = check_derivatives(f, y, options);
  EXPECT_TRUE(r.ok) << r.report();
  // The same with the tendon's attachment anchored to the nodes within 15 mm.
  scene.bodies[0].tendons[0].anchor_radius = 0.015;
  FemModel anchored(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  ASSERT_NE(anchored.anchor_energy(), nullptr);
  anchored.set_base(Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.2, 0.3)), {0.0, 0.0, -9.81});
  anchored.set_rest_lengths(Eigen::VectorXd::Constant(1, 0.039));
  const DerivativeCheckResult ra =
      check_derivatives(test::model_energy_function(anchored), y, options);
  EXPECT_TRUE(ra.ok) << ra.report();
}

TEST(FemModel, MixedDerivativeMatchesFiniteDifferencesOfTheGradient) {
  FemScene scene = test::box_scene({0.04, 0.01, 0.01}, {4, 1, 1}, true);
  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  const Eigen::VectorXd y = test::perturbed(model.rest_positions(), 5e-4, 5);
  const double l = 0.039, h = 1e-7;
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, l));
  const Eigen::MatrixXd b = model.rest_length_mixed_derivative(y);
  Eigen::VectorXd gp, gm;
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, l + h));
  model.gradient(y, gp);
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, l - h));
  model.gradient(y, gm);
  const Eigen::VectorXd fd = (gp - gm) / (2 * h);
  EXPECT_LT((b.col(0) - fd).norm(), 1e-6 * fd.norm());
  EXPECT_GT(fd.norm(), 0.0);
}

}  // namespace
}  // namespace softdrone
