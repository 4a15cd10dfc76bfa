// The node-triangle invariants (lib/softdrone/fem/node_triangle_invariants.hpp): their values
// against the geometry they stand for (Lagrange's identity, the projection's barycentric weights)
// and the chain rule to the 12 coordinates against finite differences for a function of all six.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/node_triangle_invariants.hpp"

namespace softdrone {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::VectorXd random_pair(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  Eigen::VectorXd x(12);
  for (Eigen::Index k = 0; k < 12; ++k) x[k] = u(rng);
  return x;
}

TEST(NodeTriangleInvariants, GiveThePlaneDistanceAndTheBarycentricWeights) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Eigen::VectorXd x = random_pair(seed);
    const Eigen::Vector3d p = x.segment<3>(0), a = x.segment<3>(3), b = x.segment<3>(6),
                          c = x.segment<3>(9);
    const NodeTriangleInvariants s = node_triangle_invariants(x.data());
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double nn = s[0] * s[1] - s[2] * s[2];
    EXPECT_NEAR(nn, n.squaredNorm(), 1e-12 * n.squaredNorm());
    EXPECT_NEAR(s[5] / std::sqrt(nn), (p - a).dot(n.normalized()), 1e-12);
    // The projection a + wb (b - a) + wc (c - a) is p less its component along n.
    const double wb = (s[3] * s[1] - s[4] * s[2]) / nn, wc = (s[4] * s[0] - s[3] * s[2]) / nn;
    const Eigen::Vector3d projection = p - n * (p - a).dot(n) / n.squaredNorm();
    EXPECT_LT((a + wb * (b - a) + wc * (c - a) - projection).norm(), 1e-12);
  }
}

TEST(NodeTriangleInvariants, ChainRuleMatchesFiniteDifferences) {
  // F(s) = c . s + s^T Q s / 2 + s0 s3 s5: every first and second partial nonzero.
  Vector6d c;
  c << 1.0, -2.0, 0.5, 3.0, -1.5, 2.5;
  Matrix6d q = Matrix6d::Random();
  q = (q + q.transpose()).eval();
  const ScalarFunction f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    const NodeTriangleInvariants si = node_triangle_invariants(x.data());
    const Vector6d s = Eigen::Map<const Vector6d>(si.data());
    Vector6d f_s = c + q * s;
    f_s[0] += s[3] * s[5];
    f_s[3] += s[0] * s[5];
    f_s[5] += s[0] * s[3];
    Matrix6d f_ss = q;
    f_ss(0, 3) += s[5];
    f_ss(3, 0) += s[5];
    f_ss(0, 5) += s[3];
    f_ss(5, 0) += s[3];
    f_ss(3, 5) += s[0];
    f_ss(5, 3) += s[0];
    if (g) g->resize(12);
    if (h) h->resize(12, 12);
    node_triangle_chain(x.data(), f_s, f_ss, g ? g->data() : nullptr, h ? h->data() : nullptr);
    return c.dot(s) + 0.5 * s.dot(q * s) + s[0] * s[3] * s[5];
  };
  DerivativeCheckOptions options;
  options.step = 1e-7;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const DerivativeCheckResult r = check_derivatives(f, random_pair(seed), options);
    EXPECT_TRUE(r.ok) << "seed " << seed << ": " << r.report();
  }
}

}  // namespace
}  // namespace softdrone
