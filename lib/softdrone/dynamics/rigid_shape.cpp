#include "softdrone/dynamics/rigid_shape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

const char* to_string(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::sphere:
      return "sphere";
    case ShapeKind::box:
      return "box";
    case ShapeKind::cylinder:
      return "cylinder";
  }
  return "unknown";
}

ShapeKind shape_kind_from_string(const std::string& name, const std::string& field) {
  if (name == "sphere") return ShapeKind::sphere;
  if (name == "box") return ShapeKind::box;
  if (name == "cylinder") return ShapeKind::cylinder;
  throw InputError(field + ": unknown shape \"" + name +
                   "\" (allowed: \"sphere\", \"box\", \"cylinder\")");
}

bool RigidShape::is_valid(std::string* error) const {
  const int used = kind == ShapeKind::sphere ? 1 : 3;
  for (int i = 0; i < used; ++i) {
    if (kind == ShapeKind::cylinder && i == 1) continue;
    if (!(dimensions[i] > 0.0) || !std::isfinite(dimensions[i])) {
      if (error)
        *error = "the dimensions of a " + std::string(to_string(kind)) +
                 " must be positive and finite (m)";
      return false;
    }
  }
  return true;
}

double RigidShape::volume() const {
  const Eigen::Vector3d& s = dimensions;
  switch (kind) {
    case ShapeKind::sphere:
      return 4.0 / 3.0 * std::numbers::pi * std::pow(s.x(), 3);
    case ShapeKind::box:
      return 8.0 * s.x() * s.y() * s.z();
    case ShapeKind::cylinder:
      return std::numbers::pi * s.x() * s.x() * 2.0 * s.z();
  }
  return 0.0;
}

Eigen::Matrix3d RigidShape::unit_density_inertia() const {
  const Eigen::Vector3d& s = dimensions;
  const double m = volume();
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  switch (kind) {
    case ShapeKind::sphere:
      d.setConstant(0.4 * m * s.x() * s.x());
      break;
    case ShapeKind::box:  // full extents 2 s: m (b^2 + c^2) / 12 = m (s_y^2 + s_z^2) / 3
      d << m * (s.y() * s.y() + s.z() * s.z()) / 3.0, m * (s.x() * s.x() + s.z() * s.z()) / 3.0,
          m * (s.x() * s.x() + s.y() * s.y()) / 3.0;
      break;
    case ShapeKind::cylinder: {  // length 2 s_z: m (3 r^2 + L^2) / 12 across, m r^2 / 2 along
      const double across = m * (3.0 * s.x() * s.x() + 4.0 * s.z() * s.z()) / 12.0;
      d << across, across, 0.5 * m * s.x() * s.x();
      break;
    }
  }
  return d.asDiagonal();
}

double RigidShape::circumradius() const {
  const Eigen::Vector3d& s = dimensions;
  switch (kind) {
    case ShapeKind::sphere:
      return s.x();
    case ShapeKind::box:
      return s.norm();
    case ShapeKind::cylinder:
      return std::hypot(s.x(), s.z());
  }
  return 0.0;
}

std::vector<Eigen::Vector3d> RigidShape::support_samples() const {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d& s = dimensions;
  if (kind == ShapeKind::box) {
    for (int corner = 0; corner < 8; ++corner)
      points.emplace_back((corner & 1 ? 1.0 : -1.0) * s.x(), (corner & 2 ? 1.0 : -1.0) * s.y(),
                          (corner & 4 ? 1.0 : -1.0) * s.z());
  } else if (kind == ShapeKind::cylinder) {
    constexpr int kPerRim = 32;
    for (const double z : {-s.z(), s.z()})
      for (int k = 0; k < kPerRim; ++k) {
        const double angle = 2.0 * std::numbers::pi * k / kPerRim;
        points.emplace_back(s.x() * std::cos(angle), s.x() * std::sin(angle), z);
      }
  }
  return points;
}

void RigidShape::tessellate(Eigen::MatrixXd& vertices, Eigen::MatrixXi& triangles) const {
  // A latitude-longitude grid of the sphere (poles as rings of coincident points, harmless for
  // pictures) mapped onto each shape: the sphere as it is, the box by its corner signs, the
  // cylinder by sides and caps.
  constexpr int kAround = 24, kAlong = 12;
  const Eigen::Vector3d& s = dimensions;
  vertices.resize((kAround + 1) * (kAlong + 1), 3);
  for (int j = 0; j <= kAlong; ++j)
    for (int i = 0; i <= kAround; ++i) {
      const double theta = std::numbers::pi * j / kAlong,
                   phi = 2.0 * std::numbers::pi * i / kAround;
      const Eigen::Vector3d u(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      Eigen::Vector3d p;
      switch (kind) {
        case ShapeKind::sphere:
          p = s.x() * u;
          break;
        case ShapeKind::box:  // the cube's surface point in direction u, scaled to the box
          p = u / u.cwiseAbs().maxCoeff();
          p = p.cwiseProduct(s);
          break;
        case ShapeKind::cylinder: {
          const double radial = std::hypot(u.x(), u.y());
          const double k =
              std::min(radial > 0.0 ? 1.0 / radial : 1e300,
                       std::abs(u.z()) > 0.0 ? s.z() / (s.x() * std::abs(u.z())) : 1e300);
          p = s.x() * k * u;
          break;
        }
      }
      vertices.row(j * (kAround + 1) + i) = p.transpose();
    }
  triangles.resize(2 * kAround * kAlong, 3);
  int t = 0;
  for (int j = 0; j < kAlong; ++j)
    for (int i = 0; i < kAround; ++i) {
      const int a = j * (kAround + 1) + i, b = a + 1, c = a + kAround + 1, d = c + 1;
      triangles.row(t++) << a, c, b;
      triangles.row(t++) << b, c, d;
    }
}

double shape_signed_distance(const RigidShape& shape, const Eigen::Vector3d& x) {
  DualPoint<3> p;
  for (int i = 0; i < 3; ++i) p[static_cast<std::size_t>(i)] = Dual2<3>::constant(x[i]);
  return shape_signed_distance<3>(shape, p).v;
}

}  // namespace softdrone
