#pragma once
// Shared helpers for the mesh tests: the CGAL meshes are made once per process (coarse, to keep
// the suite fast) and the CLI is run as a child process.
#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "geometry/finger_design.hpp"
#include "mesh/cgal_finger_mesher.hpp"

namespace softdrone::test {

inline const std::filesystem::path kGeometry =
    std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry";
inline const std::filesystem::path kMeshData =
    std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "tests" / "data" / "mesh";
// Coarse enough for a fast suite, fine enough for two elements through the thinnest bridge.
inline constexpr double kTestEdgeLength = 0.006;

inline const FingerDesign& design2() {
  static const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  return d;
}

inline const FingerMesh& design2_mesh() {
  static const FingerMesh m = [] {
    MeshingOptions o;
    o.edge_length = kTestEdgeLength;
    return mesh_finger(design2(), o);
  }();
  return m;
}

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs the softdrone binary with ARGS (already shell-quoted where needed).
inline CliResult run_cli(const std::string& args) {
  // Unique per process and call: ctest may run the tests of this file in parallel.
  static int calls = 0;
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("softdrone_mesh_cli_" + std::to_string(::getpid()) + "_" + std::to_string(calls++));
  std::filesystem::create_directories(dir);
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string command = std::string("'") + SOFTDRONE_CLI + "' " + args + " >'" +
                              out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace softdrone::test
