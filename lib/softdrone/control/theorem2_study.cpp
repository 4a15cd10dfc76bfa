#include "softdrone/control/theorem2_study.hpp"

#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

#include "softdrone/control/load_torque.hpp"
#include "softdrone/control/theorem2_analysis.hpp"
#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/io/plot.hpp"

namespace softdrone {
namespace {

struct StudyCase {
  std::string name;
  Theorem2Setup setup;
};

struct Run {
  std::string id;
  std::string case_name;
  double k_r_scale = 1.0;
  std::string load;
  Theorem2Setup setup;
  Theorem2Report report;
  std::string error;
};

std::string fixed(double v, int digits = 4) {
  if (!std::isfinite(v)) return "inf";
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

std::string slug(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
  }
  return s;
}

std::string violation_summary(const Theorem2Report& r) {
  std::map<std::string, long> counts;
  for (const auto* sim : {&r.attitude, &r.coupled}) {
    if (!*sim) continue;
    for (const auto& [k, n] : (*sim)->violation_counts) counts[k] += n;
  }
  if (counts.empty()) return "none";
  std::string out;
  for (const auto& [k, n] : counts) out += (out.empty() ? "" : " ") + k + ":" + std::to_string(n);
  return out;
}

void write_plots(const std::filesystem::path& dir, const std::string& stem,
                 const std::vector<const Run*>& runs) {
  PlotSpec v{"V_theta (6.33), attitude loop: " + stem, "t [s]", "V_theta - V_theta(end) [J]"};
  v.log_y = true;
  PlotSpec th{"theta(t), attitude loop (dashed: theta_eq of (6.35)): " + stem, "t [s]",
              "theta [rad]"};
  for (PlotSpec* spec : {&v, &th}) spec->commands.push_back("set key inside top right");
  PlotSpec err{"Coupled loop error norms: " + stem, "t [s]", "||e_v|| [m/s], |e_r|"};
  err.log_y = true;
  for (const Run* run : runs) {
    const auto& att = *run->report.attitude;
    const auto& cpl = *run->report.coupled;
    PlotSeries sv{run->load, {}, {}}, st{run->load, {}, {}}, se{run->load + " ||e_v||", {}, {}},
        sr{run->load + " |e_r|", {}, {}};
    sr.extra = "dt 2";
    const double v_end = att.samples.back().v_theta;
    // At most ~1500 points per curve: the plots are for looking, the tables hold the numbers.
    const std::size_t stride_a = std::max<std::size_t>(1, att.samples.size() / 1500);
    const std::size_t stride_c = std::max<std::size_t>(1, cpl.samples.size() / 1500);
    for (std::size_t k = 0; k < att.samples.size(); k += stride_a) {
      const auto& s = att.samples[k];
      const double dv = s.v_theta - v_end;
      if (dv > 1e-14) {
        sv.x.push_back(s.t);
        sv.y.push_back(dv);
      }
      st.x.push_back(s.t);
      st.y.push_back(s.state.theta);
    }
    for (std::size_t k = 0; k < cpl.samples.size(); k += stride_c) {
      const auto& s = cpl.samples[k];
      const double n = std::hypot(s.state.evx, s.state.evz);
      if (n > 1e-12) {
        se.x.push_back(s.t);
        se.y.push_back(n);
      }
      if (std::abs(s.e_r) > 1e-12) {
        sr.x.push_back(s.t);
        sr.y.push_back(std::abs(s.e_r));
      }
    }
    if (!sv.x.empty()) v.series.push_back(sv);
    th.series.push_back(st);
    if (run->report.theta_eq.found) {
      PlotSeries eq{"",
                    {0.0, att.samples.back().t},
                    {run->report.theta_eq.theta, run->report.theta_eq.theta}};
      eq.extra = "dt 2";
      th.series.push_back(eq);
    }
    if (!se.x.empty()) err.series.push_back(se);
    if (!sr.x.empty()) err.series.push_back(sr);
  }
  if (!v.series.empty()) write_plot_png(dir / (stem + "_V_theta.png"), v);
  write_plot_png(dir / (stem + "_theta.png"), th);
  if (!err.series.empty()) write_plot_png(dir / (stem + "_errors.png"), err);
}

// What a study file asks for: the base setup, the sweeps and the gain-set cases.
struct StudyInputs {
  Theorem2Setup base;
  bool plots = true;
  std::vector<double> scales;
  std::vector<double> theta_ds, theta0s;  // empty: each case's own angle
  std::vector<std::string> loads;
  std::vector<StudyCase> cases;
};

// Step 1: reads and validates the study file (every key, the cases' setups included).
StudyInputs read_study_inputs(const std::filesystem::path& study) {
  JsonReader reader = JsonReader::from_file(study);
  StudyInputs in;
  Theorem2Setup& base = in.base;
  base.params.m_L = 0.02;
  const double duration = reader.number_or("duration", base.simulation.duration, Range::positive());
  base.simulation.duration = duration;
  in.plots = reader.boolean_or("plots", true);
  in.scales = {1.0};
  if (reader.has("k_r_scale")) in.scales = reader.numbers("k_r_scale", Range::positive());
  const Range angle = Range::open(-std::numbers::pi / 2, std::numbers::pi / 2);
  if (reader.has("theta_d")) in.theta_ds = reader.numbers("theta_d", angle);
  if (reader.has("theta0")) in.theta0s = reader.numbers("theta0", angle);
  {
    const nlohmann::json& raw = reader.raw("loads");
    if (!raw.is_array() || raw.empty()) reader.fail("loads", "expected a non-empty list of specs");
    for (const auto& l : raw) {
      if (!l.is_string()) reader.fail("loads", "every entry must be a load spec string");
      in.loads.push_back(l.get<std::string>());
    }
  }
  for (JsonReader& c : reader.objects("cases")) {
    StudyCase sc;
    sc.name = c.string("name");
    sc.setup = read_theorem2_setup(c, base);
    c.finish();
    in.cases.push_back(std::move(sc));
  }
  reader.finish();
  if (in.cases.empty()) reader.fail("cases", "needs at least one case");
  return in;
}

// Step 2: validates every load spec before anything runs or is written; the table and FEM
// gripper loads, built once here (serially), are returned to be shared by the runs.
std::map<std::string, std::shared_ptr<const LoadTorque>> build_shared_loads(
    const StudyInputs& in, const std::filesystem::path& base_dir, const ModelChoice& choice) {
  std::map<std::string, std::shared_ptr<const LoadTorque>> cached;
  for (const auto& l : in.loads) {
    std::shared_ptr<const LoadTorque> model =
        make_load_torque(l, 0.02, in.base.params.gravity, base_dir, "loads", {}, choice);
    if (l.rfind("table:", 0) == 0 || l.rfind("fem:", 0) == 0) cached[l] = std::move(model);
  }
  return cached;
}

// Step 3: one validated run per case, k_r scale, load, theta_d and theta0.
std::vector<Run> expand_runs(const StudyInputs& in) {
  std::vector<Run> runs;
  for (const auto& c : in.cases) {
    for (double scale : in.scales) {
      const std::vector<double> tds =
          in.theta_ds.empty() ? std::vector{c.setup.theta_d} : in.theta_ds;
      const std::vector<double> t0s = in.theta0s.empty() ? std::vector{c.setup.theta0} : in.theta0s;
      for (const auto& l : in.loads) {
        for (double td : tds) {
          for (double t0 : t0s) {
            Run run;
            run.case_name = c.name;
            run.k_r_scale = scale;
            run.load = l;
            run.setup = c.setup;
            run.setup.params.k_r *= scale;
            run.setup.theta_d = td;
            run.setup.theta0 = t0;
            std::ostringstream id;
            id << c.name << "/kr_x" << scale << "/" << l << "/theta_d=" << td << "/theta0=" << t0;
            run.id = id.str();
            run.setup.validate();
            runs.push_back(std::move(run));
          }
        }
      }
    }
  }
  return runs;
}

// Step 4: analyses every run in parallel; the first run (in order) that threw is rethrown.
void analyze_runs(std::vector<Run>& runs,
                  const std::map<std::string, std::shared_ptr<const LoadTorque>>& cached,
                  const std::filesystem::path& base_dir) {
  ProgressBar bar(runs.size(), "theorem2 study");
  // Loads are built once per run (a table or FEM load is read from its file).
#pragma omp parallel for schedule(dynamic)
  for (std::size_t i = 0; i < runs.size(); ++i) {
    Run& run = runs[i];
    try {
      const auto hit = cached.find(run.load);
      const std::shared_ptr<const LoadTorque> load =
          hit != cached.end()
              ? hit->second
              : std::shared_ptr<const LoadTorque>(make_load_torque(
                    run.load, run.setup.params.m_L, run.setup.params.gravity, base_dir, "loads"));
      run.setup.params.m_L = load->first_moment();
      run.report = analyze_theorem2(run.setup, *load);
    } catch (const std::exception& e) {
      run.error = e.what();  // exceptions must not leave the parallel region
    }
    bar.advance();
  }
  bar.finish();
  for (const Run& run : runs) {
    if (!run.error.empty()) throw ComputationError(run.id + ": " + run.error);
  }
}

// The study's tables: one JSON row, CSV line and Markdown line per run, and the violations.
struct StudyTables {
  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json violations = nlohmann::json::array();
  long violation_total = 0;
  long runs_not_ok = 0;
  std::ostringstream csv, md;
};

// Step 5a: the header lines of summary.csv and summary.md.
void write_table_headers(StudyTables& t) {
  t.csv << "case,k_r_scale,k_v,k_r,k_omega,mass,inertia,m_L,load,theta_d,theta0,eta,theta_eq,"
           "theta_eq_lower,theta_eq_upper,theta_eq_within_bounds,er_eq,er_eq_bound,"
           "assumptions_hold,assumption_margin,assumption_worst_theta,V_monotone,V_max_increase,"
           "energy_residual,theta_final,attitude_converged,ev_final,velocity_converged,"
           "coupled_rate_residual_6_34,violations\n";
  t.md << "| case | k_r | load | theta_d | theta0 | eta | theta_eq | (6.39) bounds | e_r(theta_eq) "
          "/ "
          "bound "
          "| (6.26)-(6.27) margin | V_theta mono. | theta_final | e_v end | status | violations |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
}

// Step 5b: one run's JSON row and its violations (each tagged with the run and loop).
void add_json_row(StudyTables& t, const Run& run) {
  const Theorem2Report& r = run.report;
  const auto& p = run.setup.params;
  nlohmann::json row = r.to_json(false);
  row["id"] = run.id;
  row["case"] = run.case_name;
  row["k_r_scale"] = run.k_r_scale;
  row["load"] = run.load;
  row["params"] = {{"k_v", p.k_v},
                   {"k_r", p.k_r},
                   {"k_omega", p.k_omega},
                   {"mass", p.mass},
                   {"inertia", p.inertia},
                   {"m_L", p.m_L},
                   {"theta_d", run.setup.theta_d},
                   {"theta0", run.setup.theta0}};
  t.rows.push_back(row);
  for (const auto* sim : {&r.attitude, &r.coupled}) {
    for (const auto& v : (*sim)->violations) {
      nlohmann::json j = to_json(v);
      j["run"] = run.id;
      j["loop"] = sim == &r.attitude ? "attitude" : "coupled";
      t.violations.push_back(j);
    }
    t.violation_total += (*sim)->total_violations();
  }
}

// Step 5c: one run's line of summary.csv and of summary.md.
void add_text_rows(StudyTables& t, const Run& run) {
  const Theorem2Report& r = run.report;
  const auto& p = run.setup.params;
  const auto& fa = r.attitude->samples.back();
  const auto& fc = r.coupled->samples.back();
  const double ev_final = std::hypot(fc.state.evx, fc.state.evz);
  t.csv << run.case_name << ',' << run.k_r_scale << ',' << p.k_v << ',' << p.k_r << ',' << p.k_omega
        << ',' << p.mass << ',' << p.inertia << ',' << p.m_L << ',' << run.load << ','
        << run.setup.theta_d << ',' << run.setup.theta0 << ',' << r.eta << ',' << r.theta_eq.theta
        << ',' << r.bounds.lower << ',' << r.bounds.upper << ',' << r.theta_eq_within_bounds << ','
        << r.er_eq << ',' << r.er_eq_bound << ',' << r.assumptions.holds << ','
        << r.assumptions.margin << ',' << r.assumptions.worst_theta << ',' << r.attitude->v_monotone
        << ',' << r.attitude->v_max_increase << ',' << r.attitude->energy_residual << ','
        << fa.state.theta << ',' << r.attitude_converged << ',' << ev_final << ','
        << r.velocity_converged << ',' << r.coupled->rate_residual_634 << ','
        << violation_summary(r) << '\n';
  t.md << "| " << run.case_name << " | " << fixed(p.k_r) << " | " << run.load << " | "
       << fixed(run.setup.theta_d) << " | " << fixed(run.setup.theta0) << " | " << fixed(r.eta)
       << " | " << fixed(r.theta_eq.theta) << (r.theta_eq_within_bounds ? "" : " (out)") << " | ["
       << fixed(r.bounds.lower) << ", " << fixed(r.bounds.upper) << "] | " << fixed(r.er_eq)
       << " / " << fixed(r.er_eq_bound) << " | " << (r.assumptions.holds ? "" : "**")
       << fixed(r.assumptions.margin) << (r.assumptions.holds ? "" : "**") << " | "
       << (r.attitude->v_monotone ? "yes" : "**no**") << " | " << fixed(fa.state.theta) << " | "
       << fixed(ev_final, 2) << " | " << r.status() << " | " << violation_summary(r) << " |\n";
}

// Step 5: the tables of every run, in run order.
void tabulate_runs(StudyTables& t, const std::vector<Run>& runs) {
  write_table_headers(t);
  for (const Run& run : runs) {
    if (!run.report.ok()) ++t.runs_not_ok;  // a finding (e.g. theta ran away), not a tool failure
    add_json_row(t, run);
    add_text_rows(t, run);
  }
}

// Step 6: one set of plots per gain set and k_r scale, at the first theta_d and theta0.
void plot_run_groups(const std::vector<Run>& runs, const std::filesystem::path& out_dir) {
  std::map<std::string, std::vector<const Run*>> groups;
  std::map<std::string, std::pair<double, double>> first;
  for (const Run& run : runs) {
    std::ostringstream key;
    key << slug(run.case_name) << "_kr_x" << run.k_r_scale;
    const auto [it, inserted] = first.try_emplace(key.str(), run.setup.theta_d, run.setup.theta0);
    if (it->second == std::pair{run.setup.theta_d, run.setup.theta0}) {
      groups[key.str()].push_back(&run);
    }
    (void)inserted;
  }
  for (const auto& [stem, group] : groups) write_plots(out_dir / "plots", stem, group);
}

}  // namespace

nlohmann::json run_theorem2_study(const std::filesystem::path& study,
                                  const std::filesystem::path& out_dir, const ModelChoice& model) {
  const StudyInputs in = read_study_inputs(study);
  const std::filesystem::path base_dir = study.parent_path();
  const auto cached = build_shared_loads(in, base_dir, model);
  std::vector<Run> runs = expand_runs(in);
  analyze_runs(runs, cached, base_dir);

  StudyTables tables;
  tabulate_runs(tables, runs);
  if (in.plots) plot_run_groups(runs, out_dir);
  nlohmann::json summary = {{"status", "ok"},
                            {"runs_not_ok", tables.runs_not_ok},
                            {"study", study.string()},
                            {"out", out_dir.string()},
                            {"runs", runs.size()},
                            {"violation_total", tables.violation_total},
                            {"summary_markdown", tables.md.str()},
                            {"rows", tables.rows},
                            {"violations", tables.violations}};
  write_text_atomically(out_dir / "summary.csv", tables.csv.str());
  write_text_atomically(out_dir / "summary.md", tables.md.str());
  write_text_atomically(out_dir / "summary.json", summary.dump(2));
  log_info("theorem2 study: " + std::to_string(runs.size()) + " runs, " +
           std::to_string(tables.violation_total) + " violations; tables in " + out_dir.string());
  summary.erase("rows");
  return summary;
}

}  // namespace softdrone
