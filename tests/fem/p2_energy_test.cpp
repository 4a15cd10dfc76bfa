// The quadratic (10-node) neo-Hookean tet: quadrature rules, derivatives against central
// differences (and a deliberately wrong one), zero energy and force at rest, rigid-motion
// invariance, PSD projection, inversion, the patch tests (homogeneous stretch exactly; a
// quadratic displacement field's small-strain energy exactly), and the consistent load.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "fem_test_util.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/neo_hookean_energy.hpp"
#include "softdrone/fem/neo_hookean_p2_energy.hpp"
#include "softdrone/fem/neo_hookean_point.hpp"
#include "softdrone/fem/sparse_assembler.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/quadratic_tet_mesh.hpp"

namespace softdrone {
namespace {

using Matrix30d = Eigen::Matrix<double, 30, 30>;

// One straight-sided 10-node tet (about 1 cm), VTK order.
QuadraticTetMesh one_p2_tet() {
  TetMesh m;
  m.nodes.resize(4, 3);
  m.nodes << 0.0, 0.0, 0.0, 0.01, 0.001, 0.0, 0.002, 0.012, 0.001, 0.001, 0.002, 0.009;
  m.tets.resize(1, 4);
  m.tets << 0, 1, 2, 3;
  return quadratic_tet_mesh(m);
}

using test::flat;

ScalarFunction element_function(const ElementEnergy& term, int e, bool project = false) {
  return [&term, e, project](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    if (g) g->resize(x.size());
    if (h) h->resize(x.size(), x.size());
    return term.element_eval(e, x.data(), g ? g->data() : nullptr, h ? h->data() : nullptr,
                             project);
  };
}

// A rotated, finitely strained (up to ~20 %) and non-affinely (edge nodes off their midpoints)
// deformed tet; F varies over the element.
Eigen::VectorXd random_configuration(const Eigen::VectorXd& rest, unsigned seed) {
  const Eigen::Matrix3d r = test::random_rotation(seed);
  Eigen::VectorXd x = test::perturbed(rest, 1.0e-3, seed);
  for (int a = 0; a < 10; ++a)
    x.segment<3>(3 * a) = r * x.segment<3>(3 * a) + Eigen::Vector3d(0.1, -0.2, 0.3);
  return x;
}

TEST(TetQuadrature, RulesIntegrateMonomialsUpToTheirDegreeWithPositiveWeights) {
  // Integral over the unit tet of L1^a L2^b L3^c / volume = 6 a! b! c! / (a + b + c + 3)!.
  auto fact = [](int n) { return std::tgamma(n + 1.0); };
  for (const TetQuadrature* rule : {&tet_quadrature_degree2(), &tet_quadrature_degree5()}) {
    double sum = 0.0;
    for (double w : rule->weights) {
      EXPECT_GT(w, 0.0);
      sum += w;
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
    for (int d = 0; d <= rule->degree; ++d)
      for (int a = 0; a <= d; ++a)
        for (int b = 0; a + b <= d; ++b) {
          const int c = d - a - b;
          double q = 0.0;
          for (std::size_t k = 0; k < rule->points.size(); ++k) {
            const Eigen::Vector4d& l = rule->points[k];
            EXPECT_NEAR(l.sum(), 1.0, 1e-15);
            q += rule->weights[k] * std::pow(l[1], a) * std::pow(l[2], b) * std::pow(l[3], c);
          }
          const double exact = 6.0 * fact(a) * fact(b) * fact(c) / fact(d + 3);
          EXPECT_NEAR(q, exact, 1e-14 * exact) << a << b << c;
        }
    // And not one degree more: x^(degree+1) is not exact (the degree is the rule's true one).
    double q = 0.0;
    for (std::size_t k = 0; k < rule->points.size(); ++k)
      q += rule->weights[k] * std::pow(rule->points[k][1], rule->degree + 1);
    const double exact = 6.0 * fact(rule->degree + 1) / fact(rule->degree + 4);
    EXPECT_GT(std::abs(q - exact), 1e-6 * exact);
  }
}

TEST(NeoHookeanPoint, AgreesWithTheLinearElementsPointwiseLaw) {
  const Material m;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::Matrix3d f =
        test::random_rotation(seed) *
        (Eigen::Matrix3d::Identity() + 0.2 * Eigen::Matrix3d::Random()).eval();
    if (f.determinant() <= 0.0) continue;
    const NeoHookeanPoint p = neo_hookean_point(f, m.mu(), m.lambda(), true, true);
    EXPECT_NEAR(p.psi, neo_hookean_density(f, m.mu(), m.lambda()), 1e-9 * std::abs(p.psi));
    EXPECT_LT((p.stress - neo_hookean_stress(f, m.mu(), m.lambda())).norm(),
              1e-9 * p.stress.norm());
  }
}

TEST(NeoHookeanP2, DerivativesMatchFiniteDifferencesAtRandomDeformations) {
  const QuadraticTetMesh mesh = one_p2_tet();
  const Eigen::VectorXd rest = flat(mesh.nodes);
  DerivativeCheckOptions options;
  options.step = 1e-7;  // m, on a 1 cm tet
  for (const TetQuadrature* rule : {&tet_quadrature_degree2(), &tet_quadrature_degree5()}) {
    const NeoHookeanP2Energy energy(mesh.nodes, mesh.tets, Material{}, *rule);
    for (unsigned seed = 1; seed <= 20; ++seed) {
      const Eigen::VectorXd x = random_configuration(rest, seed);
      // Away from inversion (near det F = 0 the central differences' truncation error grows).
      ASSERT_GT(energy.min_volume_ratio(0, x.data()), 0.2) << seed;
      ASSERT_GT(energy.element_eval(0, x.data(), nullptr, nullptr, false), 0.0);
      const DerivativeCheckResult result =
          check_derivatives(element_function(energy, 0), x, options);
      EXPECT_TRUE(result.ok) << "degree " << rule->degree << " seed " << seed << ": "
                             << result.report();
    }
  }
}

TEST(NeoHookeanP2, DeliberatelyWrongDerivativesFailTheChecker) {
  const QuadraticTetMesh mesh = one_p2_tet();
  const NeoHookeanP2Energy right(mesh.nodes, mesh.tets, Material{});
  const NeoHookeanP2Energy other_rule(mesh.nodes, mesh.tets, Material{}, tet_quadrature_degree5());
  const Eigen::VectorXd x = random_configuration(flat(mesh.nodes), 3);
  DerivativeCheckOptions options;
  options.step = 1e-7;
  ASSERT_TRUE(check_derivatives(element_function(right, 0), x, options).ok);
  // A node-order bug: the gradient of edge nodes (1,3) and (2,3) written to each other's slots.
  auto swapped = [&](const Eigen::VectorXd& y, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    const double e = element_function(right, 0)(y, g, h);
    if (g) g->segment<3>(24).swap(g->segment<3>(27));
    return e;
  };
  const DerivativeCheckResult r1 = check_derivatives(swapped, x, options);
  EXPECT_FALSE(r1.ok) << r1.report();
  EXPECT_GT(r1.gradient_error, 1e-5);
  // A quadrature mismatch: the Hessian of the 14-point rule with the 4-point energy.
  auto mismatched = [&](const Eigen::VectorXd& y, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    const double e = element_function(right, 0)(y, g, nullptr);
    if (h) element_function(other_rule, 0)(y, nullptr, h);
    return e;
  };
  const DerivativeCheckResult r2 = check_derivatives(mismatched, x, options);
  EXPECT_FALSE(r2.ok) << r2.report();
  EXPECT_GT(r2.hessian_error, 1e-5);
}

TEST(NeoHookeanP2, InvertedQuadraturePointGivesInfiniteEnergyAndLeavesDerivativesAlone) {
  const QuadraticTetMesh mesh = one_p2_tet();
  const NeoHookeanP2Energy energy(mesh.nodes, mesh.tets, Material{});
  Eigen::VectorXd x = flat(mesh.nodes);
  // Corners stay put (the corner tet is not inverted); the edge node of (0,3) is pushed
  // through the opposite face far enough to fold the element near it.
  x.segment<3>(3 * 7) += Eigen::Vector3d(0.0, 0.0, -0.012);
  EXPECT_LE(energy.min_volume_ratio(0, x.data()), 0.0);
  Eigen::Matrix<double, 30, 1> g = Eigen::Matrix<double, 30, 1>::Constant(7.0);
  EXPECT_TRUE(std::isinf(energy.element_eval(0, x.data(), g.data(), nullptr, false)));
  EXPECT_EQ(g, (Eigen::Matrix<double, 30, 1>::Constant(7.0)));
}

TEST(NeoHookeanP2, ProjectedHessianIsPositiveSemiDefiniteAndExactOneCanBeIndefinite) {
  const QuadraticTetMesh mesh = one_p2_tet();
  const NeoHookeanP2Energy energy(mesh.nodes, mesh.tets, Material{});
  Eigen::VectorXd x = flat(mesh.nodes);
  for (int a = 0; a < 10; ++a) x[3 * a] *= 0.3;  // strong compression along x
  Matrix30d h, hp;
  energy.element_eval(0, x.data(), nullptr, h.data(), false);
  energy.element_eval(0, x.data(), nullptr, hp.data(), true);
  const double min_exact = Eigen::SelfAdjointEigenSolver<Matrix30d>(h).eigenvalues().minCoeff();
  const double min_projected =
      Eigen::SelfAdjointEigenSolver<Matrix30d>(hp).eigenvalues().minCoeff();
  EXPECT_LT(min_exact, -1e-6 * h.norm());
  EXPECT_GT(min_projected, -1e-9 * hp.norm());
  EXPECT_LT((hp - hp.transpose()).norm(), 1e-9 * hp.norm());
  EXPECT_LT((h - h.transpose()).norm(), 1e-9 * h.norm());
}

TEST(NeoHookeanP2, RestStiffnessHasExactlyTheSixRigidModes) {
  // Rank 24 = 30 - 6 with the 4-point rule: no spurious zero-energy (hourglass) modes.
  const QuadraticTetMesh mesh = one_p2_tet();
  const NeoHookeanP2Energy energy(mesh.nodes, mesh.tets, Material{});
  const Eigen::VectorXd x = flat(mesh.nodes);
  Matrix30d h;
  energy.element_eval(0, x.data(), nullptr, h.data(), false);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Matrix30d>(h).eigenvalues();
  const double scale = ev.cwiseAbs().maxCoeff();
  int zero = 0;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    EXPECT_GT(ev[i], -1e-10 * scale);
    if (ev[i] < 1e-10 * scale) ++zero;
  }
  EXPECT_EQ(zero, 6);
  EXPECT_GT(ev[6], 1e-4 * scale);
}

TEST(NeoHookeanP2, ZeroEnergyAndForceAtRestAndInvariantToRigidMotions) {
  const TetMesh linear = structured_box_mesh({0.05, 0.02, 0.01}, {3, 2, 1});
  const QuadraticTetMesh mesh = quadratic_tet_mesh(linear);
  const NeoHookeanP2Energy energy(mesh.nodes, mesh.tets, Material{});
  const SparseAssembler assembler(static_cast<int>(mesh.nodes.rows()), {&energy});
  const double volume = mesh_volume(linear);
  for (unsigned seed : {0u, 7u}) {
    const Eigen::Matrix3d r = seed ? test::random_rotation(seed) : Eigen::Matrix3d::Identity();
    const Eigen::VectorXd y = test::affine(mesh.nodes, r, Eigen::Vector3d(seed * 0.1, 0.5, -0.2));
    Eigen::VectorXd g;
    const double e = assembler.gradient(y, g);
    EXPECT_LT(std::abs(e), 1e-12 * 4e5 * volume);
    EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-10 * 4e5 * 1e-4);
  }
  const Eigen::VectorXd deformed = test::perturbed(test::flat(mesh.nodes), 4e-4, 3);
  test::expect_invariant_to_rigid_motions(assembler, deformed);
}

