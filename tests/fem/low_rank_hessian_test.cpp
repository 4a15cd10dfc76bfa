// The Hessian split H = K + U D U^T without the tendons' dense rank-one terms (6.15) (FemModel,
// LowRankHessian) and the Newton solver's Woodbury solves with the factor of K: the split
// reproduces the full Hessian entrywise (taut, blended and slack tendons, eps = 0 and eps > 0,
// projected or not), K has no coupling of non-consecutive via points, solves with the factor
// equal direct solves of the full H, and Newton with and without the split finds the same
// equilibrium and the same dY/dl (box, 10-node tets, a Design 2 finger with self-contact).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "fem_test_util.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/newton_solver.hpp"
#include "softdrone/fem/quadratic_body.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

// A 0.1 m box beam with three tendons along its length: bottom row (group 0), top row (group
// 1), and the middle row (group 2).
FemScene three_tendon_scene(double smoothing) {
  FemScene scene = test::box_scene({0.1, 0.01, 0.012}, {10, 1, 2}, true, 0);
  for (int row = 1; row <= 2; ++row) {
    Tendon t = test::box_scene({0.1, 0.01, 0.012}, {10, 1, 2}, true, row).bodies[0].tendons[0];
    t.group = row == 2 ? 1 : 2;
    scene.bodies[0].tendons.push_back(t);
  }
  for (Tendon& t : scene.bodies[0].tendons) t.smoothing = smoothing;
  scene.num_groups = 3;
  scene.rest_lengths = Eigen::Vector3d(0.098, 0.099, 0.1);
  scene.solver.tolerance = 1e-11;  // above the round-off floor (~1e-12 here)
  return scene;
}

FemModel make_model(const FemScene& scene, int body = 0) {
  return FemModel(scene.bodies[static_cast<std::size_t>(body)], scene.material, scene.pin_stiffness,
                  scene.num_groups, scene.self_contact);
}

// Whether the lower-triangle pattern P holds (r, c).
bool has_entry(const Eigen::SparseMatrix<double>& p, int r, int c) {
  const int row = std::max(r, c), col = std::min(r, c);
  const int* first = p.innerIndexPtr() + p.outerIndexPtr()[col];
  const int* last = p.innerIndexPtr() + p.outerIndexPtr()[col + 1];
  return std::binary_search(first, last, row);
}

// max |(K + U D U^T) - H| over H's pattern, relative to max |H|; 1 if K has an entry outside it.
double split_error(const LowRankHessian& split, const Eigen::SparseMatrix<double>& h) {
  for (int c = 0; c < split.k.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(split.k, c); it; ++it)
      if (!has_entry(h, static_cast<int>(it.row()), c)) return 1.0;
  double error = 0.0, scale = 0.0;
  for (int c = 0; c < h.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(h, c); it; ++it) {
      const auto r = static_cast<int>(it.row());
      double sum = split.k.coeff(r, c);
      for (Eigen::Index j = 0; j < split.d.size(); ++j)
        sum += split.d[j] * split.u(r, j) * split.u(c, j);
      error = std::max(error, std::abs(sum - it.value()));
      scale = std::max(scale, std::abs(it.value()));
    }
  return error / scale;
}

