#pragma once
// Gravity on nodal load weights (thesis (6.19), lumped masses): E_i = -m_i g^T (y_i - r_i), where g
// is the effective gravity (gravity minus the base's uniform acceleration, thesis Sec. 2.3.2 fn. 5,
// in the frame the positions live in) and r_i a fixed reference point (it only shifts the
// energy by a constant, and keeps it small for round-off in the line search).
#include <Eigen/Core>
#include <span>
#include <vector>

#include "softdrone/fem/element_energy.hpp"

namespace softdrone {

class GravityEnergy final : public ElementEnergy {
 public:
  // MASSES: one load weight per node (kg), finite: lumped masses (>= 0) for linear tets, or
  // the consistent load integral rho N_i dV of 10-node tets, whose corner weights are negative
  // (NeoHookeanP2Energy::consistent_load_weights). The nodal force is m_i g either way.
  explicit GravityEnergy(Eigen::VectorXd masses);

  int num_elements() const override { return static_cast<int>(m_masses.size()); }
  std::span<const int> element_nodes(int e) const override { return {m_nodes.data() + e, 1}; }
  double element_eval(int e, const double* x, double* gradient, double* hessian,
                      bool project_psd) const override;

  // G: effective gravity (m/s^2); REFERENCE: #nodes by 3 points (m).
  void set_gravity(const Eigen::Vector3d& g, const Eigen::MatrixXd& reference);
  const Eigen::VectorXd& masses() const { return m_masses; }
  const Eigen::Vector3d& gravity() const { return m_gravity; }

 private:
  Eigen::VectorXd m_masses;
  std::vector<int> m_nodes;
  Eigen::Vector3d m_gravity = Eigen::Vector3d::Zero();
  Eigen::MatrixXd m_reference;
};

}  // namespace softdrone
