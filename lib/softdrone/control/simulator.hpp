#pragma once
// Closed-loop simulation of the quadrotor base with the geometric (or adaptive) controller,
// rotor allocation with saturation, RK4 rigid-body dynamics (2.17), and a carried load.
//
// The load interface (the soft gripper plugs in here): a load has a mass and an inertia about
// the base centre of mass (body frame) that move with the base and are added to the dynamics,
// and a wrench callable giving the remaining pin reactions on the base (force in the world
// frame, torque in the body frame) from the state and the last base acceleration. The callable
// is evaluated once per control step and held (zero-order hold), which is where a quasi-static
// FEM gripper re-solves its equilibrium under gravity and the base acceleration (warm-started).
#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/control/adaptive_controller.hpp"
#include "softdrone/control/geometric_controller.hpp"
#include "softdrone/control/quadrotor_dynamics.hpp"
#include "softdrone/control/rotor_allocation.hpp"
#include "softdrone/trajectory/min_snap.hpp"

namespace softdrone {

struct LoadInput {
  double t = 0.0;
  RigidBodyState state;
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // base p'' (world, m/s^2)
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
};

// What a load that solves for its wrench (the quasi-static FEM gripper) reports per evaluation.
struct LoadSolveInfo {
  bool solved = false;    // the wrench came from an equilibrium solve
  bool converged = true;  // false: the solve failed and the previous wrench is held
  int iterations = 0;     // Newton iterations (worst body)
  double residual = 0.0;  // relative force residual reached (worst body)
  double seconds = 0.0;   // wall time of the solve
};

struct LoadWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // on the base, world frame (N)
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // on the base about its CoM, body (N m)
  LoadSolveInfo solve;
};

struct LoadModel {
  std::string name = "none";
  double mass = 0.0;                                   // kg
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   // kg m^2, about the base CoM, body
  std::function<LoadWrench(const LoadInput&)> wrench;  // empty: no extra wrench
  // A load whose inertia reaches the base through its wrench (the dynamic gripper): the mass
  // and inertia (about the base CoM, body frame) the controller's model adds when it knows the
  // load, not lumped into the integrated plant.
  double carried_mass = 0.0;
  Eigen::Matrix3d carried_inertia = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd points_body;  // optional #points by 3 (body frame) drawn in the VTU series
  // Optional: what the load reports at the end of a run (the FEM load on a reduced model: its
  // certificate, "rom"), merged into the run's JSON.
  std::function<nlohmann::json()> report;
  // Whether runs side by side may share this load: its wrench keeps no state (a point mass, or no
  // load). Otherwise (the FEM gripper: one solver, warm-started from its last answer) COPY, if
  // set, makes an independent load of the same model for a run on another worker.
  bool shareable = false;
  std::function<LoadModel()> copy;
};

// A rigid point mass at OFFSET (body frame, m from the base CoM): its mass and parallel-axis
// inertia are lumped into the base, and the torque of its weight and inertial force,
// mass * offset x R^T (g - p''), is the wrench (the quasi-static reading of the gripper: exact
// for the torque, neglecting the offset's rotational terms in the translational equation).
LoadModel point_mass_load(double mass, const Eigen::Vector3d& offset_body);

enum class ControllerType { geometric, adaptive, feedforward };

