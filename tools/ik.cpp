// softdrone ik SCENE.json --objective grasp|approach-c1|approach-c2 --target X,Y,Z
//   [--pose FILE | --drone-position X,Y,Z] [--method ipopt|nlopt|thesis]
//   [--strategy trust-region|direct] [--design FILE] [--rom ROM.h5 [--polish] | --full] [--json]
// The tendon rest lengths that optimise a fingertip objective (thesis Sec. 2.2.1-2.2.2) on the
// FEM equilibrium of a gripper scene (or on a finger's reduced model, with the full model's
// certificate of the answer), inside the design's winch travel.
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include "rom_report.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/ik/fem_fingertip_model.hpp"
#include "softdrone/ik/rom_fingertip_model.hpp"
#include "softdrone/ik/rom_polish.hpp"
#include "softdrone/ik/scene_ik_setup.hpp"
#include "softdrone/ik/tendon_ik.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

// Pose file: {"position_m": [x, y, z], "rpy_deg": [roll, pitch, yaw] (optional, extrinsic
// x-y-z), "acceleration_m_s2": [ax, ay, az] (optional)}.
ik::BaseState load_pose(const std::filesystem::path& path) {
  JsonReader r = JsonReader::from_file(path);
  ik::BaseState base;
  base.pose.translation() = r.vector3("position_m");
  const Eigen::Vector3d rpy =
      r.vector3_or("rpy_deg", Eigen::Vector3d::Zero()) * (std::numbers::pi / 180.0);
  base.pose.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                        Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                        Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                           .toRotationMatrix();
  base.acceleration = r.vector3_or("acceleration_m_s2", Eigen::Vector3d::Zero());
  r.finish();
  return base;
}

// The design whose winch travel bounds the rest lengths: --design, else the scene's
// mesh.design.
std::filesystem::path design_of_scene(const std::filesystem::path& scene,
                                      const std::string& option) {
  if (!option.empty()) return option;
  std::ifstream in(scene);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_object() && j.contains("mesh") && j["mesh"].is_object() &&
      j["mesh"].contains("design") && j["mesh"]["design"].is_string()) {
    return scene.parent_path() / j["mesh"]["design"].get<std::string>();
  }
  throw InputError(scene, "mesh.design",
                   "the scene names no design; give --design FILE for the winch travel "
                   "(tendons.rest_length_min_m / rest_length_max_m)");
}

nlohmann::json matrix_rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(m(i, k));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

struct IkArgs {
  std::string scene, objective, target, pose, drone_position, method = "ipopt", design, initial,
                                                              strategy = "trust-region", rom;
  int max_iterations = 200;
  bool polish = false;
  bool full = false;
  bool json = false;
};

void declare_options(CLI::App& app, IkArgs& a) {
  app.add_option("SCENE", a.scene, "Gripper scene file (JSON, see docs/fem.md)")->required();
  app.add_option("--objective", a.objective, "grasp | approach-c1 | approach-c2 (Sec. 2.2.1)")
      ->required();
  app.add_option("--target", a.target, "Target centroid o in the world frame, X,Y,Z (m)")
      ->required();
  auto* pose =
      app.add_option("--pose", a.pose, "Drone pose file: {position_m, rpy_deg, acceleration_m_s2}");
  app.add_option("--drone-position", a.drone_position, "Drone position X,Y,Z (m), level")
      ->excludes(pose);
  app.add_option("--method", a.method, "ipopt (default) | nlopt | thesis");
  app.add_option("--strategy", a.strategy,
                 "trust-region (default: the method minimises a linearised fingertip model, the "
                 "FEM is solved at its steps) | direct (every evaluation an FEM solve)");
  app.add_option("--design", a.design, "Design file for the winch travel (default: the scene's)");
  app.add_option("--initial", a.initial, "Initial rest lengths L0,L1,L2,L3 (m; default: scene)");
  app.add_option("--max-iterations", a.max_iterations, "Optimizer iteration limit");
  app.add_option("--rom", a.rom,
                 "Solve the equilibria on this reduced model (softdrone rom train, docs/rom.md; "
                 "default: the scene's \"rom\")");
  app.add_flag("--full", a.full, "Solve on the full FEM even if the scene names a reduced model");
  app.add_flag("--polish", a.polish,
               "With --rom: end with the full FEM's equilibrium at the answer, started from the "
               "reduced one, and report the fingertip shift and the objective on both");
  app.add_flag("--json", a.json, "Print one JSON object on stdout");
}

// --initial L0,L1,L2,L3 (m).
Eigen::Vector4d parse_initial(const std::string& text) {
  std::vector<double> l;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    try {
      l.push_back(std::stod(part));
    } catch (const std::exception&) {
      l.clear();
      break;
    }
  }
  if (l.size() != 4) throw InputError("", "--initial", "expected four lengths L0,L1,L2,L3 (m)");
  return {l[0], l[1], l[2], l[3]};
}

