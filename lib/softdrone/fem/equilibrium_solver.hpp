#pragma once
// The forward kinematics l -> Y(l, X) of a scene (thesis Sec. 2.2.3) and its sensitivities, for
// the IK and everyone else. Bodies (fingers) interact through the rigid base and, when they
// touch, through contact: each is first solved as an independent Newton problem, in parallel;
// the bodies whose results touch or pass through each other (FemScene::finger_contact on) are
// solved again, each connected group as one problem with the contact between them
// (CoupledBodiesProblem), continued from its nearest solved state. A body that is a translated
// copy of an earlier one (translated_twins.hpp) starts at that body's moved answer instead of
// being solved alike (the gripper's four fingers: two solves). They are reported as one
// assembled configuration: nodes of body 0, then body 1, ... ("assembled" indices below).
// Vectorised Y is node-major (x0 y0 z0 x1 ...), 3 * num_nodes() long.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <map>
#include <memory>
#include <vector>

#include "softdrone/fem/body_contact_energy.hpp"
#include "softdrone/fem/coupled_bodies_problem.hpp"
#include "softdrone/fem/equilibrium_continuation.hpp"
#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/fem/newton_solver.hpp"

namespace softdrone {

class EquilibriumSolver {
 public:
  explicit EquilibriumSolver(const FemScene& scene);

  int num_bodies() const { return static_cast<int>(m_models.size()); }
  int num_nodes() const { return m_offsets.back(); }
  int num_groups() const { return m_num_groups; }
  // First assembled node index of each body, plus num_nodes() at the end.
  const std::vector<int>& body_offsets() const { return m_offsets; }
  const FemModel& model(int body) const { return *m_models[static_cast<std::size_t>(body)]; }

  // New solver options for every body (tolerance, iterations, ...); keeps the symbolic analysis.
  void set_options(const NewtonOptions& options);
  const NewtonOptions& options() const { return m_solvers.front()->options(); }
  // The base's uniform acceleration (world frame, m/s^2): effective gravity g - a.
  void set_body_acceleration(const Eigen::Vector3d& acceleration);

  // Equilibrium for REST_LENGTHS (one per group, m) with the base at BASE_POSE (world from base).
  // WARM_START: assembled num_nodes() by 3 positions (e.g. a previous equilibrium); without one,
  // the rest configuration at BASE_POSE. A body whose direct Newton solve stalls is continued
  // from its nearest solved state (options().continuation, EquilibriumContinuation), all within
  // options().time_limit_s. The summary is the worst over bodies (status, residual, iterations;
  // continuation steps summed) with the wall time of the whole solve.
  SolveSummary solve(const Eigen::VectorXd& rest_lengths,
                     const Eigen::Isometry3d& base_pose = Eigen::Isometry3d::Identity(),
                     const Eigen::MatrixXd* warm_start = nullptr);
  const SolveSummary& summary() const { return m_summary; }
  // Whether the scene has contact between its bodies (finger_contact on, several bodies that
  // are apart at rest).
  bool has_body_contact() const { return m_contact_test != nullptr; }
  // Whether the last solve needed the bodies together (they touch), and the contact then (no
  // active pair otherwise).
  bool solved_in_contact() const { return m_in_contact; }
  BodyContactState contact_state() const;
  // Per assembled node (num_nodes()), its distance to the nearest boundary triangle of another
  // body where below the contact margin, else the margin (m); empty without body contact.
  Eigen::VectorXd contact_gaps() const;
  const std::vector<SolveSummary>& body_summaries() const { return m_body_summaries; }

  // num_nodes() by 3 positions of the last solve (m), assembled.
  Eigen::MatrixXd positions() const;
  // Rest positions in the base frame, assembled (num_nodes() by 3).
  Eigen::MatrixXd rest_positions() const;
  // Tension (6.13) of every tendon (N): body 0's tendons, then body 1's, ...
  Eigen::VectorXd tendon_tensions() const;
  // Assembled fingertip node indices and their positions (m).
  std::vector<int> fingertips() const;
  Eigen::MatrixXd fingertip_positions() const;
  // The fingertip rows of assembled POSITIONS (num_nodes() by 3), e.g. another model's answer.
  Eigen::MatrixXd fingertip_positions(const Eigen::MatrixXd& positions) const;

