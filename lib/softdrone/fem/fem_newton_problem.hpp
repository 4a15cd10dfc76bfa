#pragma once
// The full FEM model of one body as a NewtonProblem: the energy (6.2) of FemModel, its Hessian
// with the taut tendons' rank-one terms (6.15) as the low-rank part, and the largest of the
// external, tendon and pin forces as the load scale.
#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/newton_problem.hpp"

namespace softdrone {

class FemNewtonProblem : public NewtonProblem {
 public:
  // MODEL must outlive the problem.
  explicit FemNewtonProblem(const FemModel& model);
  const FemModel& model() const { return m_model; }

  int num_dofs() const override { return m_model.num_dofs(); }
  double energy(const Eigen::VectorXd& y) const override { return m_model.energy(y); }
  double gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const override {
    return m_model.gradient(y, g);
  }
  double last_energy_magnitude() const override { return m_model.last_energy_magnitude(); }
  double energy_noise() const override { return m_energy_noise; }
  bool admissible(const Eigen::VectorXd& y) const override {
    return m_model.min_volume_ratio(y) > 0.0;
  }
  void hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
               LowRankHessian& h) const override;
  const Eigen::SparseMatrix<double>& hessian_pattern(bool low_rank) const override {
    return low_rank ? m_model.low_rank_pattern() : m_model.hessian_pattern();
  }
  bool has_low_rank_terms() const override { return !m_model.body().tendons.empty(); }
  double load_scale(const Eigen::VectorXd& y) const override;
  double reference_force() const override { return m_model.reference_force(); }

 private:
  const FemModel& m_model;
  double m_energy_noise;
};

}  // namespace softdrone
