#pragma once
// Binary STL of a triangle surface (plain C++, no CGAL): 80-byte header, uint32 triangle
// count, then per triangle the unit normal, three vertices (float32, little-endian, m) and a
// zero attribute word.
#include <filesystem>
#include <string>

#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// Writes SURFACE to PATH atomically. Normals are computed from the vertex order (outward for
// a counter-clockwise-from-outside TriMesh). HEADER (at most 80 bytes are kept) names the part.
void write_stl(const std::filesystem::path& path, const TriMesh& surface,
               const std::string& header = "softdrone");

// Reads a binary STL. Vertices are merged when their float32 coordinates coincide exactly, so
// a surface written by write_stl comes back with its connectivity. Throws InputError naming
// the file when it is truncated or its triangle count does not match its size.
TriMesh read_stl(const std::filesystem::path& path);

}  // namespace softdrone
