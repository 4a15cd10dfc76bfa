#include "softdrone/mold/lay_flat.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace softdrone {
namespace {

// Entries within 1e-12 of 0 or +-1 snapped, so axis-aligned rotations are exact.
Eigen::Matrix3d snapped(Eigen::Matrix3d r) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (double exact : {-1.0, 0.0, 1.0}) {
        if (std::abs(r(i, j) - exact) < 1e-12) r(i, j) = exact;
      }
    }
  }
  return r;
}

}  // namespace

FlatFace largest_flat_face(const TriMesh& surface, double tolerance) {
  std::vector<FlatFace> planes;
  for (Eigen::Index f = 0; f < surface.faces.rows(); ++f) {
    const Eigen::Vector3d a = surface.vertices.row(surface.faces(f, 0)).transpose();
    const Eigen::Vector3d b = surface.vertices.row(surface.faces(f, 1)).transpose();
    const Eigen::Vector3d c = surface.vertices.row(surface.faces(f, 2)).transpose();
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    if (area <= 0.0) continue;
    const Eigen::Vector3d normal = cross.normalized();
    const double offset = normal.dot(a);
    bool merged = false;
    for (auto& plane : planes) {
      if (plane.normal.dot(normal) > 1.0 - 1e-12 && std::abs(plane.offset - offset) < tolerance) {
        plane.area += area;
        merged = true;
        break;
      }
    }
    if (!merged) planes.push_back({normal, offset, area});
  }
  FlatFace best;
  for (const auto& plane : planes) {
    if (plane.area <= best.area) continue;
    bool supporting = true;
    for (Eigen::Index v = 0; v < surface.vertices.rows() && supporting; ++v) {
      supporting =
          plane.normal.dot(surface.vertices.row(v).transpose()) <= plane.offset + tolerance;
    }
    if (supporting) best = plane;
  }
  return best;
}

Eigen::Isometry3d lay_flat_transform(const TriMesh& surface, const FlatFace& face) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d rotation;
  if (face.normal.dot(down) < -1.0 + 1e-12) {
    rotation =
        Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();  // flip
  } else {
    rotation = Eigen::Quaterniond::FromTwoVectors(face.normal, down).toRotationMatrix();
  }
  transform.linear() = snapped(rotation);
  Eigen::AlignedBox3d box;
  for (Eigen::Index v = 0; v < surface.vertices.rows(); ++v) {
    box.extend(transform.linear() * surface.vertices.row(v).transpose());
  }
  // The face lies on z = -offset after the rotation; shift it and the box corner to 0.
  transform.translation() = Eigen::Vector3d(-box.min().x(), -box.min().y(), face.offset);
  return transform;
}

}  // namespace softdrone
