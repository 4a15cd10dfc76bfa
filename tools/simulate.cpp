// softdrone simulate SIM.json --out DIR [--json]: closed-loop flights of the quadrotor base
// with the geometric (or adaptive) controller (thesis Sec. 2.3.2, 4.1.1): error plots (PNG),
// state histories (HDF5), a ParaView series of the first run, and convergence figures.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "flight_history.hpp"
#include "softdrone/control/simulation_spec.hpp"
#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/hdf5_file.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/io/plot.hpp"
#include "softdrone/io/vtu_writer.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The drone as line segments: centre, four rotor hubs, and the load points, for ParaView.
VtuGrid drone_grid(const SimulationResult& r, Eigen::Index i, double arm,
                   const Eigen::MatrixXd& load_points) {
  Eigen::Matrix3d rot;
  for (int k = 0; k < 9; ++k) rot(k / 3, k % 3) = r.rotation(i, k);
  const Eigen::Vector3d p = r.position.row(i).transpose();
  const Eigen::Index nl = load_points.rows();
  VtuGrid g;
  g.points.resize(5 + nl, 3);
  g.points.row(0) = p.transpose();
  const Eigen::Vector3d hubs[4] = {{arm, 0, 0}, {0, arm, 0}, {-arm, 0, 0}, {0, -arm, 0}};
  for (int k = 0; k < 4; ++k) g.points.row(1 + k) = (p + rot * hubs[k]).transpose();
  for (Eigen::Index k = 0; k < nl; ++k) {
    g.points.row(5 + k) = (p + rot * load_points.row(k).transpose()).transpose();
  }
  g.cells.resize(4 + nl, 2);
  for (int k = 0; k < 4; ++k) g.cells.row(k) << 0, 1 + k;
  for (Eigen::Index k = 0; k < nl; ++k) g.cells.row(4 + k) << 0, static_cast<int>(5 + k);
  Eigen::MatrixXd force = Eigen::MatrixXd::Zero(g.cells.rows(), 1);
  for (int k = 0; k < 4; ++k) force(k, 0) = r.rotor_forces(i, k);
  g.cell_data["rotor_force"] = force;
  return g;
}

void plot_errors(const std::filesystem::path& png, const std::string& what,
                 const std::vector<SimulationResult>& runs,
                 std::vector<double> SimulationResult::*member) {
  std::size_t n = runs.front().time.size();
  for (const auto& r : runs) n = std::min(n, r.time.size());
  PlotSeries mean{"mean"}, lo{"mean - std"}, hi{"mean + std"};
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0.0, s2 = 0.0;
    for (const auto& r : runs) {
      const double e = (r.*member)[i];
      s += e;
      s2 += e * e;
    }
    const double m = s / static_cast<double>(runs.size());
    const double sd = std::sqrt(std::max(0.0, s2 / static_cast<double>(runs.size()) - m * m));
    for (auto* series : {&mean, &lo, &hi}) series->x.push_back(runs.front().time[i]);
    mean.y.push_back(m);
    lo.y.push_back(m - sd);
    hi.y.push_back(m + sd);
  }
  mean.extra = "lw 2 lc rgb '#1b9e77'";
  lo.extra = hi.extra = "lw 1 dt 2 lc rgb '#7570b3'";
  PlotSpec spec;
  spec.title = what + " tracking error over " + std::to_string(runs.size()) + " run(s)";
  spec.x_label = "t (s)";
  spec.y_label = what;
  spec.series = {mean, lo, hi};
  write_plot_png(png, spec);
}

struct Options {
  std::string spec_path;
  std::string out;
  bool json = false;
  bool no_plots = false;
  ModelChoice model;  // --rom / --full of an FEM load
};

void declare_options(CLI::App& app, Options& o) {
  app.add_option("SIM", o.spec_path, "Simulation file (JSON)")->required();
  app.add_option("--out", o.out, "Output folder")->required();
  app.add_option("--rom", o.model.rom,
                 "An FEM load on a reduced model: ROM.h5 or auto (default: the load's or its "
                 "scene's \"rom\")");
  app.add_flag("--full", o.model.full, "An FEM load on the full FEM, whatever the files say");
  app.add_flag("--no-plots", o.no_plots, "Skip the gnuplot PNGs");
  app.add_flag("--json", o.json, "Print one JSON object on stdout");
}

