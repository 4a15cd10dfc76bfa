// softdrone plan-grasp PLAN.json --out DIR [--rom ROM.h5 | --full] [--json]
// The open-loop grasp plan (thesis Sec. 2.2.4, 2.3.3): t_a by root finding, l*(t_a) and l*(t_g)
// by tendon IK, the schedule l(t) as CSV, HDF5 and the gripper's serial byte stream, plots and
// a ParaView series of the gripper along the plan. Formats: docs/ik.md.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "rom_report.hpp"
#include "softdrone/ik/grasp_plan.hpp"
#include "softdrone/ik/scene_ik_setup.hpp"
#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/hdf5_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/io/plot.hpp"
#include "softdrone/io/vtu_writer.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

namespace fs = std::filesystem;

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

nlohmann::json matrix_rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    rows.push_back(vector_json(m.row(i).transpose()));
  }
  return rows;
}

nlohmann::json ik_json(const ik::IkResult& r) {
  return {
      {"status", r.status_name()},
      {"initial_rest_lengths_m", vector_json(r.initial_rest_lengths)},
      {"rest_lengths_m", vector_json(r.rest_lengths)},
      {"objective", r.objective},
      {"initial_objective", r.initial_objective},
      {"fingertips", matrix_rows(r.fingertips)},
      {"iterations", r.iterations},
      {"solves", r.solves},
      {"failed_trials", r.failed_trials},
      {"kkt_error", std::isfinite(r.kkt_error) ? nlohmann::json(r.kkt_error) : nlohmann::json()},
      {"time_s", r.time_s}};
}

void write_schedule_csv(const fs::path& path, const ik::TendonSchedule& s, double rate_hz) {
  std::ostringstream out;
  out << std::setprecision(10) << "t,l0,l1,l2,l3\n";
  for (double t : s.sample_times(rate_hz)) {
    const Eigen::VectorXd l = s.at(t);
    out << t;
    for (Eigen::Index k = 0; k < l.size(); ++k) out << ',' << l[k];
    out << '\n';
  }
  write_text_atomically(path, out.str());
}

void write_schedule_hdf5(const fs::path& path, const ik::GraspPlanSpec& spec,
                         const ik::GraspPlan& plan) {
  write_atomically(path, [&](const fs::path& tmp) {
    Hdf5File h5(tmp, Hdf5File::Mode::create);
    const auto times = plan.schedule->sample_times(spec.schedule_rate_hz);
    Eigen::MatrixXd l(static_cast<Eigen::Index>(times.size()), 4);
    for (std::size_t i = 0; i < times.size(); ++i) {
      l.row(static_cast<Eigen::Index>(i)) = plan.schedule->at(times[i]).transpose();
    }
    h5.write("schedule/t", times);
    h5.write("schedule/rest_lengths", l);
    h5.write("approach/rest_lengths", Eigen::MatrixXd(plan.approach.rest_lengths.transpose()));
    h5.write("approach/fingertips", plan.approach.fingertips);
    h5.write("grasp/rest_lengths", Eigen::MatrixXd(plan.grasp.rest_lengths.transpose()));
    h5.write("grasp/fingertips", plan.grasp.fingertips);
    h5.write("target", Eigen::MatrixXd(spec.target.transpose()));
    h5.write_attribute("/", "status", std::string(ik::to_string(plan.status)));
    h5.write_attribute("/", "t_a", plan.approach_time.t_a);
    h5.write_attribute("/", "approach_setpoint_time", plan.approach_setpoint_time);
    h5.write_attribute("/", "t_g", spec.grasp_time);
    h5.write_attribute("/", "t_f", spec.final_time);
    h5.write_attribute("/", "j_tendon", plan.j_tendon);
  });
}

void write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  write_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw ComputationError("cannot write " + tmp.string());
  });
}

