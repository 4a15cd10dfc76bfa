#pragma once
// The boundary surface of the finger solid (thesis Sec. 3.2.1, Figs. 3-2, 3-3) as a plain
// triangle mesh: the x-z profile (a thickness-by-length rectangle with the three V-shaped joint
// cutouts on the palm-side face z = 0) extruded over y in [-width/2, width/2].
//
// Only the plain TriMesh struct of mesh_data/tet_mesh.hpp is used (header-only, no CGAL), so molds,
// STL export and the mesher all start from the same surface.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// The profile polygon of the finger in the x-z plane, counter-clockwise seen with x to the
// right and z up: the palm-side chain from (0, 0) to (length, 0) with the three notches
// (left edge, apex at z = depth, right edge), then (length, thickness) and (0, thickness).
// #profile by 2 (x, z) in m.
Eigen::MatrixX2d finger_profile(const FingerDesign& design);

// The closed, manifold, outward-oriented surface of one finger in the finger frame (m).
// 44 vertices and 84 triangles: each profile strip between consecutive palm-side vertices is
// a trapezoid, so flat faces carry extra (coplanar) edges but no T-junctions.
// Its enclosed volume equals design.volume() up to round-off.
TriMesh finger_surface(const FingerDesign& design);

// The finger_count placed fingers (FingerDesign::finger_placements) in the gripper frame, as
// one triangle mesh of finger_count disjoint closed components (each outward-oriented).
TriMesh gripper_surface(const FingerDesign& design);

// The x intervals [x_begin, x_end] (x_begin > x_end, ordered from the tip attachment to the base
// exit) where TENDON runs inside material; between consecutive intervals it spans a cutout
// gap in a straight line. A tendon deeper than a cutout's apex passes it without a gap.
std::vector<std::array<double, 2>> tendon_material_spans(const FingerDesign& design,
                                                         const TendonPath& tendon);

// Copies of a point/cell set under TRANSFORMS, cell indices shifted per copy (any cell size).
void place_copies(const Eigen::MatrixXd& points, const Eigen::MatrixXi& cells,
                  const std::vector<Eigen::Isometry3d>& transforms, Eigen::MatrixXd& placed_points,
                  Eigen::MatrixXi& placed_cells);

// Applies rigid TRANSFORMS to copies of SURFACE and concatenates them.
TriMesh place_copies(const TriMesh& surface, const std::vector<Eigen::Isometry3d>& transforms);

}  // namespace softdrone
