#include "softdrone/fem/fem_newton_problem.hpp"

#include <algorithm>
#include <cmath>

namespace softdrone {

FemNewtonProblem::FemNewtonProblem(const FemModel& model)
    : m_model(model),
      // Each elastic element energy cancels ~mu V_e (tr F^T F - 3 against 2 ln J) down to its
      // small strain energy, so the total carries an absolute round-off of ~eps mu V however
      // small the strains are; below that, energy comparisons are noise (generously 1e-15 mu V).
      m_energy_noise(1e-15 * model.reference_force() *
                     std::cbrt(std::abs(mesh_volume(model.body().mesh)))) {}

void FemNewtonProblem::hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
                               LowRankHessian& h) const {
  if (low_rank) {
    m_model.hessian(y, project_psd, h);
    return;
  }
  m_model.hessian(y, project_psd, h.k);
  h.u.resize(h.k.rows(), 0);
  h.d.resize(0);
}

double FemNewtonProblem::load_scale(const Eigen::VectorXd& y) const {
  const ForceScales f = m_model.force_scales(y);
  return std::max({f.external, f.tendon, f.pin});
}

}  // namespace softdrone
