// softdrone solve SCENE.json --out RESULT.h5 [--vtu FILE] [--rom ROM.h5 | --full] [--json]: the
// quasi-static equilibrium of a scene (thesis Sec. 2.2.3) by Newton's method, on the full FEM or
// on a finger's reduced model (--rom, or the scene's "rom") with the full model's certificate;
// exit 1 if it did not converge.
#include <iostream>
#include <numbers>

#include "rom_report.hpp"
#include "softdrone/fem/equilibrium_output.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/io/vtu_writer.hpp"
#include "softdrone/metrics/fem_reach.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/rom/reduced_scene.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

nlohmann::json matrix_rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

// Equivalent joint angles (deg, closing positive) of every finger of a design scene at the
// solver's answer: each finger's rest and deformed nodes in its own frame.
nlohmann::json joint_angles_deg(const FemScene& scene, const EquilibriumSolver& solver,
                                const Eigen::MatrixXd& y) {
  const FingerDesign design = load_finger_design(scene.design);
  nlohmann::json fingers = nlohmann::json::array();
  for (int b = 0; b < solver.num_bodies(); ++b) {
    const FemBody& body = solver.model(b).body();
    const Eigen::Isometry3d to_finger = (scene.base_pose * body.frame).inverse();
    const Eigen::Isometry3d rest_to_finger = body.frame.inverse();
    const Eigen::MatrixXd& rest = body.mesh.nodes;
    Eigen::MatrixXd rest_f(rest.rows(), 3), deformed_f(rest.rows(), 3);
    for (Eigen::Index i = 0; i < rest.rows(); ++i) {
      // The finger-frame rest nodes as meshed where the body has them: the same for every copy
      // of the finger, so nodes on a segment's bounding plane count alike for all four.
      rest_f.row(i) = body.frame_nodes.rows() == rest.rows()
                          ? Eigen::RowVector3d(body.frame_nodes.row(i))
                          : (rest_to_finger * Eigen::Vector3d(rest.row(i).transpose())).transpose();
      const Eigen::Vector3d p = y.row(solver.body_offsets()[static_cast<std::size_t>(b)] + i);
      deformed_f.row(i) = (to_finger * p).transpose();
    }
    const Eigen::Vector3d a =
        equivalent_joint_angles(design, rest_f, deformed_f) * 180.0 / std::numbers::pi;
    fingers.push_back({a[0], a[1], a[2]});
  }
  return fingers;
}

// The scene solved on the reduced model in ROM_PATH, with its certificate in REPORT.
EquilibriumAnswer reduced_answer(const FemScene& scene, const std::string& rom_path,
                                 nlohmann::json& report) {
  const LoadedRom rom = load_rom(rom_path, scene, log_info);
  ReducedScene reduced(scene, *rom.model);  // the scene's body acceleration included
  const SolveSummary s = reduced.solve(scene.rest_lengths, scene.base_pose);
  report = rom_report_json(rom.file, *rom.model, reduced.certificates(), reduced.extrapolated());
  return {reduced.positions(), reduced.tendon_tensions(), s, false};
}

Action setup(CLI::App& app) {
  auto scene_path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto vtu = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto rom_option = std::make_shared<std::string>();
  auto full = std::make_shared<bool>(false);
  app.add_option("SCENE", *scene_path, "Scene file (JSON, SI units; see docs/fem.md)")->required();
  app.add_option("--out", *out, "Result file (HDF5; layout: docs/architecture.md)")->required();
  app.add_option("--vtu", *vtu, "Also write the deformed mesh for ParaView (.vtu)");
  app.add_option("--rom", *rom_option,
                 "Solve on this reduced model (ROM file of softdrone rom train, or auto: trained "
                 "once and cached; docs/rom.md; default: the scene's \"rom\")");
  app.add_flag("--full", *full, "Solve on the full FEM even if the scene names a reduced model");
  app.add_flag("--json", *json, "Print one JSON object on stdout");
  return [=]() {
    const FemScene scene = load_fem_scene(*scene_path);
    const std::string rom = chosen_rom(*rom_option, *full, scene);
    EquilibriumSolver solver(scene);
    log_info("solving " + std::to_string(solver.num_bodies()) + " bodies, " +
             std::to_string(solver.num_nodes()) + " nodes" +
             (rom.empty() ? "" : " on the reduced model " + rom));
    EquilibriumAnswer answer;
    nlohmann::json rom_report;
    if (rom.empty()) {
      solver.solve(scene.rest_lengths, scene.base_pose);
      answer = {solver.positions(), solver.tendon_tensions(), solver.summary(), true};
    } else {
      answer = reduced_answer(scene, rom, rom_report);
    }
    const SolveSummary& s = answer.summary;
    log_info(s.report());
    write_equilibrium_hdf5(*out, solver, scene.rest_lengths, answer);
    if (!vtu->empty()) write_vtu(*vtu, equilibrium_vtu(solver, answer.positions));
    const Eigen::VectorXd& tension = answer.tendon_tensions;
    const Eigen::MatrixXd tips = solver.fingertip_positions(answer.positions);
    nlohmann::json result = {
        {"status", to_string(s.status)},
        {"iterations", s.iterations},
        {"projected_iterations", s.projected_iterations},
        {"factorizations", s.factorizations},
        {"pcg_iterations", s.pcg_iterations},
        {"continued", s.continued()},
        {"continuation_steps", s.continuation_steps},
        {"rejected_steps", s.rejected_steps},
        {"residual", s.residual},
        {"load_scale_N", s.load_scale},
        {"solve_s", s.solve_seconds},
        {"bodies", solver.num_bodies()},
        {"nodes", solver.num_nodes()},
        {"fingertips", matrix_rows(tips)},
        {"tendon_tension_N", std::vector<double>(tension.data(), tension.data() + tension.size())},
        {"model", rom.empty() ? "fem" : "rom"},
        {"out", *out}};
    if (!scene.design.empty())
      result["joint_angles_deg"] = joint_angles_deg(scene, solver, answer.positions);
    if (!rom_report.is_null()) result["rom"] = rom_report;
    if (rom.empty() && solver.has_body_contact()) {
      const BodyContactState c = solver.contact_state();
      result["finger_contact"] = {{"solved_together", solver.solved_in_contact()},
                                  {"active_pairs", c.active_pairs},
                                  {"min_distance_m", c.min_distance},
                                  {"margin_m", c.margin},
                                  {"penetrating_nodes", c.penetrating_nodes}};
    }
    if (*json) {
      print_json(result);
    } else {
      std::cout << "solve: " << s.report() << "\n";
      for (Eigen::Index i = 0; i < tips.rows(); ++i)
        std::cout << "fingertip " << i << ": " << tips.row(i) << " m\n";
    }
    return s.converged() ? 0 : 1;
  };
}

const Registrar registrar("solve", "Quasi-static FEM equilibrium of a scene (Newton, CHOLMOD)",
                          setup);
}  // namespace
}  // namespace softdrone::cli