TEST(NeoHookeanP2, HomogeneousStretchPatchTestMatchesClosedForm) {
  const Eigen::Vector3d size(0.04, 0.02, 0.03);
  const QuadraticTetMesh mesh = quadratic_tet_mesh(structured_box_mesh(size, {4, 2, 3}));
  const NeoHookeanP2Energy energy(mesh.nodes, mesh.tets, Material{});
  const SparseAssembler assembler(static_cast<int>(mesh.nodes.rows()), {&energy});
  Eigen::Matrix3d f;
  f << 1.10, 0.04, 0.00, 0.02, 0.95, 0.03, -0.01, 0.00, 1.05;
  const Eigen::VectorXd y = test::affine(mesh.nodes, f, {0.01, 0.02, 0.03});
  Eigen::VectorXd g;
  const double e = assembler.gradient(y, g);
  const double volume = size.prod();
  const double mu = 4e5, lambda = 4e5, j = f.determinant();  // by hand, (6.5), (6.6)
  const double psi = 0.5 * mu * ((f.transpose() * f).trace() - 3) - mu * std::log(j) +
                     0.5 * lambda * std::log(j) * std::log(j);
  EXPECT_NEAR(e, volume * psi, 1e-10 * volume * psi);
  const Eigen::Matrix3d fit = f.inverse().transpose();
  const Eigen::Matrix3d p = mu * (f - fit) + lambda * std::log(j) * fit;
  Eigen::Vector3d face_force = Eigen::Vector3d::Zero();
  double interior = 0.0;
  int interior_count = 0;
  for (Eigen::Index i = 0; i < mesh.nodes.rows(); ++i) {
    const Eigen::Vector3d x = mesh.nodes.row(i).transpose();
    const bool on_boundary = (x.array() < 1e-12).any() || ((size - x).array() < 1e-12).any();
    if (!on_boundary) interior = std::max(interior, g.segment<3>(3 * i).norm()), ++interior_count;
    if (std::abs(x.x() - size.x()) < 1e-12) face_force += g.segment<3>(3 * i);
  }
  const Eigen::Vector3d traction = p.col(0) * size.y() * size.z();
  EXPECT_GT(interior_count, 6);  // corner and edge nodes inside
  EXPECT_LT(interior, 1e-9 * traction.norm());
  EXPECT_LT((face_force - traction).norm(), 1e-9 * traction.norm());
}

