#pragma once
// One finger's reduced model (rom/reduced_finger.hpp) in time, in its own frame, which the
// flying base carries: the incremental potential (incremental_potential.hpp) on the r reduced
// coordinates q, with the exact reduced mass M_r = Phi^T M Phi (M the consistent mass), the
// base's linear acceleration in the effective gravity g - a of the reduced model, and the
// rotational fictitious forces of the frame, -Phi^T M (alpha x r + w x (w x r) + 2 w x v) at
// the nodes (r the node's position from the frame's centre of rotation), held over the step.
#include <Eigen/Core>
#include <memory>

#include "softdrone/dynamics/time_stepper.hpp"
#include "softdrone/dynamics/vibration_modes.hpp"
#include "softdrone/rom/reduced_finger.hpp"

namespace softdrone {

// How the finger's frame moves (all in the finger frame): the effective gravity g - a of its
// origin, its angular velocity and angular acceleration, and the centre of rotation.
struct FrameMotion {
  Eigen::Vector3d effective_gravity{0.0, 0.0, -9.81};              // m/s^2
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      // rad/s
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // rad/s^2
  Eigen::Vector3d rotation_centre = Eigen::Vector3d::Zero();       // m
};

// The rotational fictitious forces of a frame moving as MOTION on a body with positions Y and
// velocities V (its frame, 3N), reduced: -Phi^T M (alpha x r + w x (w x r) + 2 w x v) (r x 1),
// M the lower triangle MASS_LOWER of the consistent mass; zero for a frame that does not turn.
Eigen::VectorXd rotational_fictitious_force(const Eigen::SparseMatrix<double>& mass_lower,
                                            const Eigen::MatrixXd& basis, const Eigen::VectorXd& y,
                                            const Eigen::VectorXd& v, const FrameMotion& motion);

class ReducedFingerDynamics {
 public:
  // FINGER: the reduced finger (it must outlive this); DENSITY of its material (kg/m^3).
  ReducedFingerDynamics(ReducedFinger& finger, double density,
                        const TimeIntegrationOptions& integration = {},
                        const NewtonOptions& newton = {});

  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& q_velocity, double t = 0.0);
  // One step of H under the rest lengths LENGTHS (per tendon) with the frame moving as MOTION
  // (its state at the step's end; the rotational forces from the state at its start).
  StepReport step(double h, const Eigen::VectorXd& lengths, const FrameMotion& motion,
                  const Eigen::VectorXd& external = Eigen::VectorXd());
  const MotionState& state() const { return m_stepper->state(); }
  double time() const { return m_stepper->time(); }
  // Finger-frame positions and velocities of every node (3N).
  Eigen::VectorXd positions() const;
  Eigen::VectorXd velocities() const;
  // The lowest COUNT modes of the reduced model about Q under LENGTHS and G_FINGER (the reduced
  // Hessian and M_r; shapes in reduced coordinates).
  VibrationModes modes(const Eigen::VectorXd& q, const Eigen::VectorXd& lengths,
                       const Eigen::Vector3d& g_finger, int count);
  const Eigen::MatrixXd& reduced_mass() const { return m_reduced_mass; }

 private:
  ReducedFinger& m_finger;
  Eigen::SparseMatrix<double> m_mass;  // full consistent mass, lower (3N)
  Eigen::MatrixXd m_reduced_mass;      // Phi^T M Phi
  std::unique_ptr<TimeStepper> m_stepper;
};

}  // namespace softdrone
