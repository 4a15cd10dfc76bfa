// Soft bodies against a rigid object and the ground: the coupled problem's derivatives against
// finite differences (barrier, friction and the object's own terms), and a beam swept at 2 m/s
// into a 2 mm plate never passing through it.
#include <gtest/gtest.h>

#include <cmath>

#include "dynamics_test_util.hpp"
#include "softdrone/dynamics/time_stepper.hpp"
#include "softdrone/dynamics/world_contact_problem.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "support/problem_function.hpp"

namespace softdrone {
namespace {

// A box object whose face x = -half lies DX beyond the beam's free end (x = 0.2 at rest).
Vector12d object_ahead(const RigidShape& box, double dx, double z) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(test::kBeamLength + dx + box.dimensions.x(), 0.01, z);
  return affine_coordinates(pose);
}

TEST(WorldContact, DerivativesWithObjectGroundAndFrictionMatchFiniteDifferences) {
  test::BeamModel b = test::beam_model({3, 1, 1}, true, {0.0, 0.0, -9.81});
  const PositionNodeMap nodes(surface_nodes(b.scene.bodies[0]));
  RigidShape box;
  box.kind = ShapeKind::box;
  box.dimensions = Eigen::Vector3d(0.01, 0.03, 0.03);
  BarrierContactOptions contact;
  contact.distance = 4e-3;
  RigidObjectProblem object(AffineBody::from_density(box, 500.0), contact, -0.0015);
  WorldContactProblem world(*b.problem, nodes, object, contact, contact, -0.0015);
  // The beam's end 1.5 mm from the box, its bottom 1.5 mm above the ground (z = -1.5 mm);
  // the box tilted a little and resting just above the ground.
  Eigen::VectorXd y(world.num_dofs());
  y.head(b.model->num_dofs()) = b.model->rest_positions();
  Vector12d q = object_ahead(box, 1.5e-3, box.dimensions.z() - 0.0015 + 2e-3);
  y.tail<12>() = q;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(y.size());
  world.begin_step(y, v, 0.01);
  const WorldContactReport start = world.report(y);
  ASSERT_GT(start.object_contacts, 0);
  ASSERT_GT(start.ground_contacts, 0);
  // Slipping against both, past the friction smoothing (eps_v h = 1e-5 m).
  Eigen::VectorXd moved = y;
  for (int i = 0; i < b.model->num_nodes(); ++i)
    moved.segment<3>(3 * i) += Eigen::Vector3d(2e-4, 3e-5, -1e-4);
  moved.tail<12>()[1] -= 4e-5;
  world.prepare(moved);
  DerivativeCheckOptions check;
  check.step = 1e-8;
  check.tolerance = 3e-5;
  const DerivativeCheckResult r = check_derivatives(test::as_scalar_function(world), moved, check);
  EXPECT_TRUE(r.ok) << r.report();
}

TEST(WorldContact, ABeamSweptAt2MetresPerSecondNeverPassesThroughAThinPlate) {
  // The beam's base moves at 2 m/s along +x; 1 cm per step against a 2 mm plate standing on the
  // ground 5 mm ahead of the beam's end, across its path.
  test::BeamModel b = test::beam_model({8, 1, 1}, true, {0.0, 0.0, -9.81});
  b.model->set_base(Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.05)), {0.0, 0.0, -9.81});
  const PositionNodeMap nodes(surface_nodes(b.scene.bodies[0]));
  RigidShape plate;
  plate.kind = ShapeKind::box;
  plate.dimensions = Eigen::Vector3d(0.001, 0.05, 0.05);
  BarrierContactOptions contact;
  RigidObjectProblem object(AffineBody::from_density(plate, 2000.0), contact);
  WorldContactProblem world(*b.problem, nodes, object, contact, contact);
  Eigen::VectorXd y(world.num_dofs());
  y.head(b.model->num_dofs()) = b.model->rest_positions();
  Vector12d q = object_ahead(plate, 0.005, plate.dimensions.z() + 0.6e-3);
  q[1] = 0.0;
  y.tail<12>() = q;
  const double speed = 2.0, h = 0.005;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(y.size());
  for (int i = 0; i < b.model->num_nodes(); ++i) v[3 * i] = speed;
  NewtonOptions newton;
  newton.force_floor = 0.1;
  TimeStepper stepper(world, world.mass_lower(b.mass), {}, newton);
  stepper.reset({y, v});
  const int tip = b.scene.bodies[0].fingertips[0];
  double closest = 1.0;
  for (int n = 1; n <= 20; ++n) {
    b.model->set_base(Eigen::Isometry3d(Eigen::Translation3d(speed * n * h, 0.0, 0.05)),
                      {0.0, 0.0, -9.81});
    world.begin_step(stepper.state().y, stepper.state().v, h);
    const StepReport r = stepper.step(h);
    ASSERT_TRUE(r.solve.converged()) << "step " << n << ": " << r.solve.report();
    const WorldContactReport c = world.report(stepper.state().y);
    closest = std::min(closest, c.min_object_gap);
    ASSERT_GT(c.min_object_gap, 0.0) << "step " << n;
    // The tip stays on its side of the plate.
    const Eigen::Vector3d x_tip = stepper.state().y.segment<3>(3 * tip);
    const Eigen::Isometry3d pose = affine_pose(world.object_coordinates(stepper.state().y));
    EXPECT_LT((pose.inverse() * x_tip).x(), 0.0) << "step " << n;
  }
  EXPECT_LT(closest, contact.distance);  // it did touch
  // The plate was pushed along (or knocked over) instead of being passed through.
  EXPECT_GT(world.object_coordinates(stepper.state().y)[0] - q[0], 0.01);
}

}  // namespace
}  // namespace softdrone