// The objective, target and base of the options (in the order the options are checked).
void read_objective(const IkArgs& a, ik::IkProblem& problem) {
  const auto o = parse_triple("--target", a.target);
  problem.target = Eigen::Vector3d(o[0], o[1], o[2]);
  if (!a.pose.empty()) {
    problem.base = load_pose(a.pose);
  } else if (!a.drone_position.empty()) {
    const auto p = parse_triple("--drone-position", a.drone_position);
    problem.base.pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  }
}

nlohmann::json result_json(const IkArgs& a, const ik::IkProblem& problem,
                           const ik::IkOptions& options, const ik::IkResult& r,
                           int newton_iterations) {
  return {{"status", r.status_name()},
          {"objective_name", a.objective},
          {"method", optim::to_string(options.method)},
          {"strategy", ik::to_string(r.strategy)},
          {"initial_rest_lengths_m", vector_json(r.initial_rest_lengths)},
          {"rest_lengths_m", vector_json(r.rest_lengths)},
          {"objective", r.objective},
          {"initial_objective", r.initial_objective},
          {"kkt_error",
           std::isnan(r.kkt_error) ? nlohmann::json(nullptr) : nlohmann::json(r.kkt_error)},
          {"fingertips", matrix_rows(r.fingertips)},
          {"target_m", {problem.target.x(), problem.target.y(), problem.target.z()}},
          {"iterations", r.iterations},
          {"solves", r.solves},
          {"failed_trials", r.failed_trials},
          {"newton_iterations", newton_iterations},
          {"time_s", r.time_s},
          {"report", r.brief_report()}};
}

int run(const IkArgs& a) {
  ik::IkProblem problem;
  problem.objective = ik::objective_from_string(a.objective, "--objective");
  ik::IkOptions options;
  options.method = ik::ik_method_from_string(a.method, "--method");
  options.strategy = ik::ik_strategy_from_string(a.strategy, "--strategy");
  if (a.max_iterations < 1) throw InputError("", "--max-iterations", "must be >= 1");
  options.max_iterations = a.max_iterations;
  read_objective(a, problem);
  const std::filesystem::path scene_path = a.scene;
  const FingerDesign design = load_finger_design(design_of_scene(scene_path, a.design));
  const FemScene scene = load_fem_scene(scene_path);
  std::optional<Eigen::VectorXd> initial;
  if (!a.initial.empty()) initial = parse_initial(a.initial);
  ik::set_winch_travel(problem, scene, design, scene_path, initial, "--initial");
  const std::string rom_file = chosen_rom(a.rom, a.full, scene);
  int newton_iterations = 0;
  nlohmann::json rom_report, polish;
  if (a.polish && rom_file.empty())
    throw InputError("", "--polish", "needs a reduced model (--rom ROM.h5 or the scene's \"rom\")");
  ik::IkResult r;
  if (rom_file.empty()) {
    auto fem = std::make_unique<ik::FemFingertipModel>(scene);
    log_info("ik: " + a.objective + " with " + a.method + " on " + scene_path.string() + " (" +
             std::to_string(fem->num_nodes()) + " nodes, " +
             std::to_string(fem->num_solved_nodes()) + " solved for)");
    r = ik::solve_tendon_ik(*fem, problem, options);
    newton_iterations = fem->newton_iterations();
  } else {
    const LoadedRom loaded = load_rom(rom_file, scene, log_info);
    const ReducedModel& model = *loaded.model;
    ik::RomFingertipModel rom(scene, model);
    log_info("ik: " + a.objective + " with " + a.method + " on " + scene_path.string() +
             " on the reduced model " + loaded.file);
    r = ik::solve_tendon_ik(rom, problem, options);
    newton_iterations = rom.newton_iterations();
    rom_report = rom_report_json(loaded.file, model, rom.certificates(), rom.extrapolated());
    if (a.polish && r.usable()) {
      EquilibriumSolver full(scene);
      if (const auto p = ik::polish_on_full_model(scene, full, problem, r.rest_lengths, rom)) {
        log_info("ik: polished on the full FEM: " + p->summary.report() + "; fingertips moved " +
                 std::to_string(1e3 * p->fingertip_shift) + " mm");
        polish = p->to_json();
      }
    }
  }
  log_info(r.brief_report());
  if (a.json) {
    nlohmann::json result = result_json(a, problem, options, r, newton_iterations);
    result["model"] = rom_file.empty() ? "fem" : "rom";
    if (!rom_report.is_null()) result["rom"] = rom_report;
    if (!polish.is_null()) result["polish"] = polish;
    print_json(result);
  } else {
    std::cout << r.brief_report() << "\nrest lengths (mm):";
    for (Eigen::Index k = 0; k < r.rest_lengths.size(); ++k) {
      std::cout << ' ' << r.rest_lengths[k] * 1e3;
    }
    std::cout << "\n";
  }
  if (a.polish && (polish.is_null() || polish["status"] != "converged")) return 1;
  return r.usable() ? 0 : 1;  // solvable_edge: a usable l*, its status says what it is
}

Action setup(CLI::App& app) {
  auto a = std::make_shared<IkArgs>();
  declare_options(app, *a);
  return [a]() { return run(*a); };
}

const Registrar registrar("ik", "Tendon rest lengths for a fingertip objective (IK, Sec. 2.2)",
                          setup);

}  // namespace
}  // namespace softdrone::cli