void plot_lengths(const fs::path& png, const ik::GraspPlanSpec& spec, const ik::GraspPlan& plan) {
  PlotSpec p;
  p.title = "Open-loop tendon schedule (t_a = " + std::to_string(plan.approach_time.t_a) +
            " s, t_g = " + std::to_string(spec.grasp_time) + " s)";
  p.x_label = "t (s)";
  p.y_label = "rest length (mm)";
  const auto times = plan.schedule->sample_times(spec.schedule_rate_hz);
  for (int k = 0; k < 4; ++k) {
    PlotSeries s;
    s.title = "group " + std::to_string(k);
    for (double t : times) {
      s.x.push_back(t);
      s.y.push_back(plan.schedule->at(t)[k] * 1e3);
    }
    p.series.push_back(s);
  }
  // The approach setpoint's time: t_a, or earlier for winches too slow to close after it.
  p.commands.push_back("set arrow from " + std::to_string(plan.approach_setpoint_time) +
                       ", graph 0 to " + std::to_string(plan.approach_setpoint_time) +
                       ", graph 1 nohead dt 2");
  p.commands.push_back("set arrow from " + std::to_string(spec.grasp_time) + ", graph 0 to " +
                       std::to_string(spec.grasp_time) + ", graph 1 nohead dt 2");
  write_plot_png(png, p);
}

// Side view (x-z, world) of the fingertips at t_a and t_g, the drone and the target.
void plot_fingertips(const fs::path& png, const ik::GraspPlanSpec& spec,
                     const ik::GraspPlan& plan) {
  PlotSpec p;
  p.title = "Fingertips at t_a and t_g against the target (side view)";
  p.x_label = "x (m)";
  p.y_label = "z (m)";
  p.equal_axes = true;
  auto points = [](const std::string& title, const Eigen::MatrixXd& m, const std::string& extra) {
    PlotSeries s;
    s.title = title;
    s.style = "points";
    s.extra = extra;
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      s.x.push_back(m(i, 0));
      s.y.push_back(m(i, 2));
    }
    return s;
  };
  p.series.push_back(points("fingertips at t_a", plan.approach.fingertips, "pt 7 ps 1.5"));
  p.series.push_back(points("fingertips at t_g", plan.grasp.fingertips, "pt 5 ps 1.5"));
  p.series.push_back(points("target centroid", Eigen::MatrixXd(spec.target.transpose()),
                            "pt 3 ps 2.5 lc rgb 'dark-green'"));
  Eigen::MatrixXd drone(2, 3);
  drone.row(0) = plan.approach_base.pose.translation().transpose();
  drone.row(1) = plan.grasp_base.pose.translation().transpose();
  p.series.push_back(points("drone at t_a, t_g", drone, "pt 1 ps 2"));
  write_plot_png(png, p);
}

void write_vtu_series(const fs::path& dir, const ik::GraspPlanSpec& spec, const ik::GraspPlan& plan,
                      ik::FingertipModel& model) {
  std::vector<std::string> files;
  std::vector<double> times;
  for (int k = 0; k < spec.vtu_frames; ++k) {
    const double t = spec.final_time * k / (spec.vtu_frames - 1);
    const ik::BaseState base = ik::base_state_at(*spec.trajectory, t, spec.inertial_load);
    if (!model.solve(plan.schedule->at(t), base)) {
      log_info("plan-grasp: no equilibrium at t = " + std::to_string(t) + " s, frame skipped (" +
               model.last_error() + ")");
      continue;
    }
    char name[64];
    std::snprintf(name, sizeof name, "gripper_%04d.vtu", k);
    write_vtu(dir / name, model.grid());
    files.emplace_back(name);
    times.push_back(t);
  }
  write_pvd(dir / "gripper.pvd", files, times);
}

