#pragma once
// The quasi-static FEM model of one body (a finger, or any pinned tet mesh): the total energy
// (thesis (6.2)) E(Y, l, X) = E_mesh(Y) + E_tendons(Y, l) + E_pins(Y, X) + E_gravity(Y), its
// gradient and Hessian (6.21), and the mixed derivative d2E/dY dl used by (6.20).
// Positions Y are 3N vectors, node-major (x0 y0 z0 x1 ...), in the world frame; the body's
// rest positions and pin points are given in the base frame and placed by the base pose X.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "softdrone/fem/gravity_energy.hpp"
#include "softdrone/fem/material.hpp"
#include "softdrone/fem/neo_hookean_energy.hpp"
#include "softdrone/fem/neo_hookean_p2_energy.hpp"
#include "softdrone/fem/pin_energy.hpp"
#include "softdrone/fem/self_contact_energy.hpp"
#include "softdrone/fem/sparse_assembler.hpp"
#include "softdrone/fem/tendon_anchor_energy.hpp"
#include "softdrone/fem/tendon_energy.hpp"
#include "softdrone/mesh/cutout_faces.hpp"
#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// One independently solvable body. Fingers interact only through the rigid base.
struct FemBody {
  TetMesh mesh;                 // rest positions in the base frame (m), positively oriented tets
  std::vector<int> pins;        // pinned nodes; each is tied to its rest position on the base
  std::vector<Tendon> tendons;  // groups index the actuators (rest lengths) of the whole scene
  std::vector<int> fingertips;  // nodes reported as fingertips
  // Element order 2 (quadratic_body.hpp): #tets by 10 nodes, VTK_QUADRATIC_TETRA order, with
  // mesh.tets its corner tets; empty for linear tets.
  Eigen::MatrixXi quadratic_tets;
  // Surfaces that may touch each other (a finger's cutout faces, find_cutout_faces); they get
  // the self-contact energy unless the model's ContactOptions disable it. With 10-node tets
  // only the corner nodes and corner triangles take part.
  std::vector<FacingSurfaces> contact_surfaces;
  // The body's own frame in the base frame: a designed finger's placement on the palm (its
  // finger-frame rest positions are frame^-1 mesh.nodes); the identity for other meshes.
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  // The rest positions in that frame as meshed (#nodes by 3; empty: frame^-1 mesh.nodes), so
  // that the copies of one finger agree bit for bit in their own frames.
  Eigen::MatrixXd frame_nodes;
};

// The Hessian split as H = K + U D U^T for the Newton solver (thesis (6.15)-(6.17)). A taut
// tendon's (6.15) term sigma' dgamma/dY dgamma/dY^T couples each of its via-point nodes with every
// other, a dense block that multiplies the fill of a sparse Cholesky factor (Design 2 finger:
// 666 vs 100 Mflop); here it is kept apart as a rank-one term. K holds everything else: elastic,
// pins, gravity, self-contact and the tendons' per-segment blocks (6.16)-(6.17), which couple
// consecutive via points only, on FemModel::low_rank_pattern().
struct LowRankHessian {
  Eigen::SparseMatrix<double> k;  // lower triangle of K
  Eigen::MatrixXd u;  // 3N by #tendons with sigma' > 0 (body order): dgamma/dY (6.14) of each
  Eigen::VectorXd d;  // sigma' = dsigma/dgamma (6.13) of each (N/m, > 0)
};

// 2-norms of the force contributions at a configuration (N), for convergence scaling.
struct ForceScales {
  double external = 0.0;  // gravity and body acceleration
  double tendon = 0.0;
  double pin = 0.0;
};

class FemModel {
 public:
  // Validates indices (InputError); NUM_GROUPS is the number of rest lengths of the scene.
  // CONTACT: the self-contact of body.contact_surfaces (none if disabled or no surfaces).
  FemModel(FemBody body, const Material& material, double pin_stiffness, int num_groups,
           const ContactOptions& contact = {});
  FemModel(const FemModel&) = delete;
  FemModel& operator=(const FemModel&) = delete;

  int num_nodes() const { return static_cast<int>(m_body.mesh.nodes.rows()); }
  int num_dofs() const { return 3 * num_nodes(); }
  int num_groups() const { return m_num_groups; }
  const FemBody& body() const { return m_body; }
  // The elastic term of linear tets. @pre body().quadratic_tets is empty.
  const NeoHookeanEnergy& mesh_energy() const { return *m_mesh; }
  // The elastic term, linear (NeoHookeanEnergy) or 10-node (NeoHookeanP2Energy) tets.
  const ElementEnergy& elastic_energy() const;
  const TendonEnergy& tendon_energy() const { return *m_tendons; }
  const PinEnergy& pin_energy() const { return *m_pins; }
  const GravityEnergy& gravity_energy() const { return *m_gravity; }
  // The tendon anchors, or null when no tendon has an anchor radius.
  const TendonAnchorEnergy* anchor_energy() const { return m_anchors.get(); }
  // The self-contact term, or nullptr when the body has none.
  const SelfContactEnergy* self_contact() const { return m_contact.get(); }

  // X: world from base; EFFECTIVE_GRAVITY: g - a in the world frame (m/s^2).
  void set_base(const Eigen::Isometry3d& base_pose, const Eigen::Vector3d& effective_gravity);
  // One rest length per group (m).
  void set_rest_lengths(const Eigen::VectorXd& group_rest_lengths);
  const Eigen::VectorXd& rest_lengths() const { return m_group_rest_lengths; }
  // The stress-free configuration at the current base pose (3N, m).
  Eigen::VectorXd rest_positions() const;

