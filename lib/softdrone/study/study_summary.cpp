#include "softdrone/study/study_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/io/plot.hpp"
#include "softdrone/study/grasp_summary.hpp"
#include "softdrone/study/study_evaluator.hpp"
#include "softdrone/study/study_spec.hpp"

namespace softdrone {
namespace {

std::size_t column_of(const StudyTable& table, const std::string& name, const std::string& what) {
  const auto& c = table.header.columns;
  const auto it = std::find(c.begin(), c.end(), name);
  if (it == c.end()) {
    std::string allowed;
    for (const auto& n : c) allowed += " " + n;
    throw InputError("", what, "\"" + name + "\" is not a column of the study; columns:" + allowed);
  }
  return static_cast<std::size_t>(it - c.begin());
}

bool dominates(double a_max, double a_min, double b_max, double b_min) {
  return a_max >= b_max && a_min <= b_min && (a_max > b_max || a_min < b_min);
}

std::string number(double v, int precision = 6) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream out;
  out << std::setprecision(precision) << v;
  return out.str();
}

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

struct Reference {
  std::string name;
  std::vector<double> parameters;  // study parameter values of the reference design
  Evaluation evaluation;
  long long dominated_by = 0;
};

// Renders a gnuplot script (which writes to the PNG named in it) atomically.
void run_gnuplot(const std::filesystem::path& png, const std::string& script_body,
                 const std::filesystem::path& work_dir, const std::string& stem) {
  write_atomically(png, [&](const std::filesystem::path& temporary) {
    const std::filesystem::path script = work_dir / ("." + stem + ".gp");
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 1000,760 noenhanced font ',11'\n";
    gp << "set output '" << temporary.string() << "'\n";
    gp << script_body;
    gp.close();
    const std::string command = "gnuplot '" + script.string() + "' 2>&1";
    const int rc = std::system(command.c_str());
    std::filesystem::remove(script);
    if (rc != 0) throw ComputationError("gnuplot failed for " + png.string());
  });
}

// Step 1: the study table; a file that cannot be read as one is bad input.
StudyTable read_table_or_input_error(const std::filesystem::path& table_file) {
  try {
    return read_study_table(table_file);
  } catch (const std::exception& e) {
    throw InputError(table_file, "", std::string("not a readable study table: ") + e.what());
  }
}

// Step 2: the study file as stored in the table (summary options and reference designs); none,
// with a warning, when it cannot be re-read.
std::optional<StudySpec> stored_study_spec(const StudyTable& table,
                                           const std::filesystem::path& table_file) {
  std::optional<StudySpec> spec;
  try {
    spec = load_study_json(nlohmann::json::parse(table.header.spec_json), table.header.spec_file);
  } catch (const std::exception& e) {
    log_info("warning: cannot re-read the study stored in " + table_file.string() + " (" +
             e.what() + "); summary without reference designs");
  }
  return spec;
}

// The column names the Pareto front and the heat map use.
struct SummaryColumns {
  std::string maximize, minimize;
  std::string heat_x, heat_y, heat_value;
};

// Step 3: each summary column from the options, else the stored study, else a default.
SummaryColumns choose_summary_columns(const StudySummaryOptions& options,
                                      const std::optional<StudySpec>& spec,
                                      const StudyTable& table) {
  const auto pick = [&](const std::string& given, const std::string& from_spec,
                        const std::string& fallback) {
    return !given.empty() ? given : !from_spec.empty() ? from_spec : fallback;
  };
  const auto& columns = table.header.columns;
  const auto P = static_cast<std::size_t>(table.header.parameter_count);
  SummaryColumns names;
  names.maximize = pick(options.maximize, spec ? spec->pareto_maximize : "", "workspace_m2");
  names.minimize =
      pick(options.minimize, spec ? spec->pareto_minimize : "", "longest_rigid_segment_m");
  names.heat_x = pick(options.heat_x, spec ? spec->heat_x : "", P >= 1 ? columns[0] : "");
  names.heat_y = pick(options.heat_y, spec ? spec->heat_y : "", P >= 2 ? columns[1] : "");
  names.heat_value = pick(options.heat_value, spec ? spec->heat_value : "", names.maximize);
  return names;
}

// Rows per status, and the infeasible rows per reason.
struct StatusTally {
  std::map<std::string, long long> counts;
  std::map<std::string, long long> reasons;
};

// Step 4: counts the rows per status and groups the infeasible rows' reasons.
StatusTally tally_statuses(const StudyTable& table) {
  StatusTally tally;
  for (const auto& r : table.rows) {
    ++tally.counts[to_string(r.status)];
    if (r.status != RowStatus::ok) {
      // Group reasons by their field ("cannot be built: joints[1]: ..." -> up to the 2nd colon).
      const auto first = r.reason.find(": ");
      const auto second = first == std::string::npos ? first : r.reason.find(": ", first + 2);
      ++tally.reasons[r.reason.substr(0, second)];
    }
  }
  return tally;
}

// The Pareto front's columns and rows; empty unless both columns are in the table.
struct ParetoSelection {
  bool have_pair = false;
  std::size_t cmax = 0, cmin = 0;
  std::vector<std::size_t> front;
};

// Step 5: the non-dominated rows of the maximised against the minimised column.
ParetoSelection select_pareto_front(const StudyTable& table, const SummaryColumns& names) {
  const auto& columns = table.header.columns;
  ParetoSelection pareto;
  pareto.have_pair = std::find(columns.begin(), columns.end(), names.maximize) != columns.end() &&
                     std::find(columns.begin(), columns.end(), names.minimize) != columns.end();
  if (pareto.have_pair) {
    pareto.cmax = column_of(table, names.maximize, "pareto.maximize");
    pareto.cmin = column_of(table, names.minimize, "pareto.minimize");
    pareto.front = pareto_front(table.rows, pareto.cmax, pareto.cmin);
  }
  return pareto;
}

// Step 6: the reference designs evaluated under the study's own model, each with the number of
// feasible rows that dominate it.
std::vector<Reference> evaluate_references(const std::optional<StudySpec>& spec,
                                           const StudyTable& table, const ParetoSelection& pareto) {
  const auto P = static_cast<std::size_t>(table.header.parameter_count);
  const std::size_t cmax = pareto.cmax, cmin = pareto.cmin;
  std::vector<Reference> references;
  if (!spec) return references;
  for (const auto& path : spec->reference_designs) {
    Reference ref;
    StudyDesign design{load_finger_design(path), spec->base.material};
    ref.name = design.finger.name;
    for (const auto& p : spec->parameters)
      ref.parameters.push_back(parameter_value(design, p.name));
    ref.evaluation = evaluate_design(*spec, design, -1, Deadline::after(spec->time_limit_s));
    if (pareto.have_pair && ref.evaluation.status == RowStatus::ok) {
      const double a = ref.evaluation.metrics[cmax - P], b = ref.evaluation.metrics[cmin - P];
      for (const auto& r : table.rows) {
        if (r.status == RowStatus::ok && dominates(r.values[cmax], r.values[cmin], a, b))
          ++ref.dominated_by;
      }
    }
    references.push_back(std::move(ref));
  }
  return references;
}

// Step 7: writes pareto.csv (when there is a front) and returns the front for the report.
nlohmann::json write_pareto_csv(const StudyTable& table, const ParetoSelection& pareto,
                                const std::filesystem::path& out_dir) {
  const auto& columns = table.header.columns;
  nlohmann::json front_json = nlohmann::json::array();
  if (!pareto.have_pair) return front_json;
  std::ostringstream csv;
  csv << std::setprecision(12) << "index";
  for (const auto& c : columns) csv << ',' << c;
  csv << '\n';
  for (std::size_t i : pareto.front) {
    const auto& r = table.rows[i];
    csv << r.index;
    nlohmann::json entry = {{"index", r.index}};
    for (std::size_t c = 0; c < columns.size(); ++c) {
      csv << ',' << r.values[c];
      entry[columns[c]] = finite_or_null(r.values[c]);
    }
    csv << '\n';
    front_json.push_back(entry);
  }
  write_text_atomically(out_dir / "pareto.csv", csv.str());
  return front_json;
}

// Step 8: the reference designs for the report (status, parameters, metrics, dominating rows).
nlohmann::json references_json(const std::vector<Reference>& references, const StudyTable& table,
                               bool have_pair) {
  const auto& columns = table.header.columns;
  const auto P = static_cast<std::size_t>(table.header.parameter_count);
  nlohmann::json refs = nlohmann::json::array();
  for (const auto& ref : references) {
    nlohmann::json r = {{"name", ref.name}, {"status", to_string(ref.evaluation.status)}};
    if (!ref.evaluation.reason.empty()) r["reason"] = ref.evaluation.reason;
    for (std::size_t j = 0; j < P; ++j)
      r["parameters"][columns[j]] = finite_or_null(ref.parameters[j]);
    for (std::size_t m = 0; m + P < columns.size(); ++m) {
      r["metrics"][columns[P + m]] = finite_or_null(ref.evaluation.metrics[m]);
    }
    if (have_pair) r["dominated_by_rows"] = ref.dominated_by;
    refs.push_back(r);
  }
  return refs;
}

// Step 9: pareto.dat and pareto.png: the feasible designs, the front and the references.
void plot_pareto(const StudyTable& table, const ParetoSelection& pareto,
                 const std::vector<Reference>& references, const SummaryColumns& names,
                 const std::filesystem::path& out_dir) {
  const auto P = static_cast<std::size_t>(table.header.parameter_count);
  const std::size_t cmax = pareto.cmax, cmin = pareto.cmin;
  std::ostringstream data;
  data << std::setprecision(10);
  data << "# feasible designs: minimize maximize\n";
  for (const auto& r : table.rows) {
    if (r.status == RowStatus::ok && std::isfinite(r.values[cmax]) &&
        std::isfinite(r.values[cmin])) {
      data << r.values[cmin] << ' ' << r.values[cmax] << '\n';
    }
  }
  data << "\n\n# front\n";
  for (std::size_t i : pareto.front)
    data << table.rows[i].values[cmin] << ' ' << table.rows[i].values[cmax] << '\n';
  data << "\n\n# references: minimize maximize name\n";
  for (const auto& ref : references) {
    if (ref.evaluation.status != RowStatus::ok) continue;
    data << ref.evaluation.metrics[cmin - P] << ' ' << ref.evaluation.metrics[cmax - P] << " \""
         << ref.name << "\"\n";
  }
  const std::filesystem::path dat = out_dir / "pareto.dat";
  write_text_atomically(dat, data.str());
  std::ostringstream gp;
  gp << "set title 'Study " << table.header.name << ": " << names.maximize << " against "
     << names.minimize << "'\n"
     << "set xlabel '" << names.minimize << " (smaller is more adaptable)'\nset ylabel '"
     << names.maximize << "'\n"
     << "set grid\nset key bottom right\n"
     << "plot '" << dat.string()
     << "' index 0 using 1:2 with points pt 7 ps 0.5 lc rgb '#999999' title 'feasible designs', "
     << "'' index 1 using 1:2 with linespoints pt 7 lw 2 lc rgb '#d95f02' title 'Pareto front'";
  if (!references.empty()) {
    gp << ", '' index 2 using 1:2 with points pt 9 ps 2.2 lc rgb '#1b9e77' title 'reference "
          "designs', "
       << "'' index 2 using 1:2:3 with labels offset 1.5,1 left notitle";
  }
  gp << "\n";
  run_gnuplot(out_dir / "pareto.png", gp.str(), out_dir, "pareto");
}

// The heat map's cells: the best value at each (x, y), and the distinct x and y.
struct HeatCells {
  std::map<std::pair<double, double>, double> cells;
  std::set<double> xs, ys;
  bool regular = false;  // every (x, y) of the x and y sets present, more than one of each
};

// Step 10a: the value over (x, y), best (largest) over the other parameters.
HeatCells collect_heat_cells(const StudyTable& table, std::size_t cx, std::size_t cy,
                             std::size_t cv) {
  HeatCells heat;
  for (const auto& r : table.rows) {
    const double x = r.values[cx], y = r.values[cy];
    heat.xs.insert(x);
    heat.ys.insert(y);
    auto [it, inserted] = heat.cells.emplace(std::make_pair(x, y), std::nan(""));
    const double v = r.status == RowStatus::ok ? r.values[cv] : std::nan("");
    if (std::isfinite(v) && !(v <= it->second)) it->second = v;  // NaN compares false
  }
  heat.regular = heat.cells.size() == heat.xs.size() * heat.ys.size() && heat.xs.size() > 1 &&
                 heat.ys.size() > 1;
  return heat;
}

// Step 10b: heat_map.dat: the cells (a full grid with NaN holes when regular), then the
// reference designs when both axes are parameters.
std::string heat_map_data(HeatCells& heat, const std::vector<Reference>& references, std::size_t jx,
                          std::size_t jy, std::size_t P) {
  std::ostringstream data;
  data << std::setprecision(10);
  if (heat.regular) {
    for (double x : heat.xs) {
      for (double y : heat.ys) {
        const double v = heat.cells[{x, y}];
        data << x << ' ' << y << ' ';
        if (std::isfinite(v))
          data << v;
        else
          data << "NaN";
        data << '\n';
      }
      data << '\n';
    }
  } else {
    for (const auto& [xy, v] : heat.cells) {
      if (std::isfinite(v)) data << xy.first << ' ' << xy.second << ' ' << v << '\n';
    }
  }
  data << "\n\n# references\n";
  for (const auto& ref : references) {
    if (jx < P && jy < P)
      data << ref.parameters[jx] << ' ' << ref.parameters[jy] << " \"" << ref.name << "\"\n";
  }
  return data.str();
}

// Step 10: heat_map.dat and heat_map.png; returns the heat map's entry in the report.
nlohmann::json plot_heat_map(const StudyTable& table, const std::vector<Reference>& references,
                             const SummaryColumns& names, const std::filesystem::path& out_dir) {
  const auto P = static_cast<std::size_t>(table.header.parameter_count);
  const std::string& heat_x = names.heat_x;
  const std::string& heat_y = names.heat_y;
  const std::string& heat_value = names.heat_value;
  const std::size_t cx = column_of(table, heat_x, "heat_map.x");
  const std::size_t cy = column_of(table, heat_y, "heat_map.y");
  const std::size_t cv = column_of(table, heat_value, "heat_map.value");
  HeatCells heat = collect_heat_cells(table, cx, cy, cv);
  const std::set<double>& xs = heat.xs;
  const std::set<double>& ys = heat.ys;
  const std::size_t jx = cx, jy = cy;
  const std::filesystem::path dat = out_dir / "heat_map.dat";
  write_text_atomically(dat, heat_map_data(heat, references, jx, jy, P));
  std::ostringstream gp;
  gp << "set title '" << heat_value << " over " << heat_x << " and " << heat_y
     << " (blank: infeasible)'\nset xlabel '" << heat_x << "'\nset ylabel '" << heat_y << "'\n"
     << "set cblabel '" << heat_value
     << "'\nset palette rgbformulae 33,13,10\nset datafile missing 'NaN'\n"
     << "set key top right\n";
  if (heat.regular) {
    const double dx = (*xs.rbegin() - *xs.begin()) / static_cast<double>(xs.size() - 1);
    const double dy = (*ys.rbegin() - *ys.begin()) / static_cast<double>(ys.size() - 1);
    gp << "set xrange [" << *xs.begin() - dx / 2 << ":" << *xs.rbegin() + dx / 2 << "]\n"
       << "set yrange [" << *ys.begin() - dy / 2 << ":" << *ys.rbegin() + dy / 2 << "]\n"
       << "plot '" << dat.string() << "' index 0 using 1:2:3 with image notitle";
  } else {
    gp << "plot '" << dat.string() << "' index 0 using 1:2:3 with points pt 5 ps 1 palette notitle";
  }
  if (!references.empty() && jx < P && jy < P) {
    gp << ", '' index 1 using 1:2 with points pt 9 ps 2.5 lc rgb 'black' title 'reference "
          "designs', "
       << "'' index 1 using 1:2:3 with labels offset 1.5,1 left tc rgb 'black' notitle";
  }
  gp << "\n";
  run_gnuplot(out_dir / "heat_map.png", gp.str(), out_dir, "heat_map");
  return {{"x", heat_x}, {"y", heat_y}, {"value", heat_value}, {"regular_grid", heat.regular}};
}

// Step 11: summary.md's text: the row counts, the references against the front, the front.
std::string summary_markdown(const StudyTable& table, const StatusTally& tally,
                             const std::vector<Reference>& references,
                             const ParetoSelection& pareto, const SummaryColumns& names) {
  const auto& columns = table.header.columns;
  const auto P = static_cast<std::size_t>(table.header.parameter_count);
  const bool have_pair = pareto.have_pair;
  std::ostringstream md;
  md << "Study `" << table.header.name << "` (" << table.header.model
     << " model): " << table.rows.size() << " of " << table.header.sample_count << " samples,";
  for (const auto& [status, n] : tally.counts) md << ' ' << n << ' ' << status;
  md << ".\n\n";
  if (!references.empty()) {
    md << "| design |";
    for (std::size_t j = 0; j < P; ++j) md << ' ' << columns[j] << " |";
    for (std::size_t m = P; m < columns.size(); ++m) md << ' ' << columns[m] << " |";
    if (have_pair) md << " rows dominating it |";
    md << "\n|---|";
    for (std::size_t c = 0; c < columns.size() + (have_pair ? 1 : 0); ++c) md << "---|";
    md << '\n';
    for (const auto& ref : references) {
      md << "| " << ref.name << " |";
      for (double v : ref.parameters) md << ' ' << number(v, 4) << " |";
      for (double v : ref.evaluation.metrics) md << ' ' << number(v, 4) << " |";
      if (have_pair) md << ' ' << ref.dominated_by << " |";
      md << '\n';
    }
    md << '\n';
  }
  if (have_pair) {
    md << "Pareto front (" << names.maximize << " up, " << names.minimize << " down), "
       << pareto.front.size() << " designs:\n\n| index |";
    for (const auto& c : columns) md << ' ' << c << " |";
    md << "\n|---|";
    for (std::size_t c = 0; c < columns.size(); ++c) md << "---|";
    md << '\n';
    for (std::size_t i : pareto.front) {
      md << "| " << table.rows[i].index << " |";
      for (double v : table.rows[i].values) md << ' ' << number(v, 4) << " |";
      md << '\n';
    }
  }
  return md.str();
}

}  // namespace

