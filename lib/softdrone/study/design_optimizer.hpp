#pragma once
// Design optimization through lib/softdrone/optim (never Ipopt or NLopt directly): maximise the
// kinematic workspace (or the reach at a chosen joint-1 angle) of a finger over its segment
// ratios, palm width and cutout (wedge) angles, at fixed total length, subject to
//   - proximal, medial, distal <= longest_rigid_segment_max (adaptability, Sec. 3.2.1),
//   - optionally metacarpal length >= metacarpal_min (the tendon-force proxy),
//   - the cutout inequalities of validate_finger_design (each cutout inside its two segments,
//     neighbours not overlapping, the tendon attachment beyond the last cutout) with a margin,
//   - optionally the fingertips touching before the joint limits (require_contact),
//   - joint-range bounds (variable bounds).
// The kinematic model stops at fingertip contact, so the workspace is the area swept until the
// opposing fingertips touch. Gradients are analytic (lib/softdrone/metrics) through the chain rule
// of the ratio parameterization, checked by finite differences at the start. Multi-start: the base
// design, then Latin-hypercube starts inside the bounds.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/metrics/kinematic_reach.hpp"
#include "softdrone/optim/optimizer.hpp"
#include "softdrone/study/design_parameters.hpp"

namespace softdrone {

struct DesignParameter;

// The FEM refinement's method unless the file's fem_refinement.method says otherwise: COBYLA,
// which keeps the kinematic constraints (BOBYQA takes bounds only).
inline constexpr optim::Method kDefaultFemRefinementMethod = optim::Method::nlopt_cobyla;

struct OptimizationVariable {
  std::string name;  // a registry parameter with a ratio derivative (design_parameter_registry)
  double min = 0.0;
  double max = 0.0;
};

enum class DesignObjective { workspace, reach_at };

struct DesignOptimizationSpec {
  std::string name;
  std::filesystem::path file;
  std::filesystem::path base_design;
  StudyDesign base;
  DesignObjective objective = DesignObjective::workspace;
  double reach_joint1_deg = 0.0;  // reach_at only
  std::vector<OptimizationVariable> variables;
  double longest_rigid_segment_max = std::numeric_limits<double>::infinity();  // m
  double metacarpal_min = 0.0;  // m (0: no constraint)
  bool require_contact = false;
  double cutout_margin = 0.001;  // m
  int reach_samples = 100;
  optim::Method method = optim::Method::ipopt;
  int starts = 4;
  std::uint64_t seed = 1;
  int max_iterations = 300;
  double tolerance = 1e-7;
  std::string design_name;
  // FEM-in-the-loop refinement (derivative-free, remeshing each candidate).
  bool fem_refinement = false;
  optim::Method fem_method = kDefaultFemRefinementMethod;
  int fem_max_evaluations = 30;
  double fem_time_limit_s = 600.0;
  nlohmann::json fem_options;  // passed to the FEM refinement model
};

// Reads and validates an optimization file (strict; InputError names file and field).
DesignOptimizationSpec load_design_optimization(const std::filesystem::path& path);

// The kinematic problem of a spec: objective (minimised: -metric / scale) and constraints
// g(x) <= 0 over the variable vector x (in the variables' own units).
class KinematicDesignProblem {
 public:
  explicit KinematicDesignProblem(const DesignOptimizationSpec& spec);

  int dimension() const { return static_cast<int>(m_spec.variables.size()); }
  Eigen::VectorXd base_point() const;  // the base design's variable values
  Eigen::VectorXd lower() const;
  Eigen::VectorXd upper() const;
  // The maximised metric (m^2 or m) at X, and its gradient; NaN where the model cannot be
  // evaluated (a segment ratio <= 0).
  double metric(const Eigen::VectorXd& x, Eigen::VectorXd* gradient = nullptr) const;
  double objective(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const;
  double scale() const { return m_scale; }  // objective = -metric / scale
  int constraint_count() const { return static_cast<int>(m_constraint_names.size()); }
  const std::vector<std::string>& constraint_names() const { return m_constraint_names; }
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& values,
                   Eigen::MatrixXd* jacobian) const;
  optim::Problem problem(const Eigen::VectorXd& x0) const;
  // The design at X, validated (InputError if it cannot be built).
  StudyDesign design(const Eigen::VectorXd& x) const;

 private:
  // The ratio parameters at X (no checks: the optimizer evaluates everywhere).
  RatioFingerParameters ratio_parameters(const Eigen::VectorXd& x) const;

  const DesignOptimizationSpec& m_spec;
  std::vector<const DesignParameter*> m_parameters;  // of the variables
  Eigen::MatrixXd m_ratio_derivative;                // d(ratio parameters) / dx, constant in x
  double m_scale = 1.0;
  std::vector<std::string> m_constraint_names;
};

struct DesignOptimizationResult {
  // The best start's status, or infeasible when no start met the constraints.
  optim::Status status = optim::Status::infeasible;
  // Whether the best start converged (by any of the optimizer's convergence tests).
  bool converged() const {
    return status == optim::Status::converged || status == optim::Status::function_tolerance ||
           status == optim::Status::parameter_tolerance;
  }
  bool feasible = false;
  Eigen::VectorXd x;
  double objective = 0.0;          // the maximised metric at x
  double initial_objective = 0.0;  // at the base design
  double objective_scale = 1.0;    // the starts' optim objectives are -metric / scale
  int iterations = 0;              // summed over starts
  int evaluations = 0;             // summed over starts
  double time_s = 0.0;
  double gradient_check_error = 0.0;  // relative, objective and constraints at the base point
  double constraint_violation = 0.0;
  std::vector<optim::Summary> starts;
  int best_start = -1;
  FingerDesign design;
  std::filesystem::path design_file;
  nlohmann::json fem;  // FEM refinement report (status "unavailable" when not linked)
  nlohmann::json to_json(const DesignOptimizationSpec& spec) const;
};

// The FEM objective of the refinement: a scalar to MAXIMISE for the design, or NaN if the
// design cannot be meshed or solved. Installed by the FEM-aware layer when available.
using FemDesignObjective =
    std::function<double(const StudyDesign& design, const nlohmann::json& options)>;
void set_fem_design_objective(FemDesignObjective objective);

// Runs the kinematic multi-start optimization (and the FEM refinement when requested and
// available); writes OUT_DIR/<design_name>.json (a design file) and returns the result.
DesignOptimizationResult optimize_design(const DesignOptimizationSpec& spec,
                                         const std::filesystem::path& out_dir);

}  // namespace softdrone