// Every run of SPEC, with a progress bar; WALL: the seconds they took.
std::vector<SimulationResult> simulate_all(const SimulationSpec& spec, double& wall) {
  const std::vector<SimulationConfig> configs = simulation_runs(spec);
  std::vector<SimulationResult> runs;
  const auto start = std::chrono::steady_clock::now();
  {
    ProgressBar bar(configs.size(), "simulate");
    runs = simulate_all(configs, [&bar] { bar.advance(); });
    bar.finish();
  }
  wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return runs;
}

// One run's histories under group G ("runs/<k>/").
void write_history(const std::filesystem::path& h5_path,
                   const std::vector<SimulationResult>& runs) {
  write_atomically(h5_path, [&](const std::filesystem::path& tmp) {
    Hdf5File h5(tmp, Hdf5File::Mode::create);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      write_run_history(h5, "runs/" + std::to_string(k) + "/", runs[k]);
    }
    h5.write_attribute("/", "runs", static_cast<long long>(runs.size()));
  });
}

// ParaView series of the FIRST run, every spec.vtu_stride-th step.
void write_drone_series(const std::filesystem::path& dir, const SimulationResult& first,
                        const SimulationSpec& spec) {
  std::vector<std::string> files;
  std::vector<double> times;
  for (std::size_t i = 0; i < first.time.size(); i += static_cast<std::size_t>(spec.vtu_stride)) {
    std::ostringstream name;
    name << "drone/drone_" << std::setw(5) << std::setfill('0') << files.size() << ".vtu";
    write_vtu(dir / name.str(),
              drone_grid(first, static_cast<Eigen::Index>(i), spec.config.rotors.arm_length,
                         spec.config.load.points_body));
    files.push_back(name.str());
    times.push_back(first.time[i]);
  }
  write_pvd(dir / "drone.pvd", files, times);
}

void write_error_plots(const std::filesystem::path& dir,
                       const std::vector<SimulationResult>& runs) {
  plot_errors(dir / "error_position.png", "|e_p| (m)", runs, &SimulationResult::error_position);
  plot_errors(dir / "error_velocity.png", "|e_v| (m/s)", runs, &SimulationResult::error_velocity);
  plot_errors(dir / "error_rotation.png", "|e_R|", runs, &SimulationResult::error_rotation);
}

// Sums over the runs for the summary.
struct RunTotals {
  int diverged = 0;
  long saturated = 0;
  double final_sum = 0.0, decay_sum = 0.0, decay_sq = 0.0, final_max = 0.0;
  int decay_n = 0;  // runs whose error decayed to 5%
  long load_solves = 0, load_failed = 0, load_iterations = 0;
  int load_max_iterations = 0;
  double load_worst = 0.0, load_seconds = 0.0;
  std::vector<double> step_seconds;  // every load solve's wall time

  void add(const SimulationResult& r) {
    if (r.status != SimulationStatus::ok) ++diverged;
    saturated += r.saturated_steps;
    final_sum += r.final_position_error;
    final_max = std::max(final_max, r.final_position_error);
    if (std::isfinite(r.decay_95_time)) {
      decay_sum += r.decay_95_time;
      decay_sq += r.decay_95_time * r.decay_95_time;
      ++decay_n;
    }
    load_solves += r.load_solves;
    load_failed += r.load_failed_solves;
    load_worst = std::max(load_worst, r.load_worst_residual);
    for (int it : r.load_iterations) {
      load_iterations += it;
      load_max_iterations = std::max(load_max_iterations, it);
    }
    for (double sec : r.load_seconds) load_seconds += sec;
    step_seconds.insert(step_seconds.end(), r.load_seconds.begin(), r.load_seconds.end());
  }
  double decay_mean() const { return decay_n ? decay_sum / decay_n : std::nan(""); }
  double decay_std() const {
    const double mean = decay_mean();
    return decay_n ? std::sqrt(std::max(0.0, decay_sq / decay_n - mean * mean)) : std::nan("");
  }
};

// Run K's entry of "per_run".
nlohmann::json run_json(const SimulationResult& r, std::size_t k, const SimulationSpec& spec) {
  nlohmann::json one = {{"status", to_string(r.status)},
                        {"final_position_error_m", r.final_position_error},
                        {"decay_95_s", number_or_null(r.decay_95_time)},
                        {"saturated_steps", r.saturated_steps}};
  if (r.load_solves > 0) {
    one["load_solves"] = r.load_solves;
    one["load_failed_solves"] = r.load_failed_solves;
    one["load_worst_residual"] = r.load_worst_residual;
  }
  if (!spec.targets.empty()) {
    const Eigen::Vector3d& t = spec.targets[k];
    one["target"] = {t.x(), t.y(), t.z()};
  }
  return one;
}

