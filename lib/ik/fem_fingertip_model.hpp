#pragma once
// The tendon IK's forward model on the FEM (lib/fem): the quasi-static equilibrium Y(l, X) of
// a scene (Newton, thesis Sec. 2.2.3) and dC/dl by the adjoint, with the thesis' warm start
// Y + dY/dl dl (Sec. 2.2.2, footnote 3) from the previous equilibrium. Fingertip i is the mean
// of body i's fingertip nodes (one body per finger in the gripper scenes); a one-body scene has
// one fingertip per fingertip node.
#include <memory>
#include <string>

#include "fem/equilibrium_solver.hpp"
#include "fem/fem_scene.hpp"
#include "ik/fingertip_model.hpp"
#include "io/vtu_writer.hpp"

namespace softdrone::ik {

class FemFingertipModel : public FingertipModel {
 public:
  // LINEARIZED_WARM_START: start Newton from Y_prev + dY/dl (l - l_prev) (rigidly moved to a new
  // base pose); otherwise from Y_prev. A failed warm solve is retried from rest.
  explicit FemFingertipModel(const FemScene& scene, bool linearized_warm_start = true);

  int num_rest_lengths() const override { return m_solver.num_groups(); }
  int num_fingertips() const override { return static_cast<int>(m_body_tips.size()); }
  bool solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) override;
  Eigen::MatrixXd fingertips() const override;
  Eigen::VectorXd adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) override;
  int equilibrium_solves() const override { return m_solves; }
  std::string last_error() const override { return m_error; }

  EquilibriumSolver& solver() { return m_solver; }
  const EquilibriumSolver& solver() const { return m_solver; }
  // Newton iterations summed over all solves (worst body per solve).
  int newton_iterations() const { return m_newton_iterations; }
  // The deformed gripper of the last solve, for ParaView.
  VtuGrid grid() const override;
  // The scene's own rest lengths (one per group).
  const Eigen::VectorXd& scene_rest_lengths() const { return m_scene_rest_lengths; }

 private:
  EquilibriumSolver m_solver;
  Eigen::VectorXd m_scene_rest_lengths;
  bool m_linearized_warm_start;
  bool m_has_previous = false;
  Eigen::VectorXd m_previous_lengths;
  Eigen::Isometry3d m_previous_pose = Eigen::Isometry3d::Identity();
  Eigen::MatrixXd m_previous_positions;
  std::vector<std::vector<int>> m_body_tips;  // assembled fingertip nodes of each body
  int m_solves = 0;
  int m_newton_iterations = 0;
  std::string m_error;
};

}  // namespace softdrone::ik
