#pragma once
// The quasi-static FEM soft gripper as a simulator load (thesis Sec. 2.3.2, Fig. 2-3): at each
// control step the gripper is solved in equilibrium in the body frame (base at MOUNT) under the
// effective gravity R^T (g - a) of the base acceleration a (warm-started from the previous
// body-frame equilibrium; the same equilibrium as at the drone's world pose, carried rigidly),
// and the reactions of its pin springs (force kappa (y_i - x_i) on the base at
// every pin point x_i) are applied to the drone. The gripper's mass and rest-shape inertia are
// lumped into the base (as for point_mass_load), so the returned force is the pin resultant
// minus m_L (g - a) (zero at exact equilibrium) and the torque is the full pin moment about the
// base centre of mass, in the body frame. Tendon rest lengths follow SCHEDULE open loop.
// On the scene's reduced model (FemScene::rom: a file or "auto") the same wrench comes from the
// weight of the deformed mass (equal to the pin reactions at any equilibrium), every 100th
// answer and the last are certified by the full model, and LoadModel::report gives the worst.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>

#include "softdrone/control/simulator.hpp"
#include "softdrone/fem/fem_scene.hpp"

namespace softdrone {

struct FemLoadStats {
  int solves = 0;
  int failed_solves = 0;   // not converged: the previous wrench is kept
  double tolerance = 0.0;  // the relative Newton tolerance used (after FORCE_SCALE)
  int newton_iterations = 0;
  double solve_seconds = 0.0;
  double worst_residual = 0.0;  // relative force residual, over all solves
  std::string last_failure;     // SolveSummary::report() of the last failed solve
};

// MOUNT: the gripper (scene base) frame in the drone body frame. SCHEDULE: rest lengths (one per
// group, m) at time t; empty: the scene's rest lengths. STATS (optional) is filled as it runs.
// FORCE_SCALE (N, optional): the force the coupling's accuracy is measured against, e.g. the
// drone's weight. The FEM's criterion is relative to the gripper's own loads (docs/fem.md); for
// a very light gripper (Fig. 4-2, rho = 1e-2) that is ~1e-5 N and the round-off of the pin
// springs (kappa * 1e-16 * |x|, ~1e-12 N) sits above tolerance * load: Newton then stalls at
// the iteration limit on an answer that is exact for the drone. With FORCE_SCALE the relative
// tolerance is applied to max(gripper weight, FORCE_SCALE) instead (never tighter).
LoadModel fem_gripper_load(const FemScene& scene, const Eigen::Isometry3d& mount,
                           std::function<Eigen::VectorXd(double)> schedule = {},
                           std::shared_ptr<FemLoadStats> stats = nullptr, double force_scale = 0.0);

// A piecewise-linear tendon schedule through (TIMES[k], REST_LENGTHS.row(k)), held at the ends
// (thesis Sec. 2.2.4: linear interpolation to l*(t_a), then to l*(t_g), then constant).
std::function<Eigen::VectorXd(double)> linear_schedule(std::vector<double> times,
                                                       Eigen::MatrixXd rest_lengths);

}  // namespace softdrone
