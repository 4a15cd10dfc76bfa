#include "softdrone/mesh/cutout_faces.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/surface_topology.hpp"

namespace softdrone {
namespace {

// One cut face of a wedge cutout: the plane n . p = offset in the finger frame (n the unit
// outward normal, pointing into the gap), bounded by the apex line (z = depth) and the
// palm-side face (z = 0) across the width.
struct CutFace {
  Eigen::Vector3d normal;
  double offset = 0.0;
};

// The V of joint J: apex at (position, depth), opening towards z = 0 with half-angle a. The
// face towards the base is x = position - (depth - z) tan a; its outward normal points along
// +x and -z (into the gap): (cos a, 0, -sin a). The distal face mirrors it.
CutFace cut_face(const JointCutout& j, bool distal) {
  const double a = 0.5 * j.wedge_angle;
  const double s = distal ? -1.0 : 1.0;
  CutFace f;
  f.normal = Eigen::Vector3d(s * std::cos(a), 0.0, -std::sin(a));
  f.offset = f.normal.dot(Eigen::Vector3d(j.position, 0.0, j.depth));  // the apex is on it
  return f;
}

}  // namespace

std::vector<FacingSurfaces> find_cutout_faces(const FingerDesign& design, const TetMesh& mesh,
                                              double tolerance) {
  const TriMesh boundary = boundary_surface(mesh);
  const double cos_limit = std::cos(10.0 * 3.141592653589793 / 180.0);
  std::vector<FacingSurfaces> out;
  for (std::size_t i = 0; i < design.joints.size(); ++i) {
    const JointCutout& j = design.joints[i];
    FacingSurfaces pair;
    pair.name = "joints[" + std::to_string(i) + "]";
    for (const bool distal : {false, true}) {
      const CutFace face = cut_face(j, distal);
      auto on_face = [&](int node) {
        const Eigen::Vector3d p = mesh.nodes.row(node).transpose();
        return std::abs(face.normal.dot(p) - face.offset) <= tolerance && p.z() >= -tolerance &&
               p.z() <= j.depth + tolerance && std::abs(p.y()) <= 0.5 * design.width + tolerance;
      };
      std::vector<Eigen::Vector3i> triangles;
      for (Eigen::Index f = 0; f < boundary.faces.rows(); ++f) {
        const Eigen::Vector3i t = boundary.faces.row(f).transpose();
        if (!on_face(t[0]) || !on_face(t[1]) || !on_face(t[2])) continue;
        const Eigen::Vector3d a = mesh.nodes.row(t[0]).transpose();
        const Eigen::Vector3d b = mesh.nodes.row(t[1]).transpose();
        const Eigen::Vector3d c = mesh.nodes.row(t[2]).transpose();
        const Eigen::Vector3d n = (b - a).cross(c - a);
        if (n.norm() > 0.0 && n.normalized().dot(face.normal) >= cos_limit) triangles.push_back(t);
      }
      if (triangles.empty())
        throw ComputationError("cutout faces: no boundary triangle of the mesh lies on the " +
                               std::string(distal ? "distal" : "proximal") + " face of " +
                               pair.name + " (is the mesh in the finger frame of this design?)");
      Eigen::MatrixXi& target = distal ? pair.second : pair.first;
      target.resize(static_cast<Eigen::Index>(triangles.size()), 3);
      for (std::size_t k = 0; k < triangles.size(); ++k)
        target.row(static_cast<Eigen::Index>(k)) = triangles[k].transpose();
    }
    out.push_back(std::move(pair));
  }
  return out;
}

}  // namespace softdrone
