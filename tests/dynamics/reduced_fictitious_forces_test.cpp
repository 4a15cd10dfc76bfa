// The reduced form of the rotational fictitious forces against the nodal formula it replaces
// (rotational_fictitious_force): the same force for any mass, basis, rest shape and motion.
#include <gtest/gtest.h>

#include <random>

#include "softdrone/dynamics/reduced_fictitious_forces.hpp"

namespace softdrone {
namespace {

Eigen::SparseMatrix<double> random_mass_lower(int n3, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd b(n3, n3);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = u(rng);
  // SPD and coupling different coordinates of different nodes (no I_3 Kronecker structure).
  const Eigen::MatrixXd m = b * b.transpose() + Eigen::MatrixXd::Identity(n3, n3);
  return m.triangularView<Eigen::Lower>().toDenseMatrix().sparseView();
}

TEST(ReducedFictitiousForces, MatchTheNodalFormula) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int nodes = 9, modes = 4;
  const Eigen::SparseMatrix<double> mass = random_mass_lower(3 * nodes, rng);
  Eigen::MatrixXd basis(3 * nodes, modes);
  Eigen::VectorXd rest(3 * nodes), q(modes), qdot(modes);
  for (Eigen::Index i = 0; i < basis.size(); ++i) basis.data()[i] = u(rng);
  for (Eigen::Index i = 0; i < rest.size(); ++i) rest[i] = u(rng);
  for (Eigen::Index i = 0; i < modes; ++i) q[i] = u(rng), qdot[i] = u(rng);
  const ReducedFictitiousForces reduced(mass, basis, rest);
  FrameMotion motion;
  motion.angular_velocity = {0.3, -1.2, 2.0};
  motion.angular_acceleration = {-4.0, 0.5, 1.5};
  motion.rotation_centre = {0.1, -0.05, 0.2};
  const Eigen::VectorXd nodal =
      rotational_fictitious_force(mass, basis, rest + basis * q, basis * qdot, motion);
  const Eigen::VectorXd f = reduced.force(q, qdot, motion);
  ASSERT_EQ(f.size(), modes);
  EXPECT_LT((f - nodal).norm(), 1e-12 * nodal.norm()) << f.transpose() << "\n" << nodal.transpose();
  // Each part alone (velocity only: centripetal and Coriolis; acceleration only).
  for (const bool turning : {true, false}) {
    FrameMotion m = motion;
    (turning ? m.angular_acceleration : m.angular_velocity).setZero();
    const Eigen::VectorXd expected =
        rotational_fictitious_force(mass, basis, rest + basis * q, basis * qdot, m);
    EXPECT_LT((reduced.force(q, qdot, m) - expected).norm(), 1e-12 * expected.norm());
  }
  // A frame that does not turn: none.
  EXPECT_EQ(reduced.force(q, qdot, FrameMotion{}).norm(), 0.0);
}

TEST(ReducedFictitiousForces, RejectMismatchedSizes) {
  std::mt19937 rng(3);
  const Eigen::SparseMatrix<double> mass = random_mass_lower(6, rng);
  EXPECT_THROW(ReducedFictitiousForces(mass, Eigen::MatrixXd::Zero(9, 2), Eigen::VectorXd::Zero(9)),
               std::exception);
}

}  // namespace
}  // namespace softdrone
