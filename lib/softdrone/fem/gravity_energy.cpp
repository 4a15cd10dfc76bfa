#include "softdrone/fem/gravity_energy.hpp"

#include <numeric>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

GravityEnergy::GravityEnergy(Eigen::VectorXd masses) : m_masses(std::move(masses)) {
  if (!m_masses.allFinite()) throw InputError("nodal load weights (kg) must be finite");
  m_nodes.resize(static_cast<std::size_t>(m_masses.size()));
  std::iota(m_nodes.begin(), m_nodes.end(), 0);
  m_reference = Eigen::MatrixXd::Zero(m_masses.size(), 3);
}

void GravityEnergy::set_gravity(const Eigen::Vector3d& g, const Eigen::MatrixXd& reference) {
  if (reference.rows() != m_masses.size() || reference.cols() != 3)
    throw InputError("gravity reference points must be #nodes by 3");
  m_gravity = g;
  m_reference = reference;
}

double GravityEnergy::element_eval(int e, const double* x, double* gradient, double* hessian,
                                   bool /*project_psd*/) const {
  const double m = m_masses[e];
  if (gradient) Eigen::Map<Eigen::Vector3d>{gradient} = -m * m_gravity;  // -F = -m g
  if (hessian) Eigen::Map<Eigen::Matrix3d>(hessian).setZero();
  return -m * m_gravity.dot(Eigen::Map<const Eigen::Vector3d>(x) - m_reference.row(e).transpose());
}

}  // namespace softdrone
