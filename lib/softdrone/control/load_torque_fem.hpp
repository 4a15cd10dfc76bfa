#pragma once
// The FEM gripper as a Theorem 2 load (issue 7): the quasi-static gripper is solved with gravity
// tilted by theta in the body frame (equivalently the base pitched by theta, b_z = [-sin theta,
// 0, cos theta]), and tau_load(theta) is the moment of the pin reaction forces on the base about
// the quadrotor's centre of mass, in the planar sense of increasing theta (minus the world y
// component). m_L is the first moment of the gripper's (lumped) mass below the centre of mass
// at theta = 0. The curve is tabulated on a grid of angles and interpolated (TableLoad).
#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/control/load_torque.hpp"
#include "softdrone/fem/fem_scene.hpp"

namespace softdrone {

struct FemLoadOptions {
  int angles = 31;                        // grid over [-theta_max, theta_max], odd
  double theta_max = 1.5707963267948966;  // rad, <= pi/2
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  // quadrotor CoM, base frame (m)
  // Polled in every Newton iteration: true ends the curve with ComputationError ("cancelled").
  std::function<bool()> cancel;
};

struct FemTorqueCurve {
  std::vector<double> theta;   // rad
  std::vector<double> torque;  // N m
  double first_moment = 0.0;   // m_L, kg m
  double gripper_mass = 0.0;   // kg
  // max over angles of |sum of pin forces - gripper weight| / weight: equilibrium check (on a
  // reduced model it measures how well the basis resolves the pins, not the answer: its torque
  // is the weight's moment).
  double max_force_balance_error = 0.0;
  // max over angles of |pin-reaction torque - gravity torque of the deformed mass| / (m g L):
  // the two must agree at a quasi-static equilibrium.
  double max_torque_balance_error = 0.0;
  bool converged = true;     // every solve converged
  std::string worst_status;  // a non-converged solve's report, if any
  double solve_seconds = 0.0;
  // On the scene's reduced model (FemScene::rom): rom_answer_report over every answer of the
  // curve (each certified by the full model), else null.
  nlohmann::json rom;
};

// Solves SCENE at every grid angle (warm-started outward from theta = 0), on its reduced model
// if it names one (FemScene::rom: a file or "auto"), else on the full FEM.
FemTorqueCurve fem_load_torque_curve(const FemScene& scene, const FemLoadOptions& options = {});

// The curve as a load model; throws ComputationError if a solve did not converge.
std::unique_ptr<TableLoad> make_fem_load_torque(const FemScene& scene,
                                                const FemLoadOptions& options = {},
                                                const std::string& source = "fem");

}  // namespace softdrone