  // The element terms (tets, pins, gravity) go through SparseAssembler; the tendons (few,
  // long elements) and the self-contact (whose active pairs change with Y) through
  // active_set_assembly (only the contact pairs that touch are evaluated).
  double energy(const Eigen::VectorXd& y) const;
  double gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const;
  // Lower triangle of the Hessian (fixed pattern), optionally with per-element PSD projection.
  double hessian(const Eigen::VectorXd& y, bool project_psd, Eigen::SparseMatrix<double>& h,
                 Eigen::VectorXd* g = nullptr) const;
  // The same Hessian split as K + U D U^T (LowRankHessian), K on low_rank_pattern(); PROJECT_PSD
  // projects the element Hessians of K (the tendon terms are PSD as they are).
  double hessian(const Eigen::VectorXd& y, bool project_psd, LowRankHessian& h,
                 Eigen::VectorXd* g = nullptr) const;
  // Round-off scale of the last energy evaluation (J), see SparseAssembler.
  double last_energy_magnitude() const {
    return m_assembler->last_energy_magnitude() + m_tendon_magnitude + m_contact_magnitude;
  }
  // Every coupling of the elastic mesh, tendons and all candidate contact pairs.
  const Eigen::SparseMatrix<double>& hessian_pattern() const { return pattern(m_full); }
  // The same without the tendons' couplings of non-consecutive via points (the pattern of K).
  const Eigen::SparseMatrix<double>& low_rank_pattern() const { return pattern(m_low_rank); }

  // Smallest det F over all tets (<= 0 means an inverted element).
  double min_volume_ratio(const Eigen::VectorXd& y) const;
  // det F of element E (the smallest over its quadrature points for 10-node tets).
  double element_volume_ratio(int e, const Eigen::VectorXd& y) const;
  // Tension sigma (6.13) of each tendon (N), in body order.
  Eigen::VectorXd tendon_tensions(const Eigen::VectorXd& y) const;
  // d2E / dY dl (3N by #groups): column g is -sum_{tendons in g} dsigma/dgamma dgamma/dY.
  Eigen::MatrixXd rest_length_mixed_derivative(const Eigen::VectorXd& y) const;
  ForceScales force_scales(const Eigen::VectorXd& y) const;
  // mu V^(2/3) (N): the force unit used when nothing loads the body.
  double reference_force() const { return m_reference_force; }

 private:
  // The assembler's pattern extended by the couplings of the tendons and contact pairs;
  // empty BASE_TO_UNION: nothing to add, the assembler's pattern itself.
  struct ExtendedPattern {
    Eigen::SparseMatrix<double> pattern;
    std::vector<int> base_to_union;
  };
  const Eigen::SparseMatrix<double>& pattern(const ExtendedPattern& p) const {
    build_patterns();
    return p.base_to_union.empty() ? m_assembler->pattern() : p.pattern;
  }
  // m_full and m_low_rank, at the first Hessian or pattern (SparseAssembler's maps likewise).
  void build_patterns() const;
  // Energy, gradient (if non-null) and Hessian on PATTERN; with SPLIT the tendons' rank-one
  // terms go to SPLIT's U and D instead of H (then H is SPLIT->k and PATTERN m_low_rank).
  double assemble_hessian(const Eigen::VectorXd& y, bool project_psd,
                          const ExtendedPattern& pattern, Eigen::SparseMatrix<double>& h,
                          LowRankHessian* split, Eigen::VectorXd* g) const;
  Eigen::VectorXd local(const ElementEnergy& term, int e, const Eigen::VectorXd& y) const;
  bool has_contact() const { return m_contact && m_contact->num_elements() > 0; }
  // Energy of the tendons at Y, adding their derivatives where non-null (H on the full pattern).
  double tendon_terms(const Eigen::VectorXd& y, Eigen::VectorXd* g,
                      Eigen::SparseMatrix<double>* h) const;
  // The same with the Hessian split: the segment blocks (6.16)-(6.17) into K, the rank-one
  // terms (6.15) into U and D.
  double split_tendon_terms(const Eigen::VectorXd& y, Eigen::VectorXd* g,
                            LowRankHessian& split) const;
  // Energy of the active contact pairs at Y, adding their derivatives where non-null.
  double contact_terms(const Eigen::VectorXd& y, Eigen::VectorXd* g, Eigen::SparseMatrix<double>* h,
                       bool project_psd) const;

  FemBody m_body;
  int m_num_groups;
  std::unique_ptr<NeoHookeanEnergy> m_mesh;       // element order 1
  std::unique_ptr<NeoHookeanP2Energy> m_mesh_p2;  // element order 2
  std::unique_ptr<TendonEnergy> m_tendons;
  std::unique_ptr<PinEnergy> m_pins;
  std::unique_ptr<GravityEnergy> m_gravity;
  std::unique_ptr<TendonAnchorEnergy> m_anchors;  // tendons with an anchor radius; else null
  std::unique_ptr<SelfContactEnergy> m_contact;
  std::unique_ptr<SparseAssembler> m_assembler;  // tets, pins, gravity, anchors
  mutable bool m_patterns_ready = false;
  mutable ExtendedPattern m_full;      // + every tendon's via points with each other, contact pairs
  mutable ExtendedPattern m_low_rank;  // + consecutive via points only, contact pairs
  std::vector<int> m_all_tendons;      // 0, 1, ..., #tendons - 1
  mutable Eigen::SparseMatrix<double> m_base_hessian;
  mutable std::vector<int> m_active;
  mutable double m_contact_magnitude = 0.0, m_tendon_magnitude = 0.0;
  Eigen::Isometry3d m_base_pose = Eigen::Isometry3d::Identity();
  Eigen::VectorXd m_group_rest_lengths;
  double m_reference_force = 0.0;
};

}  // namespace softdrone
