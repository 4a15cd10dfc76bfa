// The hyper-reduction's training side (lib/softdrone/rom/nnls.hpp, ecsw.hpp): NNLS against a
// known non-negative solution and its KKT conditions; ECSW on a tendon-bent beam, whose few
// weighted elements reproduce the reduced elastic forces on the training snapshots within the
// tolerance and generalise to a snapshot it was not trained on.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fem/fem_test_util.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/ecsw.hpp"
#include "softdrone/rom/nnls.hpp"
#include "softdrone/rom/pod_basis.hpp"

namespace softdrone {
namespace {

using test::flat;

TEST(Nnls, RecoversANonNegativeSolutionAndMeetsKkt) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a(30, 12);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = u(rng);
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(12);
  truth << 0.5, 0, 2.0, 0, 0, 1.5, 0, 0.1, 0, 0, 3.0, 0;
  const NnlsResult exact = nnls(a, a * truth, 1e-13);
  ASSERT_TRUE(exact.converged);
  EXPECT_LT((exact.x - truth).norm(), 1e-10);
  // A right-hand side outside the cone: the KKT point (x >= 0; the dual A^T (b - A x) is zero
  // where x > 0 and non-positive where x = 0).
  Eigen::VectorXd b(30);
  for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = u(rng);
  const NnlsResult kkt = nnls(a, b, 0.0);
  ASSERT_TRUE(kkt.converged);
  EXPECT_GE(kkt.x.minCoeff(), 0.0);
  const Eigen::VectorXd w = a.transpose() * (b - a * kkt.x);
  for (Eigen::Index j = 0; j < 12; ++j) {
    if (kkt.x[j] > 0.0)
      EXPECT_NEAR(w[j], 0.0, 1e-10) << j;
    else
      EXPECT_LE(w[j], 1e-10) << j;
  }
  EXPECT_GT(kkt.relative_residual, 0.1);  // b is not reachable
  EXPECT_THROW(nnls(a, Eigen::VectorXd::Zero(3), 1e-6), InputError);
}

// Large enough that the passive set's QR factorisation grows to dozens of columns and is
// refactored after drops: still the KKT point of a right-hand side outside the cone, and the
// exact non-negative solution of one inside it.
TEST(Nnls, AGrownFactorisationReachesTheKktPointOfALargeProblem) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Index m = 400, n = 300;
  Eigen::MatrixXd a(m, n);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = u(rng);
  Eigen::VectorXd b(m);
  for (Eigen::Index i = 0; i < m; ++i) b[i] = u(rng);
  const NnlsResult kkt = nnls(a, b, 0.0);
  ASSERT_TRUE(kkt.converged);
  EXPECT_GE(kkt.x.minCoeff(), 0.0);
  int positive = 0;
  const Eigen::VectorXd w = a.transpose() * (b - a * kkt.x);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (kkt.x[j] > 0.0) {
      ++positive;
      EXPECT_NEAR(w[j], 0.0, 1e-9) << j;
    } else {
      EXPECT_LE(w[j], 1e-9) << j;
    }
  }
  EXPECT_GT(positive, 32);
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(n);
  for (Eigen::Index j = 0; j < n; j += 4) truth[j] = 1.0 + 0.01 * static_cast<double>(j);
  const NnlsResult exact = nnls(a, a * truth, 1e-12);
  ASSERT_TRUE(exact.converged) << exact.iterations << " " << exact.relative_residual;
  EXPECT_LT((a * exact.x - a * truth).norm(), 1e-10 * (a * truth).norm());
  EXPECT_GE(exact.x.minCoeff(), 0.0);
}

TEST(Ecsw, FewWeightedElementsReproduceTheReducedElasticForces) {
  const FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 2, 2}, true, 0);
  EquilibriumSolver solver(scene);
  const Eigen::VectorXd rest = flat(solver.rest_positions());
  std::vector<Eigen::VectorXd> training;
  Eigen::MatrixXd displacements(rest.size(), 6);
  const std::vector<double> lengths{0.0995, 0.099, 0.098, 0.097, 0.096, 0.095};
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    ASSERT_TRUE(solver.solve(Eigen::VectorXd::Constant(1, lengths[k])).converged());
    training.push_back(flat(solver.positions()));
    displacements.col(static_cast<Eigen::Index>(k)) = training.back() - rest;
  }
  const PodBasis basis = pod_basis(displacements, 0.0);
  const ElementEnergy& elastic = solver.model(0).elastic_energy();
  const double tolerance = 1e-3;
  const ElementSample sample = ecsw_sample(elastic, basis.modes, training, tolerance);
  EXPECT_EQ(sample.num_elements, elastic.num_elements());
  EXPECT_LE(sample.training_error, tolerance);
  ASSERT_FALSE(sample.elements.empty());
  EXPECT_LT(static_cast<int>(sample.elements.size()), elastic.num_elements() / 2);
  for (double w : sample.weights) EXPECT_GT(w, 0.0);
  RecordProperty("sampled_elements", static_cast<int>(sample.elements.size()));
  RecordProperty("elements", elastic.num_elements());
  // Recomputed independently over the stacked training snapshots, the weighted forces match the
  // full ones within the tolerance ...
  double error2 = 0.0, norm2 = 0.0;
  for (const Eigen::VectorXd& y : training) {
    const Eigen::VectorXd full = full_reduced_force(elastic, basis.modes, y);
    error2 += (sampled_reduced_force(elastic, sample, basis.modes, y) - full).squaredNorm();
    norm2 += full.squaredNorm();
  }
  EXPECT_LE(std::sqrt(error2 / norm2), 1.001 * tolerance);
  EXPECT_NEAR(std::sqrt(error2 / norm2), sample.training_error, 1e-6);
  // ... and at a length between them, not trained on, within a few percent.
  ASSERT_TRUE(solver.solve(Eigen::VectorXd::Constant(1, 0.0965)).converged());
  const Eigen::VectorXd y = flat(solver.positions());
  const Eigen::VectorXd full = full_reduced_force(elastic, basis.modes, y);
  EXPECT_LT((sampled_reduced_force(elastic, sample, basis.modes, y) - full).norm(),
            0.05 * full.norm());
  // Per snapshot: the root mean square of each snapshot's own relative error is within the
  // tolerance (the stacked error above lets the small-force snapshots be off far more).
  const ElementSample each = ecsw_sample(elastic, basis.modes, training, tolerance, true);
  EXPECT_LE(each.training_error, tolerance);
  double relative2 = 0.0;
  for (const Eigen::VectorXd& t : training) {
    const Eigen::VectorXd f = full_reduced_force(elastic, basis.modes, t);
    relative2 +=
        (sampled_reduced_force(elastic, each, basis.modes, t) - f).squaredNorm() / f.squaredNorm();
  }
  EXPECT_LE(std::sqrt(relative2 / static_cast<double>(training.size())), 1.001 * tolerance);
  EXPECT_GE(each.elements.size(), sample.elements.size());
}

}  // namespace
}  // namespace softdrone
