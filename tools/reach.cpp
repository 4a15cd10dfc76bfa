// softdrone reach DESIGN.json [--vs OTHER.json ...] | --study FILE [--model kinematic|fem]
//   [--samples N] [--joint1-max-deg A] --out DIR [--json]
// Fingertip reach, workspace and adaptability indicators of finger designs (thesis Sec. 3.2.1,
// Fig. 3-4), with plots, CSV and JSON in DIR. See docs/reach.md.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/io/units.hpp"
#include "softdrone/mesh/cgal_finger_mesher.hpp"
#include "softdrone/metrics/reach_study.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

struct Options {
  std::string design;
  std::vector<std::string> vs;
  std::string study;
  std::string model;
  int samples = 0;  // 0: the study's (or the default)
  double joint1_max_deg = 0.0;
  double contact_clearance = -1.0;
  int fem_steps = 0;
  bool fem_gravity = false;
  double edge_length = 0.0;
  int element_order = 0;  // 0: the study's (or the default)
  std::string rom;        // the FEM sweep on a reduced model: a file or "auto"
  std::string out;
  bool json = false;
};

ReachStudy build_study(const Options& o) {
  ReachStudy study;
  if (!o.study.empty()) {
    if (!o.design.empty() || !o.vs.empty()) {
      throw InputError("", "--study",
                       "give either --study FILE or DESIGN.json [--vs ...], not both");
    }
    study = load_reach_study(o.study);
  } else {
    if (o.design.empty()) throw InputError("", "DESIGN", "give a design file or --study FILE");
    study.designs.push_back(load_reach_design(o.design));
    for (const auto& v : o.vs) study.designs.push_back(load_reach_design(v));
    for (std::size_t i = 0; i < study.designs.size(); ++i) {
      for (std::size_t k = 0; k < i; ++k) {
        if (study.designs[i].name == study.designs[k].name) {
          study.designs[i].name += "_" + std::to_string(i);  // same file twice: keep outputs apart
          study.designs[i].finger.name = study.designs[i].name;
        }
      }
    }
  }
  if (!o.model.empty()) study.model = o.model;
  if (o.samples != 0) study.options.samples = o.samples;
  if (o.joint1_max_deg != 0.0) study.options.joint1_max = o.joint1_max_deg * kDeg;
  if (o.contact_clearance >= 0.0) study.options.contact_clearance = o.contact_clearance;
  std::string error;
  if (!study.options.is_valid(&error)) throw InputError("", "options", error);
  if (o.fem_steps != 0) study.fem.steps = o.fem_steps;
  if (o.fem_gravity) study.fem.gravity = true;
  if (o.edge_length != 0.0) study.fem.meshing.edge_length = o.edge_length;
  if (o.element_order != 0) study.fem.element_order = o.element_order;
  if (!o.rom.empty()) {
    if (study.model != "fem") throw InputError("", "--rom", "is for --model fem");
    study.fem.rom = o.rom;
  }
  study.fem.contact_clearance = study.options.contact_clearance;
  study.fem.stop_at_contact = study.options.stop_at_contact;
  if (study.model == "fem") {
    if (!study.fem.is_valid(&error)) throw InputError("", "fem options", error);
    study.fem.meshing.validate();
    for (const auto& d : study.designs) {
      if (!d.design) {
        throw InputError(study.source, "designs",
                         "design \"" + d.name + "\" has no design file; the FEM model needs one");
      }
    }
  }
  return study;
}