struct SimulationConfig {
  RigidBodyParams body;  // the base alone (mass, inertia, gravity, drag)
  RotorConfig rotors;
  ControllerType controller = ControllerType::geometric;
  GeometricGains gains;
  AdaptiveGains adaptive;
  bool controller_knows_load = true;  // the thesis' m in (2.17)-(2.19) is base plus gripper
  // The measured acceleration the controller differentiates its commanded force with, low-pass
  // filtered at this cut-off (first order, Hz; 0: unfiltered). Contact impulses reach the
  // measurement unfiltered and, through the desired attitude's derivatives, the torque command.
  double acceleration_filter_hz = 0.0;
  double control_rate_hz = 100.0;  // 0: control evaluated inside every RK4 stage
  double time_step = 0.001;        // integration step (s); a divisor of the control period
  double duration = 5.0;           // s
  RigidBodyState initial;
  Eigen::Vector3d disturbance_force = Eigen::Vector3d::Zero();   // constant, world (N)
  Eigen::Vector3d disturbance_torque = Eigen::Vector3d::Zero();  // constant, body (N m)
  std::function<FlatReference(double)> reference;
  LoadModel load;
  double divergence_limit = 1e3;  // m: |e_p| beyond this stops the run as diverged
  std::function<bool()> cancel;   // polled every control step; true ends the run as cancelled
};

// diverged: |e_p| left cfg.divergence_limit (or stopped being finite).
enum class SimulationStatus { ok, diverged, cancelled };
const char* to_string(SimulationStatus status);

struct SimulationResult {
  SimulationStatus status = SimulationStatus::ok;
  std::vector<double> time;  // s, one row per recorded control step
  Eigen::MatrixXd position, velocity, rotation, angular_velocity;    // N x 3 (rotation N x 9)
  Eigen::MatrixXd desired_position, desired_velocity, rotor_forces;  // N x 3, N x 3, N x 4
  Eigen::MatrixXd force_estimate, torque_estimate;                   // adaptive; else zeros
  // The load's wrench held over the step from each row's time (world force, body torque about
  // the centre of mass), N x 3; zeros without a load.
  Eigen::MatrixXd load_force, load_torque;
  std::vector<double> error_position, error_velocity, error_rotation, error_omega, thrust;
  std::vector<int> saturated;  // rotors at a limit per step
  int saturated_steps = 0;
  double final_position_error = 0.0;
  double decay_95_time = 0.0;  // s; NaN if the error never stays below 5% of its start
  double max_position_error = 0.0;
  // Load solves (FEM gripper), one entry per control step that evaluated the load.
  std::vector<int> load_iterations, load_converged;
  std::vector<double> load_residual, load_seconds;
  int load_solves = 0, load_failed_solves = 0;
  double load_worst_residual = 0.0;  // over all solves, converged or not
};

// Throws InputError for a non-positive duration or time step, or a missing reference.
SimulationResult simulate(const SimulationConfig& config);

// Every run of CONFIGS, in their order. Side by side on the OpenMP threads when every load
// allows it (shareable, or copied: worker w flies runs w, w + W, ... on a copy of its own made
// before, so the results do not depend on timing; a load with a report stays on one worker, whose
// report covers every run); else one after another. ADVANCE (optional) after each run, one call
// at a time. The first run's exception is rethrown.
std::vector<SimulationResult> simulate_all(const std::vector<SimulationConfig>& configs,
                                           const std::function<void()>& advance = {});

// The first time after which E stays at or below FRACTION of its initial value (of its maximum
// if it starts at zero); NaN if it never does.
double decay_time(const std::vector<double>& time, const std::vector<double>& error,
                  double fraction = 0.05);

// Reference trajectories.
std::function<FlatReference(double)> setpoint_reference(const Eigen::Vector3d& position,
                                                        double yaw = 0.0);
// Lee et al. 2010, case 1: p_d = (0.4 t, 0.4 sin(pi t), 0.6 cos(pi t)), b1d = (cos pi t, sin pi t,
// 0).
std::function<FlatReference(double)> lee2010_case1_reference();
// A minimum-snap trajectory (x, y, z, yaw), held at its end point after its end time.
std::function<FlatReference(double)> trajectory_reference(const PiecewisePolynomial& trajectory);

// The state on the nominal trajectory at REF by differential flatness: p, p', R_d, Omega_d of
// a body with the mass and gravity of MODEL.
RigidBodyState nominal_state(const FlatReference& ref, const RigidBodyParams& model);

}  // namespace softdrone
