// softdrone mesh DESIGN.json --out DIR [--edge-length M] [--facet-distance M] [--no-optimize]
// [--sliver-bound-deg A] [--lloyd] [--odt]
// [--json]: meshes one finger of a design with CGAL (tendon via points at mesh nodes, pins and
// fingertips marked) and writes finger.stl, mesh.vtu, mesh.msh, mesh.mesh, mesh.h5, gripper.vtu.
// Given a mesh file (.msh or .mesh) instead of a design, it checks it, reports its quality and
// converts it (every format but gripper.vtu, which needs the design's palm layout).
#include <chrono>
#include <filesystem>
#include <iostream>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/geometry/finger_surface.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/io/vtu_writer.hpp"
#include "softdrone/mesh/cgal_finger_mesher.hpp"
#include "softdrone/mesh/finger_assembly.hpp"
#include "softdrone/mesh/mesh_io.hpp"
#include "softdrone/mesh/mesh_quality.hpp"
#include "softdrone/mesh/stl_io.hpp"
#include "softdrone/mesh/surface_topology.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {
namespace fs = std::filesystem;

// Edge lengths outside this range either cannot resolve the cutouts or take minutes to mesh.
constexpr double kMinEdgeLength = 0.0005, kMaxEdgeLength = 0.05;

struct MeshArgs {
  std::string design;
  std::string out;
  double edge_length = kDefaultEdgeLength;
  double facet_distance = kDefaultFacetDistance;
  bool no_optimize = false;
  double sliver_bound_deg = kDefaultSliverBoundDeg;
  bool lloyd = false;
  bool odt = false;
  bool json = false;
};

nlohmann::json quality_json(const MeshQuality& q) {
  return {{"nodes", q.nodes},
          {"tets", q.tets},
          {"volume_m3", q.volume},
          {"min_dihedral_deg", q.min_dihedral_deg},
          {"max_dihedral_deg", q.max_dihedral_deg},
          {"max_radius_edge_ratio", q.max_radius_edge_ratio},
          {"min_tet_volume_m3", q.min_tet_volume},
          {"dihedral_histogram_10deg", q.dihedral_histogram},
          {"tets_below_10_deg", q.tets_below_10_deg}};
}

void write_common(const fs::path& dir, const FingerMesh& mesh) {
  VtuGrid grid = finger_mesh_grid(mesh);
  grid.cell_data["min_dihedral_deg"] = tet_min_dihedral_deg(mesh.mesh);  // where the slivers are
  write_vtu(dir / "mesh.vtu", grid);
  write_msh(dir / "mesh.msh", mesh);
  write_medit(dir / "mesh.mesh", mesh);
  write_finger_mesh_h5(dir / "mesh.h5", mesh);
}

int convert(const MeshArgs& args) {
  const FingerMesh mesh = read_mesh_file(args.design);  // InputError for malformed files
  const MeshQuality q = mesh_quality(mesh.mesh);
  nlohmann::json out = quality_json(q);
  out["input"] = args.design;
  out["pins"] = mesh.pins.size();
  out["fingertips"] = mesh.fingertips.size();
  out["tendon_count"] = mesh.tendons.size();
  const fs::path dir(args.out);
  write_stl(dir / "finger.stl", boundary_surface(mesh.mesh), "softdrone mesh boundary");
  write_common(dir, mesh);
  out["outputs"] = {{"stl", (dir / "finger.stl").string()},
                    {"vtu", (dir / "mesh.vtu").string()},
                    {"msh", (dir / "mesh.msh").string()},
                    {"medit", (dir / "mesh.mesh").string()},
                    {"h5", (dir / "mesh.h5").string()}};
  out["status"] = "ok";
  if (args.json) {
    print_json(out);
  } else {
    std::cout << args.design << ": " << q.nodes << " nodes, " << q.tets << " tets, volume "
              << q.volume * 1e6 << " cm^3; wrote " << dir.string() << "\n";
  }
  return 0;
}

