// The linear tets' reduced elastic term (lib/softdrone/rom/reduced_linear_tets.hpp) against the
// element-by-element projection it replaces: at a deformed state of a beam, with a random
// orthonormal basis and random sample weights, the energy, sum w_e Phi_e^T g_e and
// sum w_e Phi_e^T H_e Phi_e of NeoHookeanEnergy agree to round-off; an inverted element gives +inf.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <random>

#include "fem/fem_test_util.hpp"
#include "softdrone/fem/neo_hookean_energy.hpp"
#include "softdrone/rom/reduced_linear_tets.hpp"

namespace softdrone {
namespace {

TEST(ReducedLinearTets, AgreesWithTheElementByElementProjection) {
  const FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 2, 2});
  const TetMesh& mesh = scene.bodies[0].mesh;
  const NeoHookeanEnergy energy(mesh, scene.material);
  const Eigen::Index n3 = 3 * mesh.nodes.rows(), r = 7;
  Eigen::VectorXd rest(n3);
  for (Eigen::Index i = 0; i < mesh.nodes.rows(); ++i) rest.segment<3>(3 * i) = mesh.nodes.row(i);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd random(n3, r);
  for (Eigen::Index k = 0; k < random.size(); ++k) random.data()[k] = u(rng);
  const Eigen::MatrixXd basis = Eigen::HouseholderQR<Eigen::MatrixXd>(random).householderQ() *
                                Eigen::MatrixXd::Identity(n3, r);
  ElementSample sample;
  for (int e = 0; e < energy.num_elements(); e += 3) {
    sample.elements.push_back(e);
    sample.weights.push_back(0.5 + 0.5 * (u(rng) + 1.0));
  }
  const ReducedLinearTets reduced(energy, rest, basis, sample);
  Eigen::VectorXd q(r);
  for (Eigen::Index k = 0; k < r; ++k) q[k] = 2e-4 * u(rng);  // strains of a few percent

  const Eigen::VectorXd y = rest + basis * q;
  double e_ref = 0.0;
  Eigen::VectorXd g_ref = Eigen::VectorXd::Zero(r);
  Eigen::MatrixXd h_ref = Eigen::MatrixXd::Zero(r, r);
  for (std::size_t k = 0; k < sample.elements.size(); ++k) {
    const int e = sample.elements[k];
    const auto nodes = energy.element_nodes(e);
    Eigen::Matrix<double, 12, 1> x, ge;
    Eigen::Matrix<double, 12, 12> he;
    Eigen::MatrixXd phi(12, r);
    for (int a = 0; a < 4; ++a) {
      x.segment<3>(3 * a) = y.segment<3>(3 * nodes[static_cast<std::size_t>(a)]);
      phi.middleRows<3>(3 * a) = basis.middleRows<3>(3 * nodes[static_cast<std::size_t>(a)]);
    }
    e_ref += sample.weights[k] * energy.element_eval(e, x.data(), ge.data(), he.data(), false);
    g_ref += sample.weights[k] * phi.transpose() * ge;
    h_ref += sample.weights[k] * phi.transpose() * he * phi;
  }
  double magnitude = 0.0;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(r);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(r, r);
  const double e_fast = reduced.evaluate(q, &g, &h, magnitude);
  ASSERT_GT(e_ref, 0.0);
  EXPECT_NEAR(e_fast, e_ref, 1e-12 * e_ref);
  EXPECT_GE(magnitude, e_fast);
  EXPECT_LT((g - g_ref).norm(), 1e-10 * g_ref.norm());
  // evaluate() fills the lower triangle.
  const Eigen::MatrixXd lower = h_ref.triangularView<Eigen::Lower>();
  EXPECT_LT((h.triangularView<Eigen::Lower>().toDenseMatrix() - lower).norm(),
            1e-10 * lower.norm());

  // Collapse the sampled tets: +inf.
  EXPECT_EQ(reduced.evaluate(-q.normalized() * 10.0, nullptr, nullptr, magnitude),
            std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace softdrone
