#pragma once
// What the grippers whose fingers live in frames the drone carries share (the reduced model,
// reduced_dynamic_gripper.hpp; the rigid hinged fingers, rigid_hinged_gripper.hpp): the step
// whose frames jump to its end first, and the pins' reaction from the fingers' momentum balance.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "softdrone/control/quadrotor_dynamics.hpp"
#include "softdrone/dynamics/time_stepper.hpp"
#include "softdrone/dynamics/world_contact_problem.hpp"
#include "softdrone/grasp/dynamic_gripper.hpp"

namespace softdrone {

struct FrameJumpStep {
  bool placed = true;    // false: even 1/64 of the step put a node inside the object or ground
  bool carried = false;  // the solve started with the object carried along by the frames' jump
  double h = 0.0;        // the step taken (s)
  StepReport report;
  std::string failure;  // why it was not placed
};

// Where PLACE put the fingers' frames: the external force held over the step and the frames'
// rigid motion from the step's start (world; all fingers' frames move with the gripper).
struct FramePlacement {
  Eigen::VectorXd external;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
};

// One step of STEPPER on WORLD of at most H. The fingers' frames jump to the step's end before
// it (the collision filter sweeps the unknowns, not the frames): RESTORE puts them back at the
// step's start, PLACE(END) moves them to time END. Where the jump puts a node inside the object
// (the fingers holding it), the solve starts from y_n with the object moved by the same rigid
// motion: its place among the fingers is y_n's, and only the ground can stop it. A jump neither
// start admits, or a carried start that does not converge, is split, down to 1/64 of the step.
FrameJumpStep step_with_frame_jump(WorldContactProblem& world, TimeStepper& stepper, double h,
                                   const std::function<FramePlacement(double end)>& place,
                                   const std::function<void()>& restore);

// Adds step R (ended at time NOW) to A: false (A not converged, jammed or with the solver's
// report) if the advance must stop there.
bool account_frame_jump_step(const FrameJumpStep& r, double now, GripperAdvance& a);

// The base holds each finger against gravity, contact and its own inertia: the reaction on the
// base is sum_i (w_i g + f_contact,i - (M a)_i) over the finger's nodes, a the second difference
// of their world positions over the last two recorded intervals (zero before two; the grippers
// record once per control tick, as the base's velocity changes at the ticks and a second
// difference over split steps of a few microseconds would turn that change into a spike), and
// its moment about the drone's centre likewise. (The springs of reconstructed pin nodes would not
// do: with stiff pins a small error of a reduced basis there is a large force.)
class FingerMomentumBalance {
 public:
  // A finger: MASS_LOWER its consistent mass (3N, lower), NODE_MASSES its gravity weights (N),
  // CONTACT_NODES its nodes in the contact map, whose rows follow the fingers' order.
  void add_finger(Eigen::SparseMatrix<double> mass_lower, Eigen::VectorXd node_masses,
                  std::vector<int> contact_nodes);
  // Pushes each finger's world positions (3N) after an interval H (RESET: the only ones, at rest).
  void record(const std::vector<Eigen::VectorXd>& world_positions, bool reset, double h);
  // CONTACT: WorldContactProblem::node_contact_forces; GRAVITY (world); BASE: the drone now.
  void wrench(const Eigen::MatrixXd& contact, const Eigen::Vector3d& gravity,
              const RigidBodyState& base, Eigen::Vector3d& force_world,
              Eigen::Vector3d& torque_body) const;

 private:
  struct Finger {
    Eigen::SparseMatrix<double> mass;
    Eigen::VectorXd node_masses;
    std::vector<int> contact_nodes;
    int first_contact_row = 0;
    std::array<Eigen::VectorXd, 3> history;  // newest last
  };
  std::vector<Finger> m_fingers;
  Eigen::Vector2d m_steps = Eigen::Vector2d::Zero();  // the last two steps' lengths
};

// What the reduced and the rigid gripper share: the gripper carried by the drone, the object and
// the world contact problem, the stepper, the base's motion and the fingers' momentum balance,
// and the GripperInTime answers that follow from them. A derived gripper builds m_object,
// m_world and m_stepper (make_gripper_world), says where its fingers' nodes are
// (world_positions), and calls release_world() in its destructor: the world and the stepper
// refer to its own problems, which go before these members would.
class CarriedFingersGripper : public GripperInTime {
 public:
  double time() const final { return m_stepper->time(); }
  void pin_wrench(Eigen::Vector3d& force_world, Eigen::Vector3d& torque_body) const final;
  Eigen::Isometry3d object_pose() const final;
  WorldContactReport contact_report() const final;
  Eigen::MatrixXd finger_positions() const final;
  double fingers_mass() const final { return m_fingers_mass; }

 protected:
  // InputError for invalid OPTIONS.
  CarriedFingersGripper(const FemScene& scene, const Eigen::Isometry3d& mount,
                        const Eigen::Isometry3d& object_pose, const DynamicGripperOptions& options);
  void release_world();
  virtual std::size_t finger_count() const = 0;
  // Finger B's node positions in the world now (3N).
  virtual Eigen::VectorXd world_positions(std::size_t b) const = 0;
  // Records the current world positions (H: the interval that led there; RESET: the only ones).
  void record_world_positions(bool reset, double h);
  // Before advancing to T with the drone at BASE: the base's accelerations over the interval.
  void estimate_base_acceleration(double t, const RigidBodyState& base);
  // After advancing from T0 to BASE: the interval recorded (whole ticks: split steps are too short
  // for a second difference of a base whose velocity changes at the ticks), BASE kept.
  void finish_advance(double t0, const RigidBodyState& base);

  FemScene m_scene;
  Eigen::Isometry3d m_mount;
  DynamicGripperOptions m_options;
  std::unique_ptr<RigidObjectProblem> m_object;
  std::unique_ptr<WorldContactProblem> m_world;
  std::unique_ptr<TimeStepper> m_stepper;
  Eigen::Isometry3d m_object_start;
  RigidBodyState m_base;                                                  // the drone at time()
  Eigen::Vector3d m_base_acceleration = Eigen::Vector3d::Zero();          // world
  Eigen::Vector3d m_base_angular_acceleration = Eigen::Vector3d::Zero();  // body
  double m_fingers_mass = 0.0;
  FingerMomentumBalance m_momentum;
};

}  // namespace softdrone