TEST(LowRankHessian, SplitReproducesTheFullHessianForTautBlendedAndSlackTendons) {
  for (const double eps : {0.0, 5e-4}) {
    FemModel model = make_model(three_tendon_scene(eps));
    const Eigen::VectorXd rest = model.rest_positions();
    int taut = 0, slack = 0, blend = 0;
    for (unsigned seed = 1; seed <= 8; ++seed) {
      // A stretch of 0-1.2 % along the beam plus noise (which changes the routed lengths by
      // ~0.4 mm); against rest lengths 2 mm shorter, equal or 2 mm longer each tendon is taut,
      // in the blend of (6.12) (or just taut / slack for eps = 0) or slack.
      const double stretch = 0.004 * (seed % 4);
      Eigen::VectorXd y = rest;
      for (int i = 0; i < model.num_nodes(); ++i) y[3 * i] *= 1.0 + stretch;
      y = test::perturbed(y, 2e-4, seed);
      Eigen::VectorXd lengths(3);
      for (int g = 0; g < 3; ++g)
        lengths[g] = 0.1 * (1.0 + stretch) + 2e-3 * ((static_cast<int>(seed) + g) % 3 - 1.0);
      model.set_rest_lengths(lengths);
      const Eigen::VectorXd tension = model.tendon_tensions(y);
      const auto expected = static_cast<Eigen::Index>((tension.array() > 0.0).count());
      for (const bool project : {false, true}) {
        Eigen::SparseMatrix<double> h;
        Eigen::VectorXd g_full, g_split, g;
        const double e_full = model.hessian(y, project, h, &g_full);
        LowRankHessian split;
        const double e_split = model.hessian(y, project, split, &g_split);
        EXPECT_LT(split_error(split, h), 1e-13) << "eps " << eps << " seed " << seed;
        // sigma' > 0 exactly where sigma > 0 (6.12): one column per such tendon.
        ASSERT_EQ(split.u.cols(), expected);
        ASSERT_EQ(split.d.size(), expected);
        if (expected > 0) {
          EXPECT_GT(split.d.minCoeff(), 0.0);
        }
        // Energy and gradient are the same arithmetic as energy() and gradient().
        model.gradient(y, g);
        EXPECT_EQ(e_split, e_full);
        EXPECT_EQ(e_split, model.energy(y));
        EXPECT_EQ((g_split - g).cwiseAbs().maxCoeff(), 0.0);
        EXPECT_EQ((g_full - g).cwiseAbs().maxCoeff(), 0.0);
      }
      taut += static_cast<int>(expected);
      for (int t = 0; t < 3; ++t) {
        slack += tension[t] == 0.0;
        blend += tension[t] > 0.0 && tension[t] < 2.0 * 1e3 * eps;  // sigma(eps) = 2 kappa eps
      }
    }
    EXPECT_GT(taut, 0);
    EXPECT_GT(slack, 0) << "eps " << eps;
    if (eps > 0.0) {
      EXPECT_GT(blend, 0);
    }
  }
}

TEST(LowRankHessian, KCouplesOnlyConsecutiveViaPoints) {
  FemModel model = make_model(three_tendon_scene(0.0));
  const Eigen::SparseMatrix<double>& full = model.hessian_pattern();
  const Eigen::SparseMatrix<double>& low = model.low_rank_pattern();
  EXPECT_LT(low.nonZeros(), full.nonZeros());
  const std::vector<int>& via = model.body().tendons[0].nodes;  // along x, 10 mm apart
  ASSERT_GE(via.size(), 4u);
  EXPECT_TRUE(has_entry(full, 3 * via[0], 3 * via[3] + 1));
  EXPECT_FALSE(has_entry(low, 3 * via[0], 3 * via[3] + 1));
  EXPECT_TRUE(has_entry(low, 3 * via[0], 3 * via[1] + 1));
  // Without tendons both patterns are the elastic mesh's.
  FemScene plain = three_tendon_scene(0.0);
  plain.bodies[0].tendons.clear();
  FemModel without = make_model(plain);
  EXPECT_EQ(without.low_rank_pattern().nonZeros(), without.hessian_pattern().nonZeros());
}

// Rest lengths of three_tendon_scene under gravity: the bottom and top tendons taut, the
// middle one slack.
const Eigen::Vector3d kTwoTautOneSlack(0.096, 0.0985, 0.101);

