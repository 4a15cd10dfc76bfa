// The consistent mass matrix: total mass, first and second moments of the rest mesh integrated
// exactly (linear fields lie in both element spaces), positive definiteness of the 10-node
// matrix (where row-sum lumping fails), and the row sums equal to the gravity load weights.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "dynamics_test_util.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

class MassMatrix : public ::testing::TestWithParam<bool> {};

TEST_P(MassMatrix, IntegratesTheMassAndItsFirstAndSecondMomentsExactly) {
  const test::BeamModel b = test::beam_model({6, 2, 2}, GetParam());
  const Eigen::SparseMatrix<double> m = scalar_mass_matrix(b.scene.bodies[0], 1000.0);
  const Eigen::MatrixXd& x = b.scene.bodies[0].mesh.nodes;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(x.rows());
  const double a = test::kBeamLength, w = test::kBeamWidth, h = test::kBeamHeight;
  const double mass = 1000.0 * a * w * h;
  EXPECT_NEAR(ones.dot(m * ones), mass, 1e-12 * mass);
  EXPECT_NEAR(ones.dot(m * x.col(0)), mass * a / 2.0, 1e-12 * mass * a);
  EXPECT_NEAR(ones.dot(m * x.col(2)), mass * h / 2.0, 1e-12 * mass * h);
  // integral of x^2 dV and of x z dV over the box.
  EXPECT_NEAR(x.col(0).dot(m * x.col(0)), mass * a * a / 3.0, 1e-12 * mass * a * a);
  EXPECT_NEAR(x.col(0).dot(m * x.col(2)), mass * a * h / 4.0, 1e-12 * mass * a * h);
}

TEST_P(MassMatrix, IsPositiveDefiniteWithRowSumsEqualToTheGravityLoadWeights) {
  const test::BeamModel b = test::beam_model({4, 1, 1}, GetParam());
  const Eigen::MatrixXd m = Eigen::MatrixXd(b.mass).selfadjointView<Eigen::Lower>();
  Eigen::LLT<Eigen::MatrixXd> llt(m);
  EXPECT_EQ(llt.info(), Eigen::Success);
  // The node-major layout: the x rows sum to the nodal load weight of gravity.
  const Eigen::VectorXd& weights = b.model->gravity_energy().masses();
  const Eigen::VectorXd sums = m.rowwise().sum();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < weights.size(); ++i)
    worst = std::max(worst, std::abs(sums[3 * i] - weights[i]));
  EXPECT_LT(worst, 1e-12 * weights.cwiseAbs().maxCoeff());
  if (GetParam()) {
    EXPECT_LT(weights.minCoeff(), 0.0);  // lumping 10-node tets would fail
  }
}

INSTANTIATE_TEST_SUITE_P(ElementOrder, MassMatrix, ::testing::Values(false, true),
                         [](const auto& p) { return p.param ? "TenNode" : "Linear"; });

TEST(MassMatrix, RefusesANonPositiveDensity) {
  const test::BeamModel b = test::beam_model({2, 1, 1}, false);
  EXPECT_THROW(consistent_mass_matrix(b.scene.bodies[0], 0.0), InputError);
  EXPECT_THROW(consistent_mass_matrix(b.scene.bodies[0], -1.0), InputError);
}

}  // namespace
}  // namespace softdrone
