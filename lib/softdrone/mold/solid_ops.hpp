#pragma once
// Exact solid operations on plain triangle surfaces, implemented with CGAL in
// cgal_solid_ops.cpp (softdrone_moldmaker). The surfaces must be closed and bound a volume.
#include <Eigen/Core>
#include <vector>

#include "softdrone/mesh_data/tet_mesh.hpp"
#include "softdrone/mold/mold.hpp"

namespace softdrone {

// Closed, vertex-manifold, outward oriented and free of self-intersections (CGAL PMP, exact
// predicates on the given double coordinates), and the enclosed volume (m^3).
SolidCheck check_solid(const TriMesh& surface);

enum class BooleanOperation { union_of, intersection_of, difference_of };

// A op B by corefinement with exact constructions; the result is rounded to doubles.
// Throws ComputationError when CGAL cannot produce a manifold result.
TriMesh boolean_operation(const TriMesh& a, const TriMesh& b, BooleanOperation operation);

// For each row of POINTS (#points by 3): +1 strictly inside SURFACE, 0 on it, -1 outside.
std::vector<int> side_of_surface(const TriMesh& surface, const Eigen::MatrixX3d& points);

}  // namespace softdrone
