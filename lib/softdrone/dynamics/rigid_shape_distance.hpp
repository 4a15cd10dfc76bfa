#pragma once
// The signed distance kernels of RigidShape on dual numbers (included by rigid_shape.hpp).
#include <algorithm>
#include <cmath>

namespace softdrone {
namespace shape_detail {

template <int N>
Dual2<N> dual_sqrt(const Dual2<N>& a) {
  const double s = std::sqrt(a.v);
  return chain(a, s, 0.5 / s, -0.25 / (s * a.v));
}

template <int N>
Dual2<N> dual_abs(const Dual2<N>& a) {
  return a.v < 0.0 ? -1.0 * a : a;
}

template <int N>
const Dual2<N>& dual_max(const Dual2<N>& a, const Dual2<N>& b) {
  return a.v >= b.v ? a : b;
}

}  // namespace shape_detail

template <int N>
Dual2<N> shape_signed_distance(const RigidShape& shape, const DualPoint<N>& x) {
  using namespace shape_detail;
  const Eigen::Vector3d& s = shape.dimensions;
  switch (shape.kind) {
    case ShapeKind::sphere:
      return dual_sqrt(dot(x, x)) - Dual2<N>::constant(s.x());
    case ShapeKind::box: {
      // q = |x| - half extents: outside, the norm of its positive part; inside, its largest.
      std::array<Dual2<N>, 3> q;
      Dual2<N> outside_squared = Dual2<N>::constant(0.0);
      bool outside = false;
      for (int i = 0; i < 3; ++i) {
        q[static_cast<std::size_t>(i)] =
            dual_abs(x[static_cast<std::size_t>(i)]) - Dual2<N>::constant(s[i]);
        if (q[static_cast<std::size_t>(i)].v > 0.0) {
          outside = true;
          outside_squared =
              outside_squared + q[static_cast<std::size_t>(i)] * q[static_cast<std::size_t>(i)];
        }
      }
      if (outside) return dual_sqrt(outside_squared);
      return dual_max(q[0], dual_max(q[1], q[2]));
    }
    case ShapeKind::cylinder: {
      const Dual2<N> radial = dual_sqrt(x[0] * x[0] + x[1] * x[1]) - Dual2<N>::constant(s.x());
      const Dual2<N> axial = dual_abs(x[2]) - Dual2<N>::constant(s.z());
      if (radial.v > 0.0 && axial.v > 0.0) return dual_sqrt(radial * radial + axial * axial);
      return dual_max(radial, axial);
    }
  }
  return Dual2<N>::constant(0.0);
}

}  // namespace softdrone
