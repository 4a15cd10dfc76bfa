#include "softdrone/trajectory/flatness.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "softdrone/trajectory/min_snap.hpp"

namespace softdrone {
namespace {

// A smooth analytic force and heading (with their exact derivatives) for checks.
VectorJet force_at(double t) {
  VectorJet f;
  f.value = {std::sin(t), 0.5 * std::cos(2 * t), 9.81 + 0.3 * std::sin(3 * t)};
  f.d1 = {std::cos(t), -std::sin(2 * t), 0.9 * std::cos(3 * t)};
  f.d2 = {-std::sin(t), -2 * std::cos(2 * t), -2.7 * std::sin(3 * t)};
  return f;
}

TEST(Flatness, NormalizedJetMatchesFiniteDifferences) {
  const double h = 1e-5, t = 0.7;
  const VectorJet u = normalized_jet(force_at(t));
  const VectorJet up = normalized_jet(force_at(t + h)), um = normalized_jet(force_at(t - h));
  EXPECT_NEAR(u.value.norm(), 1.0, 1e-14);
  EXPECT_LT((u.d1 - (up.value - um.value) / (2 * h)).norm(), 1e-8);
  EXPECT_LT((u.d2 - (up.d1 - um.d1) / (2 * h)).norm(), 1e-8);
}

TEST(Flatness, AngularVelocityAndAccelerationMatchFiniteDifferences) {
  const double h = 1e-5;
  auto at = [](double t) {
    return attitude_from_force(force_at(t), heading_from_yaw(0.4 * t, 0.4, 0.0));
  };
  for (double t : {0.1, 1.3, 2.2}) {
    const AttitudeReference a = at(t), ap = at(t + h), am = at(t - h);
    EXPECT_LT((a.rotation.transpose() * a.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-13);
    EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-13);
    const Eigen::Matrix3d dr = (ap.rotation - am.rotation) / (2 * h);
    EXPECT_LT((a.rotation * hat(a.angular_velocity) - dr).norm(), 1e-8);
    const Eigen::Vector3d dw = (ap.angular_velocity - am.angular_velocity) / (2 * h);
    EXPECT_LT((a.angular_acceleration - dw).norm(), 1e-7);
    EXPECT_LT((a.thrust * a.rotation.col(2) - force_at(t).value).norm(), 1e-12);
  }
}

TEST(Flatness, HatAndVeeAreInverse) {
  const Eigen::Vector3d w(0.3, -1.2, 2.0), v(1.0, 0.5, -0.25);
  EXPECT_LT((vee(hat(w)) - w).norm(), 1e-15);
  EXPECT_LT((hat(w) * v - w.cross(v)).norm(), 1e-15);
}

TEST(Flatness, HeadingFollowsYaw) {
  const VectorJet h = heading_from_yaw(0.8, 0.5, -0.2);
  const VectorJet hp = heading_from_yaw(0.8 + 0.5e-5, 0.5 - 0.2e-5, -0.2);
  EXPECT_LT(((hp.value - h.value) / 1e-5 - h.d1).norm(), 1e-5);
  const AttitudeReference a = flat_attitude(1.0, {0, 0, -9.81}, Eigen::Vector3d::Zero(),
                                            Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), h);
  EXPECT_NEAR(a.thrust, 9.81, 1e-12);
  EXPECT_LT((a.rotation.col(0) - h.value).norm(), 1e-12);  // level: b1 is the heading
}

}  // namespace
}  // namespace softdrone
