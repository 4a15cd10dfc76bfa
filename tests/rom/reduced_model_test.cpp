// The reduced-order model's foundation (lib/softdrone/rom): the POD basis against a snapshot
// matrix of known rank and spectrum; the reduced problem's derivatives against finite
// differences; and a reduced Newton solve of a tendon-bent beam between its training snapshots
// against the full solve, with the full model's certificate telling a good basis from a poor one.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "fem/fem_test_util.hpp"
#include "rom/rom_test_util.hpp"
#include "softdrone/fem/dense_cholesky_solver.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/newton_loop.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/pod_basis.hpp"
#include "softdrone/rom/reduced_problem.hpp"

namespace softdrone {
namespace {

using test::flat;

TEST(PodBasis, RankSpectrumAndTolerance) {
  // Snapshots spanned by three orthonormal directions with weights 1, 0.1 and 0.001.
  const Eigen::MatrixXd q = Eigen::MatrixXd::Random(60, 3).householderQr().householderQ() *
                            Eigen::MatrixXd::Identity(60, 3);
  const Eigen::MatrixXd c = Eigen::MatrixXd::Random(3, 8);
  Eigen::MatrixXd s = q * Eigen::Vector3d(1.0, 0.1, 0.001).asDiagonal() * c;
  const PodBasis all = pod_basis(s, 0.0);
  ASSERT_EQ(all.size(), 3);  // the numerical rank
  EXPECT_NEAR(all.captured, 1.0, 1e-14);
  EXPECT_LT((all.modes.transpose() * all.modes - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT((s - all.modes * (all.modes.transpose() * s)).norm(), 1e-12 * s.norm());
  // A looser tolerance keeps fewer modes, and what it leaves out is within it.
  const PodBasis two = pod_basis(s, 1e-4);
  EXPECT_LT(two.size(), 3);
  EXPECT_GE(two.captured, 1.0 - 1e-4);
  EXPECT_EQ(pod_basis(s, 0.0, 1).size(), 1);
  EXPECT_EQ(pod_basis(s, 0.5, 0, 2).size(), 2);
  EXPECT_THROW(pod_basis(Eigen::MatrixXd(0, 0), 0.0), InputError);
  EXPECT_THROW(pod_basis(s, 1.0), InputError);
}

TEST(PodBasis, EnergyNormChoosesTheStiffDirectionFirst) {
  // Two uncorrelated snapshot directions: displacements of 1 along e0 and of 0.01-0.02 along e1,
  // which the inner product weighs 1e6 times more (energies 2 and 500).
  const int n = 12;
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(n, 4);
  s(0, 0) = 1.0;
  s(0, 1) = -1.0;
  s(1, 2) = 0.01;
  s(1, 3) = 0.02;
  std::vector<Eigen::Triplet<double>> k;
  for (int i = 0; i < n; ++i) k.emplace_back(i, i, i == 1 ? 1e6 : 1.0);
  Eigen::SparseMatrix<double> inner(n, n);
  inner.setFromTriplets(k.begin(), k.end());
  // One mode: the Euclidean POD keeps e0, the energy-norm one e1.
  const PodBasis euclid = pod_basis(s, 0.0, 0, 1), energy = pod_basis(s, inner, 0.0, 0, 1);
  EXPECT_GT(std::abs(euclid.modes(0, 0)), 0.99);
  EXPECT_GT(std::abs(energy.modes(1, 0)), 0.99);
  // All modes: the same span as the snapshots, orthonormal, the K-norm spectrum.
  const PodBasis all = pod_basis(s, inner, 0.0);
  ASSERT_EQ(all.size(), 2);
  EXPECT_LT((all.modes.transpose() * all.modes - Eigen::Matrix2d::Identity()).norm(), 1e-12);
  EXPECT_LT((s - all.modes * (all.modes.transpose() * s)).norm(), 1e-12 * s.norm());
  const Eigen::MatrixXd ks = inner * s;
  EXPECT_NEAR(all.singular_values.squaredNorm(), (s.transpose() * ks).trace(), 1e-9);
  // The tolerance against the soft direction's share of the energy (2 of 502).
  const double soft = 2.0 / (s.transpose() * ks).trace();
  EXPECT_EQ(pod_basis(s, inner, 2.0 * soft).size(), 1);
  EXPECT_EQ(pod_basis(s, inner, 0.5 * soft).size(), 2);
  EXPECT_THROW(pod_basis(s, Eigen::SparseMatrix<double>(3, 3), 0.0), InputError);
}

// A 100 x 10 x 10 mm beam clamped at x = 0 with a tendon along its bottom row, under gravity.
FemScene beam() {
  return test::box_scene({0.1, 0.01, 0.01}, {10, 2, 2}, true, 0);
}

// Full equilibria at the tendon rest lengths LENGTHS as displacement snapshots from rest.
Eigen::MatrixXd snapshots(const FemScene& scene, const std::vector<double>& lengths) {
  EquilibriumSolver solver(scene);
  const Eigen::VectorXd rest = flat(solver.rest_positions());
  Eigen::MatrixXd s(rest.size(), static_cast<Eigen::Index>(lengths.size()));
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    const SolveSummary r = solver.solve(Eigen::VectorXd::Constant(1, lengths[k]));
    EXPECT_TRUE(r.converged()) << r.report();
    s.col(static_cast<Eigen::Index>(k)) = flat(solver.positions()) - rest;
  }
  return s;
}

TEST(ReducedProblem, DerivativesMatchFiniteDifferences) {
  const FemScene scene = beam();
  const Eigen::MatrixXd s = snapshots(scene, {0.099, 0.097, 0.095});
  const PodBasis basis = pod_basis(s, 0.0);
  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, 0.096));
  const ReducedProblem problem(model, model.rest_positions(), basis.modes);
  const Eigen::VectorXd q = problem.project(model.rest_positions() + s.col(1)) * 0.9;
  const ScalarFunction f = test::as_scalar_function(problem);
  DerivativeCheckOptions o;
  o.step = 1e-7;
  o.tolerance = 1e-5;
  const DerivativeCheckResult r = check_derivatives(f, q, o);
  EXPECT_TRUE(r.ok) << r.report();
}

TEST(ReducedProblem, NewtonBetweenSnapshotsMatchesTheFullSolveAndIsCertified) {
  const FemScene scene = beam();
  const Eigen::MatrixXd s = snapshots(scene, {0.0995, 0.099, 0.098, 0.097, 0.096, 0.095});
  const double target = 0.0965;
  // The full answer at a length between the snapshots.
  EquilibriumSolver full(scene);
  ASSERT_TRUE(full.solve(Eigen::VectorXd::Constant(1, target)).converged());
  const Eigen::VectorXd y_full = flat(full.positions());

  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, target));
  const Eigen::VectorXd rest = model.rest_positions();
  const double deflection = (y_full - rest).norm();
  auto reduced_answer = [&](int modes, RomCertificate& certificate, SolveSummary& summary) {
    const PodBasis basis = pod_basis(s, 0.0, 0, modes);
    const ReducedProblem problem(model, rest, basis.modes);
    NewtonOptions options;
    options.tolerance = 1e-10;
    NewtonLoop loop(problem, options, [] { return std::make_unique<DenseCholeskySolver>(); });
    summary = loop.solve(Eigen::VectorXd::Zero(basis.size()));
    const Eigen::VectorXd y = problem.reconstruct(loop.positions());
    certificate = certify(model, y);
    return y;
  };
  RomCertificate good, poor;
  SolveSummary good_summary, poor_summary;
  const Eigen::VectorXd y_good = reduced_answer(6, good, good_summary);
  const Eigen::VectorXd y_poor = reduced_answer(1, poor, poor_summary);
  ASSERT_TRUE(good_summary.converged()) << good_summary.report();
  ASSERT_TRUE(poor_summary.converged()) << poor_summary.report();
  EXPECT_EQ(good_summary.factorizations > 0, true);
  // Six modes reproduce the full answer closely; one mode does not, and its certificate
  // (the full residual at the reconstruction) says so.
  const double good_error = (y_good - y_full).norm() / deflection;
  const double poor_error = (y_poor - y_full).norm() / deflection;
  EXPECT_LT(good_error, 2e-3);
  EXPECT_GT(poor_error, 5.0 * good_error);
  EXPECT_TRUE(good.admissible());
  EXPECT_LT(good.residual, 0.5 * poor.residual);
  EXPECT_GT(good.residual, 1e-9);  // a reduced answer is not an exact full equilibrium
}

}  // namespace
}  // namespace softdrone
