#pragma once
// Compressible neo-Hookean tetrahedra (thesis (6.3)-(6.10), following Bern et al. / Sifakis):
//   psi(F) = mu/2 (tr(F^T F) - 3) - mu ln J + lambda/2 ln^2 J,   J = det F,   E_t = V_t psi(F_t),
// with F = Ds Dm^-1 (deformed and rest edge matrices, edges from node 0) and V_t the rest volume.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "softdrone/fem/element_energy.hpp"
#include "softdrone/fem/material.hpp"
#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// First Piola-Kirchhoff stress (6.6): P = mu (F - F^-T) + lambda ln J F^-T (Pa). @pre det F > 0.
Eigen::Matrix3d neo_hookean_stress(const Eigen::Matrix3d& F, double mu, double lambda);
// Energy density (6.5) (J/m^3); +inf if det F <= 0.
double neo_hookean_density(const Eigen::Matrix3d& F, double mu, double lambda);

class NeoHookeanEnergy final : public ElementEnergy {
 public:
  // MESH: rest positions (m) and positively oriented tets; MATERIAL validated by the caller.
  // Throws InputError for a degenerate or inverted rest tet.
  NeoHookeanEnergy(const TetMesh& mesh, const Material& material);

  int num_elements() const override { return static_cast<int>(m_rest_volume.size()); }
  std::span<const int> element_nodes(int e) const override { return {m_tets.data() + 4 * e, 4}; }
  double element_eval(int e, const double* x, double* gradient, double* hessian,
                      bool project_psd) const override;

  // Deformation gradient of element E at local coordinates X (12).
  Eigen::Matrix3d deformation_gradient(int e, const double* x) const;
  double rest_volume(int e) const { return m_rest_volume[static_cast<std::size_t>(e)]; }
  // Row a: grad N_a of element E's shape functions, so that F = sum_a x_a grad N_a^T.
  Eigen::Matrix<double, 4, 3> shape_gradients(int e) const;
  double mu() const { return m_mu; }  // Lame parameters, Pa
  double lambda() const { return m_lambda; }
  // Lumped nodal masses (6.19): each tet gives a quarter of rho V_t to each of its nodes (kg).
  Eigen::VectorXd lumped_masses(int num_nodes, double density) const;

 private:
  double m_mu;
  double m_lambda;
  std::vector<int> m_tets;                // 4 per tet
  std::vector<Eigen::Matrix3d> m_dm_inv;  // Dm^-1 per tet
  std::vector<double> m_rest_volume;      // m^3
};

}  // namespace softdrone