TEST(NeoHookeanP2, QuadraticDisplacementSmallStrainEnergyIsExact) {
  // u = (b y^2 / 2, c y^2 / 2, a x^2 / 2 + d y z): P2 interpolates it exactly, and the 4-point
  // rule integrates its (quadratic) linear-elastic energy density exactly, so u^T K u / 2 with
  // K the Hessian at rest equals the closed form. Linear tets cannot.
  const Eigen::Vector3d size(0.04, 0.02, 0.03);
  const TetMesh linear = structured_box_mesh(size, {2, 2, 2});
  const QuadraticTetMesh mesh = quadratic_tet_mesh(linear);
  const Material material;
  const double a = 0.7, b = -0.4, c = 0.3, d = 0.5;  // 1/m (strains of order 1 %)
  auto field = [&](const Eigen::MatrixXd& nodes) {
    Eigen::VectorXd u(3 * nodes.rows());
    for (Eigen::Index i = 0; i < nodes.rows(); ++i) {
      const double x = nodes(i, 0), y = nodes(i, 1), z = nodes(i, 2);
      u.segment<3>(3 * i) << b * y * y / 2, c * y * y / 2, a * x * x / 2 + d * y * z;
    }
    return u;
  };
  // Strain: e_xy = b y / 2, e_yy = c y, e_xz = a x / 2, e_yz = d z / 2, e_zz = d y.
  // W = mu e:e + lambda / 2 (tr e)^2, integrated over the box by hand.
  const double lx = size.x(), ly = size.y(), lz = size.z(), vol = size.prod();
  const double mean_x2 = lx * lx / 3, mean_y2 = ly * ly / 3, mean_z2 = lz * lz / 3;
  const double mu = material.mu(), lambda = material.lambda();
  const double ee = 2 * (b * b / 4) * mean_y2 + c * c * mean_y2 + 2 * (a * a / 4) * mean_x2 +
                    2 * (d * d / 4) * mean_z2 + d * d * mean_y2;
  const double tr2 = (c + d) * (c + d) * mean_y2;
  const double exact = vol * (mu * ee + 0.5 * lambda * tr2);
  auto small_strain_energy = [&](const ElementEnergy& term, const Eigen::MatrixXd& nodes) {
    const SparseAssembler assembler(static_cast<int>(nodes.rows()), {&term});
    Eigen::SparseMatrix<double> lower;
    assembler.hessian(flat(nodes), false, lower);
    const Eigen::VectorXd u = field(nodes);
    return 0.5 * u.dot(lower.selfadjointView<Eigen::Lower>() * u);
  };
  const NeoHookeanP2Energy p2(mesh.nodes, mesh.tets, material);
  EXPECT_NEAR(small_strain_energy(p2, mesh.nodes), exact, 1e-10 * exact);
  const NeoHookeanEnergy p1(linear, material);
  EXPECT_GT(std::abs(small_strain_energy(p1, linear.nodes) - exact), 1e-4 * exact);  // 1e-3
}

