#include "softdrone/study/grasp_summary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/plot.hpp"

namespace softdrone {
namespace {

constexpr int kOutcomes = 5;  // the four outcome codes, then rows without an outcome
const std::array<const char*, kOutcomes> kOutcomeNames = {"success", "miss", "knocked_away",
                                                          "post_grasp_failure", "no_outcome"};
const std::array<const char*, kOutcomes> kOutcomeStyles = {
    "pt 5 ps 2.5 lc rgb '#1b9e77'", "pt 4 ps 2.5 lc rgb '#d95f02'", "pt 9 ps 2.5 lc rgb '#7570b3'",
    "pt 7 ps 2.5 lc rgb '#e7298a'", "pt 1 ps 2.5 lc rgb '#666666'"};

using Counts = std::array<long long, kOutcomes>;

std::size_t column(const StudyTable& table, const std::string& name) {
  const auto& c = table.header.columns;
  return static_cast<std::size_t>(std::find(c.begin(), c.end(), name) - c.begin());
}

int outcome_of(const StudyRow& r, std::size_t outcome_column) {
  const double code = r.values[outcome_column];
  if (r.status != RowStatus::ok || !std::isfinite(code)) return kOutcomes - 1;
  return std::clamp(static_cast<int>(std::lround(code)), 0, kOutcomes - 2);
}

int most_frequent(const Counts& c) {
  return static_cast<int>(std::max_element(c.begin(), c.end()) - c.begin());
}

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// The label of a group level: the trial file's name for "trial", else name = value.
std::string level_label(const StudySpec& spec, const std::string& name, double level) {
  if (name == "trial") {
    const auto i = static_cast<std::size_t>(std::llround(level));
    if (i < spec.grasp_trials.size()) return spec.grasp_trials[i].stem().string();
  }
  return name + " = " + number(level);
}

nlohmann::json outcome_map(const StudyTable& table, const StudySpec& spec,
                           const std::filesystem::path& out_dir, bool plots) {
  const std::size_t cx = column(table, spec.outcome_x), cy = column(table, spec.outcome_y);
  const std::size_t co = column(table, "outcome_code");
  const bool panels = !spec.outcome_panels.empty();
  const std::size_t cp = panels ? column(table, spec.outcome_panels) : 0;
  std::map<double, std::map<std::pair<double, double>, Counts>> cells;  // panel -> (x, y)
  for (const StudyRow& r : table.rows) {
    Counts& c = cells[panels ? r.values[cp] : 0.0][{r.values[cx], r.values[cy]}];
    ++c[static_cast<std::size_t>(outcome_of(r, co))];
  }
  std::ostringstream csv;
  csv << spec.outcome_x << ',' << spec.outcome_y << ',' << (panels ? spec.outcome_panels : "panel")
      << ",trials";
  for (const char* n : kOutcomeNames) csv << ',' << n;
  csv << '\n';
  nlohmann::json entry = {
      {"x", spec.outcome_x}, {"y", spec.outcome_y}, {"maps", nlohmann::json::array()}};
  for (const auto& [panel, map] : cells) {
    Counts total{};
    PlotSpec plot;
    plot.x_label = spec.outcome_x + " (m)";
    plot.y_label = spec.outcome_y + " (m)";
    plot.title =
        "grasp outcome" + (panels ? ", " + level_label(spec, spec.outcome_panels, panel) : "");
    plot.commands = {"set key outside right",
                     "set offsets graph 0.08, graph 0.08, graph 0.08, graph 0.08"};
    std::array<PlotSeries, kOutcomes> series;
    for (int k = 0; k < kOutcomes; ++k) {
      series[static_cast<std::size_t>(k)].title = kOutcomeNames[static_cast<std::size_t>(k)];
      series[static_cast<std::size_t>(k)].style = "points";
      series[static_cast<std::size_t>(k)].extra = kOutcomeStyles[static_cast<std::size_t>(k)];
    }
    for (const auto& [xy, c] : map) {
      long long n = 0;
      for (int k = 0; k < kOutcomes; ++k) {
        n += c[static_cast<std::size_t>(k)];
        total[static_cast<std::size_t>(k)] += c[static_cast<std::size_t>(k)];
      }
      csv << xy.first << ',' << xy.second << ',' << panel << ',' << n;
      for (long long v : c) csv << ',' << v;
      csv << '\n';
      PlotSeries& s = series[static_cast<std::size_t>(most_frequent(c))];
      s.x.push_back(xy.first);
      s.y.push_back(xy.second);
    }
    for (auto& s : series)
      if (!s.x.empty()) plot.series.push_back(std::move(s));
    const std::string png =
        panels ? "outcome_map_" + std::to_string(entry["maps"].size()) + ".png" : "outcome_map.png";
    if (plots && !plot.series.empty()) write_plot_png(out_dir / png, plot);
    nlohmann::json m = {{"png", png}, {"cells", map.size()}};
    if (panels) m[spec.outcome_panels] = panel;
    for (int k = 0; k < kOutcomes; ++k)
      m[kOutcomeNames[static_cast<std::size_t>(k)]] = total[static_cast<std::size_t>(k)];
    entry["maps"].push_back(m);
  }
  write_text_atomically(out_dir / "outcome_map.csv", csv.str());
  return entry;
}

nlohmann::json rates(const StudyTable& table, const StudySpec& spec,
                     const std::filesystem::path& out_dir, bool plots) {
  const std::size_t cx = column(table, spec.rates_x), co = column(table, "outcome_code");
  const bool grouped = !spec.rates_group.empty();
  const std::size_t cg = grouped ? column(table, spec.rates_group) : 0;
  std::map<double, std::map<double, Counts>> by_group;  // group -> x -> counts
  std::map<double, int> xs;
  for (const StudyRow& r : table.rows) {
    ++by_group[grouped ? r.values[cg] : 0.0][r.values[cx]]
              [static_cast<std::size_t>(outcome_of(r, co))];
    xs.emplace(r.values[cx], 0);
  }
  int slot = 0;
  for (auto& [x, i] : xs) i = slot++;
  std::ostringstream csv;
  csv << spec.rates_x << ',' << (grouped ? spec.rates_group : "group")
      << ",trials,success_rate,post_grasp_failure_rate\n";
  PlotSpec plot;
  plot.title = "grasp success rate by " + spec.rates_x;
  plot.x_label = spec.rates_x;
  plot.y_label = "fraction of trials";
  const double groups = static_cast<double>(by_group.size());
  const double width = 0.8 / (2.0 * groups);
  std::ostringstream tics;
  tics << "set xtics (";
  for (const auto& [x, i] : xs) tics << (i ? ", " : "") << '"' << number(x) << "\" " << i;
  tics << ")";
  plot.commands = {"set yrange [0:1.05]",
                   "set style fill solid 0.8 border -1",
                   "set boxwidth " + number(width),
                   tics.str(),
                   "set key outside right",
                   "set xrange [-0.6:" + number(static_cast<double>(xs.size()) - 0.4) + "]"};
  nlohmann::json entry = {{"x", spec.rates_x}, {"groups", nlohmann::json::array()}};
  int g = 0;
  for (const auto& [group, per_x] : by_group) {
    const std::string label = grouped ? level_label(spec, spec.rates_group, group) : "all";
    PlotSeries success{label + " (success)", {}, {}, "boxes", ""};
    PlotSeries post{label + " (post-grasp failure)", {}, {}, "boxes", "fill pattern 4"};
    nlohmann::json gj = {{"group", label}, {"rates", nlohmann::json::array()}};
    for (const auto& [x, c] : per_x) {
      long long n = 0;
      for (long long v : c) n += v;
      const double ok = static_cast<double>(c[0]) / static_cast<double>(n);
      const double pg = static_cast<double>(c[3]) / static_cast<double>(n);
      csv << x << ',' << group << ',' << n << ',' << ok << ',' << pg << '\n';
      const double at = xs[x] - 0.4 + width * (2.0 * g + 0.5);
      success.x.push_back(at);
      success.y.push_back(ok);
      post.x.push_back(at + width);
      post.y.push_back(pg);
      gj["rates"].push_back({{spec.rates_x, x},
                             {"trials", n},
                             {"success_rate", ok},
                             {"post_grasp_failure_rate", pg}});
    }
    plot.series.push_back(std::move(success));
    plot.series.push_back(std::move(post));
    entry["groups"].push_back(gj);
    ++g;
  }
  write_text_atomically(out_dir / "rates.csv", csv.str());
  if (plots) write_plot_png(out_dir / "rates.png", plot);
  return entry;
}

}  // namespace

nlohmann::json write_grasp_summaries(const StudyTable& table, const StudySpec& spec,
                                     const std::filesystem::path& out_dir, bool plots) {
  nlohmann::json out = nlohmann::json::object();
  if (!spec.outcome_x.empty()) out["outcome_map"] = outcome_map(table, spec, out_dir, plots);
  if (!spec.rates_x.empty()) out["rates"] = rates(table, spec, out_dir, plots);
  return out;
}

}  // namespace softdrone
