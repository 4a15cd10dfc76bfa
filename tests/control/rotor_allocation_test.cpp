#include "softdrone/control/rotor_allocation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace softdrone {
namespace {

TEST(RotorAllocation, InvertsTheMixerWithinLimits) {
  RotorConfig c;
  c.max_force = 20.0;
  const Eigen::Vector3d tau(0.3, -0.2, 0.01);
  const RotorCommand cmd = allocate_rotors(c, 42.0, tau);
  EXPECT_EQ(cmd.saturated, 0);
  EXPECT_NEAR(cmd.thrust, 42.0, 1e-12);
  EXPECT_LT((cmd.torque - tau).norm(), 1e-12);
  Eigen::Vector4d w;
  w << 42.0, tau;
  EXPECT_LT((rotor_mixer(c) * cmd.forces - w).norm(), 1e-12);
  // The mixer is the moment of rotor forces at the arm positions (+x, +y, -x, -y).
  const Eigen::Vector3d arms[4] = {
      {c.arm_length, 0, 0}, {0, c.arm_length, 0}, {-c.arm_length, 0, 0}, {0, -c.arm_length, 0}};
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) moment += arms[i].cross(Eigen::Vector3d(0, 0, cmd.forces(i)));
  EXPECT_LT((moment.head<2>() - tau.head<2>()).norm(), 1e-12);
}

TEST(RotorAllocation, ReportsSaturationAndTheAchievedWrench) {
  RotorConfig c;
  c.max_force = 5.0;
  const RotorCommand cmd = allocate_rotors(c, 30.0, Eigen::Vector3d(0, 0, 0.0));
  EXPECT_EQ(cmd.saturated, 4);
  EXPECT_NEAR(cmd.thrust, 20.0, 1e-12);
  const RotorCommand neg = allocate_rotors(c, 1.0, Eigen::Vector3d(2.0, 0, 0));
  EXPECT_GT(neg.saturated, 0);
  EXPECT_GE(neg.forces.minCoeff(), 0.0);
  EXPECT_LE(neg.forces.maxCoeff(), 5.0);
  Eigen::Vector4d achieved;
  achieved << neg.thrust, neg.torque;
  EXPECT_LT((rotor_mixer(c) * neg.forces - achieved).norm(), 1e-12);
}

// A yaw command that no rotor split can give at the commanded thrust is scaled down; the thrust
// and the roll/pitch torque are kept (without it the collective would surge to make room).
TEST(RotorAllocation, GivesUpYawBeforeThrust) {
  RotorConfig c;  // max_force infinite: only min_force = 0 binds
  const double thrust = 20.0;
  const Eigen::Vector3d tau(0.2, -0.1, 0.5);  // 0.5 N m of yaw needs 156 N differentials
  const RotorCommand cmd = allocate_rotors(c, thrust, tau);
  EXPECT_GT(cmd.saturated, 0);
  EXPECT_NEAR(cmd.thrust, thrust, 1e-9);
  EXPECT_LT((cmd.torque.head<2>() - tau.head<2>()).norm(), 1e-9);
  EXPECT_GT(cmd.torque.z(), 0.0);  // the share that fits, same sign
  EXPECT_LT(cmd.torque.z(), tau.z());
  EXPECT_NEAR(cmd.forces.minCoeff(), 0.0, 1e-9);  // the largest share: a rotor at its limit
  // Roll/pitch beyond what the thrust allows still raises the collective (attitude first).
  const RotorCommand tilt = allocate_rotors(c, 1.0, Eigen::Vector3d(2.0, 0.0, 0.0));
  EXPECT_NEAR(tilt.torque.x(), 2.0, 1e-9);
  EXPECT_GT(tilt.thrust, 1.0);
}

}  // namespace
}  // namespace softdrone
