#pragma once
// Topological checks of triangle surfaces and the boundary surface of a tet mesh.
#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

struct SurfaceTopology {
  int vertices = 0;  // referenced by at least one face
  int edges = 0;     // distinct undirected edges
  int faces = 0;
  int boundary_edges = 0;      // edges with one face: 0 for a closed surface
  int non_manifold_edges = 0;  // edges with more than two faces
  int misoriented_edges = 0;   // edges whose two faces traverse them the same way
  int degenerate_faces = 0;    // faces repeating a vertex
  double signed_volume = 0.0;  // m^3, positive for outward orientation

  int euler_characteristic() const { return vertices - edges + faces; }
  // Closed, edge-manifold and consistently oriented.
  bool closed_manifold_oriented() const {
    return boundary_edges == 0 && non_manifold_edges == 0 && misoriented_edges == 0 &&
           degenerate_faces == 0;
  }
};

SurfaceTopology analyze_surface(const TriMesh& surface);

// The boundary faces of MESH (faces of exactly one tet), oriented outwards, over all of MESH's
// nodes (interior nodes are simply unreferenced).
TriMesh boundary_surface(const TetMesh& mesh);

}  // namespace softdrone
