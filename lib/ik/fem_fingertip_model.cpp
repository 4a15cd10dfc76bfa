#include "ik/fem_fingertip_model.hpp"

#include <exception>

#include "fem/equilibrium_output.hpp"
#include "io/input_error.hpp"

namespace softdrone::ik {

FemFingertipModel::FemFingertipModel(const FemScene& scene, bool linearized_warm_start)
    : m_solver(scene),
      m_scene_rest_lengths(scene.rest_lengths),
      m_linearized_warm_start(linearized_warm_start) {
  const auto& offsets = m_solver.body_offsets();
  for (int b = 0; b < m_solver.num_bodies(); ++b) {
    const auto& tips = m_solver.model(b).body().fingertips;
    if (tips.empty()) {
      throw InputError("scene body " + std::to_string(b) + " has no fingertip node for the IK");
    }
    if (m_solver.num_bodies() == 1) {
      // One body (a plain mesh scene): each fingertip node is a fingertip of its own.
      for (int t : tips) m_body_tips.push_back({t});
      break;
    }
    std::vector<int> assembled;
    for (int t : tips) assembled.push_back(offsets[static_cast<std::size_t>(b)] + t);
    m_body_tips.push_back(assembled);
  }
}

bool FemFingertipModel::solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) {
  m_error.clear();
  m_solver.set_body_acceleration(base.acceleration);
  Eigen::MatrixXd warm;
  bool have_warm = false;
  if (m_has_previous) {
    try {
      warm = m_previous_positions;
      if (m_linearized_warm_start) {
        // Y + dY/dl dl (thesis Sec. 2.2.2, footnote 3), at the previous equilibrium.
        const Eigen::VectorXd dy =
            m_solver.actuator_jacobian() * (rest_lengths - m_previous_lengths);
        warm += Eigen::Map<const Eigen::MatrixXd>(dy.data(), 3, warm.rows()).transpose();
      }
      if (!base.pose.isApprox(m_previous_pose)) {
        const Eigen::Isometry3d move = base.pose * m_previous_pose.inverse();
        warm = ((move.linear() * warm.transpose()).colwise() + move.translation()).transpose();
      }
      have_warm = warm.allFinite();
    } catch (const std::exception&) {
      have_warm = false;  // no Jacobian at the previous point: start from rest instead
    }
  }
  SolveSummary summary;
  try {
    summary = m_solver.solve(rest_lengths, base.pose, have_warm ? &warm : nullptr);
    ++m_solves;
    m_newton_iterations += summary.iterations;
    if (!summary.converged() && have_warm) {
      summary = m_solver.solve(rest_lengths, base.pose, nullptr);
      ++m_solves;
      m_newton_iterations += summary.iterations;
    }
  } catch (const std::exception& e) {
    m_error = e.what();
    m_has_previous = false;
    return false;
  }
  if (!summary.converged()) {
    m_error = "equilibrium: " + summary.report();
    m_has_previous = false;
    return false;
  }
  m_has_previous = true;
  m_previous_lengths = rest_lengths;
  m_previous_pose = base.pose;
  m_previous_positions = m_solver.positions();
  return true;
}

Eigen::MatrixXd FemFingertipModel::fingertips() const {
  const Eigen::MatrixXd y = m_solver.positions();
  Eigen::MatrixXd tips = Eigen::MatrixXd::Zero(num_fingertips(), 3);
  for (std::size_t b = 0; b < m_body_tips.size(); ++b) {
    for (int n : m_body_tips[b]) tips.row(static_cast<Eigen::Index>(b)) += y.row(n);
    tips.row(static_cast<Eigen::Index>(b)) /= static_cast<double>(m_body_tips[b].size());
  }
  return tips;
}

Eigen::VectorXd FemFingertipModel::adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) {
  Eigen::VectorXd dc_dy = Eigen::VectorXd::Zero(3 * m_solver.num_nodes());
  for (std::size_t b = 0; b < m_body_tips.size(); ++b) {
    const double share = 1.0 / static_cast<double>(m_body_tips[b].size());
    for (int n : m_body_tips[b]) {
      dc_dy.segment<3>(3 * n) +=
          share * dc_dfingertips.row(static_cast<Eigen::Index>(b)).transpose();
    }
  }
  return m_solver.adjoint_gradient(dc_dy);  // dC/dl = (dY/dl)^T dC/dY, one solve per body
}

VtuGrid FemFingertipModel::grid() const {
  return equilibrium_vtu(m_solver);
}

}  // namespace softdrone::ik
