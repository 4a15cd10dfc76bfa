#include "softdrone/study/design_fem_refinement.hpp"

#include <cmath>
#include <limits>
#include <mutex>

#include "softdrone/geometry/design_writer.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/study/fem_study_model.hpp"

namespace softdrone {
namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFemFailurePenalty = 1.0;  // scaled objective of a failed FEM candidate

std::mutex g_fem_mutex;
FemDesignObjective g_fem_objective = fem_design_objective;

FemDesignObjective installed_fem_objective() {
  std::lock_guard<std::mutex> lock(g_fem_mutex);
  return g_fem_objective;
}

// The FEM objective defaults to the kinematic one (workspace, or reach at the same angle).
nlohmann::json fem_objective_options(const DesignOptimizationSpec& spec) {
  nlohmann::json options = spec.fem_options.is_null() ? nlohmann::json::object() : spec.fem_options;
  if (!options.contains("objective") && spec.objective == DesignObjective::reach_at) {
    options["objective"] = "reach_m";
    options["joint1_deg"] = spec.reach_joint1_deg;
  }
  return options;
}

nlohmann::json parameters_json(const DesignOptimizationSpec& spec, const Eigen::VectorXd& x) {
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t k = 0; k < spec.variables.size(); ++k)
    params[spec.variables[k].name] = x[static_cast<Eigen::Index>(k)];
  return params;
}

// The kinematic optimum with the values Ipopt left a hair inside a bound put on it: NLopt's
// default initial step is 3/4 of the distance to a bound, so from 1e-10 inside the bound the
// refinement could never move in that variable.
Eigen::VectorXd refinement_start(const KinematicDesignProblem& problem, Eigen::VectorXd x) {
  const Eigen::VectorXd lo = problem.lower(), hi = problem.upper();
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const double near = 1e-6 * (hi[k] - lo[k]);
    if (x[k] - lo[k] < near) x[k] = lo[k];
    if (hi[k] - x[k] < near) x[k] = hi[k];
  }
  return x;
}

// The derivative-free run from the kinematic optimum: the kinematic constraints stay unless the
// method takes bounds only (BOBYQA).
struct FemRun {
  optim::Summary summary;
  double f0 = kNaN;    // the FEM metric at the kinematic optimum
  double scale = 1.0;  // optim objective = -metric / scale
  int failures = 0;
};

FemRun run_fem_refinement(const DesignOptimizationSpec& spec, const KinematicDesignProblem& problem,
                          const Eigen::VectorXd& x0, const FemDesignObjective& fem,
                          const nlohmann::json& options) {
  FemRun run;
  run.f0 = fem(problem.design(x0), options);
  run.scale = std::isfinite(run.f0) && run.f0 != 0.0 ? std::abs(run.f0) : 1.0;
  optim::Problem p = problem.problem(x0);
  p.objective = [&](const Eigen::VectorXd& x, Eigen::VectorXd*) {
    try {
      const double v = fem(problem.design(x), options);
      if (std::isfinite(v)) return -v / run.scale;
    } catch (const std::exception&) {
      // cannot be built, meshed or solved
    }
    // A failed candidate gets a finite penalty, worse than any design with a positive
    // metric (objective -v / scale <= 0): the derivative-free model steps elsewhere.
    ++run.failures;
    return kFemFailurePenalty;
  };
  if (spec.fem_method == optim::Method::nlopt_bobyqa) {
    p.num_inequality = 0;
    p.inequality = nullptr;
  }
  optim::Options fo;
  fo.method = spec.fem_method;
  fo.max_function_evaluations = spec.fem_max_evaluations;
  fo.max_iterations = spec.fem_max_evaluations;
  fo.time_limit_s = spec.fem_time_limit_s;
  fo.parameter_tolerance = 1e-4;
  run.summary = optim::minimize(p, fo);
  return run;
}

// Writes the refined design when it improves on the kinematic optimum's FEM metric.
void write_refined_design(const DesignOptimizationSpec& spec, const KinematicDesignProblem& problem,
                          const std::filesystem::path& out_dir, const FemRun& run,
                          DesignOptimizationResult& result) {
  const optim::Summary& s = run.summary;
  const bool improved = std::isfinite(s.objective) && s.objective < kFemFailurePenalty &&
                        (!std::isfinite(run.f0) || -s.objective * run.scale > run.f0);
  if (!improved) return;
  try {
    StudyDesign d = problem.design(s.x);
    d.finger.name = spec.design_name + "_fem";
    const auto file = out_dir / (spec.design_name + "_fem.json");
    write_finger_design(file, d.finger,
                        "FEM-refined from " + result.design_file.filename().string());
    result.fem["design_file"] = file.string();
  } catch (const InputError& e) {
    result.fem["design_file_error"] = e.what();
  }
}
}  // namespace

void set_fem_design_objective(FemDesignObjective objective) {
  std::lock_guard<std::mutex> lock(g_fem_mutex);
  g_fem_objective = std::move(objective);
}

void refine_with_fem(const DesignOptimizationSpec& spec, const KinematicDesignProblem& problem,
                     const std::filesystem::path& out_dir, DesignOptimizationResult& result) {
  const FemDesignObjective fem = installed_fem_objective();
  if (!fem) {
    result.fem = {{"status", "unavailable"},
                  {"reason",
                   "no FEM design objective is linked into this build (lib/softdrone/fem, "
                   "lib/softdrone/mesh)"}};
    return;
  }
  if (!result.feasible) {
    result.fem = {{"status", "skipped"},
                  {"reason", "the kinematic optimization found no feasible design"}};
    return;
  }
  const nlohmann::json options = fem_objective_options(spec);
  const FemRun run =
      run_fem_refinement(spec, problem, refinement_start(problem, result.x), fem, options);
  const optim::Summary& s = run.summary;
  const bool found = std::isfinite(s.objective) && s.objective < kFemFailurePenalty;
  result.fem = {{"status", optim::to_string(s.status)},
                {"method", optim::to_string(s.method)},
                {"initial_fem_objective", run.f0},
                {"fem_objective", found ? -s.objective * run.scale : kNaN},
                {"parameters", parameters_json(spec, s.x)},
                {"evaluations", s.function_evaluations},
                {"failed_evaluations", run.failures},
                {"time_s", s.time_s}};
  result.evaluations += s.function_evaluations;
  result.fem["objective_name"] = options.value("objective", std::string("workspace_m2"));
  write_refined_design(spec, problem, out_dir, run, result);
}

}  // namespace softdrone
