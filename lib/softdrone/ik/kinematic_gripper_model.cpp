#include "softdrone/ik/kinematic_gripper_model.hpp"

#include <cmath>
#include <stdexcept>

namespace softdrone::ik {

KinematicGripperModel::KinematicGripperModel(const FingerDesign& design, TendonCoupling coupling,
                                             double bias)
    : m_coupling(std::move(coupling)),
      m_bias(bias),
      m_thickness(design.thickness),
      m_moment_arm(design.thickness - design.tendons.flexor_offset -
                   design.tendons.extensor_offset),
      m_placements(design.finger_placements()) {
  if (m_coupling.num_tendons() != 4 * static_cast<int>(m_placements.size())) {
    throw std::invalid_argument(
        "kinematic gripper: the coupling must cover four tendons per "
        "finger (" +
        std::to_string(4 * m_placements.size()) + ")");
  }
  if (!(m_moment_arm > 0.0)) throw std::invalid_argument("kinematic gripper: no moment arm");
  for (double s : design.segment_lengths()) m_segments.push_back(s);
  double total = 0.0;
  for (const auto& j : design.joints) total += j.wedge_angle;
  for (const auto& j : design.joints) m_joint_shares.push_back(j.wedge_angle / total);
  m_bend_limit = total;
}

void KinematicGripperModel::finger_tip(double theta, Eigen::Vector3d& tip, Eigen::Vector3d& d_tip,
                                       Eigen::Matrix<double, 5, 3>* chain) const {
  // Neutral axis z = thickness / 2; the chain turns towards -z (the palm side) as it flexes.
  tip = Eigen::Vector3d(0.0, 0.0, 0.5 * m_thickness);
  d_tip.setZero();
  double share = 0.0;  // fraction of theta turned before the current segment
  if (chain) chain->row(0) = tip.transpose();
  for (std::size_t s = 0; s < m_segments.size(); ++s) {
    const double phi = share * theta;
    tip += m_segments[s] * Eigen::Vector3d(std::cos(phi), 0.0, -std::sin(phi));
    d_tip += m_segments[s] * share * Eigen::Vector3d(-std::sin(phi), 0.0, -std::cos(phi));
    if (chain) chain->row(static_cast<Eigen::Index>(s) + 1) = tip.transpose();
    if (s < m_joint_shares.size()) share += m_joint_shares[s];
  }
}

bool KinematicGripperModel::solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) {
  const Eigen::VectorXd l = m_coupling.expand(rest_lengths);
  const auto f = static_cast<Eigen::Index>(m_placements.size());
  m_tips.setZero(f, 3);
  m_d_tips.setZero(f, 3);
  m_theta.setZero(f);
  m_chain.setZero(5 * f, 3);
  for (Eigen::Index i = 0; i < f; ++i) {
    const double flexor = 0.5 * (l[4 * i] + l[4 * i + 1]);
    const double extensor = 0.5 * (l[4 * i + 2] + l[4 * i + 3]);
    // The joints' range of motion bounds the bend: a smooth saturation at +-(sum of wedges).
    const double u = (extensor - flexor - m_bias) / m_moment_arm;
    m_theta[i] = m_bend_limit * std::tanh(u / m_bend_limit);
    const double dtheta_du = 1.0 - std::pow(std::tanh(u / m_bend_limit), 2);
    Eigen::Vector3d tip, d_tip;
    Eigen::Matrix<double, 5, 3> chain;
    finger_tip(m_theta[i], tip, d_tip, &chain);
    const Eigen::Isometry3d world = base.pose * m_placements[static_cast<std::size_t>(i)];
    for (int k = 0; k < 5; ++k) {
      m_chain.row(5 * i + k) = (world * chain.row(k).transpose()).transpose();
    }
    m_tips.row(i) = (world * tip).transpose();
    m_d_tips.row(i) = dtheta_du * (world.linear() * d_tip).transpose();
  }
  ++m_solves;
  return true;
}

Eigen::VectorXd KinematicGripperModel::adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) {
  return chain_rule(dc_dfingertips);
}

Eigen::VectorXd KinematicGripperModel::chain_rule(const Eigen::MatrixXd& dc_dfingertips) const {
  const Eigen::Index f = m_tips.rows();
  Eigen::VectorXd per_tendon = Eigen::VectorXd::Zero(4 * f);
  for (Eigen::Index i = 0; i < f; ++i) {
    const double dc_dtheta = dc_dfingertips.row(i).dot(m_d_tips.row(i));
    const double half = 0.5 / m_moment_arm;
    per_tendon[4 * i] = per_tendon[4 * i + 1] = -half * dc_dtheta;
    per_tendon[4 * i + 2] = per_tendon[4 * i + 3] = half * dc_dtheta;
  }
  return m_coupling.reduce(per_tendon);
}

Eigen::MatrixXd KinematicGripperModel::jacobian() const {
  const Eigen::Index f = m_tips.rows();
  Eigen::MatrixXd j(3 * f, num_rest_lengths());
  for (Eigen::Index k = 0; k < 3 * f; ++k) {
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(f, 3);
    unit(k / 3, k % 3) = 1.0;
    j.row(k) = chain_rule(unit).transpose();
  }
  return j;
}

}  // namespace softdrone::ik

namespace softdrone::ik {

VtuGrid KinematicGripperModel::grid() {
  VtuGrid g;
  g.points = m_chain;
  const auto f = m_chain.rows() / 5;
  g.cells.resize(4 * f, 2);
  Eigen::MatrixXd finger(4 * f, 1);
  for (Eigen::Index i = 0; i < f; ++i) {
    for (int k = 0; k < 4; ++k) {
      g.cells.row(4 * i + k) << static_cast<int>(5 * i + k), static_cast<int>(5 * i + k + 1);
      finger(4 * i + k, 0) = static_cast<double>(i);
    }
  }
  g.cell_data["finger"] = finger;
  return g;
}

}  // namespace softdrone::ik
