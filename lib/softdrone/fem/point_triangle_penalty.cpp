#include "softdrone/fem/point_triangle_penalty.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "softdrone/fem/dual2.hpp"

namespace softdrone {
namespace {

using D = Dual2<12>;
using V3 = DualPoint<12>;

D inverse(const D& a) {
  return chain(a, 1.0 / a.v, -1.0 / (a.v * a.v), 2.0 / (a.v * a.v * a.v));
}

// Squared distance from P to the point U.
D squared_to_point(const V3& p, const V3& u) {
  const V3 d = sub(p, u);
  return dot(d, d);
}
// Squared distance from P to the line through U and V.
D squared_to_line(const V3& p, const V3& u, const V3& v) {
  const V3 e = sub(v, u), d = sub(p, u);
  const D along = dot(d, e);
  return dot(d, d) - along * along * inverse(dot(e, e));
}
// Squared distance from P to the plane of A, B, C.
D squared_to_plane(const V3& p, const V3& a, const V3& b, const V3& c) {
  const V3 n = cross(sub(b, a), sub(c, a));
  const D h = dot(sub(p, a), n);
  return h * h * inverse(dot(n, n));
}

}  // namespace

TriangleFeature closest_triangle_feature(const double* x) {
  // The Voronoi regions of the triangle's features (Ericson, Real-Time Collision Detection,
  // Sec. 5.1.5), tested in barycentric terms.
  const Eigen::Map<const Eigen::Vector3d> p(x), a(x + 3), b(x + 6), c(x + 9);
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a, bp = p - b, cp = p - c;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return TriangleFeature::vertex_a;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return TriangleFeature::vertex_b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return TriangleFeature::edge_ab;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return TriangleFeature::vertex_c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return TriangleFeature::edge_ca;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return TriangleFeature::edge_bc;
  return TriangleFeature::face;
}

namespace {

// The distance from p to FEATURE of the triangle (the closest one at X).
double distance_to_feature(const double* x, TriangleFeature feature) {
  const Eigen::Map<const Eigen::Vector3d> p(x), a(x + 3), b(x + 6), c(x + 9);
  auto to_segment = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const Eigen::Vector3d e = v - u;
    const double s = std::clamp((p - u).dot(e) / e.squaredNorm(), 0.0, 1.0);
    return (p - (u + s * e)).norm();
  };
  switch (feature) {
    case TriangleFeature::vertex_a:
      return (p - a).norm();
    case TriangleFeature::vertex_b:
      return (p - b).norm();
    case TriangleFeature::vertex_c:
      return (p - c).norm();
    case TriangleFeature::edge_ab:
      return to_segment(a, b);
    case TriangleFeature::edge_bc:
      return to_segment(b, c);
    case TriangleFeature::edge_ca:
      return to_segment(c, a);
    case TriangleFeature::face:
      break;
  }
  const Eigen::Vector3d n = (b - a).cross(c - a);
  return std::abs((p - a).dot(n)) / n.norm();
}

}  // namespace

double point_triangle_distance(const double* x) {
  return distance_to_feature(x, closest_triangle_feature(x));
}

double point_triangle_penalty(const double* x, double margin, double stiffness, double* gradient,
                              double* hessian, bool project_psd) {
  const TriangleFeature feature = closest_triangle_feature(x);
  const double distance = distance_to_feature(x, feature);
  if (!(distance < margin)) {
    if (gradient) std::fill(gradient, gradient + 12, 0.0);
    if (hessian) std::fill(hessian, hessian + 144, 0.0);
    return 0.0;
  }
  const double overlap = margin - distance;
  const double value = stiffness / 3.0 * overlap * overlap * overlap;
  if (!gradient && !hessian) return value;
  // The squared distance to the closest feature by second-order forward differentiation, then
  // d = sqrt(s) and P(d) by the chain rule.
  const auto [p, a, b, c] = dual_points<12>(x);
  D squared;
  switch (feature) {
    case TriangleFeature::vertex_a:
      squared = squared_to_point(p, a);
      break;
    case TriangleFeature::vertex_b:
      squared = squared_to_point(p, b);
      break;
    case TriangleFeature::vertex_c:
      squared = squared_to_point(p, c);
      break;
    case TriangleFeature::edge_ab:
      squared = squared_to_line(p, a, b);
      break;
    case TriangleFeature::edge_bc:
      squared = squared_to_line(p, b, c);
      break;
    case TriangleFeature::edge_ca:
      squared = squared_to_line(p, c, a);
      break;
    case TriangleFeature::face:
      squared = squared_to_plane(p, a, b, c);
      break;
  }
  // At d = 0 (the point on the triangle) the direction is undefined: no derivative to give.
  const double d = std::sqrt(std::max(squared.v, 0.0));
  if (!(d > 1e-12 * margin)) {
    if (gradient) std::fill(gradient, gradient + 12, 0.0);
    if (hessian) std::fill(hessian, hessian + 144, 0.0);
    return value;
  }
  const D dist = chain(squared, d, 0.5 / d, -0.25 / (d * d * d));
  const D energy = chain(dist, value, -stiffness * overlap * overlap, 2.0 * stiffness * overlap);
  store_derivatives(energy, gradient, hessian, project_psd);
  return value;
}

}  // namespace softdrone
