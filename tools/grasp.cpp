// softdrone grasp TRIAL.json --out DIR [--rom ROM.h5 | --full] [--json]: one dynamic grasp trial
// (thesis Sec. 2.3.3, 4.1): the drone flies to the object with the soft gripper hanging from it,
// the fingers follow the tendon schedule, and the outcome says whether it grasped
// (docs/grasping.md). Writes grasp.json, history.h5 (flight, object, finger nodes), ParaView series
// (fingers.pvd, object.pvd) and side_view.gif.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "flight_history.hpp"
#include "rom_report.hpp"
#include "softdrone/grasp/grasp_rom.hpp"
#include "softdrone/grasp/grasp_spec.hpp"
#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/hdf5_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/io/plot.hpp"
#include "softdrone/io/vtu_writer.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

struct Options {
  std::string spec_path, out, rom;
  bool json = false, no_pictures = false, full = false;
};

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The fingers' corner tets, assembled like their nodes.
Eigen::MatrixXi finger_tets(const FemScene& scene) {
  Eigen::Index rows = 0;
  for (const FemBody& b : scene.bodies) rows += b.mesh.tets.rows();
  Eigen::MatrixXi tets(rows, 4);
  Eigen::Index row = 0;
  int offset = 0;
  for (const FemBody& b : scene.bodies) {
    tets.middleRows(row, b.mesh.tets.rows()) = b.mesh.tets.array() + offset;
    row += b.mesh.tets.rows();
    offset += static_cast<int>(b.mesh.nodes.rows());
  }
  return tets;
}

Eigen::MatrixXd placed(const Eigen::MatrixXd& body_points, const Eigen::Vector3d& p,
                       const Eigen::Matrix3d& r) {
  return ((body_points * r.transpose()).rowwise() + p.transpose()).eval();
}

void write_history(const std::filesystem::path& path, const GraspTrialResult& r,
                   const Eigen::MatrixXi& tets) {
  const GraspHistory& h = r.history;
  const Eigen::Index frames = static_cast<Eigen::Index>(h.time.size());
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    Hdf5File h5(tmp, Hdf5File::Mode::create);
    write_run_history(h5, "flight/", r.flight);
    Eigen::MatrixXd drone(frames, 3), object(frames, 3), object_rotation(frames, 9);
    Eigen::MatrixXd nodes(frames, frames ? h.finger_nodes.front().size() : 0);
    for (Eigen::Index k = 0; k < frames; ++k) {
      const std::size_t f = static_cast<std::size_t>(k);
      drone.row(k) = h.drone_position[f].transpose();
      object.row(k) = h.object_position[f].transpose();
      for (int i = 0; i < 9; ++i) object_rotation(k, i) = h.object_rotation[f](i / 3, i % 3);
      const Eigen::MatrixXd& n = h.finger_nodes[f];
      for (Eigen::Index i = 0; i < n.rows(); ++i) nodes.block<1, 3>(k, 3 * i) = n.row(i);
    }
    h5.write("frames/time", h.time);
    h5.write("frames/drone_position", drone);
    h5.write("frames/object_position", object);
    h5.write("frames/object_rotation", object_rotation);
    h5.write("frames/finger_nodes", nodes);  // frame by (x0 y0 z0 x1 ...), world
    h5.write("frames/max_contact_force", h.max_contact_force);
    h5.write("frames/min_object_gap", h.min_object_gap);
    h5.write("fingers/tets", tets);
    h5.write_attribute("/", "outcome", std::string(to_string(r.verdict.outcome)));
    h5.write_attribute("/", "reason", r.verdict.reason);
  });
}

void write_series(const std::filesystem::path& dir, const GraspTrialResult& r,
                  const Eigen::MatrixXi& tets, const RigidShape& shape) {
  Eigen::MatrixXd vertices;
  Eigen::MatrixXi triangles;
  shape.tessellate(vertices, triangles);
  std::vector<std::string> finger_files, object_files;
  const GraspHistory& h = r.history;
  for (std::size_t k = 0; k < h.time.size(); ++k) {
    std::ostringstream f, o;
    f << "fingers/fingers_" << std::setw(5) << std::setfill('0') << k << ".vtu";
    o << "object/object_" << std::setw(5) << std::setfill('0') << k << ".vtu";
    VtuGrid fingers;
    fingers.points = h.finger_nodes[k];
    fingers.cells = tets;
    write_vtu(dir / f.str(), fingers);
    VtuGrid object;
    object.points = placed(vertices, h.object_position[k], h.object_rotation[k]);
    object.cells = triangles;
    write_vtu(dir / o.str(), object);
    finger_files.push_back(f.str());
    object_files.push_back(o.str());
  }
  write_pvd(dir / "fingers.pvd", finger_files, h.time);
  write_pvd(dir / "object.pvd", object_files, h.time);
}

