#include "softdrone/mold/solid_primitives.hpp"

#include <cmath>
#include <numbers>

namespace softdrone {

TriMesh box_surface(const Eigen::AlignedBox3d& box) {
  TriMesh mesh;
  mesh.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d& lo = box.min();
    const Eigen::Vector3d& hi = box.max();
    mesh.vertices.row(i) << ((i & 1) ? hi.x() : lo.x()), ((i & 2) ? hi.y() : lo.y()),
        ((i & 4) ? hi.z() : lo.z());
  }
  // Two counter-clockwise (seen from outside) triangles per face.
  mesh.faces.resize(12, 3);
  mesh.faces << 0, 2, 3, 0, 3, 1,  // z = min
      4, 5, 7, 4, 7, 6,            // z = max
      0, 1, 5, 0, 5, 4,            // y = min
      2, 6, 7, 2, 7, 3,            // y = max
      0, 4, 6, 0, 6, 2,            // x = min
      1, 3, 7, 1, 7, 5;            // x = max
  return mesh;
}

TriMesh frustum_surface(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                        double start_radius, double end_radius, int sides) {
  const Eigen::Vector3d axis = (end - start).normalized();
  // A right-handed frame (u, v, axis).
  const Eigen::Vector3d helper =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = axis.cross(helper).normalized();
  const Eigen::Vector3d v = axis.cross(u);
  // Vertex (circumscribed) radius of a polygon with inscribed radius r: r / cos(pi / sides).
  const double to_vertex = 1.0 / std::cos(std::numbers::pi / sides);
  TriMesh mesh;
  mesh.vertices.resize(2 * sides + 2, 3);
  for (int i = 0; i < sides; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / sides;
    const Eigen::Vector3d dir = std::cos(angle) * u + std::sin(angle) * v;
    mesh.vertices.row(i) = (start + start_radius * to_vertex * dir).transpose();
    mesh.vertices.row(sides + i) = (end + end_radius * to_vertex * dir).transpose();
  }
  mesh.vertices.row(2 * sides) = start.transpose();
  mesh.vertices.row(2 * sides + 1) = end.transpose();
  mesh.faces.resize(4 * sides, 3);
  const int c0 = 2 * sides, c1 = 2 * sides + 1;
  for (int i = 0; i < sides; ++i) {
    const int j = (i + 1) % sides;
    // The ring runs counter-clockwise about the axis: the start cap faces -axis.
    mesh.faces.row(4 * i) << c0, j, i;
    mesh.faces.row(4 * i + 1) << c1, sides + i, sides + j;
    mesh.faces.row(4 * i + 2) << i, j, sides + j;
    mesh.faces.row(4 * i + 3) << i, sides + j, sides + i;
  }
  // A zero radius collapses a ring onto its centre; drop the degenerate cap triangles.
  if (start_radius == 0.0 || end_radius == 0.0) {
    TriMesh cone;
    cone.vertices = mesh.vertices;
    std::vector<Eigen::Vector3i> kept;
    for (int f = 0; f < mesh.faces.rows(); ++f) {
      Eigen::Vector3i face = mesh.faces.row(f).transpose();
      for (int k = 0; k < 3; ++k) {
        if (start_radius == 0.0 && face[k] < sides) face[k] = c0;
        if (end_radius == 0.0 && face[k] >= sides && face[k] < 2 * sides) face[k] = c1;
      }
      if (face[0] != face[1] && face[1] != face[2] && face[0] != face[2]) kept.push_back(face);
    }
    cone.faces.resize(static_cast<Eigen::Index>(kept.size()), 3);
    for (std::size_t f = 0; f < kept.size(); ++f) {
      cone.faces.row(static_cast<Eigen::Index>(f)) = kept[f].transpose();
    }
    return cone;
  }
  return mesh;
}

double frustum_volume(double length, double start_radius, double end_radius, int sides) {
  // Area of a regular n-gon with inscribed radius r: n r^2 tan(pi / n).
  const double k = sides * std::tan(std::numbers::pi / sides);
  const double a0 = k * start_radius * start_radius;
  const double a1 = k * end_radius * end_radius;
  return length * (a0 + std::sqrt(a0 * a1) + a1) / 3.0;
}

TriMesh transformed(const TriMesh& surface, const Eigen::Isometry3d& transform) {
  TriMesh out = surface;
  for (Eigen::Index i = 0; i < out.vertices.rows(); ++i) {
    const Eigen::Vector3d p = surface.vertices.row(i).transpose();
    out.vertices.row(i) = (transform * p).transpose();
  }
  return out;
}

TriMesh scaled(const TriMesh& surface, double factor) {
  TriMesh out = surface;
  out.vertices *= factor;
  return out;
}

TriMesh concatenated(const TriMesh& a, const TriMesh& b) {
  TriMesh out;
  out.vertices.resize(a.vertices.rows() + b.vertices.rows(), 3);
  out.vertices << a.vertices, b.vertices;
  out.faces.resize(a.faces.rows() + b.faces.rows(), 3);
  out.faces.topRows(a.faces.rows()) = a.faces;
  out.faces.bottomRows(b.faces.rows()) = b.faces.array() + static_cast<int>(a.vertices.rows());
  return out;
}

double signed_volume(const TriMesh& surface) {
  double six_volume = 0.0;
  for (Eigen::Index f = 0; f < surface.faces.rows(); ++f) {
    const Eigen::Vector3d a = surface.vertices.row(surface.faces(f, 0)).transpose();
    const Eigen::Vector3d b = surface.vertices.row(surface.faces(f, 1)).transpose();
    const Eigen::Vector3d c = surface.vertices.row(surface.faces(f, 2)).transpose();
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

Eigen::AlignedBox3d bounding_box(const TriMesh& surface) {
  Eigen::AlignedBox3d box;
  for (Eigen::Index f = 0; f < surface.faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) box.extend(surface.vertices.row(surface.faces(f, k)).transpose());
  }
  return box;
}

bool inside_frustum(const Eigen::Vector3d& p, const Eigen::Vector3d& start,
                    const Eigen::Vector3d& end, double start_radius, double end_radius) {
  const Eigen::Vector3d axis = end - start;
  const double t = (p - start).dot(axis) / axis.squaredNorm();
  if (t < 0.0 || t > 1.0) return false;
  const double radius = start_radius + t * (end_radius - start_radius);
  return (p - start - t * axis).norm() <= radius;
}

}  // namespace softdrone
