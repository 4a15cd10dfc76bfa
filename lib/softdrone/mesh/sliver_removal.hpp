#pragma once
// Sliver removal of our own after CGAL's optimisers: CGAL's perturbation and exudation never
// move a vertex that protects a 1-D feature (the tendon polylines, the sharp edges), and most
// slivers of a finger mesh have two such vertices. Here every vertex may move inside the set
// that keeps the domain and the features as they are: interior vertices freely, vertices on a
// planar boundary face within that plane, vertices on a sharp edge or an interior feature line
// along that line; corners and the features' end points stay. Each vertex of a sliver is moved
// to raise the smallest dihedral angle of the tets around it (a pattern search), so the
// mesh's smallest angle never falls, no tet inverts, and the boundary and feature lines keep
// their place and their vertices.
#include <Eigen/Core>
#include <vector>

#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// A straight feature inside the solid that must stay a chain of mesh edges (a tendon's span in
// material): its vertices slide along it, its two end points stay.
struct FeatureLine {
  Eigen::Vector3d from;
  Eigen::Vector3d to;
};

struct SliverRemovalOptions {
  double target_deg = 12.0;  // tets whose smallest dihedral angle is below this are worked on
  int max_sweeps = 30;       // passes over the slivers left
  // Boundary faces whose normals differ by less than this belong to one plane (degrees).
  double coplanar_deg = 0.5;
  // How close a vertex must be to a feature line or a kept point to be on it (m).
  double tolerance = 1e-9;
};

struct SliverRemovalReport {
  double min_dihedral_before_deg = 0.0;
  double min_dihedral_after_deg = 0.0;
  int slivers_before = 0;  // tets below options.target_deg
  int slivers_after = 0;
  int moved_vertices = 0;  // vertices whose position changed
  int sweeps = 0;
};

// Improves MESH in place (positively oriented tets). LINES are the interior feature lines,
// KEPT the vertices that must not move besides the corners and the lines' end points (a
// fingertip node, for example). Deterministic.
SliverRemovalReport remove_slivers(TetMesh& mesh, const std::vector<FeatureLine>& lines,
                                   const std::vector<int>& kept,
                                   const SliverRemovalOptions& options = {});

}  // namespace softdrone
