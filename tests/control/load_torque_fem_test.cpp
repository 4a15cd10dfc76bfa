// The FEM gripper as a Theorem 2 load: a mirror-symmetric two-finger gripper must give
// tau(0) = 0 and an odd tau(theta), the pin reactions must balance gravity, and the soft load
// must satisfy (6.26)-(6.27).
#include "softdrone/control/load_torque_fem.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "softdrone/control/theorem2_bounds.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"

namespace softdrone {
namespace {

// Two 6 cm fingers hanging from pins at z = 0, mirror images of each other in x.
FemScene symmetric_gripper() {
  FemScene scene;
  TetMesh a = structured_box_mesh({0.01, 0.01, 0.06}, {1, 1, 6});
  for (int i = 0; i < a.nodes.rows(); ++i) {
    a.nodes(i, 0) += 0.01;
    a.nodes(i, 1) -= 0.005;
    a.nodes(i, 2) -= 0.06;
  }
  TetMesh b = a;
  b.nodes.col(0) *= -1.0;
  b.tets.col(1).swap(b.tets.col(2));  // the mirror flips orientation; swap two corners back
  for (const TetMesh* m : {&a, &b}) {
    FemBody body;
    body.mesh = *m;
    for (int i = 0; i < m->nodes.rows(); ++i) {
      if (m->nodes(i, 2) > -1e-12) body.pins.push_back(i);
    }
    scene.bodies.push_back(body);
  }
  scene.material.youngs_modulus = 5e4;
  scene.material.poisson_ratio = 0.3;
  scene.material.density = 1000.0;
  scene.pin_stiffness = 1e4;
  scene.num_groups = 0;
  scene.rest_lengths = Eigen::VectorXd(0);
  return scene;
}

TEST(LoadTorqueFem, SymmetricGripperIsOddAndBalanced) {
  FemLoadOptions o;
  o.angles = 7;
  o.theta_max = 1.2;
  const FemTorqueCurve c = fem_load_torque_curve(symmetric_gripper(), o);
  ASSERT_TRUE(c.converged) << c.worst_status;
  ASSERT_EQ(c.theta.size(), 7u);
  const double mass = 2 * 0.01 * 0.01 * 0.06 * 1000.0;
  EXPECT_NEAR(c.gripper_mass, mass, 1e-12);
  // m_L ~ mass x 3 cm (a little more: the fingers sag under gravity).
  EXPECT_GT(c.first_moment, mass * 0.03);
  EXPECT_LT(c.first_moment, mass * 0.03 * 1.1);
  EXPECT_LT(c.max_force_balance_error, 1e-6);
  EXPECT_LT(c.max_torque_balance_error, 1e-6);
  const double rigid = c.first_moment * 9.81;
  EXPECT_EQ(c.theta[3], 0.0);
  EXPECT_LT(std::abs(c.torque[3]) / rigid, 1e-8);  // symmetric: no torque when level
  for (int k = 1; k <= 3; ++k) {
    const double plus = c.torque[static_cast<std::size_t>(3 + k)];
    const double minus = c.torque[static_cast<std::size_t>(3 - k)];
    EXPECT_LT(std::abs(plus + minus) / rigid, 1e-7) << k;  // odd in theta
    EXPECT_LT(plus, 0.0);                                  // (6.27): restoring
  }
  const auto table = make_fem_load_torque(symmetric_gripper(), o);
  const AssumptionCheck check = check_assumptions(*table, 721, 1e-7);
  EXPECT_TRUE(check.holds_6_27);
  EXPECT_TRUE(check.holds_6_26) << "margin " << check.margin_6_26 << " at "
                                << check.worst_theta_6_26;
  EXPECT_LT(check.max_odd_defect, 1e-7);
}

}  // namespace
}  // namespace softdrone
