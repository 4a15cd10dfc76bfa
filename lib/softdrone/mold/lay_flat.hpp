#pragma once
// Placing a part on the print bed: its largest flat outer face down (plain C++, no CGAL).
#include <Eigen/Geometry>

#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

struct FlatFace {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward unit normal of the face
  double offset = 0.0;                               // the plane normal . x = offset
  double area = 0.0;                                 // m^2, summed over the coplanar triangles
};

// The largest planar face of SURFACE that is a supporting plane (every vertex on its inner
// side within TOLERANCE m): coplanar triangles (normals within 1e-9 rad, offsets within
// TOLERANCE) are merged, so a face cut by holes still counts as one.
FlatFace largest_flat_face(const TriMesh& surface, double tolerance = 1e-9);

// The rigid transform putting FACE on z = 0 (its outward normal to -z) with SURFACE above it
// and its bounding box starting at x = y = 0. Axis-aligned normals map exactly.
Eigen::Isometry3d lay_flat_transform(const TriMesh& surface, const FlatFace& face);

}  // namespace softdrone
