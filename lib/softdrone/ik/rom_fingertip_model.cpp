#include "softdrone/ik/rom_fingertip_model.hpp"

#include <limits>
#include <stdexcept>

#include "softdrone/rom/finger_frame.hpp"

namespace softdrone::ik {

RomFingertipModel::RomFingertipModel(const FemScene& scene, ReducedModel rom)
    : m_scene(scene, std::move(rom)), m_num_groups(scene.num_groups) {
  for (const FemBody& b : scene.bodies) m_tip_nodes.push_back(b.fingertips);
  const FemBody finger = finger_frame_body(scene.bodies.front());
  m_tendons = finger.tendons;
  m_tets = finger.mesh.tets;
}

void RomFingertipModel::require_solution() const {
  if (!m_solved) throw std::logic_error("RomFingertipModel: no successful solve");
}

bool RomFingertipModel::solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) {
  m_jacobian.resize(0, 0);
  m_scene.set_body_acceleration(base.acceleration);
  const SolveSummary s = m_scene.solve(rest_lengths, base.pose);
  ++m_solves;
  m_newton_iterations += s.iterations;
  m_solved = s.converged();
  m_error = m_solved ? "" : std::string("reduced solve: ") + s.report();
  return m_solved;
}

Eigen::MatrixXd RomFingertipModel::positions() const {
  require_solution();
  return m_scene.positions();
}

Eigen::MatrixXd RomFingertipModel::fingertips() const {
  require_solution();
  Eigen::MatrixXd tips = Eigen::MatrixXd::Zero(num_fingertips(), 3);
  for (int b = 0; b < num_fingertips(); ++b) {
    const Eigen::VectorXd& y = m_scene.finger_positions(b);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int n : m_tip_nodes[static_cast<std::size_t>(b)]) mean += y.segment<3>(3 * n);
    mean /= static_cast<double>(m_tip_nodes[static_cast<std::size_t>(b)].size());
    tips.row(b) = (m_scene.placement(b) * mean).transpose();
  }
  return tips;
}

Eigen::MatrixXd RomFingertipModel::fingertip_jacobian() {
  require_solution();
  if (m_jacobian.size() > 0) return m_jacobian;
  m_jacobian = Eigen::MatrixXd::Zero(3 * num_fingertips(), m_num_groups);
  for (int b = 0; b < num_fingertips(); ++b) {
    // Only the fingertip rows of dy/dl = Phi dq/dl (finger frame, local lengths).
    const Eigen::MatrixXd dq = m_scene.finger_coordinate_jacobian(b);
    const RowMatrixXd& phi = m_scene.finger().problem().basis();
    const std::vector<int>& tips = m_tip_nodes[static_cast<std::size_t>(b)];
    Eigen::MatrixXd tip = Eigen::MatrixXd::Zero(3, dq.cols());
    for (int n : tips) tip.noalias() += phi.middleRows<3>(3 * n) * dq;
    tip = m_scene.placement(b).linear() * tip / static_cast<double>(tips.size());
    for (std::size_t k = 0; k < m_scene.groups(b).size(); ++k)
      m_jacobian.block(3 * b, m_scene.groups(b)[k], 3, 1) += tip.col(static_cast<Eigen::Index>(k));
  }
  return m_jacobian;
}

Eigen::VectorXd RomFingertipModel::adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) {
  const Eigen::MatrixXd j = fingertip_jacobian();
  Eigen::VectorXd dc(3 * num_fingertips());
  for (int i = 0; i < num_fingertips(); ++i)
    dc.segment<3>(3 * i) = dc_dfingertips.row(i).transpose();
  return j.transpose() * dc;
}

Eigen::VectorXd RomFingertipModel::taut_lengths() const {
  require_solution();
  Eigen::VectorXd taut =
      Eigen::VectorXd::Constant(m_num_groups, std::numeric_limits<double>::infinity());
  for (int b = 0; b < num_fingertips(); ++b) {
    const Eigen::VectorXd& y = m_scene.finger_positions(b);
    const Eigen::MatrixXd nodes =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
            y.data(), y.size() / 3, 3);
    for (const Tendon& t : m_tendons) {
      const int group = m_scene.groups(b)[static_cast<std::size_t>(t.group)];
      taut[group] = std::min(taut[group], slack_length(t, nodes));
    }
  }
  return taut;
}

VtuGrid RomFingertipModel::grid() {
  require_solution();
  VtuGrid g;
  g.points = m_scene.positions();
  const Eigen::Index n = m_scene.finger_positions(0).size() / 3;
  g.cells.resize(m_tets.rows() * num_fingertips(), 4);
  for (int b = 0; b < num_fingertips(); ++b)
    g.cells.middleRows(b * m_tets.rows(), m_tets.rows()) = m_tets.array() + static_cast<int>(b * n);
  return g;
}

}  // namespace softdrone::ik