int run(const MeshArgs& args) {
  if (!(args.edge_length >= kMinEdgeLength && args.edge_length <= kMaxEdgeLength)) {
    throw InputError("", "--edge-length",
                     "value " + std::to_string(args.edge_length) +
                         " m is outside the allowed range [" + std::to_string(kMinEdgeLength) +
                         ", " + std::to_string(kMaxEdgeLength) + "]");
  }
  if (!(args.facet_distance > 0.0 && args.facet_distance <= kMaxEdgeLength)) {
    throw InputError("", "--facet-distance",
                     "value " + std::to_string(args.facet_distance) +
                         " m is outside the allowed range (0, " + std::to_string(kMaxEdgeLength) +
                         "]");
  }
  if (!(args.sliver_bound_deg >= 0.0 && args.sliver_bound_deg < 70.0)) {
    throw InputError("", "--sliver-bound-deg",
                     "value " + std::to_string(args.sliver_bound_deg) +
                         " degrees is outside the allowed range [0, 70)");
  }
  const fs::path input(args.design);
  if (input.extension() == ".msh" || input.extension() == ".mesh") return convert(args);
  const FingerDesign design = load_finger_design(args.design);
  MeshingOptions options;
  options.edge_length = args.edge_length;
  options.facet_distance = args.facet_distance;
  options.optimize = !args.no_optimize;
  options.sliver_bound_deg = args.sliver_bound_deg;
  options.lloyd = args.lloyd;
  options.odt = args.odt;
  options.validate();

  nlohmann::json out = {{"design", design.name},
                        {"edge_length_m", options.edge_length},
                        {"facet_distance_m", options.facet_distance},
                        {"optimize", options.optimize},
                        {"sliver_bound_deg", options.sliver_bound_deg},
                        {"lloyd", options.lloyd},
                        {"odt", options.odt}};
  const auto start = std::chrono::steady_clock::now();
  FingerMesh mesh;
  try {
    log_info("meshing " + design.name + " at edge length " + std::to_string(options.edge_length) +
             " m");
    mesh = mesh_finger(design, options);
  } catch (const ComputationError& e) {
    out["status"] = "failed";
    out["error"] = e.what();
    if (args.json) print_json(out);
    std::cerr << "softdrone: mesh failed: " << e.what() << std::endl;
    return 1;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const MeshQuality q = mesh_quality(mesh.mesh);
  out.update(quality_json(q));
  out["design_volume_m3"] = design.volume();
  out["volume_relative_error"] = (q.volume - design.volume()) / design.volume();
  out["pins"] = mesh.pins.size();
  out["fingertips"] = mesh.fingertips.size();
  nlohmann::json tendons = nlohmann::json::array();
  for (const auto& t : mesh.tendons) {
    tendons.push_back({{"side", t.side == TendonSide::flexor ? "flexor" : "extensor"},
                       {"lateral", t.lateral},
                       {"nodes", t.nodes.size()}});
  }
  out["tendons"] = tendons;
  out["mesh_seconds"] = seconds;

  const fs::path dir(args.out);
  const nlohmann::json files = {
      {"stl", (dir / "finger.stl").string()}, {"vtu", (dir / "mesh.vtu").string()},
      {"msh", (dir / "mesh.msh").string()},   {"medit", (dir / "mesh.mesh").string()},
      {"h5", (dir / "mesh.h5").string()},     {"gripper_vtu", (dir / "gripper.vtu").string()}};
  write_stl(dir / "finger.stl", finger_surface(design), "softdrone " + design.name + " finger");
  write_common(dir, mesh);
  const FingerMesh gripper = mesh_gripper(mesh, design);
  VtuGrid grid = finger_mesh_grid(gripper);
  Eigen::MatrixXd finger_index(gripper.mesh.tets.rows(), 1);
  for (Eigen::Index t = 0; t < finger_index.rows(); ++t) {
    finger_index(t, 0) = static_cast<double>(t / mesh.mesh.tets.rows());
  }
  grid.cell_data["finger"] = finger_index;
  write_vtu(dir / "gripper.vtu", grid);
  out["outputs"] = files;
  out["status"] = "ok";
  if (args.json) {
    print_json(out);
  } else {
    std::cout << design.name << ": " << q.nodes << " nodes, " << q.tets << " tets, volume "
              << q.volume * 1e6 << " cm^3 (design " << design.volume() * 1e6
              << "), dihedral angles " << q.min_dihedral_deg << ".." << q.max_dihedral_deg
              << " deg, max radius-edge ratio " << q.max_radius_edge_ratio << "; wrote "
              << dir.string() << "\n";
  }
  return 0;
}

Action setup(CLI::App& app) {
  auto args = std::make_shared<MeshArgs>();
  app.add_option("DESIGN", args->design,
                 "Design file (JSON, SI units), or a .msh/.mesh file to check and convert")
      ->required();
  app.add_option("--out", args->out, "Output folder")->required();
  app.add_option("--edge-length", args->edge_length,
                 "Target edge length in m (default " + std::to_string(kDefaultEdgeLength) + ")");
  app.add_option("--facet-distance", args->facet_distance,
                 "Largest distance of boundary facets from the surface in m (default " +
                     std::to_string(kDefaultFacetDistance) + ")");
  app.add_flag("--no-optimize", args->no_optimize,
               "Skip sliver perturbation and our sliver removal (exudation always runs)");
  app.add_option(
      "--sliver-bound-deg", args->sliver_bound_deg,
      "Dihedral angle the sliver perturbation, exudation and sliver removal aim above, degrees "
      "[0, 70) (default " +
          std::to_string(kDefaultSliverBoundDeg) + ")");
  app.add_flag("--lloyd", args->lloyd, "Lloyd smoothing before the sliver optimisers (slow)");
  app.add_flag("--odt", args->odt, "ODT smoothing before the sliver optimisers (slow)");
  app.add_flag("--json", args->json, "Print one JSON object on stdout");
  return [args]() { return run(*args); };
}

const Registrar registrar("mesh",
                          "Mesh one finger of a design (CGAL Mesh_3) and write STL, VTU, MSH, "
                          "MEDIT and HDF5 files",
                          setup);
}  // namespace
}  // namespace softdrone::cli
