#pragma once
// Tendon inverse kinematics (thesis Sec. 2.2.2): the four coupled rest lengths l that minimise a
// fingertip objective C(Y(l, X)) of Sec. 2.2.1, with dC/dl = (dY/dl)^T dC/dY by the adjoint of
// the forward model, solved through lib/optim (Ipopt, NLopt L-BFGS or the thesis' gradient
// descent), inside the winch travel [rest_length_min, rest_length_max] of the design.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "ik/fingertip_model.hpp"
#include "ik/grasp_objective.hpp"
#include "optim/optimizer.hpp"

namespace softdrone::ik {

struct IkProblem {
  IkObjective objective = IkObjective::grasp;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // centroid o, world frame (m)
  BaseState base;                                    // drone pose X and acceleration
  Eigen::VectorXd initial_rest_lengths;              // start l0 (m), one per group
  Eigen::VectorXd lower;                             // winch travel (m), one per group
  Eigen::VectorXd upper;
};

struct IkOptions {
  optim::Method method = optim::Method::ipopt;
  // Stationarity tolerance on the projected gradient, relative to the objective's scale: the
  // optimizer gets gradient_tolerance * s / (1 m), s = L^2 for (2.6)/(2.7) and L^4 for (2.8),
  // L = the largest start distance of a fingertip from the target (at least 1 cm).
  double gradient_tolerance = 1e-6;
  int max_iterations = 200;
  double time_limit_s = std::numeric_limits<double>::infinity();
  // The thesis' method (Sec. 2.2.2, footnote 2): learning rate (NaN: 2.5 for an approach
  // objective, 0.25 for grasp), step norm between 1 and 10 cm, Armijo alpha 0.5, beta 0.1.
  double learning_rate = std::numeric_limits<double>::quiet_NaN();
  double min_step_m = 0.01;
  double max_step_m = 0.1;
};

struct IkResult {
  optim::Summary summary;
  // "converged", ... (optim::Status names), or "equilibrium_failed" when the forward model
  // could not be solved at the final lengths.
  std::string status;
  Eigen::VectorXd rest_lengths;  // l* (m), inside [lower, upper]
  Eigen::MatrixXd fingertips;    // F by 3 at l* (world, m)
  double objective = std::numeric_limits<double>::quiet_NaN();
  double initial_objective = std::numeric_limits<double>::quiet_NaN();
  double kkt_error = std::numeric_limits<double>::quiet_NaN();  // projected gradient (C/m)
  int iterations = 0;
  int solves = 0;  // equilibrium solves of the forward model
  double time_s = 0.0;

  bool converged() const { return summary.converged() && status != "equilibrium_failed"; }
  std::string brief_report() const;
};

// The IK's method names: "ipopt" (default), "nlopt" (= "nlopt-lbfgs"), "nlopt-mma",
// "nlopt-slsqp", "thesis" (= "gradient-descent"): the gradient-based methods of lib/optim.
std::vector<std::string> ik_method_names();
// Throws std::invalid_argument listing ik_method_names() for anything else.
optim::Method ik_method_from_string(const std::string& name);

// Throws std::invalid_argument if the sizes in PROBLEM disagree with MODEL or lower > upper.
IkResult solve_tendon_ik(FingertipModel& model, const IkProblem& problem,
                         const IkOptions& options = {});

// C(l) of PROBLEM through MODEL, with dC/dl by the adjoint when GRADIENT is non-null; NaN when
// the forward model fails. The objective handed to the optimizer.
double ik_objective(FingertipModel& model, const IkProblem& problem, const Eigen::VectorXd& l,
                    Eigen::VectorXd* gradient);

}  // namespace softdrone::ik
