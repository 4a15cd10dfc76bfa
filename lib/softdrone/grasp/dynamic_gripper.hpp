#pragma once
// The soft gripper in motion with a rigid target on the ground (the dynamic grasp): the fingers'
// full FEM in the world frame, advanced in time by the incremental potential
// (dynamics/incremental_potential.hpp) with their pins following the flying base, the target an
// affine body (dynamics/affine_body.hpp), and barrier contact with lagged friction between the
// fingers, the target and the ground (dynamics/world_contact_problem.hpp; the fingers against
// each other through the scene's finger contact). The pins' reaction is the wrench the gripper
// puts on the drone (two-way coupling, staggered: the drone's state at a control tick moves the
// base over the steps since the last tick, and the reaction at the end is held until the next).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <vector>

#include "softdrone/control/quadrotor_dynamics.hpp"
#include "softdrone/dynamics/affine_body.hpp"
#include "softdrone/dynamics/contact_barrier.hpp"
#include "softdrone/dynamics/contact_nodes.hpp"
#include "softdrone/dynamics/incremental_potential.hpp"
#include "softdrone/dynamics/rigid_object_problem.hpp"
#include "softdrone/dynamics/time_stepper.hpp"
#include "softdrone/dynamics/world_contact_problem.hpp"
#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/fem_scene.hpp"

namespace softdrone {

// The drone's pose (world from body) in STATE.
Eigen::Isometry3d drone_pose(const RigidBodyState& state);

// The pose a fraction T of the way from A to B (position linear, rotation by slerp).
Eigen::Isometry3d interpolate_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                   double t);

// OBJECT settled from POSE where the ground's barrier carries its weight (one static step).
Vector12d settled_object(RigidObjectProblem& object, const Eigen::Isometry3d& pose);
// InputError with the depth if, at the start state Y, a finger reaches into the object or the
// ground.
void require_clear_start(const WorldContactProblem& world, const Eigen::VectorXd& y);

struct DynamicGripperOptions;

// What every gripper in time sets up around its fingers: the object on the ground, the contact
// problem of the fingers' contact NODES with it and the ground, and the Newton options of the
// steps (SCENE's, the force floor at the heavier of the fingers' and the object's weight).
// FINGERS and NODES must outlive it. InputError if the object starts in or below the ground.
struct GripperWorld {
  std::unique_ptr<RigidObjectProblem> object;
  std::unique_ptr<WorldContactProblem> world;  // on *object
  NewtonOptions newton;
};
GripperWorld make_gripper_world(const NewtonProblem& fingers, const ContactNodeMap& nodes,
                                const FemScene& scene, double fingers_mass,
                                const AffineBody& object, const Eigen::Isometry3d& object_pose,
                                const DynamicGripperOptions& options);

struct DynamicGripperOptions {
  double time_step = 0.005;  // s (thesis: 0.01 pre-prototype, 0.005 post-prototype)
  TimeIntegrationOptions integration;
  BarrierContactOptions finger_object;  // fingers against the target
  BarrierContactOptions finger_ground;  // fingers against the ground
  BarrierContactOptions object_ground;  // the target against the ground
  double ground_height = 0.0;           // m
  bool is_valid(std::string* error = nullptr) const;
};

// What a stretch of steps did.
struct GripperAdvance {
  int steps = 0, substeps = 0, newton_iterations = 0;
  // Steps whose frames' jump pressed the fingers into the object they hold, started with the
  // object carried along (carried_fingers.hpp) rather than split.
  int carried_steps = 0;
  bool converged = true;  // false: a step failed even halved; the state stops there
  // With converged false: not a solver failure but fingers carried in rigid frames (the reduced
  // or the rigid gripper) that the drone's motion presses into the object or the ground, an
  // impact they cannot absorb (a crash of the gripper; the state stops there).
  bool jammed = false;
  double jam_time = 0.0;
  std::string failure;  // the failed step's SolveSummary::report(), or what jammed
};

// A gripper in time on the drone, whatever its fingers' model (full FEM: DynamicGripper;
// reduced: ReducedDynamicGripper).
class GripperInTime {
 public:
  virtual ~GripperInTime() = default;
  // The start at time T (fingers in static equilibrium with the drone at BASE and rest lengths
  // LENGTHS, at rest; the object settled). InputError if the fingers reach into the object or
  // the ground.
  virtual SolveSummary initialise(double t, const RigidBodyState& base,
                                  const Eigen::VectorXd& lengths) = 0;
  // Advances to time T with the drone moving from its last state to BASE and the rest lengths
  // of SCHEDULE at each step's end.
  virtual GripperAdvance advance_to(double t, const RigidBodyState& base,
                                    const std::function<Eigen::VectorXd(double)>& schedule) = 0;
  virtual double time() const = 0;
  // The pins' reaction on the drone: force (world) and torque about its centre of mass (body).
  virtual void pin_wrench(Eigen::Vector3d& force_world, Eigen::Vector3d& torque_body) const = 0;
  virtual Eigen::Isometry3d object_pose() const = 0;
  virtual WorldContactReport contact_report() const = 0;
  // All finger nodes (assembled in body order) at the current state, world frame (#nodes by 3).
  virtual Eigen::MatrixXd finger_positions() const = 0;
  virtual double fingers_mass() const = 0;
};

class DynamicGripper final : public GripperInTime {
 public:
  // SCENE: the gripper (bodies in the gripper frame, material with its density, pins, tendons);
  // MOUNT: the gripper frame in the drone's body frame; OBJECT at OBJECT_POSE (world) resting
  // on or above the ground. InputError for invalid options or an object below the ground.
  DynamicGripper(const FemScene& scene, const Eigen::Isometry3d& mount, const AffineBody& object,
                 const Eigen::Isometry3d& object_pose, const DynamicGripperOptions& options);
  ~DynamicGripper();

  // The full FEM's equilibrium solver (continuation included) makes the start.
  SolveSummary initialise(double t, const RigidBodyState& base,
                          const Eigen::VectorXd& lengths) override;
  // The base is interpolated per step (position linear, rotation by slerp).
  GripperAdvance advance_to(double t, const RigidBodyState& base,
                            const std::function<Eigen::VectorXd(double)>& schedule) override;
  double time() const override { return m_stepper->time(); }
  void pin_wrench(Eigen::Vector3d& force_world, Eigen::Vector3d& torque_body) const override;
  Eigen::Isometry3d object_pose() const override;
  Eigen::Vector3d object_velocity() const;
  WorldContactReport contact_report() const override;
  Eigen::MatrixXd finger_positions() const override;
  double fingers_mass() const override { return m_fingers_mass; }
  int num_unknowns() const { return m_world->num_dofs(); }
  const FemScene& scene() const { return m_scene; }

 private:
  void place_base(const Eigen::Isometry3d& gripper_pose);

  FemScene m_scene;
  Eigen::Isometry3d m_mount;
  DynamicGripperOptions m_options;
  std::vector<std::unique_ptr<FemModel>> m_models;
  std::unique_ptr<NewtonProblem> m_fingers;  // FemNewtonProblem or CoupledBodiesProblem
  std::vector<int> m_offsets;                // first unknown of each body, then the count
  std::unique_ptr<PositionNodeMap> m_nodes;
  std::unique_ptr<RigidObjectProblem> m_object;
  std::unique_ptr<WorldContactProblem> m_world;
  std::unique_ptr<TimeStepper> m_stepper;
  Eigen::Isometry3d m_object_start;
  RigidBodyState m_base;  // the drone at time()
  double m_fingers_mass = 0.0;
};

}  // namespace softdrone