Action setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.add_option("DESIGN", o->design, "Design file (JSON); the first design compared");
  app.add_option("--vs", o->vs, "Further design files to compare with")->expected(1, 100);
  app.add_option("--study", o->study, "Reach study file (e.g. studies/design1_vs_design2.json)");
  app.add_option("--model", o->model, "kinematic (1-DOF chain) or fem")
      ->check(CLI::IsMember({"kinematic", "fem"}));
  app.add_option("--samples", o->samples, "Curve samples per design (>= 2)")
      ->check(CLI::Range(2, 1000000));
  app.add_option("--joint1-max-deg", o->joint1_max_deg, "Stop the motion at this joint-1 angle")
      ->check(CLI::Range(1e-9, 180.0));
  app.add_option("--contact-clearance-m", o->contact_clearance,
                 "Fingers touch when the chain comes this close to the mirror plane x = 0")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--fem-steps", o->fem_steps, "FEM: continuation steps (default 30)")
      ->check(CLI::Range(1, 100000));
  app.add_flag("--fem-gravity", o->fem_gravity, "FEM: include gravity (default off)");
  app.add_option("--edge-length-m", o->edge_length,
                 "FEM: mesh edge length (default " + std::to_string(kDefaultEdgeLength) + " m)")
      ->check(CLI::PositiveNumber);
  app.add_option(
         "--element-order", o->element_order,
         "FEM: 1 linear or 2 10-node tets (default " + std::to_string(kDefaultElementOrder) + ")")
      ->check(CLI::Range(1, 2));
  app.add_option("--rom", o->rom,
                 "FEM: sweep on the finger's reduced model: auto (trained once over the sweep's "
                 "loads and cached; docs/rom.md) or a ROM file of that finger");
  app.add_option("--out", o->out, "Output folder (JSON, CSV, PNG plots)")->required();
  app.add_flag("--json", o->json, "Print one JSON object on stdout");
  return [o]() {
    const ReachStudy study = build_study(*o);  // all input checked before anything is written
    const auto evaluations = evaluate_reach_study(study);
    bool fem_ok = true;
    for (const auto& e : evaluations)
      fem_ok = fem_ok && (!e.fem || e.fem->status == FemReachStatus::ok);
    nlohmann::json out = {{"status", fem_ok ? "ok" : "fem_failed"},
                          {"model", study.model},
                          {"study", study.source.string()},
                          {"samples", study.options.samples},
                          {"contact_clearance_m", study.options.contact_clearance},
                          {"stop_at_contact", study.options.stop_at_contact},
                          {"designs", reach_designs_json(evaluations, study)}};
    const auto files = write_reach_outputs(o->out, evaluations, study);
    nlohmann::json written = nlohmann::json::array();
    for (const auto& f : files) written.push_back(f.string());
    out["files"] = written;
    const std::filesystem::path json_path = std::filesystem::path(o->out) / "reach.json";
    write_text_atomically(json_path, out.dump(2) + "\n");
    log_info("reach: wrote " + json_path.string() + " and " + std::to_string(files.size()) +
             " files in " + o->out);
    if (o->json) {
      print_json(out);
    } else {
      std::cout << std::fixed << std::setprecision(4);
      for (const auto& e : evaluations) {
        const auto& r = e.kinematic;
        std::cout << e.design->name << ": reach " << r.reach.front() << " m straight, "
                  << r.reach_at_stop << " m at the stop (" << to_string(r.stop_reason)
                  << ", joint 1 " << std::setprecision(1) << r.stop_joint1 / kDeg
                  << " deg); workspace " << std::setprecision(2) << r.workspace * 1e4
                  << " cm^2; longest rigid segment " << std::setprecision(1)
                  << r.longest_rigid_segment * 1e3 << " mm\n"
                  << std::setprecision(4);
        if (e.fem) {
          std::cout << "  fem: " << to_string(e.fem->status) << ", " << e.fem->steps.size()
                    << " equilibria (" << to_string(e.fem->stop_reason) << " at joint 1 "
                    << std::setprecision(1) << e.fem->final_joint1 / kDeg << " deg), reach "
                    << std::setprecision(4)
                    << (e.fem->steps.empty() ? 0.0 : e.fem->steps.back().reach) << " m; tip within "
                    << e.fem->max_path_distance * 1e3 << " mm of the 1-DOF path (rms "
                    << e.fem->rms_path_distance * 1e3 << " mm)\n";
        }
      }
    }
    return fem_ok ? 0 : 1;
  };
}

const Registrar registrar("reach",
                          "Fingertip reach, workspace and adaptability of finger designs "
                          "(thesis Fig. 3-4)",
                          setup);
}  // namespace
}  // namespace softdrone::cli