TEST(LowRankHessian, WoodburySolvesEqualDirectSolvesOfTheFullHessian) {
  for (const bool reuse : {false, true}) {
    FemScene scene = three_tendon_scene(0.0);
    scene.solver.reuse_factorization = reuse;
    FemModel model = make_model(scene);
    model.set_rest_lengths(kTwoTautOneSlack);
    NewtonSolver solver(model, scene.solver);
    ASSERT_TRUE(solver.factorizes_low_rank());
    const SolveSummary s = solver.solve(model.rest_positions());
    ASSERT_TRUE(s.converged()) << s.report();
    const Eigen::VectorXd tension = model.tendon_tensions(solver.positions());
    ASSERT_EQ((tension.array() > 0.0).count(), 2) << tension.transpose();
    Eigen::SparseMatrix<double> h;
    model.hessian(solver.positions(), false, h);
    const Eigen::MatrixXd dense = Eigen::MatrixXd(h).selfadjointView<Eigen::Lower>();
    Eigen::MatrixXd rhs(model.num_dofs(), 3);
    for (int c = 0; c < 3; ++c)
      rhs.col(c) = test::perturbed(Eigen::VectorXd::Zero(model.num_dofs()), 1.0, 10u + c);
    const Eigen::LLT<Eigen::MatrixXd> direct(dense);
    ASSERT_EQ(direct.info(), Eigen::Success);
    const Eigen::MatrixXd reference = direct.solve(rhs);
    const Eigen::MatrixXd x = solver.solve_at_solution(rhs);
    // The factor path is as exact as the direct solve (its residual within 10 times that);
    // CG with the lagged factor stops at a relative residual of 1e-12.
    const double direct_residual = (dense * reference - rhs).norm();
    const double residual = (dense * x - rhs).norm();
    if (reuse) {
      EXPECT_LT(residual, 1e-11 * rhs.norm());
    } else {
      EXPECT_LT(residual, 10.0 * direct_residual);
    }
    EXPECT_LT((x - reference).norm(), (reuse ? 1e-8 : 1e-11) * reference.norm())
        << "reuse " << reuse;
  }
}

struct Solved {
  SolveSummary summary;
  Eigen::VectorXd y, displacement;
  Eigen::MatrixXd jacobian;
  bool low_rank = false;
  double flops = 0.0, nonzeros = 0.0;
};

// One body of SCENE at its rest lengths from rest, with or without the split; dY/dl there.
Solved solve_body(const FemBody& body, const FemScene& scene, bool low_rank) {
  FemModel model(body, scene.material, scene.pin_stiffness, scene.num_groups, scene.self_contact);
  model.set_rest_lengths(scene.rest_lengths);
  NewtonOptions options = scene.solver;
  options.low_rank_tendons = low_rank;
  NewtonSolver solver(model, options);
  Solved out;
  out.summary = solver.solve(model.rest_positions());
  out.y = solver.positions();
  out.displacement = out.y - model.rest_positions();
  if (out.summary.converged()) out.jacobian = solver.actuator_jacobian();
  out.low_rank = solver.factorizes_low_rank();
  out.flops = solver.factor_flops();
  out.nonzeros = solver.factor_nonzeros();
  return out;
}

// Newton with the split (the default) and on the full pattern reach the same equilibrium (to
// Y_TOLERANCE of the largest displacement) and the same dY/dl (1e-8 relative).
void expect_same_solution(const FemBody& body, const FemScene& scene, double y_tolerance) {
  const Solved low = solve_body(body, scene, true), full = solve_body(body, scene, false);
  ASSERT_TRUE(low.summary.converged()) << low.summary.report();
  ASSERT_TRUE(full.summary.converged()) << full.summary.report();
  EXPECT_TRUE(low.low_rank);
  EXPECT_FALSE(full.low_rank);
  EXPECT_LT(low.flops, full.flops);
  EXPECT_LT(low.nonzeros, full.nonzeros);
  const double scale = full.displacement.cwiseAbs().maxCoeff();
  EXPECT_GT(scale, 0.0);
  EXPECT_LT((low.y - full.y).cwiseAbs().maxCoeff(), y_tolerance * scale);
  ASSERT_EQ(low.jacobian.cols(), scene.num_groups);
  EXPECT_GT(full.jacobian.norm(), 0.0);
  EXPECT_LT((low.jacobian - full.jacobian).norm(), 1e-8 * full.jacobian.norm());
}

