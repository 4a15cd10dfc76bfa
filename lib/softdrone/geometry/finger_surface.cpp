#include "softdrone/geometry/finger_surface.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace softdrone {

Eigen::MatrixX2d finger_profile(const FingerDesign& d) {
  std::vector<Eigen::Vector2d> points;
  points.emplace_back(0.0, 0.0);
  for (const auto& j : d.joints) {
    const double h = j.half_width();
    points.emplace_back(j.position - h, 0.0);
    points.emplace_back(j.position, j.depth);
    points.emplace_back(j.position + h, 0.0);
  }
  points.emplace_back(d.length, 0.0);
  points.emplace_back(d.length, d.thickness);
  points.emplace_back(0.0, d.thickness);
  Eigen::MatrixX2d profile(static_cast<Eigen::Index>(points.size()), 2);
  for (std::size_t i = 0; i < points.size(); ++i) {
    profile.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  }
  return profile;
}

TriMesh finger_surface(const FingerDesign& d) {
  // Palm-side chain b_0..b_n (x increasing) and a back chain t_i = (x_i, thickness) above it.
  const Eigen::MatrixX2d profile = finger_profile(d);
  const int n = static_cast<int>(profile.rows()) - 2;  // palm-side vertices
  const double half_w = 0.5 * d.width;
  // Vertex layout: side s in {0: y = -w/2, 1: y = +w/2}; bottom b_i at s*2n + i, top t_i at
  // s*2n + n + i.
  TriMesh surface;
  surface.vertices.resize(4 * n, 3);
  for (int s = 0; s < 2; ++s) {
    const double y = s == 0 ? -half_w : half_w;
    for (int i = 0; i < n; ++i) {
      surface.vertices.row(s * 2 * n + i) << profile(i, 0), y, profile(i, 1);
      surface.vertices.row(s * 2 * n + n + i) << profile(i, 0), y, d.thickness;
    }
  }
  auto b = [&](int s, int i) { return s * 2 * n + i; };
  auto t = [&](int s, int i) { return s * 2 * n + n + i; };
  std::vector<Eigen::Vector3i> faces;
  // The profile loop b_0 -> ... -> b_{n-1} -> t_{n-1} -> ... -> t_0 is counter-clockwise in
  // (x, z), i.e. its normal is x cross z = -y: as listed it faces outwards on the side y = -w/2.
  for (int i = 0; i + 1 < n; ++i) {
    faces.emplace_back(b(0, i), b(0, i + 1), t(0, i + 1));
    faces.emplace_back(b(0, i), t(0, i + 1), t(0, i));
    faces.emplace_back(b(1, i), t(1, i + 1), b(1, i + 1));
    faces.emplace_back(b(1, i), t(1, i), t(1, i + 1));
  }
  // Each edge P_a -> P_b of the counter-clockwise loop sweeps a quad with outward normal
  // (dz, 0, -dx): triangles (a-, b+, b-) and (a-, a+, b+).
  auto sweep = [&](int a0, int b0, int a1, int b1) {
    faces.emplace_back(a0, b1, b0);
    faces.emplace_back(a0, a1, b1);
  };
  for (int i = 0; i + 1 < n; ++i) sweep(b(0, i), b(0, i + 1), b(1, i), b(1, i + 1));  // palm side
  sweep(b(0, n - 1), t(0, n - 1), b(1, n - 1), t(1, n - 1));                          // tip face
  for (int i = n - 1; i > 0; --i) sweep(t(0, i), t(0, i - 1), t(1, i), t(1, i - 1));  // back
  sweep(t(0, 0), b(0, 0), t(1, 0), b(1, 0));  // mounting face x = 0
  surface.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    surface.faces.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  }
  return surface;
}

std::vector<std::array<double, 2>> tendon_material_spans(const FingerDesign& d,
                                                         const TendonPath& tendon) {
  std::vector<std::array<double, 2>> spans;
  double begin = tendon.attachment.x();
  const double z = tendon.attachment.z();
  for (int i = 2; i >= 0; --i) {
    const JointCutout& j = d.joints[static_cast<std::size_t>(i)];
    if (z >= j.depth) continue;  // the tendon passes behind the cutout apex
    const double gap = (j.depth - z) * std::tan(0.5 * j.wedge_angle);
    if (j.position + gap < begin) spans.push_back({begin, j.position + gap});
    begin = std::min(begin, j.position - gap);
  }
  if (begin > tendon.exit.x()) spans.push_back({begin, tendon.exit.x()});
  return spans;
}

void place_copies(const Eigen::MatrixXd& points, const Eigen::MatrixXi& cells,
                  const std::vector<Eigen::Isometry3d>& transforms, Eigen::MatrixXd& placed_points,
                  Eigen::MatrixXi& placed_cells) {
  const auto np = points.rows();
  const auto nc = cells.rows();
  const auto copies = static_cast<Eigen::Index>(transforms.size());
  placed_points.resize(np * copies, 3);
  placed_cells.resize(nc * copies, cells.cols());
  for (Eigen::Index c = 0; c < copies; ++c) {
    const Eigen::Isometry3d& placement = transforms[static_cast<std::size_t>(c)];
    for (Eigen::Index v = 0; v < np; ++v) {
      placed_points.row(c * np + v) =
          (placement * Eigen::Vector3d(points.row(v).transpose())).transpose();
    }
    placed_cells.middleRows(c * nc, nc) = cells.array() + static_cast<int>(c * np);
  }
}

TriMesh place_copies(const TriMesh& surface, const std::vector<Eigen::Isometry3d>& transforms) {
  TriMesh out;
  place_copies(surface.vertices, surface.faces, transforms, out.vertices, out.faces);
  return out;
}

TriMesh gripper_surface(const FingerDesign& design) {
  return place_copies(finger_surface(design), design.finger_placements());
}

}  // namespace softdrone
