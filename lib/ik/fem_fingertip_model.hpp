#pragma once
// The tendon IK's forward model on the FEM (lib/fem): the quasi-static equilibrium Y(l, X) of
// a scene (Newton, thesis Sec. 2.2.3) and dC/dl by the adjoint, with the thesis' warm start
// Y + dY/dl dl (Sec. 2.2.2, footnote 3) from the previous equilibrium. Fingertip i is the mean
// of body i's fingertip nodes (one body per finger in the gripper scenes); a one-body scene has
// one fingertip per fingertip node.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "fem/equilibrium_solver.hpp"
#include "fem/fem_scene.hpp"
#include "ik/fingertip_model.hpp"
#include "ik/translated_copies.hpp"
#include "io/vtu_writer.hpp"

namespace softdrone::ik {

struct FemFingertipOptions {
  // Start Newton from Y_prev + dY/dl (l - l_prev) (rigidly moved to a new base pose); otherwise
  // from Y_prev. A failed warm solve is retried from rest.
  bool linearized_warm_start = true;
  // Solve one body per class of exact translated copies (translated_copies.hpp) and place the
  // copies by the shift: the four-finger gripper is then two Newton problems, not four.
  bool solve_translated_copies_once = true;
};

class FemFingertipModel : public FingertipModel {
 public:
  explicit FemFingertipModel(const FemScene& scene, const FemFingertipOptions& options = {});

  int num_rest_lengths() const override { return m_solver.num_groups(); }
  int num_fingertips() const override { return static_cast<int>(m_tip_nodes.size()); }
  // A call with the rest lengths, pose and acceleration of the last successful solve returns
  // at once (no solve is counted): the equilibrium and its factorisation are still at hand.
  bool solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) override;
  Eigen::MatrixXd fingertips() const override;
  Eigen::VectorXd adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) override;
  int equilibrium_solves() const override { return m_solves; }
  std::string last_error() const override { return m_error; }

  // The solver of the bodies actually solved (the representatives of translated copies).
  EquilibriumSolver& solver() { return m_solver; }
  const EquilibriumSolver& solver() const { return m_solver; }
  // Nodes of the whole scene, and how many of them are solved for.
  int num_nodes() const { return m_num_nodes; }
  int num_solved_nodes() const { return m_solver.num_nodes(); }
  // Newton iterations summed over all solves (worst body per solve).
  int newton_iterations() const { return m_newton_iterations; }
  // Wall time spent in equilibrium solves (with their warm starts) and in adjoint solves (s).
  double solve_seconds() const { return m_solve_seconds; }
  double adjoint_seconds() const { return m_adjoint_seconds; }
  // The deformed gripper of the last solve (every body, copies included), for ParaView.
  VtuGrid grid() const override;
  // The scene's own rest lengths (one per group).
  const Eigen::VectorXd& scene_rest_lengths() const { return m_scene_rest_lengths; }

 private:
  // Base-frame translation of every solved node's copy in body B (world frame: R t).
  Eigen::Vector3d world_offset(int body) const;

  TranslatedCopies m_copies;
  std::vector<int> m_solved_index;  // per scene body: its representative's index in m_solver
  EquilibriumSolver m_solver;
  int m_num_nodes = 0;
  Eigen::VectorXd m_scene_rest_lengths;
  FemFingertipOptions m_options;
  bool m_has_previous = false;
  Eigen::VectorXd m_previous_lengths;
  Eigen::Isometry3d m_previous_pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d m_previous_acceleration = Eigen::Vector3d::Zero();
  Eigen::MatrixXd m_previous_positions;
  // Per fingertip: the solved (assembled) nodes it averages and the scene body it belongs to.
  std::vector<std::vector<int>> m_tip_nodes;
  std::vector<int> m_tip_body;
  int m_solves = 0;
  int m_newton_iterations = 0;
  double m_solve_seconds = 0.0;
  double m_adjoint_seconds = 0.0;
  std::string m_error;
};

}  // namespace softdrone::ik
