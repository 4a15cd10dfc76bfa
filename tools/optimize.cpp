// softdrone optimize OPT.json --out DIR [--json]: kinematic design optimization through
// lib/softdrone/optim (multi-start Ipopt), then the FEM refinement when requested and available.
#include <iostream>
#include <memory>

#include "softdrone/study/design_optimizer.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

Action setup(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto refine = std::make_shared<bool>(false);
  auto evaluations = std::make_shared<int>(0);
  app.add_option("OPT", *path, "Optimization file (JSON)")->required();
  app.add_option("--out", *out, "Output folder for the optimized design file")->required();
  app.add_flag("--json", *json, "Print one JSON object on stdout");
  app.add_flag("--refine-fem", *refine,
               "Then refine the kinematic optimum with the FEM in the loop, remeshing every "
               "candidate (NLopt COBYLA with the kinematic constraints unless the file's "
               "fem_refinement.method says nlopt-bobyqa)");
  app.add_option("--fem-evaluations", *evaluations,
                 "FEM evaluations of the refinement (default: fem_refinement.max_evaluations, 30)")
      ->check(CLI::Range(1, 100000))
      ->needs("--refine-fem");
  return [path, out, json, refine, evaluations]() {
    DesignOptimizationSpec spec = load_design_optimization(*path);
    if (*refine) spec.fem_refinement = true;
    if (*evaluations > 0) spec.fem_max_evaluations = *evaluations;
    const DesignOptimizationResult r = optimize_design(spec, *out);
    const nlohmann::json report = r.to_json(spec);
    if (*json) {
      print_json(report);
    } else {
      std::cout << spec.name << ": " << optim::to_string(r.status) << ", "
                << (spec.objective == DesignObjective::workspace ? "workspace " : "reach ")
                << r.objective << " (base design " << r.initial_objective << "), "
                << r.starts.size() << " starts, " << r.iterations << " iterations, "
                << r.evaluations << " evaluations, " << r.time_s << " s";
      if (!r.design_file.empty()) std::cout << " -> " << r.design_file.string();
      std::cout << "\n";
      for (std::size_t k = 0; k < spec.variables.size(); ++k) {
        std::cout << "  " << spec.variables[k].name << " = " << r.x[static_cast<Eigen::Index>(k)]
                  << "\n";
      }
      if (!r.fem.is_null()) std::cout << "  FEM refinement: " << r.fem.dump() << "\n";
    }
    return r.feasible && r.converged() ? 0 : 1;
  };
}

const Registrar registrar("optimize",
                          "Optimize a finger design (kinematic Ipopt, then FEM refinement)", setup);
}  // namespace
}  // namespace softdrone::cli