// The side view (x-z) of every frame (at most about 80): finger nodes, the object's outline,
// the drone and the ground, on fixed ranges.
void write_side_view(const std::filesystem::path& gif, const GraspTrialResult& r,
                     const RigidShape& shape) {
  const GraspHistory& h = r.history;
  if (h.time.empty()) return;
  Eigen::MatrixXd vertices;
  Eigen::MatrixXi triangles;
  shape.tessellate(vertices, triangles);
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, z_hi = 0.0;
  for (std::size_t k = 0; k < h.time.size(); ++k) {
    x_lo = std::min({x_lo, h.drone_position[k].x(), h.object_position[k].x()});
    x_hi = std::max({x_hi, h.drone_position[k].x(), h.object_position[k].x()});
    z_hi = std::max(z_hi, h.drone_position[k].z());
  }
  const double pad = 0.3;
  const std::size_t stride = std::max<std::size_t>(1, h.time.size() / 80);
  std::vector<PlotSpec> frames;
  for (std::size_t k = 0; k < h.time.size(); k += stride) {
    PlotSpec p;
    std::ostringstream title;
    title << std::fixed << std::setprecision(2) << "t = " << h.time[k] << " s   ("
          << to_string(r.verdict.outcome) << ")";
    p.title = title.str();
    p.x_label = "x (m)";
    p.y_label = "z (m)";
    p.equal_axes = true;
    p.width_px = 900;
    p.height_px = 600;
    std::ostringstream xr, zr;
    xr << "set xrange [" << x_lo - pad << ":" << x_hi + pad << "]";
    zr << "set yrange [-0.02:" << z_hi + 0.15 << "]";
    p.commands = {xr.str(), zr.str()};
    PlotSeries fingers{"fingers", {}, {}, "points", "pt 7 ps 0.3 lc rgb '#d95f02'"};
    const Eigen::MatrixXd& n = h.finger_nodes[k];
    for (Eigen::Index i = 0; i < n.rows(); i += std::max<Eigen::Index>(1, n.rows() / 3000)) {
      fingers.x.push_back(n(i, 0));
      fingers.y.push_back(n(i, 2));
    }
    PlotSeries object{"object", {}, {}, "points", "pt 7 ps 0.3 lc rgb '#1b9e77'"};
    const Eigen::MatrixXd v = placed(vertices, h.object_position[k], h.object_rotation[k]);
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      object.x.push_back(v(i, 0));
      object.y.push_back(v(i, 2));
    }
    PlotSeries drone{"drone",
                     {h.drone_position[k].x()},
                     {h.drone_position[k].z()},
                     "points",
                     "pt 5 ps 1.5 lc rgb '#7570b3'"};
    PlotSeries ground{"ground", {x_lo - pad, x_hi + pad}, {0.0, 0.0}, "lines", "lc rgb '#666666'"};
    p.series = {fingers, object, drone, ground};
    frames.push_back(std::move(p));
  }
  write_animation_gif(gif, frames, 0.1);
}

nlohmann::json summary_json(const GraspTrialResult& r, const std::filesystem::path& dir) {
  nlohmann::json j;
  j["outcome"] = to_string(r.verdict.outcome);
  j["reason"] = r.verdict.reason;
  j["status"] = r.cancelled           ? "cancelled"
                : r.jammed            ? "jammed"
                : r.gripper_converged ? "completed"
                                      : "gripper_failed";
  j["object_lift_m"] = r.object_lift_m;
  j["max_object_lift_m"] = r.observations.max_lift;
  j["max_penetration_m"] = r.max_penetration_m;
  j["min_gap_m"] = finite_or_null(r.min_gap_m);
  j["max_contact_force_N"] = r.max_contact_force_N;
  j["touched"] = r.observations.touched;
  j["end_contacts"] = r.observations.end_contacts;
  j["end_axis_distance_m"] = r.observations.end_axis_distance;
  j["drone_stable"] = r.observations.drone_stable;
  j["flight_status"] = to_string(r.flight.status);
  j["final_position_error_m"] = r.flight.final_position_error;
  j["model"] = r.rigid ? "rigid" : r.reduced ? "rom" : "full";
  j["steps"] = r.steps;
  j["newton_iterations"] = r.newton_iterations;
  j["time_s"] = r.wall_seconds;
  j["simulated_s"] = r.flight.time.empty() ? 0.0 : r.flight.time.back();
  if (!r.gripper_converged || r.jammed) j["gripper_failure"] = r.gripper_failure;
  j["files"] = {{"summary", (dir / "grasp.json").string()},
                {"history", (dir / "history.h5").string()},
                {"fingers_pvd", (dir / "fingers.pvd").string()},
                {"object_pvd", (dir / "object.pvd").string()},
                {"side_view_gif", (dir / "side_view.gif").string()}};
  return j;
}

