#pragma once
// Soft bodies, a rigid object and the ground as one NewtonProblem: the soft bodies' potential
// (the full FEM in the world frame, pins following the base; or a reduced model), the object's
// (rigid_object_problem.hpp: orthogonality, gravity, ground contact and friction), and the
// barrier contact with lagged friction (contact_barrier.hpp) of every soft contact node against
// the object (its signed distance, rigid_shape.hpp) and the ground. Unknowns: the soft
// problem's, then the object's 12.
//
// The Hessian's pattern is the soft problem's plus the object's dense block plus the couplings
// of the contact candidates (the nodes near the object at the step's start, with a margin for
// the step's motion; the set only grows, like CoupledBodiesProblem's). A node that reaches the
// barrier without being a candidate still counts in the energy and gradient (exact), only its
// coupling with the object is left out of the Hessian. max_step_fraction() filters every trial
// state by conservative advancement against the object and the exact linear gap to the ground,
// so no node passes through the object between two states, however thin it is.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <vector>

#include "softdrone/dynamics/contact_barrier.hpp"
#include "softdrone/dynamics/contact_nodes.hpp"
#include "softdrone/dynamics/rigid_object_problem.hpp"
#include "softdrone/fem/newton_problem.hpp"

namespace softdrone {

struct WorldContactReport {
  double min_object_gap = 0.0;     // m, over the contact nodes (inf: no node near)
  double min_ground_gap = 0.0;     // m, over the contact nodes and the object's supports
  double max_contact_force = 0.0;  // N, the largest normal force of one contact
  Eigen::Vector3d force_on_object = Eigen::Vector3d::Zero();  // N, from the soft bodies
  int object_contacts = 0;  // soft nodes within the barrier distance of the object
  int ground_contacts = 0;  // soft nodes within the barrier distance of the ground
};

class WorldContactProblem final : public NewtonProblem {
 public:
  // SOFT, NODES and OBJECT must outlive this. OBJECT_CONTACT: the barrier and friction between
  // the soft nodes and the object; GROUND_CONTACT: between the soft nodes and the ground (the
  // object's own ground contact is OBJECT's). InputError for invalid options.
  WorldContactProblem(const NewtonProblem& soft, const ContactNodeMap& nodes,
                      RigidObjectProblem& object, const BarrierContactOptions& object_contact,
                      const BarrierContactOptions& ground_contact, double ground_height = 0.0);

  // Prepares the step of H from Y_N with velocities V_N (this problem's unknowns): lags the
  // friction of every contact (the object's with the ground too) and widens the candidates.
  void begin_step(const Eigen::VectorXd& y_n, const Eigen::VectorXd& v_n, double h);
  // blockdiag(SOFT_MASS, the object's): the mass matrix's lower triangle on this pattern.
  Eigen::SparseMatrix<double> mass_lower(const Eigen::SparseMatrix<double>& soft_mass) const;
  WorldContactReport report(const Eigen::VectorXd& y) const;
  // The contact force on every contact node at Y (world, #nodes by 3): the barriers of the
  // object and the ground and the lagged friction.
  Eigen::MatrixXd node_contact_forces(const Eigen::VectorXd& y) const;
  int num_soft_dofs() const { return m_soft.num_dofs(); }
  Vector12d object_coordinates(const Eigen::VectorXd& y) const { return y.tail<12>(); }
  // Y with the object moved rigidly by MOTION (world).
  Eigen::VectorXd with_object_moved(const Eigen::VectorXd& y,
                                    const Eigen::Isometry3d& motion) const;

