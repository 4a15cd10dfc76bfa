#pragma once
// The contact kernel between a point p and a triangle (a, b, c) of another body: the Euclidean
// distance d from p to the closed triangle (its face, one of its edges or one of its vertices,
// whichever holds the closest point) and the penalty
//   P = k/3 max(0, margin - d)^3,
// C1 in the positions wherever d > 0 (the distance to a convex set is), with a Hessian that is
// continuous inside each of the seven regions. The force on p at an overlap delta = margin - d is
// k delta^2 along the closest direction. Unlike the self-contact kernel (a signed distance from
// the plane of one of two flat facing faces), it needs no orientation and no facing surfaces, so
// any node of one finger can meet any face, edge or corner of another.
#include <array>

namespace softdrone {

// Which feature of the triangle holds the point's closest point.
enum class TriangleFeature { vertex_a, vertex_b, vertex_c, edge_ab, edge_bc, edge_ca, face };

// X: p, a, b, c (12 coordinates, m). Plain doubles, for the cheap activity test.
TriangleFeature closest_triangle_feature(const double* x);
double point_triangle_distance(const double* x);

// P at X with, when non-null, its gradient (12) and Hessian (12 by 12, column-major; PSD-projected
// with PROJECT_PSD). Zero (and zero derivatives) for d >= MARGIN. STIFFNESS k in Pa.
double point_triangle_penalty(const double* x, double margin, double stiffness, double* gradient,
                              double* hessian, bool project_psd);

}  // namespace softdrone