int run(const Options& o) {
  GraspTrialSpec spec = load_grasp_trial_spec(o.spec_path);
  // The fingers' model: --full, else --rom, else the trial's gripper.rom, else the gripper
  // scene's "rom", else the full FEM.
  const std::string rom = spec.rigid ? std::string() : chosen_rom(o.rom, o.full, spec.gripper);
  if (spec.rigid && !o.rom.empty())
    throw InputError(o.spec_path, "gripper.rigid",
                     "--rom is for soft fingers; this gripper is rigid");
  if (spec.rigid) log_info("grasp: the rigid hinged comparator (the trial's gripper.rigid)");
  std::string rom_file;
  if (!rom.empty()) {
    const LoadedRom loaded = load_grasp_rom(rom, spec.gripper, log_info);
    spec.rom = loaded.model;
    rom_file = loaded.file;
    log_info("grasp: the fingers on the reduced model " + loaded.file);
  }
  const double duration = spec.flight.duration;
  double next_report = 0.0;
  const auto wall_start = std::chrono::steady_clock::now();
  spec.progress = [&](double t, const WorldContactReport& c) {
    if (t + 1e-9 < next_report) return;
    next_report += 0.1;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    std::ostringstream line;
    line << std::fixed << std::setprecision(2) << "grasp: t = " << t << " / " << duration << " s, "
         << c.object_contacts << " finger nodes on the object, largest contact force "
         << std::setprecision(3) << c.max_contact_force << " N; " << std::setprecision(0) << wall
         << " s so far";
    if (t > 0.0) line << ", about " << wall * (duration - t) / t << " s to go";
    log_info(line.str());
  };
  const GraspTrialResult r = run_grasp_trial(spec);
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  const Eigen::MatrixXi tets = finger_tets(spec.gripper);
  write_history(dir / "history.h5", r, tets);
  if (!o.no_pictures) {
    write_series(dir, r, tets, spec.object.shape);
    write_side_view(dir / "side_view.gif", r, spec.object.shape);
  }
  nlohmann::json summary = summary_json(r, dir);
  if (!rom_file.empty()) summary["rom_file"] = rom_file;
  write_atomically(dir / "grasp.json", [&](const std::filesystem::path& tmp) {
    std::ofstream(tmp) << summary.dump(2) << "\n";
  });
  if (o.json) {
    print_json(summary);
  } else {
    std::cout << "grasp: " << to_string(r.verdict.outcome) << " (" << r.verdict.reason << "), lift "
              << r.object_lift_m << " m, closest gap " << r.min_gap_m
              << " m, largest contact force " << r.max_contact_force_N << " N, " << r.steps
              << " steps in " << r.wall_seconds << " s; results in " << dir.string() << "\n";
  }
  return r.gripper_converged && !r.cancelled ? 0 : 1;
}

Action setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.add_option("TRIAL", o->spec_path, "Grasp trial file (JSON, docs/grasping.md)")->required();
  app.add_option("--out", o->out, "Output folder")->required();
  app.add_option("--rom", o->rom,
                 "The fingers' reduced model: a ROM file or auto (trained with contact snapshots, "
                 "docs/grasping.md)");
  app.add_flag("--full", o->full, "The full FEM even if the gripper scene names a reduced model");
  app.add_flag("--no-pictures", o->no_pictures, "Skip the ParaView series and the GIF");
  app.add_flag("--json", o->json, "Print one JSON object on stdout");
  return [o]() { return run(*o); };
}

const Registrar registrar("grasp", "One dynamic grasp trial of the soft gripper (Sec. 4.1)", setup);

}  // namespace
}  // namespace softdrone::cli
