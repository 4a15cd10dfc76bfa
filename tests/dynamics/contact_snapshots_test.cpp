// Contact deformations in a finger's reduced model (RomTrainingOptions::contact_points): with
// the static responses to surface loads among the snapshots, the basis spans the full FEM's
// response to a sideways push on the fingertip; with the tendon and gravity snapshots alone it
// spans it far less well.
#include <gtest/gtest.h>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/rom/finger_frame.hpp"
#include "softdrone/rom/rom_training.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/coarse_design2_finger.hpp"

namespace softdrone {
namespace {

TEST(ContactSnapshots, TheBasisSpansAFingertipPushFarBetter) {
  const test::TempDir dir("softdrone_contact_snapshots");
  const FemScene scene = test::coarse_design2_finger(dir);
  RomTrainingOptions o = test::narrow_training_box(0);
  const ReducedModel plain = train_reduced_model(scene, o);
  o.contact_points = 8;
  o.contact_force = 0.5;
  const ReducedModel with_contact = train_reduced_model(scene, o);
  EXPECT_GT(with_contact.modes(), plain.modes());
  // The full FEM's push: the equilibrium with and without a sideways fingertip force (finger
  // frame y, across the finger: no tendon bends it that way).
  const Eigen::Vector3d push(0.0, 0.3, 0.0);
  EquilibriumSolver full(scene);
  ASSERT_TRUE(full.solve(scene.rest_lengths).converged());
  const FemBody finger = finger_frame_body(scene.bodies[0]);
  const int tip = finger.fingertips.front();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * finger.mesh.nodes.rows());
  f.segment<3>(3 * tip) = scene.bodies[0].frame.linear() * push;  // gripper frame = world here
  // The basis spans the full FEM's response (its projection error) far better with the contact
  // snapshots (measured: 0.05 % against 5 %). The reduced model's own response is another
  // matter (docs/grasping.md): 11.2 mm against the full FEM's 16.0 mm with them, 12.1 mm without.
  const Eigen::VectorXd response = full.solve_hessian(0, f).col(0);
  // The full response in the finger frame (node-major rotations of the gripper-frame vectors).
  Eigen::VectorXd local(response.size());
  for (Eigen::Index i = 0; i < response.size() / 3; ++i)
    local.segment<3>(3 * i) =
        scene.bodies[0].frame.linear().transpose() * response.segment<3>(3 * i);
  auto projection_error = [&](const ReducedModel& rom) {
    return (local - rom.basis * (rom.basis.transpose() * local)).norm() / local.norm();
  };
  const double e_with = projection_error(with_contact), e_without = projection_error(plain);
  EXPECT_LT(e_with, 0.5 * e_without) << e_with << " vs " << e_without;
}

}  // namespace
}  // namespace softdrone