TEST(LowRankHessian, NewtonWithAndWithoutTheSplitAgreeOnABox) {
  FemScene scene = three_tendon_scene(0.0);
  scene.rest_lengths = kTwoTautOneSlack;
  expect_same_solution(scene.bodies[0], scene, 1e-9);
  // The blended law (eps > 0) with the lagged-factor CG off: every step factorises K.
  FemScene blended = three_tendon_scene(1e-3);
  blended.rest_lengths = kTwoTautOneSlack;
  blended.solver.reuse_factorization = false;
  expect_same_solution(blended.bodies[0], blended, 1e-9);
}

TEST(LowRankHessian, NewtonWithAndWithoutTheSplitAgreeWithTenNodeTets) {
  FemScene scene = three_tendon_scene(0.0);
  scene.rest_lengths = kTwoTautOneSlack;
  expect_same_solution(quadratic_body(scene.bodies[0]), scene, 1e-9);
}

TEST(LowRankHessian, NewtonWithAndWithoutTheSplitAgreeOnADesign2FingerWithSelfContact) {
  // Finger 0 of geometry/design2_scene.json, linear tets at 4 mm (the cheap resolution).
  const test::TempDir tmp("softdrone_low_rank");
  const std::filesystem::path path = tmp / "design2.json";
  {
    std::ofstream out(path);
    out << R"({"mesh": {"design": ")"
        << (std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry/design2.json").string()
        << R"(", "edge_length_m": 0.004, "fingers": [0]}, "element_order": 1,
      "material": {"youngs_modulus": 1.0e6, "poisson_ratio": 0.25, "density": 1000},
      "pins": "mount", "pin_stiffness": 1.0e6,
      "tendons": {"routing": "design", "stiffness": 1.0e4, "smoothing": 0.0,
                  "rest_lengths": [0.190, 0.190, 0.208, 0.208]}})";
  }
  const FemScene scene = load_fem_scene(path);
  ASSERT_TRUE(scene.self_contact.enabled);
  ASSERT_FALSE(scene.bodies[0].contact_surfaces.empty());
  expect_same_solution(scene.bodies[0], scene, 1e-7);
}

TEST(LowRankHessian, SwitchingTheOptionChangesThePatternAtTheNextSolve) {
  FemScene scene = three_tendon_scene(0.0);
  FemModel model = make_model(scene);
  model.set_rest_lengths(kTwoTautOneSlack);
  NewtonSolver solver(model, scene.solver);
  ASSERT_TRUE(solver.factorizes_low_rank());
  const double low_flops = solver.factor_flops();
  ASSERT_TRUE(solver.solve(model.rest_positions()).converged());
  const Eigen::VectorXd y_low = solver.positions();
  const Eigen::MatrixXd j_low = solver.actuator_jacobian();
  NewtonOptions options = solver.options();
  options.low_rank_tendons = false;
  solver.set_options(options);
  ASSERT_TRUE(solver.solve(model.rest_positions()).converged());
  EXPECT_FALSE(solver.factorizes_low_rank());
  EXPECT_GT(solver.factor_flops(), low_flops);
  EXPECT_LT((solver.positions() - y_low).cwiseAbs().maxCoeff(),
            1e-9 * (y_low - model.rest_positions()).cwiseAbs().maxCoeff());
  EXPECT_LT((solver.actuator_jacobian() - j_low).norm(), 1e-8 * j_low.norm());
  options.low_rank_tendons = true;
  solver.set_options(options);
  ASSERT_TRUE(solver.solve(model.rest_positions()).converged());
  EXPECT_TRUE(solver.factorizes_low_rank());
}

}  // namespace
}  // namespace softdrone
