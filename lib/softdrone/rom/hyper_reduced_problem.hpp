#pragma once
// The hyper-reduced FEM of one body as a NewtonProblem of r reduced coordinates q, positions
// y(q) = x + Phi q (x the body's rest positions at the model's base pose, Phi the POD basis):
//   E(q) = sum_{e in S} w_e E_e(y_e(q))              elastic term on the ECSW sample (ecsw.hpp)
//        + E_tendons(y(q)) + E_pins(y(q))            exact, on their own nodes (thesis (6.12),
//        (6.18))
//        + E_contact(y(q))                           exact self-contact of the cutouts
//        - g^T M_Phi q                               gravity (6.19), linear: M_Phi = sum_i m_i
//        Phi_i
// with gradient sum w_e Phi_e^T grad E_e and Hessian sum w_e Phi_e^T H_e Phi_e (dense r by r).
// Only the rows of Phi of the nodes those terms touch are ever used, so an evaluation costs the
// sampled elements, the tendons, pins and cutout faces, not the mesh. The loads (effective
// gravity, rest lengths) are read from the model at every evaluation; its base pose must stay
// the one the reference was taken at (the ROM works in the finger frame, rom_model.hpp).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/newton_problem.hpp"
#include "softdrone/rom/ecsw.hpp"
#include "softdrone/rom/reduced_linear_tets.hpp"

namespace softdrone {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class HyperReducedProblem final : public NewtonProblem {
 public:
  // MODEL must outlive the problem; BASIS: Phi (3N by r, r >= 1) of displacements from
  // model.rest_positions(); SAMPLE: elements and weights of model.elastic_energy(). InputError
  // for mismatched sizes or element indices.
  HyperReducedProblem(const FemModel& model, const Eigen::MatrixXd& basis, ElementSample sample);
  ~HyperReducedProblem() override;

  int num_dofs() const override { return static_cast<int>(m_basis.cols()); }
  const FemModel& model() const { return m_model; }
  // y(q) = x + Phi q over every node (3N).
  Eigen::VectorXd reconstruct(const Eigen::VectorXd& q) const;
  // The least-squares coordinates Phi^T (y - x) of Y (Phi orthonormal).
  Eigen::VectorXd project(const Eigen::VectorXd& y) const;
  const RowMatrixXd& basis() const { return m_basis; }
  // Phi^T d2E/dY dl (r by the model's groups) at Q: the tendons' mixed derivative (6.20),
  // reduced on their via nodes.
  Eigen::MatrixXd rest_length_mixed_derivative(const Eigen::VectorXd& q) const;
  // Nodes whose positions the hyper-reduced terms read (ascending).
  const std::vector<int>& evaluated_nodes() const { return m_nodes; }

  double energy(const Eigen::VectorXd& q) const override;
  double gradient(const Eigen::VectorXd& q, Eigen::VectorXd& g) const override;
  void hessian(const Eigen::VectorXd& q, bool project_psd, bool low_rank,
               LowRankHessian& h) const override;
  double last_energy_magnitude() const override { return m_magnitude; }
  double energy_noise() const override { return m_energy_noise; }
  bool admissible(const Eigen::VectorXd& q) const override;
  const Eigen::SparseMatrix<double>& hessian_pattern(bool /*low_rank*/) const override {
    return m_pattern;
  }
  bool has_low_rank_terms() const override { return false; }
  double load_scale(const Eigen::VectorXd& q) const override;
  double reference_force() const override { return m_model.reference_force(); }

 private:
  // Energy at Q, adding the reduced gradient (r) and Hessian (r by r) where non-null.
  double evaluate(const Eigen::VectorXd& q, Eigen::VectorXd* g, Eigen::MatrixXd* h,
                  bool project_psd) const;
  // The pins' energy (6.18) at Q, quadratic: adds k (P q + c) to G and k P to H where non-null.
  double pin_terms(const Eigen::VectorXd& q, Eigen::VectorXd* g, Eigen::MatrixXd* h) const;
  // The tendon anchors, exact: k/2 |b + M q|^2 (linear in the positions).
  double anchor_terms(const Eigen::VectorXd& q, Eigen::VectorXd* g, Eigen::MatrixXd* h) const;
  // m_y at NODES from Q.
  void update_positions(const std::vector<int>& nodes, const Eigen::VectorXd& q) const;

  const FemModel& m_model;
  Eigen::VectorXd m_rest;  // x (3N)
  RowMatrixXd m_basis;     // Phi (3N by r), rows gathered per element
  ElementSample m_sample;
  // Linear neo-Hookean tets: the sample's exact reduced terms without node positions
  // (reduced_linear_tets.hpp); its element-by-element evaluation then only serves the
  // PSD-projected Hessian, on m_elastic_nodes. Otherwise null, and m_nodes holds those nodes.
  std::unique_ptr<ReducedLinearTets> m_linear_tets;
  std::vector<int> m_nodes, m_elastic_nodes;
  Eigen::MatrixXd m_gravity_map;  // M_Phi (3 by r)
  Eigen::MatrixXd m_pin_gram;     // P = sum_p Phi_p^T Phi_p (r by r)
  // Per anchor a, r_a = y_att - sum_i w_i y_i = b_a + M_a q: B stacked (3A), M stacked (3A by r).
  Eigen::VectorXd m_anchor_rest;
  Eigen::MatrixXd m_anchor_map;
  Eigen::MatrixXd m_anchor_gram;  // M^T M (r by r), the constant Hessian over k
  std::vector<int> m_all_tendons;
  std::vector<Eigen::MatrixXd> m_tendon_differences;  // per tendon, its segments' basis rows
  double m_energy_noise = 0.0;
  Eigen::SparseMatrix<double> m_pattern;
  mutable Eigen::VectorXd m_y;  // 3N, current at m_nodes only
  mutable std::vector<int> m_active;
  // Self-contact: the pairs near at m_candidates_at (SelfContactEnergy::near_pairs with the
  // margin plus twice m_contact_slack); valid while no contact node has moved more than the slack
  // from where it was then (m_candidate_positions), which rho |q - m_candidates_at| <= slack
  // guarantees without looking (rho the largest norm of a contact node's rows of Phi).
  void update_contact_candidates(const Eigen::VectorXd& q) const;
  bool contact_nodes_within_slack() const;
  double m_contact_rho = 0.0, m_contact_slack = 0.0;
  std::vector<int> m_contact_nodes;
  mutable std::vector<int> m_candidates;
  mutable Eigen::VectorXd m_candidates_at, m_candidate_positions;
  mutable double m_magnitude = 0.0;
  // The line search's energy() also computes the gradient there, for the gradient() the loop
  // asks for at the accepted point next (same Q, same loads: see m_cached_loads).
  struct Cached {
    Eigen::VectorXd q, g;
    double energy = 0.0, magnitude = 0.0;
    Eigen::VectorXd loads;  // the model's rest lengths and effective gravity at the time
  };
  mutable Cached m_cached;
  Eigen::VectorXd current_loads() const;
  // Whether m_cached was evaluated at Q; cached_at: and under the current loads (so holds Q's
  // energy and gradient now).
  bool cached_point(const Eigen::VectorXd& q) const;
  bool cached_at(const Eigen::VectorXd& q) const;
};

}  // namespace softdrone
