#include "softdrone/study/study_spec.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "softdrone/geometry/design_parameter_registry.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/study/sampling.hpp"

namespace softdrone {
namespace {

std::uint64_t fnv1a(const std::string& text, std::uint64_t hash = 1469598103934665603ull) {
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string angle_column(double deg) {
  std::ostringstream out;
  out << "reach_" << deg << "deg_m";
  return out.str();
}

constexpr long long kMaxSamples = 100'000'000;

// The grasp model's parameters (study/grasp_study_model.hpp).
const std::vector<std::string> kGraspParameters = {"trial",
                                                   "start.x",
                                                   "start.y",
                                                   "start.z",
                                                   "grasp_speed_m_s",
                                                   "repeat",
                                                   "gripper.youngs_modulus",
                                                   "gripper.winch_speed_m_s"};

std::string check_grasp_parameter_name(const std::string& name) {
  if (std::find(kGraspParameters.begin(), kGraspParameters.end(), name) != kGraspParameters.end())
    return "";
  std::string allowed;
  for (const auto& n : kGraspParameters) allowed += " " + n;
  return "unknown parameter \"" + name + "\" of the grasp model; allowed:" + allowed;
}

// One "parameters" entry: a registry name with explicit values or a range (grid levels).
StudyParameter read_parameter(JsonReader& p, const StudySpec& spec) {
  StudyParameter param;
  param.name = p.string("name");
  const std::string problem = spec.model == StudyModel::grasp
                                  ? check_grasp_parameter_name(param.name)
                                  : check_parameter_name(param.name);
  if (!problem.empty()) p.fail("name", problem);
  for (const auto& other : spec.parameters) {
    if (other.name == param.name)
      p.fail("name", "parameter \"" + param.name + "\" is varied twice");
  }
  if (p.has("values")) {
    if (p.has("min") || p.has("max") || p.has("levels")) {
      p.fail("values", "give either values, or min and max (with levels for a grid)");
    }
    param.levels = p.numbers("values");
    if (param.levels.empty()) p.fail("values", "needs at least one value");
    param.min = *std::min_element(param.levels.begin(), param.levels.end());
    param.max = *std::max_element(param.levels.begin(), param.levels.end());
  } else {
    param.min = p.number("min");
    param.max =
        p.number("max", Range{param.min, std::numeric_limits<double>::infinity(), false, true});
    if (spec.sampling == SamplingMethod::grid) {
      const int n = p.integer("levels", 1, 100'000);
      if (n == 1 && param.max != param.min) p.fail("levels", "one level needs min == max");
      for (int i = 0; i < n; ++i) {
        param.levels.push_back(n == 1 ? param.min
                                      : param.min + (param.max - param.min) * i / (n - 1));
      }
    } else if (p.has("levels")) {
      p.fail("levels",
             "levels apply to grid sampling; latin_hypercube and sobol sample [min, max]");
    }
  }
  p.finish();
  return param;
}

// The parameter values of every sample, in index order (grid, or LHS / Sobol points mapped onto
// the ranges; explicit levels picked by the point's stratum).
void make_samples(JsonReader& root, StudySpec& spec) {
  const int dims = static_cast<int>(spec.parameters.size());
  if (spec.sampling == SamplingMethod::grid) {
    long long total = 1;
    std::vector<int> counts;
    for (const auto& p : spec.parameters) {
      total *= static_cast<long long>(p.levels.size());
      if (total > kMaxSamples) root.fail("parameters", "the grid has more than 1e8 samples");
      counts.push_back(static_cast<int>(p.levels.size()));
    }
    spec.sample_count = static_cast<int>(total);
    for (const auto& row : full_grid(counts)) {
      std::vector<double> values;
      for (int j = 0; j < dims; ++j) {
        values.push_back(spec.parameters[static_cast<std::size_t>(j)]
                             .levels[static_cast<std::size_t>(row[static_cast<std::size_t>(j)])]);
      }
      spec.samples.push_back(std::move(values));
    }
  } else {
    if (spec.sampling == SamplingMethod::sobol && dims > kSobolMaxDimension) {
      root.fail("parameters", "sobol sampling supports at most " +
                                  std::to_string(kSobolMaxDimension) + " parameters, got " +
                                  std::to_string(dims));
    }
    const auto unit = spec.sampling == SamplingMethod::sobol
                          ? sobol_points(spec.sample_count, dims, spec.seed)
                          : latin_hypercube(spec.sample_count, dims, spec.seed);
    for (const auto& u : unit) {
      std::vector<double> values;
      for (int j = 0; j < dims; ++j) {
        const auto& p = spec.parameters[static_cast<std::size_t>(j)];
        const double uj = u[static_cast<std::size_t>(j)];
        if (!p.levels.empty()) {
          // Explicit levels: the stratum of u picks one level.
          const auto n = p.levels.size();
          values.push_back(
              p.levels[std::min(n - 1, static_cast<std::size_t>(uj * static_cast<double>(n)))]);
        } else {
          values.push_back(p.min + (p.max - p.min) * uj);
        }
      }
      spec.samples.push_back(std::move(values));
    }
  }
}

StudyMetric read_metric_name(const nlohmann::json& name, const std::string& field,
                             const StudySpec& spec) {
  const std::vector<std::pair<std::string, MetricKind>> design_metrics = {
      {"workspace_m2", MetricKind::workspace},
      {"longest_rigid_segment_m", MetricKind::longest_rigid_segment},
      {"tendon_force_proxy_per_m", MetricKind::tendon_force_proxy},
      {"closing_angle_deg", MetricKind::closing_angle},
      {"fingertip_stiffness_n_per_m", MetricKind::fingertip_stiffness},
      {"closing_tension_n", MetricKind::closing_tension}};
  const std::vector<std::pair<std::string, MetricKind>> grasp_metrics = {
      {"success", MetricKind::grasp_success},
      {"post_grasp_failure", MetricKind::post_grasp_failure},
      {"outcome_code", MetricKind::grasp_outcome},
      {"object_lift_m", MetricKind::object_lift},
      {"max_penetration_m", MetricKind::max_penetration},
      {"max_contact_force_n", MetricKind::max_contact_force},
      {"min_gap_m", MetricKind::min_gap}};
  const auto& metric_names = spec.model == StudyModel::grasp ? grasp_metrics : design_metrics;
  const std::filesystem::path& path = spec.file;
  if (!name.is_string()) throw InputError(path, field, "expected a metric name string");
  const std::string n = name.get<std::string>();
  StudyMetric m;
  m.column = n;
  const auto found = std::find_if(metric_names.begin(), metric_names.end(),
                                  [&](const auto& entry) { return entry.first == n; });
  if (found == metric_names.end()) {
    std::string allowed;
    for (const auto& a : metric_names) allowed += " " + a.first;
    throw InputError(
        path, field,
        "unknown metric \"" + n + "\" of the " + to_string(spec.model) +
            " model; allowed:" + allowed +
            (spec.model == StudyModel::grasp ? "" : " (reach angles go into reach_at_deg)"));
  }
  m.kind = found->second;
  if ((m.kind == MetricKind::fingertip_stiffness || m.kind == MetricKind::closing_tension) &&
      spec.model == StudyModel::kinematic) {
    throw InputError(path, field, "\"" + n + "\" needs \"model\": \"fem\"");
  }
  for (const auto& other : spec.metrics) {
    if (other.column == n) throw InputError(path, field, "metric \"" + n + "\" is listed twice");
  }
  return m;
}

// Metrics: named columns, then one reach column per angle.
void read_metrics(JsonReader& root, StudySpec& spec) {
  const auto names = root.has("metrics") ? root.raw("metrics") : nlohmann::json::array();
  if (!names.is_array()) root.fail("metrics", "expected a list of metric names");
  for (std::size_t k = 0; k < names.size(); ++k) {
    spec.metrics.push_back(read_metric_name(names[k], "metrics[" + std::to_string(k) + "]", spec));
  }
  if (root.has("reach_at_deg")) {
    if (spec.model == StudyModel::grasp)
      root.fail("reach_at_deg", "not a metric of the grasp model");
    for (double a : root.numbers("reach_at_deg", Range::closed(0.0, 180.0))) {
      StudyMetric m;
      m.kind = MetricKind::reach_at;
      m.angle_deg = a;
      m.column = angle_column(a);
      for (const auto& other : spec.metrics) {
        if (other.column == m.column) root.fail("reach_at_deg", "angle listed twice");
      }
      spec.metrics.push_back(m);
    }
  }
  if (spec.metrics.empty())
    root.fail("metrics", "a study needs at least one metric (or reach_at_deg)");
}

// The model's own options: kinematic, fem, the time limit, synthetic.
void read_model_options(JsonReader& root, StudySpec& spec) {
  if (auto kin = root.optional_object("kinematic")) {
    spec.reach_samples = kin->integer_or("reach_samples", 100, 2, 1'000'000);
    spec.joint1_max_deg = kin->number_or("joint1_max_deg", 0.0, Range::closed(0.0, 180.0));
    kin->finish();
  }
  if (auto fem = root.optional_object("fem")) {
    if (spec.model != StudyModel::fem) root.fail("fem", "applies only to \"model\": \"fem\"");
    read_fem_reach_options(*fem, spec.fem);
    fem->finish();
  }
  spec.time_limit_s = root.number_or("time_limit_s", 60.0, Range::positive());
  if (auto grasp = root.optional_object("grasp")) {
    if (spec.model != StudyModel::grasp) root.fail("grasp", "applies only to \"model\": \"grasp\"");
    if (grasp->has("jitter_m")) {
      const std::vector<double> j = grasp->numbers("jitter_m", Range::non_negative());
      if (j.size() != 3) grasp->fail("jitter_m", "expected 3 numbers (m, per axis)");
      for (int k = 0; k < 3; ++k)
        spec.grasp_jitter_m[static_cast<std::size_t>(k)] = j[static_cast<std::size_t>(k)];
    }
    spec.grasp_seed = static_cast<std::uint64_t>(grasp->integer_or("seed", 0, 0, 2'000'000'000));
    if (grasp->has("rom")) {
      // One file or a list (one per finger the study flies, e.g. per modulus), or "auto".
      const nlohmann::json& rom = grasp->raw("rom");
      if (rom.is_string() && rom.get<std::string>() == "auto") {
        spec.grasp_rom_auto = true;
      } else if (rom.is_string()) {
        spec.grasp_roms.push_back(grasp->resolve(rom.get<std::string>()));
      } else if (rom.is_array() && !rom.empty() &&
                 std::all_of(rom.begin(), rom.end(), [](const auto& v) { return v.is_string(); })) {
        for (const auto& v : rom) spec.grasp_roms.push_back(grasp->resolve(v.get<std::string>()));
      } else {
        grasp->fail("rom", "expected \"auto\", a reduced model file or a non-empty list of them");
      }
      for (const auto& file : spec.grasp_roms)
        if (!std::filesystem::exists(file))
          grasp->fail("rom", "no such reduced model file: " + file.string());
    }
    grasp->finish();
  }
  if (auto syn = root.optional_object("synthetic")) {
    if (spec.model != StudyModel::synthetic)
      root.fail("synthetic", "applies only to \"model\": \"synthetic\"");
    spec.synthetic_delay_s = syn->number_or("delay_s", 0.0, Range::closed(0.0, 10.0));
    if (syn->has("hang_samples")) {
      for (int i : syn->indices("hang_samples", 0, spec.sample_count - 1))
        spec.synthetic_hang.push_back(i);
    }
    syn->finish();
  }
}

// Summary options: checked against the parameters and metrics of this study.
void read_summary(JsonReader& root, StudySpec& spec) {
  if (auto summary = root.optional_object("summary")) {
    auto check_param = [&](JsonReader& r, const std::string& key) {
      const std::string v = r.string(key);
      for (const auto& p : spec.parameters) {
        if (p.name == v) return v;
      }
      r.fail(key, "\"" + v + "\" is not a varied parameter of this study");
    };
    auto check_metric = [&](JsonReader& r, const std::string& key) {
      const std::string v = r.string(key);
      for (const auto& m : spec.metrics) {
        if (m.column == v) return v;
      }
      r.fail(key, "\"" + v + "\" is not a metric of this study");
    };
    if (auto heat = summary->optional_object("heat_map")) {
      spec.heat_x = check_param(*heat, "x");
      spec.heat_y = check_param(*heat, "y");
      spec.heat_value = check_metric(*heat, "value");
      heat->finish();
    }
    if (auto map = summary->optional_object("outcome_map")) {
      if (spec.model != StudyModel::grasp)
        summary->fail("outcome_map", "applies only to \"model\": \"grasp\"");
      spec.outcome_x = check_param(*map, "x");
      spec.outcome_y = check_param(*map, "y");
      if (map->has("panels")) spec.outcome_panels = check_param(*map, "panels");
      map->finish();
    }
    if (auto rates = summary->optional_object("rates")) {
      if (spec.model != StudyModel::grasp)
        summary->fail("rates", "applies only to \"model\": \"grasp\"");
      spec.rates_x = check_param(*rates, "x");
      if (rates->has("group")) spec.rates_group = check_param(*rates, "group");
      rates->finish();
    }
    const bool has_outcome =
        std::any_of(spec.metrics.begin(), spec.metrics.end(),
                    [](const StudyMetric& m) { return m.kind == MetricKind::grasp_outcome; });
    if ((!spec.outcome_x.empty() || !spec.rates_x.empty()) && !has_outcome)
      summary->fail(spec.outcome_x.empty() ? "rates" : "outcome_map",
                    "needs the metric \"outcome_code\"");
    if (auto pareto = summary->optional_object("pareto")) {
      spec.pareto_maximize = check_metric(*pareto, "maximize");
      spec.pareto_minimize = check_metric(*pareto, "minimize");
      pareto->finish();
    }
    if (summary->has("reference_designs")) {
      const auto& refs = summary->raw("reference_designs");
      if (!refs.is_array()) summary->fail("reference_designs", "expected a list of design files");
      for (const auto& r : refs) {
        if (!r.is_string()) summary->fail("reference_designs", "expected a list of design files");
        const auto p = summary->resolve(r.get<std::string>());
        if (!std::filesystem::exists(p)) {
          summary->fail("reference_designs", "no such design file: " + p.string());
        }
        spec.reference_designs.push_back(p);
      }
    }
    summary->finish();
  }
}

// The grasp model's trial files: "trials" (a list; the parameter "trial" indexes it) or "trial".
void read_grasp_trials(JsonReader& root, StudySpec& spec) {
  if (root.has("base_design")) root.fail("base_design", "the grasp model's gripper is its trials'");
  if (root.has("trials") == root.has("trial"))
    root.fail("trials",
              "give exactly one of \"trial\" (a grasp trial file) and \"trials\" (a list)");
  std::vector<std::string> names;
  if (root.has("trial")) {
    names.push_back(root.string("trial"));
  } else {
    const nlohmann::json& list = root.raw("trials");
    if (!list.is_array() || list.empty()) root.fail("trials", "expected a list of trial files");
    for (const auto& t : list) {
      if (!t.is_string()) root.fail("trials", "expected a list of trial files");
      names.push_back(t.get<std::string>());
    }
  }
  for (const auto& n : names) {
    const std::filesystem::path p = root.resolve(n);
    if (!std::filesystem::exists(p))
      root.fail(root.has("trial") ? "trial" : "trials", "no such trial file: " + p.string());
    spec.grasp_trials.push_back(p);
  }
}

// The grasp model's parameter values: trial indices into the trials, whole repeat numbers.
void check_grasp_parameters(JsonReader& root, const StudySpec& spec) {
  bool has_trial = false;
  for (const StudyParameter& p : spec.parameters) {
    const bool trial = p.name == "trial";
    has_trial = has_trial || trial;
    if (!trial && p.name != "repeat") continue;
    if (p.levels.empty())
      root.fail("parameters", "\"" + p.name + "\" takes explicit \"values\" (whole numbers)");
    for (const double v : p.levels) {
      const bool whole = v == std::round(v) && v >= 0.0;
      if (!whole || (trial && v >= static_cast<double>(spec.grasp_trials.size())))
        root.fail("parameters", "\"" + p.name + "\" value " + std::to_string(v) + " is not " +
                                    (trial ? "an index into \"trials\" (0 to " +
                                                 std::to_string(spec.grasp_trials.size() - 1) + ")"
                                           : "a whole number >= 0"));
    }
  }
  if (spec.grasp_trials.size() > 1 && !has_trial)
    root.fail("parameters", "several \"trials\" need the parameter \"trial\" to pick one");
}

std::string hex16(std::uint64_t hash) {
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0') << hash;
  return hex.str();
}

// The fingerprint ignores the summary options: changing a plot must not invalidate results.
std::string fingerprint(const nlohmann::json& json, const StudySpec& spec) {
  nlohmann::json content = json;
  content.erase("summary");
  content.erase("description");
  std::uint64_t hash = fnv1a(content.dump());
  if (!spec.base_design.empty()) hash = fnv1a(read_text(spec.base_design), hash);
  for (const auto& trial : spec.grasp_trials) hash = fnv1a(read_text(trial), hash);
  for (const auto& rom : spec.grasp_roms) hash = fnv1a(read_text(rom), hash);
  return hex16(hash);
}

}  // namespace

void use_grasp_roms(StudySpec& spec, const std::vector<std::filesystem::path>& files) {
  if (spec.model != StudyModel::grasp)
    throw InputError("--rom: reduced models apply only to a study of \"model\": \"grasp\"");
  if (files.size() == 1 && files.front() == "auto") {
    spec.grasp_rom_auto = true;
    spec.grasp_roms.clear();
    spec.fingerprint = hex16(fnv1a("auto", fnv1a(spec.fingerprint)));
    return;
  }
  for (const auto& file : files)
    if (!std::filesystem::exists(file))
      throw InputError("--rom: no such reduced model file: " + file.string());
  spec.grasp_rom_auto = false;
  spec.grasp_roms = files;
  std::uint64_t hash = fnv1a(spec.fingerprint);
  for (const auto& rom : files) hash = fnv1a(read_text(rom), hash);
  spec.fingerprint = hex16(hash);
}

const char* to_string(StudyModel model) {
  switch (model) {
    case StudyModel::kinematic:
      return "kinematic";
    case StudyModel::fem:
      return "fem";
    case StudyModel::synthetic:
      return "synthetic";
    case StudyModel::grasp:
      return "grasp";
  }
  return "?";
}

const char* to_string(SamplingMethod method) {
  switch (method) {
    case SamplingMethod::grid:
      return "grid";
    case SamplingMethod::latin_hypercube:
      return "latin_hypercube";
    case SamplingMethod::sobol:
      return "sobol";
  }
  return "?";
}

std::vector<std::string> StudySpec::parameter_names() const {
  std::vector<std::string> names;
  for (const auto& p : parameters) names.push_back(p.name);
  return names;
}

std::vector<std::string> StudySpec::metric_columns() const {
  std::vector<std::string> columns;
  for (const auto& m : metrics) columns.push_back(m.column);
  return columns;
}

StudySpec load_study(const std::filesystem::path& path) {
  JsonReader probe = JsonReader::from_file(path);  // parse errors name the file
  std::ifstream in(path);
  nlohmann::json json;
  in >> json;
  return load_study_json(json, path);
}

StudySpec load_study_json(const nlohmann::json& json, const std::filesystem::path& path) {
  JsonReader root(json, path);
  StudySpec spec;
  spec.file = path;
  spec.source_json = json.dump();
  spec.name = root.string_or("name", path.stem().string());
  (void)root.string_or("description", "");
  const std::string model =
      root.one_of_or("model", "kinematic", {"kinematic", "fem", "synthetic", "grasp"});
  spec.model = model == "fem"         ? StudyModel::fem
               : model == "synthetic" ? StudyModel::synthetic
               : model == "grasp"     ? StudyModel::grasp
                                      : StudyModel::kinematic;
  if (spec.model == StudyModel::grasp) {
    read_grasp_trials(root, spec);
  } else {
    spec.base_design = root.path("base_design");
    if (!std::filesystem::exists(spec.base_design)) {
      root.fail("base_design", "no such design file: " + spec.base_design.string());
    }
    spec.base.finger = load_finger_design(spec.base_design);
  }

  if (spec.model == StudyModel::grasp && root.has("material"))
    root.fail("material",
              "the grasp model's gripper material is its trials' (vary "
              "gripper.youngs_modulus)");
  if (auto material = root.optional_object("material")) {
    // The keys are the registry's material.* entries, with their bounds.
    for (const char* key : {"youngs_modulus", "poisson_ratio", "density"}) {
      const DesignParameter& p = *find_design_parameter(std::string("material.") + key);
      p.set(spec.base, material->number_or(key, p.get(spec.base), p.range));
    }
    material->finish();
  }

  JsonReader sampling = root.object("sampling");
  const std::string method = sampling.one_of("method", {"grid", "latin_hypercube", "sobol"});
  spec.sampling = method == "grid"    ? SamplingMethod::grid
                  : method == "sobol" ? SamplingMethod::sobol
                                      : SamplingMethod::latin_hypercube;
  if (spec.sampling != SamplingMethod::grid) {
    spec.sample_count = sampling.integer("samples", 1, 10'000'000);
    spec.seed = static_cast<std::uint64_t>(sampling.integer_or("seed", 0, 0, 2'000'000'000));
  }
  sampling.finish();

  auto parameters = root.objects("parameters");
  if (parameters.empty()) root.fail("parameters", "a study needs at least one varied parameter");
  for (auto& p : parameters) spec.parameters.push_back(read_parameter(p, spec));
  if (spec.model == StudyModel::grasp) check_grasp_parameters(root, spec);
  make_samples(root, spec);
  read_metrics(root, spec);
  read_model_options(root, spec);
  read_summary(root, spec);
  root.finish();
  spec.fingerprint = fingerprint(json, spec);
  return spec;
}

}  // namespace softdrone
