#include "softdrone/mesh/structured_box_mesh.hpp"

#include <array>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

TetMesh structured_box_mesh(const Eigen::Vector3d& size, const Eigen::Vector3i& cells) {
  if ((size.array() <= 0).any() || (cells.array() <= 0).any()) {
    throw InputError("structured_box_mesh: sizes and cell counts must be positive");
  }
  const int nx = cells.x(), ny = cells.y(), nz = cells.z();
  auto index = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  TetMesh mesh;
  mesh.nodes.resize((nx + 1) * (ny + 1) * (nz + 1), 3);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        mesh.nodes.row(index(i, j, k)) << size.x() * i / nx, size.y() * j / ny, size.z() * k / nz;

  // Kuhn subdivision: the six tets along the cube diagonal (0,0,0)-(1,1,1), one per
  // permutation of the axes; corners are visited by adding the unit steps in that order.
  static const std::array<std::array<int, 3>, 6> orders = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  mesh.tets.resize(6 * nx * ny * nz, 4);
  int t = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& order : orders) {
          std::array<int, 3> c = {i, j, k};
          std::array<int, 4> tet{};
          tet[0] = index(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[static_cast<std::size_t>(order[static_cast<std::size_t>(s)])];
            tet[static_cast<std::size_t>(s + 1)] = index(c[0], c[1], c[2]);
          }
          mesh.tets.row(t) << tet[0], tet[1], tet[2], tet[3];
          if (tet_signed_volume6(mesh, t) < 0) std::swap(mesh.tets(t, 2), mesh.tets(t, 3));
          ++t;
        }
  return mesh;
}

}  // namespace softdrone