TEST(NeoHookeanP2, ConsistentLoadIsMinusOneTwentiethAtCornersAndOneFifthAtEdges) {
  const QuadraticTetMesh one = one_p2_tet();
  const NeoHookeanP2Energy energy(one.nodes, one.tets, Material{});
  const double rho_v = 1000.0 * energy.rest_volume(0);
  const Eigen::VectorXd w = energy.consistent_load_weights(10, 1000.0);
  for (int a = 0; a < 4; ++a) EXPECT_NEAR(w[a], -rho_v / 20, 1e-14 * rho_v);
  for (int a = 4; a < 10; ++a) EXPECT_NEAR(w[a], rho_v / 5, 1e-14 * rho_v);
  // On a box: the weights sum to the mass and their first moment is the exact one.
  const Eigen::Vector3d size(0.05, 0.02, 0.01);
  const QuadraticTetMesh box = quadratic_tet_mesh(structured_box_mesh(size, {3, 2, 2}));
  const NeoHookeanP2Energy box_energy(box.nodes, box.tets, Material{});
  const Eigen::VectorXd m =
      box_energy.consistent_load_weights(static_cast<int>(box.nodes.rows()), 1000.0);
  const double mass = 1000.0 * size.prod();
  EXPECT_NEAR(m.sum(), mass, 1e-12 * mass);
  const Eigen::Vector3d moment = box.nodes.transpose() * m;
  EXPECT_LT((moment - mass * size / 2).norm(), 1e-12 * mass * size.norm());
}

TEST(NeoHookeanP2, RejectsCurvedOrInvertedRestTets) {
  QuadraticTetMesh mesh = one_p2_tet();
  EXPECT_NO_THROW(NeoHookeanP2Energy(mesh.nodes, mesh.tets, Material{}));
  QuadraticTetMesh curved = mesh;
  curved.nodes(5, 2) += 1e-4;
  EXPECT_THROW(NeoHookeanP2Energy(curved.nodes, curved.tets, Material{}), InputError);
  QuadraticTetMesh inverted = mesh;
  inverted.tets.row(0) << 0, 2, 1, 3, 6, 5, 4, 7, 9, 8;  // corners 1 and 2 swapped
  EXPECT_THROW(NeoHookeanP2Energy(inverted.nodes, inverted.tets, Material{}), InputError);
  EXPECT_THROW(NeoHookeanP2Energy(mesh.nodes, mesh.tets.leftCols(4), Material{}), InputError);
}

}  // namespace
}  // namespace softdrone
