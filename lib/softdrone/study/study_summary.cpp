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
  namespace fs = std::filesystem;
  StudyTable table;
  try {
    table = read_study_table(table_file);
  } catch (const std::exception& e) {
    throw InputError(table_file, "", std::string("not a readable study table: ") + e.what());
  }
  fs::create_directories(out_dir);

  // The study file as stored in the table: summary options and reference designs.
  std::optional<StudySpec> spec;
  try {
    spec = load_study_json(nlohmann::json::parse(table.header.spec_json), table.header.spec_file);
  } catch (const std::exception& e) {
    log_info("warning: cannot re-read the study stored in " + table_file.string() + " (" +
             e.what() + "); summary without reference designs");
  }
  const auto pick = [&](const std::string& given, const std::string& from_spec,
                        const std::string& fallback) {
    return !given.empty() ? given : !from_spec.empty() ? from_spec : fallback;
  };
  const std::string maximize =
      pick(options.maximize, spec ? spec->pareto_maximize : "", "workspace_m2");
  const std::string minimize =
      pick(options.minimize, spec ? spec->pareto_minimize : "", "longest_rigid_segment_m");
  const auto& columns = table.header.columns;
  const auto P = static_cast<std::size_t>(table.header.parameter_count);
  std::string heat_x = pick(options.heat_x, spec ? spec->heat_x : "", P >= 1 ? columns[0] : "");
  std::string heat_y = pick(options.heat_y, spec ? spec->heat_y : "", P >= 2 ? columns[1] : "");
  std::string heat_value = pick(options.heat_value, spec ? spec->heat_value : "", maximize);

  write_study_csv(out_dir / "rows.csv", table);

  nlohmann::json report;
  report["study"] = table.header.name;
  report["model"] = table.header.model;
  report["table"] = table_file.string();
  report["sample_count"] = table.header.sample_count;
  report["rows"] = table.rows.size();
  report["complete"] = table.header.complete;
  std::map<std::string, long long> counts;
  std::map<std::string, long long> reasons;
  for (const auto& r : table.rows) {
    ++counts[to_string(r.status)];
    if (r.status != RowStatus::ok) {
      // Group reasons by their field ("cannot be built: joints[1]: ..." -> up to the 2nd colon).
      const auto first = r.reason.find(": ");
      const auto second = first == std::string::npos ? first : r.reason.find(": ", first + 2);
      ++reasons[r.reason.substr(0, second)];
    }
  }
  report["status_counts"] = counts;
  report["infeasible_reasons"] = reasons;

  const bool have_pair = std::find(columns.begin(), columns.end(), maximize) != columns.end() &&
                         std::find(columns.begin(), columns.end(), minimize) != columns.end();
  std::vector<std::size_t> front;
  std::size_t cmax = 0, cmin = 0;
  if (have_pair) {
    cmax = column_of(table, maximize, "pareto.maximize");
    cmin = column_of(table, minimize, "pareto.minimize");
    front = pareto_front(table.rows, cmax, cmin);
  }

  // Reference designs under the study's own model.
  std::vector<Reference> references;
  if (spec) {
    for (const auto& path : spec->reference_designs) {
      Reference ref;
      StudyDesign design{load_finger_design(path), spec->base.material};
      ref.name = design.finger.name;
      for (const auto& p : spec->parameters)
        ref.parameters.push_back(parameter_value(design, p.name));
      ref.evaluation = evaluate_design(*spec, design, -1, Deadline::after(spec->time_limit_s));
      if (have_pair && ref.evaluation.status == RowStatus::ok) {
        const double a = ref.evaluation.metrics[cmax - P], b = ref.evaluation.metrics[cmin - P];
        for (const auto& r : table.rows) {
          if (r.status == RowStatus::ok && dominates(r.values[cmax], r.values[cmin], a, b))
            ++ref.dominated_by;
        }
      }
      references.push_back(std::move(ref));
    }
  }

  // pareto.csv and the front in the report.
  nlohmann::json front_json = nlohmann::json::array();
  if (have_pair) {
    std::ostringstream csv;
    csv << std::setprecision(12) << "index";
    for (const auto& c : columns) csv << ',' << c;
    csv << '\n';
    for (std::size_t i : front) {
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
  }
  report["pareto"] = {{"maximize", maximize}, {"minimize", minimize}, {"front", front_json}};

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
  report["reference_designs"] = refs;

  if (options.plots && have_pair) {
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
    for (std::size_t i : front)
      data << table.rows[i].values[cmin] << ' ' << table.rows[i].values[cmax] << '\n';
    data << "\n\n# references: minimize maximize name\n";
    for (const auto& ref : references) {
      if (ref.evaluation.status != RowStatus::ok) continue;
      data << ref.evaluation.metrics[cmin - P] << ' ' << ref.evaluation.metrics[cmax - P] << " \""
           << ref.name << "\"\n";
    }
    const fs::path dat = out_dir / "pareto.dat";
    write_text_atomically(dat, data.str());
    std::ostringstream gp;
    gp << "set title 'Study " << table.header.name << ": " << maximize << " against " << minimize
       << "'\n"
       << "set xlabel '" << minimize << " (smaller is more adaptable)'\nset ylabel '" << maximize
       << "'\n"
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

  // Heat map: the value over (x, y), best (largest) over the other parameters.
  if (options.plots && !heat_x.empty() && !heat_y.empty() && heat_x != heat_y) {
    const std::size_t cx = column_of(table, heat_x, "heat_map.x");
    const std::size_t cy = column_of(table, heat_y, "heat_map.y");
    const std::size_t cv = column_of(table, heat_value, "heat_map.value");
    std::map<std::pair<double, double>, double> cells;
    std::set<double> xs, ys;
    for (const auto& r : table.rows) {
      const double x = r.values[cx], y = r.values[cy];
      xs.insert(x);
      ys.insert(y);
      auto [it, inserted] = cells.emplace(std::make_pair(x, y), std::nan(""));
      const double v = r.status == RowStatus::ok ? r.values[cv] : std::nan("");
      if (std::isfinite(v) && !(v <= it->second)) it->second = v;  // NaN compares false
    }
    const bool regular = cells.size() == xs.size() * ys.size() && xs.size() > 1 && ys.size() > 1;
    std::ostringstream data;
    data << std::setprecision(10);
    if (regular) {
      for (double x : xs) {
        for (double y : ys) {
          const double v = cells[{x, y}];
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
      for (const auto& [xy, v] : cells) {
        if (std::isfinite(v)) data << xy.first << ' ' << xy.second << ' ' << v << '\n';
      }
    }
    data << "\n\n# references\n";
    std::size_t jx = cx, jy = cy;
    for (const auto& ref : references) {
      if (jx < P && jy < P)
        data << ref.parameters[jx] << ' ' << ref.parameters[jy] << " \"" << ref.name << "\"\n";
    }
    const fs::path dat = out_dir / "heat_map.dat";
    write_text_atomically(dat, data.str());
    std::ostringstream gp;
    gp << "set title '" << heat_value << " over " << heat_x << " and " << heat_y
       << " (blank: infeasible)'\nset xlabel '" << heat_x << "'\nset ylabel '" << heat_y << "'\n"
       << "set cblabel '" << heat_value
       << "'\nset palette rgbformulae 33,13,10\nset datafile missing 'NaN'\n"
       << "set key top right\n";
    if (regular) {
      const double dx = (*xs.rbegin() - *xs.begin()) / static_cast<double>(xs.size() - 1);
      const double dy = (*ys.rbegin() - *ys.begin()) / static_cast<double>(ys.size() - 1);
      gp << "set xrange [" << *xs.begin() - dx / 2 << ":" << *xs.rbegin() + dx / 2 << "]\n"
         << "set yrange [" << *ys.begin() - dy / 2 << ":" << *ys.rbegin() + dy / 2 << "]\n"
         << "plot '" << dat.string() << "' index 0 using 1:2:3 with image notitle";
    } else {
      gp << "plot '" << dat.string()
         << "' index 0 using 1:2:3 with points pt 5 ps 1 palette notitle";
    }
    if (!references.empty() && jx < P && jy < P) {
      gp << ", '' index 1 using 1:2 with points pt 9 ps 2.5 lc rgb 'black' title 'reference "
            "designs', "
         << "'' index 1 using 1:2:3 with labels offset 1.5,1 left tc rgb 'black' notitle";
    }
    gp << "\n";
    run_gnuplot(out_dir / "heat_map.png", gp.str(), out_dir, "heat_map");
    report["heat_map"] = {
        {"x", heat_x}, {"y", heat_y}, {"value", heat_value}, {"regular_grid", regular}};
  }

  // summary.md: the references against the front.
  std::ostringstream md;
  md << "Study `" << table.header.name << "` (" << table.header.model
     << " model): " << table.rows.size() << " of " << table.header.sample_count << " samples,";
  for (const auto& [status, n] : counts) md << ' ' << n << ' ' << status;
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
    md << "Pareto front (" << maximize << " up, " << minimize << " down), " << front.size()
       << " designs:\n\n| index |";
    for (const auto& c : columns) md << ' ' << c << " |";
    md << "\n|---|";
    for (std::size_t c = 0; c < columns.size(); ++c) md << "---|";
    md << '\n';
    for (std::size_t i : front) {
      md << "| " << table.rows[i].index << " |";
      for (double v : table.rows[i].values) md << ' ' << number(v, 4) << " |";
      md << '\n';
    }
  }
  write_text_atomically(out_dir / "summary.md", md.str());
  write_text_atomically(out_dir / "summary.json", report.dump(2) + "\n");
  return report;
}

}  // namespace softdrone
