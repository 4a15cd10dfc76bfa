#pragma once
// Closed, outward-oriented triangle surfaces of simple solids, and rigid placement helpers,
// for building molds (plain C++, no CGAL).
#include <Eigen/Geometry>

#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// The axis-aligned box BOX: 8 vertices, 12 triangles.
TriMesh box_surface(const Eigen::AlignedBox3d& box);

// A frustum of a regular SIDES-gon from START to END whose inscribed circle has radius
// START_RADIUS at START and END_RADIUS at END (m; either may be 0 for a cone). 2 SIDES + 2
// vertices, 4 SIDES triangles.
TriMesh frustum_surface(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                        double start_radius, double end_radius, int sides);

// Volume of that frustum (m^3): the polygon areas A0, A1 give h (A0 + sqrt(A0 A1) + A1) / 3.
double frustum_volume(double length, double start_radius, double end_radius, int sides);

// Applies TRANSFORM to every vertex.
TriMesh transformed(const TriMesh& surface, const Eigen::Isometry3d& transform);

// SURFACE scaled by FACTOR about the origin.
TriMesh scaled(const TriMesh& surface, double factor);

// Concatenates A and B (disjoint components).
TriMesh concatenated(const TriMesh& a, const TriMesh& b);

// Signed volume by the divergence theorem (m^3, positive for outward orientation).
double signed_volume(const TriMesh& surface);

// Axis-aligned bounding box of the vertices referenced by faces.
Eigen::AlignedBox3d bounding_box(const TriMesh& surface);

// Whether P lies inside the round frustum inscribed in the one of frustum_surface (a subset
// of the polygonal solid).
bool inside_frustum(const Eigen::Vector3d& p, const Eigen::Vector3d& start,
                    const Eigen::Vector3d& end, double start_radius, double end_radius);

}  // namespace softdrone