nlohmann::json summary_json(const SimulationSpec& spec, std::size_t runs, const RunTotals& s,
                            double wall, const nlohmann::json& per_run,
                            const std::filesystem::path& dir) {
  const double nruns = static_cast<double>(runs);
  // A load solve that did not converge held the previous wrench: the run is not what the
  // model says, so the status says so (exit 1) with the count and the worst residual.
  const std::string status = s.diverged ? "diverged" : s.load_failed ? "load_not_converged" : "ok";
  return {
      {"status", status},
      {"runs", runs},
      {"diverged_runs", s.diverged},
      {"controller", spec.config.controller == ControllerType::adaptive      ? "adaptive"
                     : spec.config.controller == ControllerType::feedforward ? "feedforward"
                                                                             : "geometric"},
      {"load", spec.load_type},
      {"load_mass_kg", spec.config.load.mass},
      {"final_position_error_m", s.final_sum / nruns},
      {"final_position_error_max_m", s.final_max},
      {"decay_95_s", number_or_null(s.decay_mean())},
      {"decay_95_std_s", number_or_null(s.decay_std())},
      {"decay_95_runs", s.decay_n},
      {"saturated_steps", s.saturated},
      {"simulated_s", spec.config.duration * nruns},
      {"wall_s", wall},
      {"per_run", per_run},
      {"load_solves", s.load_solves},
      {"load_failed_solves", s.load_failed},
      {"load_worst_residual", s.load_worst},
      {"load_newton_iterations_per_step",
       s.load_solves ? static_cast<double>(s.load_iterations) / static_cast<double>(s.load_solves)
                     : 0.0},
      {"load_newton_iterations_max", s.load_max_iterations},
      {"load_solve_s", s.load_seconds},
      {"load_solve_s_median",
       s.step_seconds.empty() ? nlohmann::json(nullptr) : nlohmann::json(median(s.step_seconds))},
      {"out", dir.string()}};
}

void print_summary(std::size_t runs, const RunTotals& s, double wall,
                   const std::filesystem::path& dir) {
  std::cout << "simulate: " << runs << " run(s), " << s.diverged << " diverged; final |e_p| "
            << s.final_sum / static_cast<double>(runs) << " m, 95% decay " << s.decay_mean()
            << " s; " << wall << " s wall -> " << dir.string() << "\n";
  if (s.load_solves > 0) {
    std::cout << "load: " << s.load_solves << " solves, " << s.load_failed
              << " not converged (previous wrench held), worst residual " << s.load_worst << "\n";
  }
}

int run(const Options& o) {
  const SimulationSpec spec = load_simulation_spec(o.spec_path, o.model);
  double wall = 0.0;
  const std::vector<SimulationResult> runs = simulate_all(spec, wall);
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  write_history(dir / "history.h5", runs);
  write_drone_series(dir, runs.front(), spec);
  if (!o.no_plots) write_error_plots(dir, runs);
  RunTotals totals;
  nlohmann::json per_run = nlohmann::json::array();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    totals.add(runs[k]);
    per_run.push_back(run_json(runs[k], k, spec));
  }
  // The load's own report (an FEM load on a reduced model: its certificate, "rom").
  const nlohmann::json load_report =
      spec.config.load.report ? spec.config.load.report() : nlohmann::json::object();
  if (o.json) {
    nlohmann::json summary = summary_json(spec, runs.size(), totals, wall, per_run, dir);
    summary.update(load_report);
    print_json(summary);
  } else {
    print_summary(runs.size(), totals, wall, dir);
    if (load_report.contains("rom")) {
      const nlohmann::json& r = load_report["rom"];
      std::cout << "reduced model " << r["file"].get<std::string>() << ": "
                << r["certified_answers"] << " answers certified, worst residual "
                << r["certificate_residual"]
                << (r["extrapolated"].get<bool>() ? ", EXTRAPOLATED" : "") << "\n";
    }
  }
  return totals.diverged || totals.load_failed ? 1 : 0;
}

Action setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  declare_options(app, *o);
  return [o]() { return run(*o); };
}

const Registrar registrar("simulate",
                          "Closed-loop flight simulation with the geometric controller (Sec. 4.1)",
                          setup);
}  // namespace
}  // namespace softdrone::cli
