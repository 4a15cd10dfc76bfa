#pragma once
// Independent problems side by side as one NewtonProblem (the reduced fingers of a gripper,
// each its own dense model, before the world's contacts couple them): unknowns concatenated,
// energy summed, the Hessian block diagonal (each part's low-rank columns in its own rows),
// admissible when every part is, the load scale the largest part's, the step fraction the
// smallest.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "softdrone/fem/newton_problem.hpp"

namespace softdrone {

class StackedProblem final : public NewtonProblem {
 public:
  // PARTS must outlive this (at least one).
  explicit StackedProblem(std::vector<const NewtonProblem*> parts);
  int num_parts() const { return static_cast<int>(m_parts.size()); }
  // First unknown of each part, then num_dofs().
  const std::vector<int>& offsets() const { return m_offsets; }

  int num_dofs() const override { return m_offsets.back(); }
  double energy(const Eigen::VectorXd& y) const override;
  double gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const override;
  double last_energy_magnitude() const override;
  double energy_noise() const override;
  bool admissible(const Eigen::VectorXd& y) const override;
  void hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
               LowRankHessian& h) const override;
  const Eigen::SparseMatrix<double>& hessian_pattern(bool low_rank) const override;
  bool has_low_rank_terms() const override;
  double load_scale(const Eigen::VectorXd& y) const override;
  double reference_force() const override;
  void prepare(const Eigen::VectorXd& initial) const override;
  int pattern_version() const override;
  double max_step_fraction(const Eigen::VectorXd& y, const Eigen::VectorXd& step) const override;

 private:
  Eigen::VectorXd part(const Eigen::VectorXd& y, std::size_t k) const {
    return y.segment(m_offsets[k], m_offsets[k + 1] - m_offsets[k]);
  }
  struct Pattern {
    int version = -1;
    Eigen::SparseMatrix<double> matrix;
  };
  std::vector<const NewtonProblem*> m_parts;
  std::vector<int> m_offsets;
  mutable Pattern m_patterns[2];
};

}  // namespace softdrone
