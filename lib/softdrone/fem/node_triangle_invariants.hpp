#pragma once
// The six polynomial invariants of a node p against a triangle (a, b, c), from which the
// self-contact kernel's plane distance and barycentric coordinates are rational functions: with
// u = p - a, e1 = b - a, e2 = c - a,
//   s = (e1.e1, e2.e2, e1.e2, u.e1, u.e2, u.(e1 x e2)).
// Lagrange's identity gives |e1 x e2|^2 = s0 s1 - s2^2, and the projection's barycentric weights
// of b and c are (s3 s1 - s4 s2) / |n|^2 and (s4 s0 - s3 s2) / |n|^2 (n = e1 x e2). Each s_k is a
// dot or triple product with a constant or linear Hessian, so a function F(s) differentiated in
// six variables (Dual2<6>) gives the exact gradient and Hessian over the 12 coordinates by
//   dE/dx = J^T dF/ds,   d2E/dx2 = J^T (d2F/ds2) J + sum_k dF/ds_k d2s_k/dx2,
// some 20 times fewer flops than differentiating the geometry in twelve variables.
#include <Eigen/Core>
#include <array>

namespace softdrone {

using NodeTriangleInvariants = std::array<double, 6>;

// s at X (p, a, b, c: 12 coordinates, m).
NodeTriangleInvariants node_triangle_invariants(const double* x);

// The gradient (12) and Hessian (12 by 12, column-major) over X of a function F of the
// invariants, from F's gradient F_S (6) and Hessian F_SS (6 by 6) at s(X); either output may be
// null.
void node_triangle_chain(const double* x, const Eigen::Matrix<double, 6, 1>& f_s,
                         const Eigen::Matrix<double, 6, 6>& f_ss, double* gradient,
                         double* hessian);

}  // namespace softdrone
