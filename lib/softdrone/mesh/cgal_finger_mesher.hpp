#pragma once
// Tetrahedral meshing of a finger design with CGAL Mesh_3 (thesis Sec. 3.2; the FEM of Ch. 2
// needs tendon via points at mesh nodes, Sec. 2.2.2). This header does not include CGAL: only
// cgal_finger_mesher.cpp does, so callers see the plain FingerMesh struct.
#include <string>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/mesh/finger_mesh.hpp"

namespace softdrone {

// The default FEM resolution of a designed finger: 10-node tets (quadratic_body) on a mesh of
// this target edge length (m). Chosen by issue 3's criterion, the coarsest edge length whose
// fingertip displacement under gravity is within 2 % of the mesh at half that edge length
// (README "Mesh convergence"): P2 at 8 mm is 1.9 % from 4 mm, and 3 % stiff against the
// Richardson limit; linear tets would need 1 mm (74k nodes) for the same. At 8 mm a Design 2
// finger has about 2k vertices (the feature protection sets the count) and 13k P2 nodes.
inline constexpr double kDefaultEdgeLength = 0.008;
inline constexpr int kDefaultElementOrder = 2;
// The default facet distance (m): how far boundary facets may stray from the input surface.
// All finger faces are planar, so this only matters near sharp edges and cutout apexes.
inline constexpr double kDefaultFacetDistance = 0.0005;

// Perturbation, exudation and our sliver removal try to lift every dihedral angle above this
// bound (degrees).
inline constexpr double kDefaultSliverBoundDeg = 12.0;
// The smallest dihedral angle a finger mesh should have (degrees): where sliver removal leaves
// tets below it, the mesher meshes again with smaller cells there (at most twice).
inline constexpr double kMinDihedralDeg = 10.0;

struct MeshingOptions {
  double edge_length = kDefaultEdgeLength;        // m, target for edges, facets and cells
  double facet_distance = kDefaultFacetDistance;  // m
  double facet_angle_deg = 25.0;                  // lower bound on boundary facet angles
  double cell_radius_edge_ratio = 2.5;            // upper bound used by the refinement
  // Sliver perturbation and our sliver removal (exudation always runs: it removes flat slivers).
  bool optimize = true;
  double sliver_bound_deg = kDefaultSliverBoundDeg;  // dihedral angle the optimisers aim above
  bool lloyd = false;                                // Lloyd smoothing (slow; off by default)
  bool odt = false;                                  // ODT smoothing (slow; off by default)
  unsigned seed = 0;                                 // CGAL's random generator seed (determinism)

  // Throws InputError naming FILE and the offending field when an option is out of range.
  void validate(const std::string& file = "") const;
};

// Reads meshing options from a JSON object (keys edge_length_m, facet_distance_m, optimize,
// lloyd, odt, sliver_bound_deg); leaves other keys to the caller, who calls finish().
MeshingOptions read_meshing_options(JsonReader& reader);

// Meshes one finger of DESIGN in its finger frame. The sharp edges of the solid are protected
// as 1D features; the parts of each tendon path inside material are 1D features too, so the
// tendon's attachment, exit and the points where it crosses a cutout face are mesh nodes and
// the tendon runs along mesh edges between them (the via points of Sec. 2.2.2). With
// options.optimize, CGAL's optimisers are followed by remove_slivers (sliver_removal.hpp),
// which keeps faces, edges, tendon lines and the fingertip node in place, and the finger is
// meshed again, finer where tets stay below kMinDihedralDeg.
// Marks pins (nodes on the mounting face x = 0), fingertips (the node(s) nearest
// design.fingertip_point()) and each tendon's ordered nodes (attachment to exit, flexors then
// extensors, as design.tendon_paths()). Deterministic for the same input and options.
// Throws ComputationError if CGAL fails or produces an inverted or degenerate tet.
FingerMesh mesh_finger(const FingerDesign& design, const MeshingOptions& options = {});

}  // namespace softdrone
