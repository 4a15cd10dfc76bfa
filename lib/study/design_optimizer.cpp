#include "study/design_optimizer.hpp"

#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>

#include "io/input_error.hpp"
#include "io/json_reader.hpp"
#include "io/log.hpp"
#include "metrics/kinematic_reach.hpp"
#include "optim/gradient_check.hpp"
#include "study/design_writer.hpp"
#include "study/fem_study_model.hpp"
#include "study/sampling.hpp"

namespace softdrone {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFemFailurePenalty = 1.0;  // scaled objective of a failed FEM candidate

std::mutex g_fem_mutex;
FemDesignObjective g_fem_objective = fem_design_objective;

int joint_of(const std::string& name) {
  if (name.size() == 25 && name.rfind("joints[", 0) == 0 && name.substr(8) == "].wedge_angle_deg" &&
      name[7] >= '0' && name[7] <= '2') {
    return name[7] - '0';
  }
  return -1;
}

int ratio_of(const std::string& name) {
  const char* segments[4] = {"metacarpal", "proximal", "medial", "distal"};
  for (int i = 0; i < 4; ++i) {
    if (name == std::string("segment_ratios.") + segments[i]) return i;
  }
  return -1;
}

// The base design in the ratio parameterization of lib/metrics.
RatioFingerParameters base_ratio_parameters(const FingerDesign& d) {
  RatioFingerParameters p;
  p.length = d.length;
  p.palm_width = d.palm_width;
  p.mount_angle = d.mount_angle;
  p.ratios = d.segment_ratios;
  for (std::size_t i = 0; i < 3; ++i) p.joint_ranges[i] = d.joints[i].wedge_angle;
  return p;
}

}  // namespace

void set_fem_design_objective(FemDesignObjective objective) {
  std::lock_guard<std::mutex> lock(g_fem_mutex);
  g_fem_objective = std::move(objective);
}

