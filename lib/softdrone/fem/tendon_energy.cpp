#include "softdrone/fem/tendon_energy.hpp"

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

TendonLaw tendon_law(double gamma, double k, double eps) {
  TendonLaw law;
  if (gamma <= -eps) return law;  // slack (for eps = 0: gamma <= 0)
  if (gamma < eps) {              // the cubic blend of (6.12); only reached for eps > 0
    law.energy = k / (6.0 * eps) * gamma * gamma * gamma + 0.5 * k * gamma * gamma +
                 0.5 * k * eps * gamma + k * eps * eps / 6.0;
    law.tension = k / (2.0 * eps) * gamma * gamma + k * gamma + 0.5 * k * eps;
    law.tension_derivative = k / eps * gamma + k;
    return law;
  }
  law.energy = k * gamma * gamma + k * eps * eps / 3.0;
  law.tension = 2.0 * k * gamma;
  law.tension_derivative = 2.0 * k;
  return law;
}

TendonEnergy::TendonEnergy(std::vector<Tendon> tendons) : m_tendons(std::move(tendons)) {
  for (std::size_t i = 0; i < m_tendons.size(); ++i) {
    const Tendon& t = m_tendons[i];
    const std::string name = "tendon " + std::to_string(i);
    if (t.nodes.size() < 2) throw InputError(name + ": needs at least 2 via-point nodes");
    if (!(t.stiffness >= 0.0)) throw InputError(name + ": stiffness must be in [0, inf) N/m");
    if (!(t.smoothing >= 0.0)) throw InputError(name + ": smoothing must be in [0, inf) m");
  }
  m_rest_lengths = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m_tendons.size()));
}

void TendonEnergy::set_rest_lengths(const Eigen::VectorXd& rest_lengths) {
  if (rest_lengths.size() != m_rest_lengths.size())
    throw InputError("expected " + std::to_string(m_rest_lengths.size()) +
                     " tendon rest lengths, got " + std::to_string(rest_lengths.size()));
  m_rest_lengths = rest_lengths;
}

double slack_length(const Tendon& tendon, const Eigen::MatrixXd& nodes, int first_row) {
  double length = tendon.smoothing;
  for (std::size_t k = 0; k + 1 < tendon.nodes.size(); ++k)
    length += (nodes.row(first_row + tendon.nodes[k + 1]) - nodes.row(first_row + tendon.nodes[k]))
                  .norm();
  return length;
}

double TendonEnergy::routed_length(int e, const double* x) const {
  const auto n = static_cast<int>(m_tendons[static_cast<std::size_t>(e)].nodes.size());
  double length = 0.0;
  for (int k = 0; k + 1 < n; ++k)
    length += (Eigen::Map<const Eigen::Vector3d>(x + 3 * (k + 1)) -
               Eigen::Map<const Eigen::Vector3d>(x + 3 * k))
                  .norm();
  return length;
}

TendonLaw TendonEnergy::law(int e, const double* x) const {
  const Tendon& t = m_tendons[static_cast<std::size_t>(e)];
  return tendon_law(routed_length(e, x) - m_rest_lengths[e], t.stiffness, t.smoothing);  // (6.11)
}

void TendonEnergy::length_gradient(int e, const double* x, double* gradient) const {
  const auto n = static_cast<int>(m_tendons[static_cast<std::size_t>(e)].nodes.size());
  Eigen::Map<Eigen::VectorXd> g(gradient, 3 * n);
  g.setZero();
  for (int k = 0; k + 1 < n; ++k) {
    const Eigen::Vector3d q = Eigen::Map<const Eigen::Vector3d>(x + 3 * (k + 1)) -
                              Eigen::Map<const Eigen::Vector3d>(x + 3 * k);
    const double len = q.norm();
    if (len == 0.0) continue;              // coincident via points: take the zero subgradient
    g.segment<3>(3 * (k + 1)) += q / len;  // (6.14): unit vectors towards the neighbours
    g.segment<3>(3 * k) -= q / len;
  }
}

TendonLaw TendonEnergy::hessian_parts(int e, const double* x, double* dgamma,
                                      Eigen::Matrix3d* segments) const {
  const TendonLaw w = law(e, x);
  length_gradient(e, x, dgamma);
  if (!segments) return w;
  const auto n = static_cast<int>(m_tendons[static_cast<std::size_t>(e)].nodes.size());
  for (int k = 0; k + 1 < n; ++k) {  // (6.16)-(6.17): unit-vector Jacobians per segment
    segments[k].setZero();
    const Eigen::Vector3d q = Eigen::Map<const Eigen::Vector3d>(x + 3 * (k + 1)) -
                              Eigen::Map<const Eigen::Vector3d>(x + 3 * k);
    const double len = q.norm();
    if (w.tension == 0.0 || len == 0.0) continue;
    const Eigen::Vector3d u = q / len;
    segments[k] = w.tension * (Eigen::Matrix3d::Identity() - u * u.transpose()) / len;
  }
  return w;
}

double TendonEnergy::element_eval(int e, const double* x, double* gradient, double* hessian,
                                  bool /*project_psd*/) const {
  // The Hessian below is PSD by construction (sigma >= 0, dsigma/dgamma >= 0 and each segment's
  // length Hessian (I - q q^T)/|q| is PSD), so projection leaves it unchanged.
  if (!gradient && !hessian) return law(e, x).energy;
  const auto n = static_cast<int>(m_tendons[static_cast<std::size_t>(e)].nodes.size());
  Eigen::VectorXd dgamma(3 * n);
  std::vector<Eigen::Matrix3d> segments(hessian ? static_cast<std::size_t>(n - 1) : 0);
  const TendonLaw w = hessian_parts(e, x, dgamma.data(), hessian ? segments.data() : nullptr);
  if (gradient) Eigen::Map<Eigen::VectorXd>(gradient, 3 * n) = w.tension * dgamma;
  if (hessian) {
    Eigen::Map<Eigen::MatrixXd> h(hessian, 3 * n, 3 * n);
    h.noalias() = w.tension_derivative * dgamma * dgamma.transpose();  // (6.15), first term
    for (int k = 0; k + 1 < n; ++k) {
      const Eigen::Matrix3d& block = segments[static_cast<std::size_t>(k)];
      h.block<3, 3>(3 * k, 3 * k) += block;
      h.block<3, 3>(3 * (k + 1), 3 * (k + 1)) += block;
      h.block<3, 3>(3 * k, 3 * (k + 1)) -= block;
      h.block<3, 3>(3 * (k + 1), 3 * k) -= block;
    }
  }
  return w.energy;
}

}  // namespace softdrone
