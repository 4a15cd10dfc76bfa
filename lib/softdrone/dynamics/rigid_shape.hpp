#pragma once
// The shapes of rigid objects (a grasp target): a sphere, a box or a cylinder centred at the
// body origin (the centre of mass), with their volume, inertia and signed distance in the body
// frame, and the surface points a flat obstacle (the ground) can touch.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "softdrone/fem/dual2.hpp"

namespace softdrone {

enum class ShapeKind { sphere, box, cylinder };
const char* to_string(ShapeKind kind);
// "sphere", "box" or "cylinder"; InputError naming FIELD otherwise.
ShapeKind shape_kind_from_string(const std::string& name, const std::string& field);

struct RigidShape {
  ShapeKind kind = ShapeKind::sphere;
  // sphere: radius (x); box: half extents (x, y, z); cylinder: radius (x) and half length (z),
  // axis along body z (m).
  Eigen::Vector3d dimensions = Eigen::Vector3d::Constant(0.03);
  bool is_valid(std::string* error = nullptr) const;
  double volume() const;  // m^3
  // Inertia about the centre at unit density (kg m^2 per kg/m^3), body frame, diagonal.
  Eigen::Matrix3d unit_density_inertia() const;
  // Largest distance of a surface point from the centre (m).
  double circumradius() const;
  // Surface points that meet a plane first, whatever the orientation: the box's 8 corners, 32
  // points on each rim of the cylinder; none for the sphere (its support is analytic).
  std::vector<Eigen::Vector3d> support_samples() const;
  // A closed triangulated surface of the shape in the body frame, outward oriented, for
  // pictures (ParaView, the side view): #vertices by 3 and #triangles by 3.
  void tessellate(Eigen::MatrixXd& vertices, Eigen::MatrixXi& triangles) const;
};

// Signed distance from body-frame point X to the surface (negative inside), with derivatives.
// C1 outside the shape (the barrier only ever sees points outside).
template <int N>
Dual2<N> shape_signed_distance(const RigidShape& shape, const DualPoint<N>& x);

// The same for a plain point.
double shape_signed_distance(const RigidShape& shape, const Eigen::Vector3d& x);

}  // namespace softdrone

#include "softdrone/dynamics/rigid_shape_distance.hpp"
