#pragma once
// Several bodies solved as one NewtonProblem when they touch: the sum of their energies (6.2)
// plus the contact between them (BodyContactEnergy), over the assembled positions (body 0's
// nodes, then body 1's, ...). The Hessian is the bodies' Hessians on the block diagonal (their
// low-rank tendon terms side by side in U) plus the contact pairs' couplings; the contact
// candidates are gathered near the start of every solve (prepare), which widens the pattern only
// when new pairs appear. A state where a node of one body is inside another is inadmissible.
// It is also a LoadedProblem, so the equilibrium continuation can move its loads.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "softdrone/fem/body_contact_energy.hpp"
#include "softdrone/fem/equilibrium_continuation.hpp"
#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/fem_newton_problem.hpp"
#include "softdrone/fem/newton_problem.hpp"

namespace softdrone {

// The contact between the meshes of MODELS, numbered as their positions assembled in that order.
std::unique_ptr<BodyContactEnergy> contact_between(const std::vector<const FemModel*>& models,
                                                   double youngs_modulus,
                                                   const ContactOptions& options);

class CoupledBodiesProblem final : public NewtonProblem, public LoadedProblem {
 public:
  // MODELS must outlive the problem; CONTACT the scales of the penalty between them.
  CoupledBodiesProblem(std::vector<FemModel*> models, double youngs_modulus,
                       const ContactOptions& contact);

  int num_bodies() const { return static_cast<int>(m_models.size()); }
  // First assembled dof of each body, then num_dofs().
  const std::vector<int>& dof_offsets() const { return m_dof_offsets; }
  const BodyContactEnergy& contact() const { return *m_contact; }
  // Body B's part of the assembled Y (3 model(b).num_nodes()).
  Eigen::VectorXd body_part(const Eigen::VectorXd& y, int b) const {
    return y.segment(m_dof_offsets[static_cast<std::size_t>(b)],
                     m_models[static_cast<std::size_t>(b)]->num_dofs());
  }

  // NewtonProblem
  int num_dofs() const override { return m_dof_offsets.back(); }
  double energy(const Eigen::VectorXd& y) const override;
  double gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const override;
  double last_energy_magnitude() const override;
  double energy_noise() const override;
  bool admissible(const Eigen::VectorXd& y) const override;
  void hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
               LowRankHessian& h) const override;
  const Eigen::SparseMatrix<double>& hessian_pattern(bool low_rank) const override {
    return (low_rank ? m_low_rank : m_full).pattern;
  }
  bool has_low_rank_terms() const override;
  double load_scale(const Eigen::VectorXd& y) const override;
  double reference_force() const override;
  // Adds the contact candidates within the candidate radius of INITIAL.
  void prepare(const Eigen::VectorXd& initial) const override;
  int pattern_version() const override { return m_version; }

  // LoadedProblem: the same loads on every body.
  int num_groups() const override { return m_models.front()->num_groups(); }
  Eigen::VectorXd slack_lengths() const override;
  Eigen::VectorXd base_rest_positions() const override;
  void set_loads(const Eigen::Isometry3d& base_pose, const Eigen::Vector3d& effective_gravity,
                 const Eigen::VectorXd& rest_lengths) override;

 private:
  // The block-diagonal pattern of the bodies' patterns (LOW_RANK: K's) with the couplings of
  // the contact candidates, and where each body's k-th nonzero goes in it.
  struct Assembled {
    Eigen::SparseMatrix<double> pattern;
    std::vector<std::vector<int>> body_to_union;
  };
  void build_pattern(bool low_rank, Assembled& out) const;

  std::vector<FemModel*> m_models;
  std::vector<std::unique_ptr<FemNewtonProblem>> m_problems;
  std::vector<int> m_dof_offsets;
  // The candidates (hence the pattern) change in prepare(), a const call of the Newton loop.
  mutable std::unique_ptr<BodyContactEnergy> m_contact;
  mutable Assembled m_full, m_low_rank;
  mutable int m_version = 0;
  mutable std::vector<int> m_active;
  mutable double m_contact_magnitude = 0.0;
  mutable std::vector<LowRankHessian> m_body_h;
};

}  // namespace softdrone
