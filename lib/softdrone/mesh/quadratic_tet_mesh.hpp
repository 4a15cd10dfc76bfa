#pragma once
// Quadratic (10-node) tetrahedra from a linear tet mesh: one extra node per edge, at the edge's
// midpoint (exact on the polyhedral finger surfaces, whose faces are planar).
#include <Eigen/Core>
#include <vector>

#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// Local node order of a 10-node tet: VTK_QUADRATIC_TETRA (VTK cell type 24): corners 0-3 as in
// the linear tet, then the midpoints of the edges (0,1), (1,2), (2,0), (0,3), (1,3), (2,3).
inline constexpr int kQuadraticTetEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

struct QuadraticTetMesh {
  // #vertices + #edges by 3 (m): the linear mesh's nodes first, with their indices, then edge
  // node num_vertices + k at the midpoint of edges.row(k).
  Eigen::MatrixXd nodes;
  Eigen::MatrixXi tets;   // #tets by 10, VTK_QUADRATIC_TETRA order; columns 0-3 = linear tets
  Eigen::MatrixXi edges;  // #edges by 2: the end vertices of each edge node, smaller index first
  int num_vertices = 0;
};

// Upgrades LINEAR (valid indices) to 10-node tets. Edge nodes are numbered in order of first
// appearance, tet by tet and edge by edge in the order above: deterministic, and the same
// number for an edge shared by several tets (the mesh stays conforming).
QuadraticTetMesh quadratic_tet_mesh(const TetMesh& linear);

// MESH's nodes for the vertex positions VERTICES (num_vertices by 3, e.g. the same mesh placed
// elsewhere): the vertices, then each edge node at the midpoint of its edge.
Eigen::MatrixXd quadratic_nodes(const QuadraticTetMesh& mesh, const Eigen::MatrixXd& vertices);

// VERTICES (indices < num_vertices) plus every edge node whose two end vertices are both in
// VERTICES, sorted and without duplicates: e.g. the pinned nodes of a mounting face.
std::vector<int> with_edge_nodes(const QuadraticTetMesh& mesh, std::vector<int> vertices);

}  // namespace softdrone
