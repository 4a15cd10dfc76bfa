#pragma once
// What the tendon IK needs from a forward model: rest lengths (one per actuator group) and the
// base state -> quasi-static fingertip positions, and the adjoint dC/dl = (dY/dl)^T dC/dY.
// Implemented by FemFingertipModel (the FEM equilibrium of lib/softdrone/fem) and by
// KinematicGripperModel (a closed-form stand-in with a known Jacobian, for tests and for
// planning without a mesh).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "softdrone/io/vtu_writer.hpp"

namespace softdrone::ik {

// The drone's state as the gripper feels it: the base pose X (world from gripper frame) and the
// base's acceleration in the world frame (quasi-static inertial load, m/s^2).
struct BaseState {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

class FingertipModel {
 public:
  virtual ~FingertipModel() = default;

  virtual int num_rest_lengths() const = 0;
  virtual int num_fingertips() const = 0;
  // The equilibrium for REST_LENGTHS (m) at BASE. False if it could not be found (why in
  // last_error()); fingertips() and adjoint_gradient() then are not valid.
  virtual bool solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) = 0;
  // F by 3 fingertip positions of the last successful solve (world frame, m).
  virtual Eigen::MatrixXd fingertips() const = 0;
  // dC/dl (num_rest_lengths()) at the last solve for DC_DFINGERTIPS = dC/dy_tip (F by 3).
  virtual Eigen::VectorXd adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) = 0;
  // d fingertips / d rest lengths at the last successful solve: 3F by num_rest_lengths(), row
  // 3i + k is coordinate k of fingertip i (the rows of dY/dl (2.16) the objectives see). The
  // trust-region IK builds its model of the fingertips from it.
  virtual Eigen::MatrixXd fingertip_jacobian() = 0;
  // While on, solve() calls are an optimizer's trial points: a model may give up on them early
  // (a trial without equilibrium is just a rejected step). Off (the default): full effort.
  virtual void set_trial_mode(bool /*on*/) {}
  // Per rest-length group, at the last successful solve: the rest length below which the
  // group's tendons start to pull (the shortest of their routed lengths, plus the smoothing
  // epsilon of (6.12)). Empty for a model without slack tendons (the kinematic stand-in).
  virtual Eigen::VectorXd taut_lengths() const { return {}; }
  // Equilibrium solves done so far (each solve() call that computed one).
  virtual int equilibrium_solves() const = 0;
  virtual std::string last_error() const { return {}; }
  // The gripper at the last successful solve for ParaView (world frame): the deformed tet mesh,
  // or the stand-in's segment chains.
  virtual VtuGrid grid() = 0;
};

}  // namespace softdrone::ik
