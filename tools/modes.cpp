// softdrone modes SCENE.json --out DIR [--count N] [--json]: the lowest vibration modes of each
// body of a scene about its equilibrium (the quasi-static solve of `solve`, then
// K phi = omega^2 M phi with the full Hessian and the consistent mass; docs/grasping.md): the
// frequencies, and each mode shape as a VTU with its displacement field for ParaView.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "softdrone/dynamics/vibration_modes.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/hdf5_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/io/vtu_writer.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

struct Options {
  std::string scene, out;
  int count = 6;
  bool json = false;
};

int run(const Options& o) {
  const FemScene scene = load_fem_scene(o.scene);
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(scene.rest_lengths, scene.base_pose);
  if (!s.converged()) {
    std::cerr << "softdrone: the equilibrium did not converge (" << s.report()
              << "): no modes about it\n";
    return 1;
  }
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  const Eigen::MatrixXd all = solver.positions();
  nlohmann::json bodies = nlohmann::json::array();
  write_atomically(dir / "modes.h5", [&](const std::filesystem::path& tmp) {
    Hdf5File h5(tmp, Hdf5File::Mode::create);
    for (int b = 0; b < solver.num_bodies(); ++b) {
      const FemModel& model = solver.model(b);
      Eigen::VectorXd y(model.num_dofs());
      for (int i = 0; i < model.num_nodes(); ++i)
        y.segment<3>(3 * i) =
            all.row(solver.body_offsets()[static_cast<std::size_t>(b)] + i).transpose();
      log_info("modes: body " + std::to_string(b) + ", " + std::to_string(model.num_nodes()) +
               " nodes");
      const VibrationModes m = body_vibration_modes(model, y, scene.material.density,
                                                    std::min(o.count, model.num_dofs()));
      const std::string g = "bodies/" + std::to_string(b) + "/";
      h5.write(g + "frequencies_hz",
               std::vector<double>(m.frequencies_hz.data(),
                                   m.frequencies_hz.data() + m.frequencies_hz.size()));
      h5.write(g + "shapes", m.shapes);
      h5.write(g + "equilibrium", Eigen::MatrixXd(y));
      nlohmann::json files = nlohmann::json::array();
      for (Eigen::Index k = 0; k < m.frequencies_hz.size(); ++k) {
        VtuGrid grid;
        grid.points.resize(model.num_nodes(), 3);
        grid.point_data["mode"].resize(model.num_nodes(), 3);
        // Shapes are M-orthonormal; shown scaled to a largest nodal displacement of 1.
        const double scale = 1.0 / m.shapes.col(k).cwiseAbs().maxCoeff();
        for (int i = 0; i < model.num_nodes(); ++i) {
          grid.points.row(i) = y.segment<3>(3 * i).transpose();
          grid.point_data["mode"].row(i) = scale * m.shapes.col(k).segment<3>(3 * i).transpose();
        }
        grid.cells = model.body().mesh.tets;
        std::ostringstream name;
        name << "body" << b << "_mode" << k << ".vtu";
        write_vtu(dir / name.str(), grid);
        files.push_back((dir / name.str()).string());
      }
      bodies.push_back({{"body", b},
                        {"nodes", model.num_nodes()},
                        {"frequencies_hz",
                         std::vector<double>(m.frequencies_hz.data(),
                                             m.frequencies_hz.data() + m.frequencies_hz.size())},
                        {"subspace_iterations", m.iterations},
                        {"residual", m.residual},
                        {"shape_files", files}});
    }
  });
  nlohmann::json j = {
      {"bodies", bodies}, {"equilibrium", s.report()}, {"file", (dir / "modes.h5").string()}};
  if (o.json) {
    print_json(j);
  } else {
    for (const auto& b : bodies) {
      std::cout << "body " << b["body"].get<int>() << ":";
      for (const double f : b["frequencies_hz"])
        std::cout << ' ' << std::setprecision(4) << f << " Hz";
      std::cout << "\n";
    }
  }
  return 0;
}

Action setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.add_option("SCENE", o->scene, "Scene file (JSON)")->required();
  app.add_option("--out", o->out, "Output folder (modes.h5, one VTU per mode)")->required();
  app.add_option("--count", o->count, "Modes per body")->check(CLI::Range(1, 100));
  app.add_flag("--json", o->json, "Print one JSON object on stdout");
  return [o]() { return run(*o); };
}

const Registrar registrar("modes", "Lowest vibration modes of each body about its equilibrium",
                          setup);

}  // namespace
}  // namespace softdrone::cli
