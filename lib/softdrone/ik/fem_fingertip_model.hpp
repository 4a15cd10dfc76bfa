#pragma once
// The tendon IK's forward model on the FEM (lib/softdrone/fem): the quasi-static equilibrium Y(l,
// X) of a scene (Newton, thesis Sec. 2.2.3), dY/dl (2.16) and dC/dl = (dY/dl)^T dC/dY, with the
// thesis' warm start Y + dY/dl dl (Sec. 2.2.2, footnote 3) from the nearest equilibrium found
// so far. Fingertip i is the mean of body i's fingertip nodes (one body per finger in the
// gripper scenes); a one-body scene has one fingertip per fingertip node.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/ik/fingertip_model.hpp"
#include "softdrone/ik/translated_copies.hpp"
#include "softdrone/io/vtu_writer.hpp"

namespace softdrone::ik {

struct FemFingertipOptions {
  // Start Newton from Y_near + dY/dl (l - l_near) (rigidly moved to a new base pose), Y_near
  // the remembered equilibrium nearest in l; otherwise from Y_near itself.
  bool linearized_warm_start = true;
  // Solve one body per class of exact translated copies (translated_copies.hpp) and place the
  // copies by the shift: the four-finger gripper is then two Newton problems, not four.
  bool solve_translated_copies_once = true;
  // In trial mode (set_trial_mode(true), as the IK sets it for its trial points): the Newton
  // iteration cap of a warm-started solve (0: the scene's solver.max_iterations). A reachable trial
  // near a known equilibrium converges in a handful; one without an equilibrium (a finger bent past
  // its range with no self-contact) would otherwise spend the scene's 100 iterations, seconds each
  // time, before it is reported failed.
  int warm_max_newton_iterations = 25;
  // In trial mode, a warm solve still above this relative residual after
  // warm_check_newton_iterations is taken to have no equilibrium and stops there (measured on
  // Design 2: converging trials are at 1e-2 or below after 8 iterations, trials past the flexors'
  // solvable range hover at ~0.9).
  int warm_check_newton_iterations = 8;
  double warm_check_residual = 1e-2;
  // Equilibria remembered (lengths, base state, positions, dY/dl once computed): a point asked
  // again (the start of a second IK, an accepted point after a rejected trial) costs nothing,
  // and a failed trial leaves the warm starts intact. At least 1.
  int remembered_equilibria = 4;
};

class FemFingertipModel : public FingertipModel {
 public:
  explicit FemFingertipModel(const FemScene& scene, const FemFingertipOptions& options = {});

  int num_rest_lengths() const override { return m_solver.num_groups(); }
  Eigen::VectorXd taut_lengths() const override;
  int num_fingertips() const override { return static_cast<int>(m_tip_nodes.size()); }
  // A call with the rest lengths, pose and acceleration of a remembered equilibrium returns it
  // at once (no solve is counted). A failed solve leaves no current equilibrium (fingertips()
  // and the gradients then throw std::logic_error) but keeps the remembered ones.
  // Outside trial mode a failed warm solve is retried from rest with the scene's iterations.
  bool solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) override;
  void set_trial_mode(bool on) override { m_trial_mode = on; }
  Eigen::MatrixXd fingertips() const override;
  // J^T dC/dY with J = dY/dl of the current equilibrium (computed once per equilibrium: the
  // same matrix serves the warm starts from it and the fingertip Jacobian).
  Eigen::VectorXd adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) override;
  Eigen::MatrixXd fingertip_jacobian() override;
  int equilibrium_solves() const override { return m_solves; }
  std::string last_error() const override { return m_error; }

  // The solver of the bodies actually solved (the representatives of translated copies).
  EquilibriumSolver& solver() { return m_solver; }
  const EquilibriumSolver& solver() const { return m_solver; }
  // Nodes of the whole scene, and how many of them are solved for.
  int num_nodes() const { return m_num_nodes; }
  int num_solved_nodes() const { return m_solver.num_nodes(); }
  // Newton iterations summed over all solves (worst body per solve), failed ones included.
  int newton_iterations() const { return m_newton_iterations; }
  // Solves that did not converge (each counted in equilibrium_solves()).
  int failed_solves() const { return m_failed_solves; }
  // Wall time spent in equilibrium solves (with their warm starts) and in dY/dl (s).
  double solve_seconds() const { return m_solve_seconds; }
  double adjoint_seconds() const { return m_adjoint_seconds; }
  // The deformed gripper at the current equilibrium (every body, copies included).
  VtuGrid grid() override;
  // The scene's own rest lengths (one per group).
  const Eigen::VectorXd& scene_rest_lengths() const { return m_scene_rest_lengths; }

 private:
  struct Equilibrium {
    Eigen::VectorXd lengths;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
    Eigen::MatrixXd positions;  // solved nodes by 3 (world)
    Eigen::MatrixXd jacobian;   // dY/dl, 3 solved nodes by groups; empty until asked for
  };
  // Base-frame translation of every solved node's copy in body B (world frame: R t).
  Eigen::Vector3d world_offset(int body, const Eigen::Isometry3d& pose) const;
  const Equilibrium& current() const;
  // A warm-started solve with the checks of warm_check_newton_iterations / _residual.
  SolveSummary warm_newton(const Eigen::VectorXd& l, const BaseState& base,
                           const Eigen::MatrixXd& warm);
  // Puts the solver's state at E (a converged warm start: no Newton iteration).
  void restore_solver(const Equilibrium& e);
  // dY/dl of E, computed (from the solver's state at E) if not yet known.
  const Eigen::MatrixXd& jacobian_of(Equilibrium& e);
  // One Newton solve from WARM (or rest when null) with MAX_ITERATIONS (0: the scene's).
  SolveSummary newton(const Eigen::VectorXd& l, const BaseState& base, const Eigen::MatrixXd* warm,
                      int max_iterations);

  TranslatedCopies m_copies;
  std::vector<int> m_solved_index;  // per scene body: its representative's index in m_solver
  EquilibriumSolver m_solver;
  NewtonOptions m_scene_newton;
  int m_num_nodes = 0;
  Eigen::VectorXd m_scene_rest_lengths;
  FemFingertipOptions m_options;
  // Remembered equilibria, oldest first; m_current indexes the current one (-1: none), and
  // m_solver_at the one the solver's state (its factor) belongs to (-1: none).
  std::vector<Equilibrium> m_remembered;
  int m_current = -1;
  int m_solver_at = -1;
  bool m_trial_mode = false;
  // Per fingertip: the solved (assembled) nodes it averages and the scene body it belongs to.
  std::vector<std::vector<int>> m_tip_nodes;
  std::vector<int> m_tip_body;
  int m_solves = 0;
  int m_failed_solves = 0;
  int m_newton_iterations = 0;
  double m_solve_seconds = 0.0;
  double m_adjoint_seconds = 0.0;
  std::string m_error;
};

}  // namespace softdrone::ik
