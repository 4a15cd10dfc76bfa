// The optimization file reader (load_design_optimization): one step per top-level object.
#include <limits>

#include "softdrone/geometry/design_parameter_registry.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/study/design_optimizer.hpp"
#include "softdrone/study/fem_study_model.hpp"

namespace softdrone {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

void read_objective(JsonReader& root, DesignOptimizationSpec& s) {
  JsonReader objective = root.object("objective");
  const std::string maximize = objective.one_of("maximize", {"workspace_m2", "reach_m"});
  if (maximize == "reach_m") {
    s.objective = DesignObjective::reach_at;
    s.reach_joint1_deg = objective.number("joint1_deg", Range::open(0.0, 180.0));
  }
  objective.finish();
}

// The registry parameters the kinematic optimizer varies: those with a ratio derivative.
std::string kinematic_variable_names() {
  std::string names;
  for (const auto& p : design_parameters()) {
    if (p.ratio_derivative) names += (names.empty() ? "" : ", ") + p.name;
  }
  return names;
}

void read_variables(JsonReader& root, DesignOptimizationSpec& s) {
  auto variables = root.objects("variables");
  if (variables.empty()) root.fail("variables", "an optimization needs at least one variable");
  bool split = false, ratio = false;
  for (auto& v : variables) {
    OptimizationVariable var;
    var.name = v.string("name");
    const DesignParameter* p = find_design_parameter(var.name);
    if (p == nullptr || !p->ratio_derivative) {
      v.fail("name", "\"" + var.name +
                         "\" is not a design variable of the kinematic optimizer; allowed: " +
                         kinematic_variable_names() + " (the total length is fixed)");
    }
    using Kind = DesignParameter::Kind;
    split = split || p->kind == Kind::split_proximal || p->kind == Kind::split_distal;
    ratio = ratio || p->kind == Kind::ratio;
    if (split && ratio) {
      v.fail("name", "segment_split.* and segment_ratios.* variables cannot be combined");
    }
    for (const auto& other : s.variables) {
      if (other.name == var.name) v.fail("name", "variable \"" + var.name + "\" is listed twice");
    }
    var.min = v.number("min");
    var.max = v.number("max", Range{var.min, kInf, true, true});
    v.finish();
    s.variables.push_back(var);
  }
}

void read_constraints(JsonReader& root, DesignOptimizationSpec& s) {
  auto c = root.optional_object("constraints");
  if (!c) return;
  s.longest_rigid_segment_max =
      c->number_or("longest_rigid_segment_max_m", kInf, Range::positive());
  s.metacarpal_min = c->number_or("metacarpal_min_m", 0.0, Range::non_negative());
  s.require_contact = c->boolean_or("require_contact", false);
  s.cutout_margin = c->number_or("cutout_margin_m", 0.001, Range::non_negative());
  c->finish();
}

void read_solver(JsonReader& root, DesignOptimizationSpec& s) {
  if (auto k = root.optional_object("kinematic")) {
    s.reach_samples = k->integer_or("reach_samples", 100, 2, 100000);
    k->finish();
  }
  auto solver = root.optional_object("solver");
  if (!solver) return;
  const std::string method =
      solver->one_of_or("method", "ipopt", {"ipopt", "nlopt-mma", "nlopt-slsqp"});
  s.method = optim::method_from_string(method);
  s.starts = solver->integer_or("starts", 4, 1, 1000);
  s.seed = static_cast<std::uint64_t>(solver->integer_or("seed", 1, 0, 2'000'000'000));
  s.max_iterations = solver->integer_or("max_iterations", 300, 1, 100000);
  s.tolerance = solver->number_or("tolerance", 1e-7, Range::positive());
  solver->finish();
}

void read_fem_refinement(JsonReader& root, DesignOptimizationSpec& s) {
  auto fem = root.optional_object("fem_refinement");
  if (!fem) return;  // the struct's defaults, as with `softdrone optimize --refine-fem`
  // Off unless asked for here or by `softdrone optimize --refine-fem` (it meshes and solves
  // every candidate: minutes at the default resolution).
  s.fem_refinement = fem->boolean_or("enabled", false);
  s.fem_method = optim::method_from_string(fem->one_of_or(
      "method", optim::to_string(kDefaultFemRefinementMethod), {"nlopt-bobyqa", "nlopt-cobyla"}));
  s.fem_max_evaluations = fem->integer_or("max_evaluations", 30, 1, 100000);
  s.fem_time_limit_s = fem->number_or("time_limit_s", 600.0, Range::positive());
  if (fem->has("options")) {
    s.fem_options = fem->raw("options");
    (void)read_fem_objective_options(s.fem_options, root.file());  // InputError names the field
  }
  fem->finish();
}
}  // namespace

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
  read_objective(root, s);
  read_variables(root, s);
  read_constraints(root, s);
  read_solver(root, s);
  read_fem_refinement(root, s);
  if (auto out = root.optional_object("output")) {
    s.design_name = out->string_or("design_name", "");
    out->finish();
  }
  if (s.design_name.empty()) s.design_name = s.name;
  root.finish();
  return s;
}

}  // namespace softdrone
