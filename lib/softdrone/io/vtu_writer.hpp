#pragma once
// ParaView output: VTK XML UnstructuredGrid (.vtu) files and .pvd series for time steps.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace softdrone {

// One unstructured grid: POINTS is #points by 3 (m); CELLS is #cells by k node indices
// (zero-based), where k = 4 gives tetrahedra, 10 quadratic tetrahedra (VTK_QUADRATIC_TETRA
// order), 3 triangles and 2 line segments.
struct VtuGrid {
  Eigen::MatrixXd points;
  Eigen::MatrixXi cells;
  std::map<std::string, Eigen::MatrixXd> point_data;  // #points by 1 or 3 each
  std::map<std::string, Eigen::MatrixXd> cell_data;   // #cells by 1 or 3 each
};

// Writes GRID to PATH atomically (ASCII VTU, readable by ParaView and meshio).
void write_vtu(const std::filesystem::path& path, const VtuGrid& grid);

// Writes a ParaView collection (.pvd) listing FILES (relative to PATH's folder) at TIMES.
void write_pvd(const std::filesystem::path& path, const std::vector<std::string>& files,
               const std::vector<double>& times);

}  // namespace softdrone
