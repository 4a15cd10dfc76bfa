#include "softdrone/fem/pin_energy.hpp"

#include <string>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

PinEnergy::PinEnergy(std::vector<int> nodes, double stiffness)
    : m_nodes(std::move(nodes)), m_stiffness(stiffness) {
  if (!(stiffness >= 0.0)) throw InputError("pin stiffness must be in [0, inf) N/m");
  m_targets = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m_nodes.size()), 3);
}

void PinEnergy::set_targets(const Eigen::MatrixXd& targets) {
  if (targets.rows() != m_targets.rows() || targets.cols() != 3)
    throw InputError("expected " + std::to_string(m_targets.rows()) + " by 3 pin targets");
  m_targets = targets;
}

double PinEnergy::element_eval(int e, const double* x, double* gradient, double* hessian,
                               bool /*project_psd*/) const {
  const Eigen::Vector3d d = Eigen::Map<const Eigen::Vector3d>(x) - m_targets.row(e).transpose();
  if (gradient) Eigen::Map<Eigen::Vector3d>{gradient} = m_stiffness * d;  // -F_pin
  if (hessian) Eigen::Map<Eigen::Matrix3d>{hessian} = m_stiffness * Eigen::Matrix3d::Identity();
  return 0.5 * m_stiffness * d.squaredNorm();
}

}  // namespace softdrone
