#pragma once
// Pins (thesis Sec. 6.1.4): springs tying mesh nodes to points on the rigid base. The thesis
// writes the energy (6.18) as kappa |y - x|, but the force it then states, -kappa (y - x), is
// that of the quadratic spring E = kappa/2 |y - x|^2, which is also the only one of the two that
// is smooth at y = x. We use the quadratic energy (docs/fem.md).
#include <Eigen/Core>
#include <span>
#include <vector>

#include "softdrone/fem/element_energy.hpp"

namespace softdrone {

class PinEnergy final : public ElementEnergy {
 public:
  // NODES: pinned node indices; STIFFNESS kappa_pin (N/m), >= 0 (InputError otherwise).
  PinEnergy(std::vector<int> nodes, double stiffness);

  int num_elements() const override { return static_cast<int>(m_nodes.size()); }
  std::span<const int> element_nodes(int e) const override { return {m_nodes.data() + e, 1}; }
  double element_eval(int e, const double* x, double* gradient, double* hessian,
                      bool project_psd) const override;

  // TARGETS: #pins by 3 points on the base (m), in the frame the positions live in.
  void set_targets(const Eigen::MatrixXd& targets);
  const Eigen::MatrixXd& targets() const { return m_targets; }
  double stiffness() const { return m_stiffness; }

 private:
  std::vector<int> m_nodes;
  double m_stiffness;
  Eigen::MatrixXd m_targets;
};

}  // namespace softdrone
