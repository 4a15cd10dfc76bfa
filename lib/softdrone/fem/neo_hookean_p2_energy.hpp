#pragma once
// Compressible neo-Hookean (thesis (6.5)) on quadratic 10-node tetrahedra:
//   E_t = integral over the rest tet of psi(F(X)) dV ~ V_t sum_q w_q psi(F(X_q)),
//   F(X) = sum_a x_a grad N_a(X)^T (10 quadratic shape functions, F linear in the element),
// with the per-point law of neo_hookean_point.hpp ((6.6), (6.9)). Local node order
// VTK_QUADRATIC_TETRA (mesh/quadratic_tet_mesh.hpp). Rest tets must be straight-sided (edge
// nodes at the edge midpoints, as quadratic_tet_mesh makes them): the rest map is then affine.
//
// Quadrature: the 4-point degree-2 rule by default. In the small-strain limit the integrand
// (the linear-elastic energy density, quadratic in grad u, which is linear here) has degree 2,
// so the rule integrates the linear stiffness exactly (no spurious zero-energy modes: the
// stiffness of a single element has rank 24 = 30 - 6 rigid modes) and passes the patch test
// for quadratic displacement fields. At finite strain it is the usual reduced choice; the
// 14-point degree-5 rule is available to measure the difference (docs/fem.md).
#include <Eigen/Core>
#include <span>
#include <vector>

#include "softdrone/fem/element_energy.hpp"
#include "softdrone/fem/material.hpp"
#include "softdrone/fem/tet_quadrature.hpp"

namespace softdrone {

class NeoHookeanP2Energy final : public ElementEnergy {
 public:
  // NODES: #nodes by 3 rest positions (m); TETS: #tets by 10 node indices (VTK order), corners
  // positively oriented. Throws InputError for an index out of range, a degenerate or inverted
  // tet, or an edge node off its edge's midpoint (relative 1e-9 of the edge length).
  NeoHookeanP2Energy(const Eigen::MatrixXd& nodes, const Eigen::MatrixXi& tets,
                     const Material& material,
                     const TetQuadrature& quadrature = tet_quadrature_degree2());

  int num_elements() const override { return static_cast<int>(m_rest_volume.size()); }
  std::span<const int> element_nodes(int e) const override { return {m_tets.data() + 10 * e, 10}; }
  // X: 30 local coordinates. +inf if det F <= 0 at any quadrature point. With PROJECT_PSD the
  // dP/dF of every quadrature point is eigen-clamped (the element Hessian is then PSD).
  double element_eval(int e, const double* x, double* gradient, double* hessian,
                      bool project_psd) const override;

  // Smallest det F over the quadrature points of element E at local coordinates X (30).
  double min_volume_ratio(int e, const double* x) const;
  double rest_volume(int e) const { return m_rest_volume[static_cast<std::size_t>(e)]; }
  // The consistent gravity load per node, integral of rho N_i dV (kg; times g it is the nodal
  // force): rho V_t (-1/20) per corner and rho V_t / 5 per edge node of each tet. Corner
  // weights are negative: this is a load vector, not a lumped mass.
  Eigen::VectorXd consistent_load_weights(int num_nodes, double density) const;
  const TetQuadrature& quadrature() const { return m_quadrature; }

 private:
  // Rest gradients of the 10 shape functions at quadrature point Q of element E (10 by 3).
  Eigen::Matrix<double, 10, 3> shape_gradients(int e, std::size_t q) const;

  double m_mu;
  double m_lambda;
  TetQuadrature m_quadrature;
  std::vector<Eigen::Matrix<double, 10, 4>> m_dn_dl;  // dN_a/dL_k at each quadrature point
  std::vector<int> m_tets;                            // 10 per tet
  std::vector<Eigen::Matrix<double, 4, 3>> m_grad_l;  // rest gradients of L0..L3 per tet
  std::vector<double> m_rest_volume;                  // m^3
};

}  // namespace softdrone