  int num_dofs() const override { return m_soft.num_dofs() + 12; }
  double energy(const Eigen::VectorXd& y) const override;
  double gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const override;
  double last_energy_magnitude() const override { return m_magnitude; }
  double energy_noise() const override { return m_soft.energy_noise() + m_object.energy_noise(); }
  bool admissible(const Eigen::VectorXd& y) const override;
  void hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
               LowRankHessian& h) const override;
  const Eigen::SparseMatrix<double>& hessian_pattern(bool low_rank) const override;
  bool has_low_rank_terms() const override { return m_soft.has_low_rank_terms(); }
  double load_scale(const Eigen::VectorXd& y) const override;
  double reference_force() const override { return m_soft.reference_force(); }
  void prepare(const Eigen::VectorXd& initial) const override;
  int pattern_version() const override { return m_version * 1000 + m_soft.pattern_version(); }
  double max_step_fraction(const Eigen::VectorXd& y, const Eigen::VectorXd& step) const override;

 private:
  struct Pattern {
    int version = -1;
    Eigen::SparseMatrix<double> matrix;
    std::vector<int> soft_positions;  // where the soft pattern's k-th entry goes
  };
  struct Friction {
    int node = 0;
    bool against_object = false;
    Eigen::Vector3d body_point = Eigen::Vector3d::Zero();  // object contact point X_c
    Eigen::Vector3d node_start = Eigen::Vector3d::Zero(), object_start = Eigen::Vector3d::Zero();
    Eigen::Matrix<double, 3, 2> tangents = Eigen::Matrix<double, 3, 2>::Zero();
    double mu_lambda = 0.0;
    double eps = 0.0;
  };
  // Adds the contact terms at Y; gradient into G (full size) and Hessian blocks through ADD
  // where non-null. Returns +inf if a node is inside the object or below the ground.
  using HessianSink =
      std::function<void(const std::vector<int>& unknowns, const Eigen::MatrixXd& h)>;
  double contact_terms(const Eigen::VectorXd& y, Eigen::VectorXd* g, const HessianSink* add,
                       bool project_psd) const;
  // The gap of node I at X from the object at Q, with derivatives in (x, q) where non-null.
  double object_gap(const Eigen::Vector3d& x, const Vector12d& q, Eigen::Matrix<double, 15, 1>* g,
                    Eigen::Matrix<double, 15, 15>* h) const;
  bool near_object(const Eigen::Vector3d& x, const Vector12d& q, double margin) const;
  // The unknowns and Jacobian (3 by k + 12) of node I with the object's coordinates.
  std::vector<int> coupled_unknowns(int i) const;
  void widen_candidates(const Eigen::VectorXd& y, double margin) const;
  const Pattern& pattern(bool low_rank) const;
  // The largest step fraction of node I's path against the object (conservative advancement).
  double object_step_fraction(int i, const Eigen::VectorXd& y, const Eigen::VectorXd& step) const;
  // Node I's part of REPORT at Y (gaps, contacts, forces).
  void add_node_report(int i, const Eigen::VectorXd& y, WorldContactReport& report) const;
  // The contact nodes that may be within the barrier distance of the object or the ground at Y
  // (the others' barriers are zero there): those within kReachSlack of either at a reference
  // state, renewed at Y when a node or the object's centre may have moved farther than the slack
  // since (ContactNodeMap::motion_bound) or a finger frame has moved.
  const std::vector<int>& nodes_in_reach(const Eigen::VectorXd& y) const;
  bool within_reach_reference(const Eigen::VectorXd& y) const;
  static constexpr double kReachSlack = 0.02;  // m
  struct Reach {
    Eigen::VectorXd reference;
    long frame_version = -1;
    std::vector<int> nodes;
  };
  mutable Reach m_reach;

  const NewtonProblem& m_soft;
  const ContactNodeMap& m_nodes;
  RigidObjectProblem& m_object;
  BarrierContactOptions m_object_contact, m_ground_contact;
  double m_ground = 0.0;
  double m_margin = 0.01;  // m: candidates within this of the object's barrier zone
  std::vector<Friction> m_friction;
  mutable std::vector<char> m_is_candidate;      // per contact node
  mutable std::vector<char> m_candidate_column;  // per soft unknown
  mutable int m_version = 0;
  mutable Pattern m_patterns[2];
  mutable double m_magnitude = 0.0;
};

}  // namespace softdrone
