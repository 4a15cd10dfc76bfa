#include "softdrone/control/so3.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace softdrone {
namespace {

TEST(So3, ExpIsARotationAndMatchesTheSeries) {
  for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.3, -0.2, 1.1), Eigen::Vector3d(1e-10, 0, 0)}) {
    const Eigen::Matrix3d r = so3_exp(w);
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
    EXPECT_LT((r * w - w).norm(), 1e-14);  // the axis is fixed
  }
  // d/ds exp(s hat(w)) at s = 0 is hat(w).
  const Eigen::Vector3d w(0.4, 0.1, -0.7);
  EXPECT_LT(((so3_exp(1e-6 * w) - so3_exp(-1e-6 * w)) / 2e-6 - hat(w)).norm(), 1e-9);
}

TEST(So3, OrthonormalizeReturnsTheNearestRotation) {
  const Eigen::Matrix3d r = rotation_from_rpy(0.3, -0.4, 2.0);
  Eigen::Matrix3d noisy = r;
  noisy(0, 1) += 1e-3;
  noisy(2, 2) -= 2e-3;
  const Eigen::Matrix3d q = orthonormalize(noisy);
  EXPECT_LT((q.transpose() * q - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(q.determinant(), 1.0, 1e-14);
  EXPECT_LT((q - r).norm(), 3e-3);
  EXPECT_LT((orthonormalize(r) - r).norm(), 1e-14);
}

TEST(So3, RotationErrorVanishesOnlyAtTheDesiredAttitude) {
  const Eigen::Matrix3d rd = rotation_from_rpy(0.1, 0.2, 0.3);
  EXPECT_LT(rotation_error(rd, rd).norm(), 1e-15);
  EXPECT_NEAR(rotation_error_function(rd, rd), 0.0, 1e-15);
  // A small rotation about a body axis: e_R ~ the rotation vector.
  const Eigen::Vector3d w(0.0, 1e-4, 0.0);
  EXPECT_LT((rotation_error(rd * so3_exp(w), rd) - w).norm(), 1e-11);
  EXPECT_NEAR(rotation_error_function(rd * so3_exp(Eigen::Vector3d(0, 0, 3.14159265358979)), rd),
              2.0, 1e-12);
}

}  // namespace
}  // namespace softdrone
