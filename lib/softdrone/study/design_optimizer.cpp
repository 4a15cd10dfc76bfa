// optimize_design: the kinematic multi-start optimization, then the FEM refinement. The file
// reader is design_optimization_spec.cpp, the problem kinematic_design_problem.cpp.
#include "softdrone/study/design_optimizer.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "softdrone/geometry/design_writer.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/optim/gradient_check.hpp"
#include "softdrone/study/design_fem_refinement.hpp"
#include "softdrone/study/sampling.hpp"

namespace softdrone {
namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The analytic gradients against central differences at POINT (relative error).
double check_gradients(const KinematicDesignProblem& problem, const Eigen::VectorXd& point) {
  const auto grad = optim::check_gradient(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) { return problem.objective(x, g); }, point,
      1e-6, 1e-8);
  const auto jac = optim::check_jacobian([&](const Eigen::VectorXd& x, Eigen::VectorXd& v,
                                             Eigen::MatrixXd* J) { problem.constraints(x, v, J); },
                                         point, 1e-6, 1e-8);
  const double error = std::max(grad.relative_error, jac.relative_error);
  if (error > 1e-4) {
    log_info("warning: gradient check error " + std::to_string(error) + " at the base design");
  }
  return error;
}

// The base design, then starts - 1 Latin-hypercube points inside the bounds.
std::vector<Eigen::VectorXd> start_points(const DesignOptimizationSpec& spec,
                                          const KinematicDesignProblem& problem,
                                          const Eigen::VectorXd& base) {
  const Eigen::VectorXd lo = problem.lower(), hi = problem.upper();
  std::vector<Eigen::VectorXd> starts = {base};
  if (spec.starts <= 1) return starts;
  for (const auto& u : latin_hypercube(spec.starts - 1, problem.dimension(), spec.seed)) {
    Eigen::VectorXd x(problem.dimension());
    for (int k = 0; k < problem.dimension(); ++k)
      x[k] = lo[k] + (hi[k] - lo[k]) * u[static_cast<std::size_t>(k)];
    starts.push_back(x);
  }
  return starts;
}

// Runs every start; the best converged, buildable start wins (result.best_start, -1 if none).
void run_starts(const DesignOptimizationSpec& spec, const KinematicDesignProblem& problem,
                const std::vector<Eigen::VectorXd>& starts, DesignOptimizationResult& result) {
  optim::Options options;
  options.method = spec.method;
  options.gradient_tolerance = spec.tolerance;
  options.constraint_tolerance = 1e-9;
  options.max_iterations = spec.max_iterations;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const optim::Summary s = optim::minimize(problem.problem(starts[k]), options);
    result.iterations += s.iterations;
    result.evaluations += s.function_evaluations;
    bool buildable = std::isfinite(s.objective) && s.constraint_violation <= 1e-7;
    if (buildable) {
      try {
        (void)problem.design(s.x);
      } catch (const InputError&) {
        buildable = false;
      }
    }
    // Prefer converged starts; among them the best objective.
    const double score = buildable ? s.objective - (s.converged() ? 1e3 : 0.0)
                                   : std::numeric_limits<double>::infinity();
    if (score < best) {
      best = score;
      result.best_start = static_cast<int>(k);
    }
    log_info("optimize start " + std::to_string(k) + ": " + s.brief_report());
    result.starts.push_back(s);
  }
}

// The best start's design, written as OUT_DIR/<design_name>.json.
void adopt_best_start(const DesignOptimizationSpec& spec, const KinematicDesignProblem& problem,
                      const std::filesystem::path& out_dir, DesignOptimizationResult& result) {
  const optim::Summary& s = result.starts[static_cast<std::size_t>(result.best_start)];
  result.status = s.status;
  result.feasible = true;
  result.x = s.x;
  result.objective = problem.metric(s.x);
  result.constraint_violation = s.constraint_violation;
  StudyDesign d = problem.design(s.x);
  d.finger.name = spec.design_name;
  result.design = d.finger;
  result.design_file = out_dir / (spec.design_name + ".json");
  write_finger_design(
      result.design_file, d.finger,
      "Optimized by softdrone optimize from " + spec.file.filename().string() + " (" +
          std::string(spec.objective == DesignObjective::workspace ? "workspace" : "reach") + " " +
          std::to_string(result.objective) + ", status " + optim::to_string(result.status) + ")");
}
}  // namespace

nlohmann::json DesignOptimizationResult::to_json(const DesignOptimizationSpec& spec) const {
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t k = 0; k < spec.variables.size(); ++k) {
    params[spec.variables[k].name] = x.size() > 0 ? x[static_cast<Eigen::Index>(k)] : kNaN;
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& s : starts) {
    runs.push_back(
        {{"status", optim::to_string(s.status)},
         {"objective", std::isfinite(s.objective) ? nlohmann::json(-s.objective * objective_scale)
                                                  : nlohmann::json()},
         {"iterations", s.iterations},
         {"evaluations", s.function_evaluations},
         {"constraint_violation", s.constraint_violation},
         {"kkt_error",
          std::isfinite(s.kkt_error) ? nlohmann::json(s.kkt_error) : nlohmann::json()}});
  }
  return {
      {"status", optim::to_string(status)},
      {"feasible", feasible},
      {"objective_name", spec.objective == DesignObjective::workspace ? "workspace_m2" : "reach_m"},
      {"objective", objective},
      {"initial_objective", initial_objective},
      {"parameters", params},
      {"design_file", design_file.string()},
      {"iterations", iterations},
      {"evaluations", evaluations},
      {"time_s", time_s},
      {"gradient_check_error", gradient_check_error},
      {"constraint_violation", constraint_violation},
      {"best_start", best_start},
      {"starts", runs},
      {"fem_refinement", fem}};
}

DesignOptimizationResult optimize_design(const DesignOptimizationSpec& spec,
                                         const std::filesystem::path& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  DesignOptimizationResult result;
  const KinematicDesignProblem problem(spec);
  const Eigen::VectorXd base =
      problem.base_point().cwiseMax(problem.lower()).cwiseMin(problem.upper());
  result.initial_objective = problem.metric(base);
  result.objective_scale = problem.scale();
  result.gradient_check_error = check_gradients(problem, base);
  run_starts(spec, problem, start_points(spec, problem, base), result);
  if (result.best_start < 0) {
    result.status = optim::Status::infeasible;
    result.x = base;
    result.objective = result.initial_objective;
  } else {
    adopt_best_start(spec, problem, out_dir, result);
  }
  if (spec.fem_refinement) refine_with_fem(spec, problem, out_dir, result);
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace softdrone
