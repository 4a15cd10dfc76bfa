#include "softdrone/io/vtu_writer.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {
int vtk_cell_type(Eigen::Index nodes_per_cell) {
  switch (nodes_per_cell) {
    case 2:
      return 3;  // VTK_LINE
    case 3:
      return 5;  // VTK_TRIANGLE
    case 4:
      return 10;  // VTK_TETRA
    case 10:
      return 24;  // VTK_QUADRATIC_TETRA (corners, then edges 01 12 20 03 13 23)
    default:
      throw ComputationError("VTU: unsupported cell with " + std::to_string(nodes_per_cell) +
                             " nodes");
  }
}

void write_array(std::ostream& out, const std::string& name, const Eigen::MatrixXd& values) {
  out << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\""
      << values.cols() << "\" format=\"ascii\">\n";
  for (Eigen::Index i = 0; i < values.rows(); ++i) {
    out << "         ";
    for (Eigen::Index j = 0; j < values.cols(); ++j) out << ' ' << values(i, j);
    out << '\n';
  }
  out << "        </DataArray>\n";
}
}  // namespace

void write_vtu(const std::filesystem::path& path, const VtuGrid& grid) {
  if (grid.points.cols() != 3) throw ComputationError("VTU: points must be #points by 3");
  std::ostringstream out;
  out << std::setprecision(17);
  const Eigen::Index n = grid.points.rows();
  const Eigen::Index m = grid.cells.rows();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << m << "\">\n";
  out << "      <PointData>\n";
  for (const auto& [name, values] : grid.point_data) {
    if (values.rows() != n) throw ComputationError("VTU: point data " + name + " has wrong size");
    write_array(out, name, values);
  }
  out << "      </PointData>\n      <CellData>\n";
  for (const auto& [name, values] : grid.cell_data) {
    if (values.rows() != m) throw ComputationError("VTU: cell data " + name + " has wrong size");
    write_array(out, name, values);
  }
  out << "      </CellData>\n      <Points>\n";
  write_array(out, "Points", grid.points);
  out << "      </Points>\n      <Cells>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (Eigen::Index i = 0; i < m; ++i) {
    out << "         ";
    for (Eigen::Index j = 0; j < grid.cells.cols(); ++j) {
      const int v = grid.cells(i, j);
      if (v < 0 || v >= n) throw ComputationError("VTU: cell node index out of range");
      out << ' ' << v;
    }
    out << '\n';
  }
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n         ";
  for (Eigen::Index i = 0; i < m; ++i) out << ' ' << (i + 1) * grid.cells.cols();
  out << "\n        </DataArray>\n"
      << "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n         ";
  const int type = m > 0 ? vtk_cell_type(grid.cells.cols()) : 10;
  for (Eigen::Index i = 0; i < m; ++i) out << ' ' << type;
  out << "\n        </DataArray>\n      </Cells>\n    </Piece>\n  "
         "</UnstructuredGrid>\n</VTKFile>\n";
  write_text_atomically(path, out.str());
}

void write_pvd(const std::filesystem::path& path, const std::vector<std::string>& files,
               const std::vector<double>& times) {
  if (files.size() != times.size()) throw ComputationError("PVD: files and times differ in size");
  std::ostringstream out;
  out << std::setprecision(17);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (std::size_t i = 0; i < files.size(); ++i) {
    out << "    <DataSet timestep=\"" << times[i] << "\" part=\"0\" file=\"" << files[i]
        << "\"/>\n";
  }
  out << "  </Collection>\n</VTKFile>\n";
  write_text_atomically(path, out.str());
}

}  // namespace softdrone