Action setup(CLI::App& app) {
  auto plan_path = std::make_shared<std::string>();
  auto out_dir = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto rom_path = std::make_shared<std::string>();
  auto full = std::make_shared<bool>(false);
  app.add_option("PLAN", *plan_path, "Grasp plan file (JSON, see docs/ik.md)")->required();
  app.add_option("--out", *out_dir, "Output folder")->required();
  app.add_option("--rom", *rom_path,
                 "Solve the IKs' equilibria on this reduced model of the plan scene's finger "
                 "(default: the plan's \"rom\", else its scene's, else the full FEM; docs/rom.md)");
  app.add_flag("--full", *full, "Solve on the full FEM even if the plan or scene names a ROM");
  app.add_flag("--json", *json, "Print one JSON object on stdout");
  return [plan_path, out_dir, json, rom_path, full]() {
    ik::GraspPlanSpec spec = ik::load_grasp_plan(*plan_path);
    if (*full && !rom_path->empty()) throw InputError("", "--full", "excludes --rom");
    if (!rom_path->empty()) {
      if (!spec.scene_path)
        throw InputError("", "--rom", "the plan has no \"scene\" for a reduced model");
      spec.rom_path = *rom_path;
    }
    std::optional<FemScene> scene;
    if (spec.scene_path) {
      scene = load_fem_scene(*spec.scene_path);
    } else {
      log_info("plan-grasp: no \"scene\" in the plan, using the closed-form kinematic stand-in");
    }
    ik::choose_plan_rom(spec, scene, *full);
    std::optional<LoadedRom> rom;
    if (spec.rom_path) rom = load_rom(spec.rom_path->string(), *scene, log_info);
    const ik::GraspPlanModel planned =
        ik::grasp_plan_model(spec, scene, rom ? rom->model.get() : nullptr);
    ik::FingertipModel& model = *planned.model;
    const ik::GraspPlan plan = ik::plan_grasp(spec, model);
    nlohmann::json rom_report;  // the certificate of the grasp IK's answer, its last solve
    if (planned.reduced)
      rom_report = rom_report_json(rom->file, *rom->model, planned.reduced->certificates(),
                                   planned.reduced->extrapolated());
    log_info("plan-grasp: t_a = " + std::to_string(plan.approach_time.t_a) + " s; approach " +
             plan.approach.brief_report() + "; grasp " + plan.grasp.brief_report());
    nlohmann::json out = {
        {"status", ik::to_string(plan.status)},
        {"model", planned.name},
        {"t_a_s", plan.approach_time.t_a},
        {"approach_setpoint_time_s", plan.approach_setpoint_time},
        {"t_g_s", spec.grasp_time},
        {"t_f_s", spec.final_time},
        {"leading_fingers",
         plan.approach_time.leading_pair == 0 ? std::vector<int>{0, 1} : std::vector<int>{2, 3}},
        {"initial_rest_lengths_m", vector_json(spec.initial_rest_lengths)},
        {"approach", ik_json(plan.approach)},
        {"grasp", ik_json(plan.grasp)},
        {"j_tendon_m_s", plan.j_tendon},
        {"time_s", plan.time_s}};
    if (!rom_report.is_null()) out["rom"] = rom_report;
    if (plan.status == ik::GraspPlanStatus::solvable_edge) {
      log_info(
          "plan-grasp: warning: an IK stopped at the edge of what the FEM can solve (a finger "
          "pulled past its range without self-contact): the plan is written, its l* is "
          "as far as the model goes, not a stationary point");
    }
    if (plan.status == ik::GraspPlanStatus::ik_failed) {
      // Nothing is written for a plan whose IK failed: its bytes must never reach a gripper.
      if (*json) print_json(out);
      std::cerr << "softdrone: plan-grasp: the IK did not converge; no files written\n";
      return 1;
    }
    // Encode first: a length outside 0-255 mm is an input error and nothing is written.
    const auto bytes = ik::encode_schedule(*plan.schedule, spec.stream_rate_hz);
    const fs::path dir = *out_dir;
    fs::create_directories(dir);
    write_schedule_csv(dir / "schedule.csv", *plan.schedule, spec.schedule_rate_hz);
    write_schedule_hdf5(dir / "schedule.h5", spec, plan);
    write_bytes(dir / "setpoints.bin", bytes);
    plot_lengths(dir / "rest_lengths.png", spec, plan);
    plot_fingertips(dir / "fingertips.png", spec, plan);
    write_vtu_series(dir, spec, plan, model);
    out["files"] = {{"schedule_csv", (dir / "schedule.csv").string()},
                    {"schedule_hdf5", (dir / "schedule.h5").string()},
                    {"setpoints", (dir / "setpoints.bin").string()},
                    {"setpoint_frames", bytes.size() / ik::setpoint_frame_size},
                    {"stream_rate_hz", spec.stream_rate_hz},
                    {"rest_lengths_png", (dir / "rest_lengths.png").string()},
                    {"fingertips_png", (dir / "fingertips.png").string()},
                    {"pvd", (dir / "gripper.pvd").string()}};
    if (*json) {
      print_json(out);
    } else {
      std::cout << "t_a = " << plan.approach_time.t_a << " s, J_tendon = " << plan.j_tendon * 1e3
                << " mm/s; files in " << dir.string() << "\n";
    }
    return 0;
  };
}

const Registrar registrar("plan-grasp",
                          "Open-loop grasp plan: t_a, tendon schedule, serial byte stream", setup);

}  // namespace
}  // namespace softdrone::cli
