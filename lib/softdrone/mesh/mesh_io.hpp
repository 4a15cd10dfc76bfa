#pragma once
// Mesh files (plain C++, no CGAL). All readers return zero-based, positively oriented tets and
// throw InputError naming the file and line for malformed input (wrong counts, bad indices,
// non-tet elements); writers write atomically (docs/architecture.md).
//
// Marker conventions (see docs/mesh.md):
// - Gmsh .msh: physical groups "finger" (dim 3, the tets), "pins" and "fingertips" (dim 0,
//   one 1-node point element per marked node), and one dim-1 group per tendon named
//   "tendon_<k>_<flexor|extensor>_<lateral>" whose 2-node line elements chain the tendon's
//   nodes from the fingertip attachment to the base exit.
// - MEDIT .mesh: vertex reference = 1 (pin) + 2 (fingertip), bits combined; tendon k is the
//   chain of "Edges" with reference k + 1 (side and lateral follow the standard order
//   flexor 0, flexor 1, extensor 0, extensor 1).
// - HDF5 (docs/architecture.md layout): mesh/nodes, mesh/tets, mesh/pins, mesh/fingertips,
//   tendons/<k>/nodes with attributes side ("flexor"/"extensor") and lateral.
#include <filesystem>

#include "softdrone/io/hdf5_file.hpp"
#include "softdrone/io/vtu_writer.hpp"
#include "softdrone/mesh/finger_mesh.hpp"

namespace softdrone {

// Gmsh 4.1 ASCII.
void write_msh(const std::filesystem::path& path, const FingerMesh& mesh);
// Gmsh 2.2 or 4.1 ASCII (by its $MeshFormat). Tets (type 4) form the mesh; points (type 15)
// and lines (type 1) in the marker groups above give pins, fingertips and tendons; surface
// triangles (type 2) and unnamed points and lines are ignored; any other element type is an
// error.
FingerMesh read_msh(const std::filesystem::path& path);

// MEDIT ASCII (.mesh), 1-based indices in the file.
void write_medit(const std::filesystem::path& path, const FingerMesh& mesh);
FingerMesh read_medit(const std::filesystem::path& path);

// Reads .msh or .mesh by extension; InputError for other extensions.
FingerMesh read_mesh_file(const std::filesystem::path& path);

// The HDF5 mesh groups into an open file (so result files can add solution/ next to them),
// and back. Round trips are exact.
void write_finger_mesh(Hdf5File& file, const FingerMesh& mesh);
FingerMesh read_finger_mesh(const Hdf5File& file);
// A file holding only the mesh, written atomically.
void write_finger_mesh_h5(const std::filesystem::path& path, const FingerMesh& mesh);

// The tets with point data "pin", "fingertip" (0/1), "tendon" (k + 1 on tendon k's nodes, 0
// elsewhere) and "tendon_order" (position along its tendon from the tip, -1 elsewhere).
VtuGrid finger_mesh_grid(const FingerMesh& mesh);

// Zero-based, in-range and positively oriented: reorders inverted tets and throws InputError
// (naming FILE and the tet) for out-of-range indices or degenerate tets.
void check_and_orient(TetMesh& mesh, const std::filesystem::path& file);

}  // namespace softdrone
