#pragma once
// The two cut faces of each joint cutout of a meshed finger (thesis Sec. 3.2, Fig. 3-2): the
// surfaces that meet when the joint closes, which the FEM's self-contact keeps apart
// (lib/softdrone/fem/self_contact_energy.hpp). Found geometrically from the tet mesh's boundary and
// the design's wedge geometry; no CGAL.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// Two surfaces of one body that may touch: boundary triangles as #triangles by 3 node indices,
// counter-clockwise seen from outside (outward normals, as boundary_surface).
struct FacingSurfaces {
  std::string name;        // for messages, e.g. "joints[2]"
  Eigen::MatrixXi first;   // the cutout face towards the finger base (x < position)
  Eigen::MatrixXi second;  // the face towards the tip
};

// For each of DESIGN's three cutouts, the boundary triangles of MESH (finger frame, as
// mesh_finger returns it) lying on its two cut faces: all three vertices within TOLERANCE (m)
// of the face's plane and inside its extent, with the outward normal within 10 degrees of the
// face's. Throws ComputationError naming the joint if a face has no triangle (a mesh that is
// not of this design, or not in the finger frame).
std::vector<FacingSurfaces> find_cutout_faces(const FingerDesign& design, const TetMesh& mesh,
                                              double tolerance = 1e-6);

}  // namespace softdrone