std::vector<std::size_t> pareto_front(const std::vector<StudyRow>& rows,
                                      std::size_t maximize_column, std::size_t minimize_column) {
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    if (r.status != RowStatus::ok) continue;
    if (std::isfinite(r.values[maximize_column]) && std::isfinite(r.values[minimize_column])) {
      candidates.push_back(i);
    }
  }
  // Sort by the minimised value, ties by the larger maximised value first; then one sweep
  // keeps each row whose maximised value beats every row before it.
  std::sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
    const double ma = rows[a].values[minimize_column], mb = rows[b].values[minimize_column];
    if (ma != mb) return ma < mb;
    const double xa = rows[a].values[maximize_column], xb = rows[b].values[maximize_column];
    if (xa != xb) return xa > xb;
    return rows[a].index < rows[b].index;
  });
  std::vector<std::size_t> front;
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i : candidates) {
    const double x = rows[i].values[maximize_column];
    if (x > best) {
      front.push_back(i);
      best = x;
    }
  }
  return front;
}

nlohmann::json write_study_summary(const std::filesystem::path& table_file,
                                   const std::filesystem::path& out_dir,
                                   const StudySummaryOptions& options) {
  const StudyTable table = read_table_or_input_error(table_file);
  std::filesystem::create_directories(out_dir);
  const std::optional<StudySpec> spec = stored_study_spec(table, table_file);
  const SummaryColumns names = choose_summary_columns(options, spec, table);

  write_study_csv(out_dir / "rows.csv", table);

  nlohmann::json report;
  report["study"] = table.header.name;
  report["model"] = table.header.model;
  report["table"] = table_file.string();
  report["sample_count"] = table.header.sample_count;
  report["rows"] = table.rows.size();
  report["complete"] = table.header.complete;
  const StatusTally tally = tally_statuses(table);
  report["status_counts"] = tally.counts;
  report["infeasible_reasons"] = tally.reasons;

  const ParetoSelection pareto = select_pareto_front(table, names);
  const std::vector<Reference> references = evaluate_references(spec, table, pareto);

  const nlohmann::json front_json = write_pareto_csv(table, pareto, out_dir);
  report["pareto"] = {
      {"maximize", names.maximize}, {"minimize", names.minimize}, {"front", front_json}};
  report["reference_designs"] = references_json(references, table, pareto.have_pair);

  if (options.plots && pareto.have_pair) plot_pareto(table, pareto, references, names, out_dir);
  // A grasp study's heat map only when asked for (its defaults are the design metrics').
  const bool grasp = spec && spec->model == StudyModel::grasp;
  const bool heat_asked = !options.heat_value.empty() || (spec && !spec->heat_value.empty());
  if (options.plots && !names.heat_x.empty() && !names.heat_y.empty() &&
      names.heat_x != names.heat_y && (!grasp || heat_asked)) {
    report["heat_map"] = plot_heat_map(table, references, names, out_dir);
  }

  if (spec && spec->model == StudyModel::grasp)
    report.update(write_grasp_summaries(table, *spec, out_dir, options.plots));

  write_text_atomically(out_dir / "summary.md",
                        summary_markdown(table, tally, references, pareto, names));
  write_text_atomically(out_dir / "summary.json", report.dump(2) + "\n");
  return report;
}

}  // namespace softdrone
