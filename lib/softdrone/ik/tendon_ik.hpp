#pragma once
// Tendon inverse kinematics (thesis Sec. 2.2.2): the four coupled rest lengths l that minimise a
// fingertip objective C(Y(l, X)) of Sec. 2.2.1, with dC/dl = (dY/dl)^T dC/dY by the adjoint of
// the forward model, solved through lib/softdrone/optim (Ipopt, NLopt L-BFGS or the thesis'
// gradient descent), inside the winch travel [rest_length_min, rest_length_max] of the design.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "softdrone/ik/fingertip_model.hpp"
#include "softdrone/ik/grasp_objective.hpp"
#include "softdrone/optim/optimizer.hpp"

namespace softdrone::ik {

struct IkProblem {
  IkObjective objective = IkObjective::grasp;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // centroid o, world frame (m)
  BaseState base;                                    // drone pose X and acceleration
  Eigen::VectorXd initial_rest_lengths;              // start l0 (m), one per group
  Eigen::VectorXd lower;                             // winch travel (m), one per group
  Eigen::VectorXd upper;
};

// How the optimizer meets the FEM.
enum class IkStrategy {
  // Model-based trust region (default): at an accepted equilibrium l_k the fingertips are
  // linearised, y(l) ~ y_k + dy/dl (l - l_k) (the rows of dY/dl (2.16), four back-solves of
  // one factor), and the chosen method minimises C of that model over the travel intersected
  // with |l - l_k|_inf <= radius (no FEM solve per evaluation); the equilibrium is solved only
  // at the model's minimiser, started from the same linearisation (Sec. 2.2.2 fn. 3), accepted
  // if C drops by at least a tenth of the predicted decrease, and the radius adapts.
  trust_region,
  // Every objective evaluation is an equilibrium solve (the thesis' own loop). Ipopt and NLopt
  // run on a moving box |l - l_c|_inf <= radius, re-centred while their solution lies on it; the
  // thesis method keeps its own step limit (1-10 cm, Armijo backtracking).
  direct,
};
std::string to_string(IkStrategy strategy);
// "trust-region" or "direct"; throws InputError naming FIELD otherwise.
IkStrategy ik_strategy_from_string(const std::string& name, const std::string& field = "strategy");

struct IkOptions {
  optim::Method method = optim::Method::ipopt;
  IkStrategy strategy = IkStrategy::trust_region;
  // Stationarity tolerance on the projected gradient, relative to the objective's scale: the
  // optimizer gets gradient_tolerance * s / (1 m), s = L^2 for (2.6)/(2.7) and L^4 for (2.8),
  // L = the largest start distance of a fingertip from the target (at least 1 cm).
  double gradient_tolerance = 1e-6;
  // trust_region: stop (status parameter_tolerance) when the model's step is below this (m);
  // the setpoint bytes resolve 1 mm.
  double step_tolerance_m = 1e-7;
  // trust_region: outer iterations (one equilibrium solve each); direct: optimizer iterations.
  int max_iterations = 200;
  double time_limit_s = std::numeric_limits<double>::infinity();
  // Step limit on the rest lengths (max-norm, m): the initial trust-region radius (direct
  // Ipopt/NLopt: the box half-width), the largest it may grow to, and (trust_region) the
  // smallest before the solve stops with status parameter_tolerance.
  double trust_radius_m = 0.004;
  double max_trust_radius_m = 0.02;
  double min_trust_radius_m = 1e-6;
  // trust_region: a trial without equilibrium this close to l* (max-norm, m) ends the solve
  // with status "solvable_edge": C still decreases towards a point the forward model cannot
  // solve (a finger pulled past its range with no self-contact), so l* is as far as the model
  // goes; half the 1 mm setpoint resolution.
  double edge_tolerance_m = 5e-4;
  // The thesis' method (Sec. 2.2.2, footnote 2): learning rate (NaN: 2.5 for an approach
  // objective, 0.25 for grasp), step norm between 1 and 10 cm, Armijo alpha 0.5, beta 0.1.
  double learning_rate = std::numeric_limits<double>::quiet_NaN();
  double min_step_m = 0.01;
  double max_step_m = 0.1;
  // Take up slack before optimizing: a group whose tendons are all slack at l0 (dY/dl = 0 there,
  // (6.20): no gradient, no method would ever shorten it) starts instead just taut, 1 um below
  // the length at which it starts to pull (FingertipModel::taut_lengths), which changes the
  // equilibrium by a 1 um pre-stretch. The calibrated {190, 190, 208, 208} mm of Design 2 leave
  // the flexors 13 mm slack.
  bool take_up_slack = true;

  // False (with a reason in ERROR) for non-positive tolerances, radii or iteration limits.
  bool is_valid(std::string* error) const;
};

// How an IK ended: as its optimizer says (summary.status), or at a limit of the forward model.
enum class IkStatus {
  optimizer,
  // The forward model has no equilibrium at the starting lengths (or, after a direct solve, at
  // the final ones).
  equilibrium_failed,
  // Trust region: the objective still decreases towards lengths within edge_tolerance_m of l*
  // where the model has no equilibrium: a usable l*, not a stationary one.
  solvable_edge,
};

struct IkResult {
  optim::Summary summary;
  IkStatus status = IkStatus::optimizer;
  IkStrategy strategy = IkStrategy::trust_region;
  Eigen::VectorXd initial_rest_lengths;  // l0 as used (clamped into the travel, slack taken up)
  Eigen::VectorXd rest_lengths;          // l* (m), inside [lower, upper]
  Eigen::MatrixXd fingertips;            // F by 3 at l* (world, m)
  double objective = std::numeric_limits<double>::quiet_NaN();
  double initial_objective = std::numeric_limits<double>::quiet_NaN();
  double kkt_error = std::numeric_limits<double>::quiet_NaN();  // projected gradient (C/m)
  double gradient_tolerance = 0.0;  // the absolute tolerance the solver was given (C/m)
  int iterations = 0;
  int solves = 0;         // equilibrium solves of the forward model
  int failed_trials = 0;  // trial points where the forward model found no equilibrium
  double time_s = 0.0;

  bool converged() const { return summary.converged() && status == IkStatus::optimizer; }
  // Converged, or stopped at the edge of what the forward model can solve.
  bool usable() const { return converged() || status == IkStatus::solvable_edge; }
  // The status of the output files: "equilibrium_failed", "solvable_edge", or the optimizer's
  // (optim::Status names: "converged", "max_iterations", ...).
  std::string status_name() const;
  std::string brief_report() const;
};

// The IK's method names: "ipopt" (default), "nlopt" (= "nlopt-lbfgs"), "nlopt-mma",
// "nlopt-slsqp", "thesis" (= "gradient-descent"): the gradient-based methods of
// lib/softdrone/optim.
std::vector<std::string> ik_method_names();
// Throws InputError naming FIELD and listing ik_method_names() for anything else.
optim::Method ik_method_from_string(const std::string& name, const std::string& field = "method");

// Throws std::invalid_argument if the sizes in PROBLEM disagree with MODEL or lower > upper.
IkResult solve_tendon_ik(FingertipModel& model, const IkProblem& problem,
                         const IkOptions& options = {});

// C(l) of PROBLEM through MODEL, with dC/dl by the adjoint when GRADIENT is non-null; NaN when
// the forward model fails. The objective handed to the optimizer.
double ik_objective(FingertipModel& model, const IkProblem& problem, const Eigen::VectorXd& l,
                    Eigen::VectorXd* gradient);

}  // namespace softdrone::ik
