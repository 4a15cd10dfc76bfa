#pragma once
// The rigid comparator of thesis Sec. 4.1.2: "a 2-DOF rigid gripper of identical dimensions with
// a pre-programmed open-close action executed in open loop". The soft gripper scene's fingers
// become rigid bodies of the same outline and mass; each opposing pair turns on one hinge at the
// palm (a hinge per pair, so four fingers make two degrees of freedom): each finger turns
// about an axis through the centroid of its pinned nodes, a designed finger's bending axis
// (its frame's y; a mesh without a frame: horizontal, across its radial direction), positive
// angles closing it toward its palm side; fingers closing against each other in one plane pair. A
// position servo with a stall torque drives each hinge along the open-loop angle schedule
// (dynamics/hinge_servo_problem.hpp), so a finger that meets the object stops there and pushes with
// at most that torque rather than squeezing through it. The fingers' inertia is exact (the
// consistent mass of their meshes through the hinge's affine map), the frame they move in is the
// drone's (linear acceleration in the effective gravity, rotational fictitious forces held over the
// step), their surface nodes touch the object and the ground through the barrier contact of
// WorldContactProblem; fingers do not touch each other. The reaction on the drone is the fingers'
// momentum balance.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "softdrone/dynamics/hinge_servo_problem.hpp"
#include "softdrone/grasp/carried_fingers.hpp"

namespace softdrone {

struct RigidGripperOptions {
  // The commanded hinge angles (rad, one per hinge, 0 = as meshed, > 0 closing) at time t.
  std::function<Eigen::VectorXd(double)> angles;
  double bandwidth_hz = 10.0;  // the servo's natural frequency with the fingers' inertia
  double damping_ratio = 1.0;  // of the servo
  double max_torque = 1.0;     // N m per hinge (stall torque)
  bool is_valid(std::string* error = nullptr) const;
};

class RigidHingedGripper final : public CarriedFingersGripper {
 public:
  // SCENE: the gripper whose fingers' meshes, density and pins give the rigid fingers and their
  // hinges (its tendons are not used); the rest as DynamicGripper's. InputError if a finger's
  // pins lie on the gripper's axis (no radial direction) or the options are invalid.
  RigidHingedGripper(const FemScene& scene, const Eigen::Isometry3d& mount,
                     const RigidGripperOptions& rigid, const AffineBody& object,
                     const Eigen::Isometry3d& object_pose, const DynamicGripperOptions& options);
  ~RigidHingedGripper() override;

  // The hinges at the commanded angles of time T, at rest (LENGTHS are not used).
  SolveSummary initialise(double t, const RigidBodyState& base,
                          const Eigen::VectorXd& lengths) override;
  // SCHEDULE (rest lengths) is not used: the hinges follow the angle schedule.
  GripperAdvance advance_to(double t, const RigidBodyState& base,
                            const std::function<Eigen::VectorXd(double)>& schedule) override;

  int num_hinges() const { return static_cast<int>(m_servos.size()); }
  // Each finger's hinge (index into the hinges).
  const std::vector<int>& finger_hinges() const { return m_finger_hinge; }
  Eigen::VectorXd hinge_angles() const;   // rad
  Eigen::VectorXd hinge_torques() const;  // the servos' torques now (N m)
  // Each hinge's moment of inertia about its axis (kg m^2) and servo.
  const std::vector<double>& hinge_inertias() const { return m_inertias; }
  const std::vector<HingeServo>& servos() const { return m_servos; }

 private:
  struct Finger {
    Eigen::VectorXd rest;   // c: the gripper-frame positions of the axis' feet (3N)
    Eigen::MatrixXd basis;  // J: 3N by 2, x = c + J z_k
    Eigen::SparseMatrix<double> mass;
    int hinge = 0;
  };
  std::size_t finger_count() const override { return m_fingers.size(); }
  Eigen::VectorXd world_positions(std::size_t f) const override;
  Eigen::VectorXd hinge_state(std::size_t f, const Eigen::VectorXd& y) const {
    return y.segment<2>(2 * m_fingers[f].hinge);
  }

  RigidGripperOptions m_rigid;
  std::vector<Finger> m_fingers;
  std::vector<int> m_finger_hinge;
  std::vector<double> m_inertias;
  std::vector<HingeServo> m_servos;
  std::unique_ptr<HingeServoProblem> m_hinges;
  std::vector<std::unique_ptr<ReducedNodeMap>> m_maps;
  std::unique_ptr<CombinedNodeMap> m_nodes;
  Eigen::Isometry3d m_gripper = Eigen::Isometry3d::Identity();  // world, now
};

}  // namespace softdrone
