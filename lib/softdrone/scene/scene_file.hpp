#pragma once
// The scene file (docs/fem.md, "Scene file"): a mesh, a box or a finger design meshed by the
// CGAL mesher, its pins, tendons, fingertips, material, loads and solver options, read into a
// FemScene. The layer between the mesher and the FEM: lib/softdrone/fem itself never meshes.
#include <filesystem>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/scene/finger_mesh_cache.hpp"

namespace softdrone {

// Reads a scene file (strict: unknown keys, bad ranges and bad node indices are InputErrors
// naming the file and the field). Paths inside are relative to the file's folder. A design
// scene's finger is meshed through MESHES when given (reused across many loads of one design).
FemScene load_fem_scene(const std::filesystem::path& path, FingerMeshCache* meshes = nullptr);
// The same from a parsed scene object (SCENE.file() names it in messages; paths inside are
// relative to its folder), e.g. a scene built in Python.
FemScene read_fem_scene(JsonReader& scene, FingerMeshCache* meshes = nullptr);

}  // namespace softdrone