  // dY/dl (3 num_nodes() by num_groups()) at the last solve (6.20)-(6.21); throws
  // ComputationError unless every body converged to a strict minimum.
  Eigen::MatrixXd actuator_jacobian();
  // dC/dl for the objective gradient DC_DY (3 num_nodes()), one extra solve per body.
  Eigen::VectorXd adjoint_gradient(const Eigen::VectorXd& dc_dy);
  // H_b^-1 RHS for body B's exact Hessian at the last solve (RHS: 3 model(b).num_dofs() by k);
  // throws ComputationError unless that body converged to a strict minimum. With the bodies in
  // contact, the body's rows of the coupled H^-1 applied to RHS on its rows.
  Eigen::MatrixXd solve_hessian(int body, const Eigen::MatrixXd& rhs);

 private:
  // Body B's positions of the last solve (3 model(b).num_nodes()).
  Eigen::VectorXd body_positions(int b) const;
  Eigen::VectorXd assembled_positions() const;
  // Bodies that touch, solved as one problem: the coupled problem, its Newton loop and path.
  struct ContactGroup {
    std::vector<int> bodies;  // ascending
    std::unique_ptr<CoupledBodiesProblem> problem;
    std::unique_ptr<NewtonLoop> loop;
    std::unique_ptr<EquilibriumContinuation> path;
    // The first dof of BODY (one of BODIES) in the group's numbering.
    Eigen::Index first_dof(int body) const;
  };
  // The sets of bodies that touch at the independent results (connected by contact), each of
  // two or more bodies.
  std::vector<std::vector<int>> touching_groups() const;
  // The group of BODIES (made at its first use) for LOADS, solved from START (assembled, the
  // results so far; empty: none) or, where that passes into another body, from WARM (the warm
  // start, assembled; empty: none); failing both, by continuation from the group's nearest
  // solved state.
  SolveSummary solve_group(const std::vector<int>& bodies, const BodyLoads& loads,
                           const Eigen::VectorXd& start, const Eigen::VectorXd& warm,
                           std::chrono::steady_clock::time_point deadline);
  // The bodies of the last solve (of 0 .. num_bodies()-1, not in a kept group) that start at
  // their twin's moved answer: a copy whose twin is solved alone too and, given WARM (assembled
  // warm start; empty: none), whose warm start is the twin's moved to within 1 nm.
  std::vector<char> copies(const std::vector<char>& in_kept, const Eigen::VectorXd& warm) const;
  // Per group of GROUPS, an earlier group (no copy itself) whose bodies, in order, its bodies
  // are translated copies of, all by one offset (1e-12 m), or -1.
  std::vector<int> twin_groups(const std::vector<std::vector<int>>& groups) const;
  // The group body B was solved in by the last solve, or nullptr if alone.
  ContactGroup* group_of(int b) const;
  // The groups of the last solve, each once (in the order of their first bodies).
  std::vector<const ContactGroup*> solved_groups() const;
  // BODIES' parts of Y (assembled) one after the other (the group's numbering).
  Eigen::VectorXd gather(const std::vector<int>& bodies, const Eigen::VectorXd& y) const;
  // d2E/dY dl of BODIES at the last solve (the group's rows, num_groups() columns).
  Eigen::MatrixXd mixed_derivative(const std::vector<int>& bodies) const;

  std::vector<std::unique_ptr<FemModel>> m_models;
  std::vector<std::unique_ptr<NewtonSolver>> m_solvers;
  std::vector<std::unique_ptr<ModelLoads>> m_loads;               // one per body
  std::vector<std::unique_ptr<EquilibriumContinuation>> m_paths;  // one per body
  std::vector<int> m_offsets;
  std::vector<int> m_twin_of;  // per body, the earlier body it is a translated copy of, or -1
  // Per body, for the last solve: the twin whose moved answer it was confirmed at with no Newton
  // iteration of its own (the same Hessian and dY/dl there, so the twin's solver serves it), -1.
  std::vector<int> m_copy_of;
  int m_num_groups;
  Eigen::Vector3d m_gravity;
  Eigen::Vector3d m_acceleration;
  SolveSummary m_summary;
  std::vector<SolveSummary> m_body_summaries;
  // Contact between the bodies: the test of the independent results, and (made at the first
  // touch) the coupled problem, its Newton loop and its path.
  std::unique_ptr<BodyContactEnergy> m_contact_test;
  ContactOptions m_contact_options;
  double m_youngs_modulus = 0.0;
  std::map<std::vector<int>, ContactGroup> m_groups;
  std::vector<ContactGroup*> m_group_of;  // per body, for the last solve
  bool m_in_contact = false;
};

}  // namespace softdrone
