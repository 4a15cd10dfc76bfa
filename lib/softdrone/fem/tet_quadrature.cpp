#include "softdrone/fem/tet_quadrature.hpp"

#include <cmath>

namespace softdrone {
namespace {

// The 4 points (a, a, a, 1 - 3a) with L0..L3 permuted.
void add_orbit4(TetQuadrature& q, double a, double weight) {
  const double b = 1.0 - 3.0 * a;
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d p = Eigen::Vector4d::Constant(a);
    p[k] = b;
    q.points.push_back(p);
    q.weights.push_back(weight);
  }
}

// The 6 points (a, a, 1/2 - a, 1/2 - a) with L0..L3 permuted.
void add_orbit6(TetQuadrature& q, double a, double weight) {
  const double b = 0.5 - a;
  const int pairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (const auto& pair : pairs) {
    Eigen::Vector4d p = Eigen::Vector4d::Constant(b);
    p[pair[0]] = a;
    p[pair[1]] = a;
    q.points.push_back(p);
    q.weights.push_back(weight);
  }
}

}  // namespace

const TetQuadrature& tet_quadrature_degree2() {
  static const TetQuadrature rule = [] {
    TetQuadrature q;
    add_orbit4(q, (5.0 - std::sqrt(5.0)) / 20.0, 0.25);
    q.degree = 2;
    return q;
  }();
  return rule;
}

const TetQuadrature& tet_quadrature_degree5() {
  static const TetQuadrature rule = [] {
    TetQuadrature q;
    // Weights for the unit reference tet (volume 1/6), times 6.
    add_orbit4(q, 0.0927352503108912264, 6.0 * 0.0122488405193936582);
    add_orbit4(q, 0.310885919263300610, 6.0 * 0.0187813209530026417);
    add_orbit6(q, 0.0455037041256496495, 6.0 * 0.00709100346284691107);
    q.degree = 5;
    return q;
  }();
  return rule;
}

}  // namespace softdrone