DesignOptimizationSpec load_design_optimization(const std::filesystem::path& path) {
  JsonReader root = JsonReader::from_file(path);
  DesignOptimizationSpec s;
  s.file = path;
  s.name = root.string_or("name", path.stem().string());
  (void)root.string_or("description", "");
  s.base_design = root.path("base_design");
  if (!std::filesystem::exists(s.base_design)) {
    root.fail("base_design", "no such design file: " + s.base_design.string());
  }
  s.base.finger = load_finger_design(s.base_design);

  JsonReader objective = root.object("objective");
  const std::string maximize = objective.one_of("maximize", {"workspace_m2", "reach_m"});
  if (maximize == "reach_m") {
    s.objective = DesignObjective::reach_at;
    s.reach_joint1_deg = objective.number("joint1_deg", Range::open(0.0, 180.0));
  }
  objective.finish();

  auto variables = root.objects("variables");
  if (variables.empty()) root.fail("variables", "an optimization needs at least one variable");
  bool split = false, ratio = false;
  for (auto& v : variables) {
    OptimizationVariable var;
    var.name = v.string("name");
    const bool kinematic = var.name == "palm_width_m" || var.name == "mount_angle_deg" ||
                           var.name == "segment_split.proximal" ||
                           var.name == "segment_split.distal" || ratio_of(var.name) >= 0 ||
                           joint_of(var.name) >= 0;
    if (!kinematic) {
      v.fail("name",
             "\"" + var.name +
                 "\" is not a design variable of the kinematic optimizer; allowed: "
                 "segment_ratios.metacarpal|proximal|medial|distal, segment_split.proximal|distal, "
                 "palm_width_m, mount_angle_deg, joints[i].wedge_angle_deg (the total length is "
                 "fixed)");
    }
    split = split || var.name.rfind("segment_split.", 0) == 0;
    ratio = ratio || ratio_of(var.name) >= 0;
    if (split && ratio) {
      v.fail("name", "segment_split.* and segment_ratios.* variables cannot be combined");
    }
    for (const auto& other : s.variables) {
      if (other.name == var.name) v.fail("name", "variable \"" + var.name + "\" is listed twice");
    }
    var.min = v.number("min");
    var.max = v.number("max", Range{var.min, std::numeric_limits<double>::infinity(), true, true});
    v.finish();
    s.variables.push_back(var);
  }

  if (auto c = root.optional_object("constraints")) {
    s.longest_rigid_segment_max = c->number_or(
        "longest_rigid_segment_max_m", std::numeric_limits<double>::infinity(), Range::positive());
    s.metacarpal_min = c->number_or("metacarpal_min_m", 0.0, Range::non_negative());
    s.require_contact = c->boolean_or("require_contact", false);
    s.cutout_margin = c->number_or("cutout_margin_m", 0.001, Range::non_negative());
    c->finish();
  }
  if (auto k = root.optional_object("kinematic")) {
    s.reach_samples = k->integer_or("reach_samples", 100, 2, 100000);
    k->finish();
  }
  if (auto solver = root.optional_object("solver")) {
    const std::string method =
        solver->one_of_or("method", "ipopt", {"ipopt", "nlopt-mma", "nlopt-slsqp"});
    s.method = optim::method_from_string(method);
    s.starts = solver->integer_or("starts", 4, 1, 1000);
    s.seed = static_cast<std::uint64_t>(solver->integer_or("seed", 1, 0, 2'000'000'000));
    s.max_iterations = solver->integer_or("max_iterations", 300, 1, 100000);
    s.tolerance = solver->number_or("tolerance", 1e-7, Range::positive());
    solver->finish();
  }
  if (auto fem = root.optional_object("fem_refinement")) {
    // Off unless asked for here or by `softdrone optimize --refine-fem` (it meshes and solves
    // every candidate: minutes at the default resolution).
    s.fem_refinement = fem->boolean_or("enabled", false);
    s.fem_method = optim::method_from_string(
        fem->one_of_or("method", "nlopt-cobyla", {"nlopt-bobyqa", "nlopt-cobyla"}));
    s.fem_max_evaluations = fem->integer_or("max_evaluations", 30, 1, 100000);
    s.fem_time_limit_s = fem->number_or("time_limit_s", 600.0, Range::positive());
    if (fem->has("options")) {
      s.fem_options = fem->raw("options");
      (void)read_fem_objective_options(s.fem_options, path);  // InputError names the field
    }
    fem->finish();
  }
  if (auto out = root.optional_object("output")) {
    s.design_name = out->string_or("design_name", "");
    out->finish();
  }
  if (s.design_name.empty()) s.design_name = s.name;
  root.finish();
  // The base design's values must lie in the variable bounds' span for the first start to make
  // sense; they are clamped, but a base far outside is usually a typo.
  return s;
}

KinematicDesignProblem::KinematicDesignProblem(const DesignOptimizationSpec& spec) : m_spec(spec) {
  const auto& r = spec.base.finger.segment_ratios;
  m_phalanx_sum = r[1] + r[2] + r[3];
  if (std::isfinite(spec.longest_rigid_segment_max)) {
    for (const char* n : {"proximal", "medial", "distal"}) {
      m_constraint_names.push_back(std::string(n) + "_length <= longest_rigid_segment_max");
    }
  }
  for (int i = 0; i < 3; ++i) {
    const std::string j = "joints[" + std::to_string(i) + "]";
    m_constraint_names.push_back(j + " cutout fits the segment before it");
    m_constraint_names.push_back(j + " cutout fits the segment after it");
  }
  m_constraint_names.push_back("tendon attachment beyond the last cutout");
  if (spec.metacarpal_min > 0.0)
    m_constraint_names.push_back("metacarpal_length >= metacarpal_min");
  if (spec.require_contact)
    m_constraint_names.push_back("fingertips touch before the joint limits");
  if (spec.objective == DesignObjective::reach_at) {
    m_constraint_names.push_back("the reach angle comes before the stop");
  }
  const double m0 = metric(base_point());
  m_scale = std::isfinite(m0) && std::abs(m0) > 0.0 ? std::abs(m0) : 1.0;
}

Eigen::VectorXd KinematicDesignProblem::base_point() const {
  Eigen::VectorXd x(dimension());
  for (int k = 0; k < dimension(); ++k) {
    x[k] = parameter_value(m_spec.base, m_spec.variables[static_cast<std::size_t>(k)].name);
  }
  return x;
}

Eigen::VectorXd KinematicDesignProblem::lower() const {
  Eigen::VectorXd v(dimension());
  for (int k = 0; k < dimension(); ++k) v[k] = m_spec.variables[static_cast<std::size_t>(k)].min;
  return v;
}

Eigen::VectorXd KinematicDesignProblem::upper() const {
  Eigen::VectorXd v(dimension());
  for (int k = 0; k < dimension(); ++k) v[k] = m_spec.variables[static_cast<std::size_t>(k)].max;
  return v;
}

namespace {
// The ratio parameters at X and V = d(ratio parameters) / dx (kRatioParameterCount x n).
RatioFingerParameters at(const DesignOptimizationSpec& spec, double phalanx_sum,
                         const Eigen::VectorXd& x, Eigen::MatrixXd& V) {
  RatioFingerParameters p = base_ratio_parameters(spec.base.finger);
  const auto n = static_cast<Eigen::Index>(spec.variables.size());
  V = Eigen::MatrixXd::Zero(kRatioParameterCount, n);
  double split_p = p.ratios[1] / phalanx_sum, split_q = p.ratios[3] / phalanx_sum;
  bool split = false;
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::string& name = spec.variables[static_cast<std::size_t>(k)].name;
    if (name == "palm_width_m") {
      p.palm_width = x[k], V(kRatioPalmWidth, k) = 1.0;
    } else if (name == "mount_angle_deg") {
      p.mount_angle = x[k] * kDeg, V(kRatioMountAngle, k) = kDeg;
    } else if (const int j = joint_of(name); j >= 0) {
      p.joint_ranges[static_cast<std::size_t>(j)] = x[k] * kDeg, V(kRatioJoint1Range + j, k) = kDeg;
    } else if (const int r = ratio_of(name); r >= 0) {
      p.ratios[static_cast<std::size_t>(r)] = x[k], V(kRatioMetacarpal + r, k) = 1.0;
    } else if (name == "segment_split.proximal") {
      split_p = x[k], split = true;
      V(kRatioProximal, k) = phalanx_sum, V(kRatioMedial, k) = -phalanx_sum;
    } else if (name == "segment_split.distal") {
      split_q = x[k], split = true;
      V(kRatioDistal, k) = phalanx_sum, V(kRatioMedial, k) = -phalanx_sum;
    }
  }
  if (split) {
    p.ratios[1] = split_p * phalanx_sum;
    p.ratios[2] = (1.0 - split_p - split_q) * phalanx_sum;
    p.ratios[3] = split_q * phalanx_sum;
  }
  return p;
}
}  // namespace

double KinematicDesignProblem::metric(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const {
  Eigen::MatrixXd V;
  const RatioFingerParameters p = at(m_spec, m_phalanx_sum, x, V);
  try {
    RatioJacobian J;
    const KinematicFinger finger = kinematic_finger(p, &J);
    KinematicVector g;
    double value = 0.0;
    if (m_spec.objective == DesignObjective::workspace) {
      KinematicReachOptions options;
      options.samples = m_spec.reach_samples;
      options.gradients = gradient != nullptr;
      const KinematicReachResult r = kinematic_reach(finger, options);
      value = r.workspace;
      g = r.d_workspace;
    } else {
      finger.validate("optimizer");
      value = reach_at_joint1(finger, m_spec.reach_joint1_deg * kDeg, gradient ? &g : nullptr);
    }
    if (gradient != nullptr) *gradient = V.transpose() * (J.transpose() * g);
    return value;
  } catch (const InputError&) {
    if (gradient != nullptr) gradient->setZero(dimension());
    return kNaN;  // a segment ratio or length <= 0: no finger here
  }
}

double KinematicDesignProblem::objective(const Eigen::VectorXd& x,
                                         Eigen::VectorXd* gradient) const {
  const double m = metric(x, gradient);
  if (gradient != nullptr) *gradient *= -1.0 / m_scale;
  return -m / m_scale;
}

void KinematicDesignProblem::constraints(const Eigen::VectorXd& x, Eigen::VectorXd& values,
                                         Eigen::MatrixXd* jacobian) const {
  Eigen::MatrixXd V;
  const RatioFingerParameters p = at(m_spec, m_phalanx_sum, x, V);
  RatioJacobian J;
  const std::array<double, 4> s = ratio_segment_lengths(p, &J);
  const FingerDesign& d = m_spec.base.finger;
  std::vector<double> g;
  std::vector<KinematicVector> dg;  // in kinematic coordinates
  auto unit = [](int k) {
    KinematicVector e = KinematicVector::Zero();
    e[k] = 1.0;
    return e;
  };
  if (std::isfinite(m_spec.longest_rigid_segment_max)) {
    for (int k = 1; k < 4; ++k) {
      g.push_back(s[static_cast<std::size_t>(k)] - m_spec.longest_rigid_segment_max);
      dg.push_back(unit(k));
    }
  }
  std::array<double, 3> hw{}, dhw{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double half = 0.5 * p.joint_ranges[i], c = std::cos(half);
    hw[i] = d.joints[i].depth * std::tan(half);
    dhw[i] = d.joints[i].depth * 0.5 / (c * c);
  }
  for (int i = 0; i < 3; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    for (int side = 0; side < 2; ++side) {
      g.push_back(2.0 * hw[ui] + m_spec.cutout_margin - s[ui + static_cast<std::size_t>(side)]);
      dg.push_back(2.0 * dhw[ui] * unit(kJoint1Range + i) - unit(i + side));
    }
  }
  g.push_back(hw[2] + d.tendons.tip_inset + m_spec.cutout_margin - s[3]);
  dg.push_back(dhw[2] * unit(kJoint3Range) - unit(kDistalLength));
  if (m_spec.metacarpal_min > 0.0) {
    g.push_back(m_spec.metacarpal_min - (0.5 * p.palm_width + s[0]));
    dg.push_back(-0.5 * unit(kPalmWidth) - unit(kFirstLength));
  }
  if (m_spec.require_contact || m_spec.objective == DesignObjective::reach_at) {
    double stop = kNaN;
    KinematicVector d_stop = KinematicVector::Zero();
    try {
      const KinematicFinger finger = kinematic_finger(p);
      KinematicReachOptions options;
      options.samples = 2;  // the stop does not depend on the curve samples
      options.gradients = jacobian != nullptr;
      const KinematicReachResult r = kinematic_reach(finger, options);
      stop = r.stop_joint1;
      d_stop = r.d_stop_joint1;
    } catch (const InputError&) {
    }
    const double range1 = p.joint_ranges[0];
    if (m_spec.require_contact) {
      // stop / range_1 <= 1 - 1e-3: the fingertips touch before joint 1 reaches its limit.
      g.push_back(std::isfinite(stop) ? stop / range1 - (1.0 - 1e-3) : 1.0);
      dg.push_back(
          std::isfinite(stop)
              ? KinematicVector(d_stop / range1 - stop / (range1 * range1) * unit(kJoint1Range))
              : KinematicVector::Zero());
    }
    if (m_spec.objective == DesignObjective::reach_at) {
      g.push_back(std::isfinite(stop) ? m_spec.reach_joint1_deg * kDeg - stop : 1.0);
      dg.push_back(std::isfinite(stop) ? KinematicVector(-d_stop) : KinematicVector::Zero());
    }
  }
  values.resize(static_cast<Eigen::Index>(g.size()));
  for (std::size_t i = 0; i < g.size(); ++i) values[static_cast<Eigen::Index>(i)] = g[i];
  if (jacobian != nullptr) {
    jacobian->resize(static_cast<Eigen::Index>(g.size()), dimension());
    for (std::size_t i = 0; i < g.size(); ++i) {
      jacobian->row(static_cast<Eigen::Index>(i)) =
          (V.transpose() * (J.transpose() * dg[i])).transpose();
    }
  }
}

optim::Problem KinematicDesignProblem::problem(const Eigen::VectorXd& x0) const {
  optim::Problem p;
  p.x0 = x0;
  p.lower = lower();
  p.upper = upper();
  p.objective = [this](const Eigen::VectorXd& x, Eigen::VectorXd* g) { return objective(x, g); };
  p.num_inequality = constraint_count();
  p.inequality = [this](const Eigen::VectorXd& x, Eigen::VectorXd& v, Eigen::MatrixXd* J) {
    constraints(x, v, J);
  };
  return p;
}

StudyDesign KinematicDesignProblem::design(const Eigen::VectorXd& x) const {
  std::vector<std::string> names;
  std::vector<double> values;
  for (int k = 0; k < dimension(); ++k) {
    names.push_back(m_spec.variables[static_cast<std::size_t>(k)].name);
    values.push_back(x[k]);
  }
  return apply_parameters(m_spec.base, names, values);
}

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
      {"status", status},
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
  const Eigen::VectorXd lo = problem.lower(), hi = problem.upper();
  const Eigen::VectorXd base = problem.base_point().cwiseMax(lo).cwiseMin(hi);
  result.initial_objective = problem.metric(base);
  result.objective_scale = problem.scale();

  // The analytic gradients against central differences at the first start.
  const auto grad = optim::check_gradient(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) { return problem.objective(x, g); }, base,
      1e-6, 1e-8);
  const auto jac = optim::check_jacobian([&](const Eigen::VectorXd& x, Eigen::VectorXd& v,
                                             Eigen::MatrixXd* J) { problem.constraints(x, v, J); },
                                         base, 1e-6, 1e-8);
  result.gradient_check_error = std::max(grad.relative_error, jac.relative_error);
  if (result.gradient_check_error > 1e-4) {
    log_info("warning: gradient check error " + std::to_string(result.gradient_check_error) +
             " at the base design");
  }

  std::vector<Eigen::VectorXd> starts = {base};
  if (spec.starts > 1) {
    for (const auto& u : latin_hypercube(spec.starts - 1, problem.dimension(), spec.seed)) {
      Eigen::VectorXd x(problem.dimension());
      for (int k = 0; k < problem.dimension(); ++k)
        x[k] = lo[k] + (hi[k] - lo[k]) * u[static_cast<std::size_t>(k)];
      starts.push_back(x);
    }
  }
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
  if (result.best_start < 0) {
    result.status = "infeasible";
    result.x = base;
    result.objective = result.initial_objective;
  } else {
    const optim::Summary& s = result.starts[static_cast<std::size_t>(result.best_start)];
    result.status = optim::to_string(s.status);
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
            std::string(spec.objective == DesignObjective::workspace ? "workspace" : "reach") +
            " " + std::to_string(result.objective) + ", status " + result.status + ")");
  }

  // FEM-in-the-loop refinement, derivative-free, from the kinematic optimum.
  if (spec.fem_refinement) {
    FemDesignObjective fem;
    {
      std::lock_guard<std::mutex> lock(g_fem_mutex);
      fem = g_fem_objective;
    }
    if (!fem) {
      result.fem = {
          {"status", "unavailable"},
          {"reason", "no FEM design objective is linked into this build (lib/fem, lib/mesh)"}};
    } else if (!result.feasible) {
      result.fem = {{"status", "skipped"},
                    {"reason", "the kinematic optimization found no feasible design"}};
    } else {
      int failures = 0;
      // The FEM objective defaults to the kinematic one (workspace, or reach at the same angle).
      nlohmann::json fem_options =
          spec.fem_options.is_null() ? nlohmann::json::object() : spec.fem_options;
      if (!fem_options.contains("objective") && spec.objective == DesignObjective::reach_at) {
        fem_options["objective"] = "reach_m";
        fem_options["joint1_deg"] = spec.reach_joint1_deg;
      }
      const double f0 = fem(problem.design(result.x), fem_options);
      const double scale = std::isfinite(f0) && f0 != 0.0 ? std::abs(f0) : 1.0;
      optim::Problem p = problem.problem(result.x);
      p.objective = [&](const Eigen::VectorXd& x, Eigen::VectorXd*) {
        try {
          const double v = fem(problem.design(x), fem_options);
          if (std::isfinite(v)) return -v / scale;
        } catch (const std::exception&) {
          // cannot be built, meshed or solved
        }
        // A failed candidate gets a finite penalty, worse than any design with a positive
        // metric (objective -v / scale <= 0): the derivative-free model steps elsewhere.
        ++failures;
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
      const optim::Summary s = optim::minimize(p, fo);
      nlohmann::json params = nlohmann::json::object();
      for (std::size_t k = 0; k < spec.variables.size(); ++k)
        params[spec.variables[k].name] = s.x[static_cast<Eigen::Index>(k)];
      result.fem = {{"status", optim::to_string(s.status)},
                    {"method", optim::to_string(s.method)},
                    {"initial_fem_objective", f0},
                    {"fem_objective", std::isfinite(s.objective) && s.objective < kFemFailurePenalty
                                          ? -s.objective * scale
                                          : kNaN},
                    {"parameters", params},
                    {"evaluations", s.function_evaluations},
                    {"failed_evaluations", failures},
                    {"time_s", s.time_s}};
      result.evaluations += s.function_evaluations;
      result.fem["objective_name"] = fem_options.value("objective", std::string("workspace_m2"));
      if (std::isfinite(s.objective) && s.objective < kFemFailurePenalty &&
          (!std::isfinite(f0) || -s.objective * scale > f0)) {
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
    }
  }
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace softdrone
