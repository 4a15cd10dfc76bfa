#pragma once
// Quadrature rules on a tetrahedron with positive weights (so that a sum of PSD point
// Hessians stays PSD). Points are barycentric (L0, L1, L2, L3); weights sum to 1 (a fraction of
// the tet's volume): integral of f over the tet = V sum_q w_q f(x_q).
#include <Eigen/Core>
#include <vector>

namespace softdrone {

struct TetQuadrature {
  std::vector<Eigen::Vector4d> points;  // barycentric coordinates
  std::vector<double> weights;          // > 0, summing to 1
  int degree = 0;                       // polynomials up to this degree are integrated exactly
};

// 4 points, degree 2 (points (a, a, a, b) and permutations, a = (5 - sqrt 5) / 20, b = 1 - 3a,
// equal weights): exact for the linear-elastic energy and stiffness of 10-node tets.
const TetQuadrature& tet_quadrature_degree2();
// 14 points, degree 5, positive weights (Walkington 2000; Keast's rule 6 up to permutation).
const TetQuadrature& tet_quadrature_degree5();

}  // namespace softdrone
