#pragma once
// The Galerkin-reduced FEM of one body as a NewtonProblem: positions restricted to
// y(q) = x + Phi q (x a reference configuration, Phi a POD basis, q the r reduced coordinates),
// energy E(y(q)) of the full FemModel (thesis (6.2)), gradient Phi^T grad E and Hessian
// Phi^T H Phi (r by r, dense: DenseCholeskySolver). Every term is evaluated on the full mesh
// here (no hyper-reduction yet), so it saves the sparse factorisations, not the assembly.
// The certificate of an answer is the full model's own residual at the reconstructed state
// and its smallest det F over all elements.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/fem_newton_problem.hpp"
#include "softdrone/fem/newton_problem.hpp"

namespace softdrone {

// What the full model says of a reduced answer.
struct RomCertificate {
  double residual = 0.0;          // |grad E(y)| / load scale of the full model at y
  double min_volume_ratio = 0.0;  // smallest det F over every element of the full mesh
  bool admissible() const { return min_volume_ratio > 0.0; }
};
RomCertificate certify(const FemModel& model, const Eigen::VectorXd& y);
// The worst of CERTIFICATES (one per finger): the largest residual, the smallest det F.
RomCertificate worst_certificate(const std::vector<RomCertificate>& certificates);

class ReducedProblem final : public NewtonProblem {
 public:
  // MODEL must outlive the problem; REFERENCE: x (3N, world frame, e.g. the rest positions at
  // the base pose); BASIS: Phi (3N by r, r >= 1).
  ReducedProblem(const FemModel& model, Eigen::VectorXd reference, Eigen::MatrixXd basis);

  int num_dofs() const override { return static_cast<int>(m_basis.cols()); }
  // y(q) = x + Phi q (3N).
  Eigen::VectorXd reconstruct(const Eigen::VectorXd& q) const { return m_reference + m_basis * q; }
  // The least-squares coordinates of Y: Phi^T (y - x) (Phi orthonormal).
  Eigen::VectorXd project(const Eigen::VectorXd& y) const {
    return m_basis.transpose() * (y - m_reference);
  }

  double energy(const Eigen::VectorXd& q) const override { return m_full.energy(reconstruct(q)); }
  double gradient(const Eigen::VectorXd& q, Eigen::VectorXd& g) const override;
  double last_energy_magnitude() const override { return m_full.last_energy_magnitude(); }
  double energy_noise() const override { return m_full.energy_noise(); }
  bool admissible(const Eigen::VectorXd& q) const override {
    return m_full.admissible(reconstruct(q));
  }
  // Phi^T H Phi in K (dense lower triangle on a full r by r pattern), no low-rank part.
  void hessian(const Eigen::VectorXd& q, bool project_psd, bool low_rank,
               LowRankHessian& h) const override;
  const Eigen::SparseMatrix<double>& hessian_pattern(bool /*low_rank*/) const override {
    return m_pattern;
  }
  bool has_low_rank_terms() const override { return false; }
  double load_scale(const Eigen::VectorXd& q) const override {
    return m_full.load_scale(reconstruct(q));
  }
  double reference_force() const override { return m_full.reference_force(); }

 private:
  FemNewtonProblem m_full;  // the full model (m_full.model())
  Eigen::VectorXd m_reference;
  Eigen::MatrixXd m_basis;
  Eigen::SparseMatrix<double> m_pattern;  // every entry of the lower triangle
  mutable Eigen::SparseMatrix<double> m_full_hessian;
};

}  // namespace softdrone
