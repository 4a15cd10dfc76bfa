// The gripper on the fingers' reduced model against the full FEM: one coarse Design 2 finger
// carried by a base that hovers, then accelerates upwards; the fingertips agree within 3 mm and
// the reaction on the base (the reduced one from the fingers' momentum balance) within 1 %.
#include <gtest/gtest.h>

#include "softdrone/grasp/dynamic_gripper.hpp"
#include "softdrone/grasp/reduced_dynamic_gripper.hpp"
#include "softdrone/rom/rom_training.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/coarse_design2_finger.hpp"

namespace softdrone {
namespace {

TEST(ReducedDynamicGripper, FollowsTheFullFemOnAnAcceleratingBase) {
  const test::TempDir dir("softdrone_reduced_gripper");
  const FemScene scene = test::coarse_design2_finger(dir);
  const ReducedModel rom = train_reduced_model(scene, test::narrow_training_box(2));
  RigidShape shape;
  shape.kind = ShapeKind::sphere;
  shape.dimensions = Eigen::Vector3d(0.03, 0, 0);
  const AffineBody ball = AffineBody::from_density(shape, 300.0);
  const Eigen::Isometry3d far_away(Eigen::Translation3d(2.0, 0.0, 0.0305));
  DynamicGripperOptions options;
  options.integration.rayleigh_mass = 10.0;
  DynamicGripper full(scene, Eigen::Isometry3d::Identity(), ball, far_away, options);
  ReducedDynamicGripper reduced(scene, Eigen::Isometry3d::Identity(), rom, ball, far_away, options);
  RigidBodyState base;
  base.position = Eigen::Vector3d(0.0, 0.0, 0.5);
  ASSERT_TRUE(full.initialise(0.0, base, scene.rest_lengths).converged());
  ASSERT_TRUE(reduced.initialise(0.0, base, scene.rest_lengths).converged());
  {
    // At rest the reaction is the fingers' weight, and its moment the weight's about the drone.
    Eigen::Vector3d f0, t0, f1, t1;
    full.pin_wrench(f0, t0);
    reduced.pin_wrench(f1, t1);
    EXPECT_NEAR(f1.z(), -full.fingers_mass() * 9.81, 1e-9);
    EXPECT_LT((f1 - f0).norm(), 1e-6);
    EXPECT_LT((t1 - t0).norm(), 0.02 * t0.norm()) << t0.transpose() << " vs " << t1.transpose();
  }
  const int tip = scene.bodies[0].fingertips[0];
  auto tip_of = [&](const GripperInTime& g) {
    return Eigen::Vector3d(g.finger_positions().row(tip).transpose());
  };
  EXPECT_LT((tip_of(full) - tip_of(reduced)).norm(), 2e-3)
      << tip_of(full).transpose() << " vs " << tip_of(reduced).transpose();
  const double a = 2.0, z0 = base.position.z();
  for (int k = 1; k <= 60; ++k) {
    const double t = 0.005 * k;
    base.position.z() = z0 + 0.5 * a * t * t;
    base.velocity.z() = a * t;
    ASSERT_TRUE(full.advance_to(t, base, {}).converged) << k;
    const GripperAdvance r = reduced.advance_to(t, base, {});
    ASSERT_TRUE(r.converged) << k << ": " << r.failure;
  }
  EXPECT_LT((tip_of(full) - tip_of(reduced)).norm(), 3e-3)
      << tip_of(full).transpose() << " vs " << tip_of(reduced).transpose();
  Eigen::Vector3d f_full, t_full, f_reduced, t_reduced;
  full.pin_wrench(f_full, t_full);
  reduced.pin_wrench(f_reduced, t_reduced);
  EXPECT_NEAR(f_reduced.z() / f_full.z(), 1.0, 0.01)
      << f_full.transpose() << " vs " << f_reduced.transpose();
  EXPECT_NEAR(reduced.fingers_mass(), full.fingers_mass(), 1e-12);
}

}  // namespace
}  // namespace softdrone
