#include "softdrone/study/study_spec.hpp"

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

// One "parameters" entry: a registry name with explicit values or a range (grid levels).
StudyParameter read_parameter(JsonReader& p, const StudySpec& spec) {
  StudyParameter param;
  param.name = p.string("name");
  if (const std::string problem = check_parameter_name(param.name); !problem.empty()) {
    p.fail("name", problem);
  }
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
  const std::vector<std::string> metric_names = {
      "workspace_m2",      "longest_rigid_segment_m",     "tendon_force_proxy_per_m",
      "closing_angle_deg", "fingertip_stiffness_n_per_m", "closing_tension_n"};
  const std::filesystem::path& path = spec.file;
  if (!name.is_string()) throw InputError(path, field, "expected a metric name string");
  const std::string n = name.get<std::string>();
  StudyMetric m;
  m.column = n;
  if (n == "workspace_m2")
    m.kind = MetricKind::workspace;
  else if (n == "longest_rigid_segment_m")
    m.kind = MetricKind::longest_rigid_segment;
  else if (n == "tendon_force_proxy_per_m")
    m.kind = MetricKind::tendon_force_proxy;
  else if (n == "closing_angle_deg")
    m.kind = MetricKind::closing_angle;
  else if (n == "fingertip_stiffness_n_per_m")
    m.kind = MetricKind::fingertip_stiffness;
  else if (n == "closing_tension_n")
    m.kind = MetricKind::closing_tension;
  else {
    std::string allowed;
    for (const auto& a : metric_names) allowed += " " + a;
    throw InputError(path, field,
                     "unknown metric \"" + n + "\"; allowed:" + allowed +
                         " (reach angles go into reach_at_deg)");
  }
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

// The fingerprint ignores the summary options: changing a plot must not invalidate results.
std::string fingerprint(const nlohmann::json& json, const StudySpec& spec) {
  nlohmann::json content = json;
  content.erase("summary");
  content.erase("description");
  std::uint64_t hash = fnv1a(content.dump());
  hash = fnv1a(read_text(spec.base_design), hash);
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0') << hash;
  return hex.str();
}

}  // namespace

const char* to_string(StudyModel model) {
  switch (model) {
    case StudyModel::kinematic:
      return "kinematic";
    case StudyModel::fem:
      return "fem";
    case StudyModel::synthetic:
      return "synthetic";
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
  spec.base_design = root.path("base_design");
  if (!std::filesystem::exists(spec.base_design)) {
    root.fail("base_design", "no such design file: " + spec.base_design.string());
  }
  spec.base.finger = load_finger_design(spec.base_design);
  const std::string model = root.one_of_or("model", "kinematic", {"kinematic", "fem", "synthetic"});
  spec.model = model == "fem"         ? StudyModel::fem
               : model == "synthetic" ? StudyModel::synthetic
                                      : StudyModel::kinematic;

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
  make_samples(root, spec);
  read_metrics(root, spec);
  read_model_options(root, spec);
  read_summary(root, spec);
  root.finish();
  spec.fingerprint = fingerprint(json, spec);
  return spec;
}

}  // namespace softdrone
