#pragma once
// A NewtonProblem as the derivative checker's function: its energy, gradient and whole
// (symmetric) Hessian, optionally PSD-projected.
#include <Eigen/Core>

#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/newton_problem.hpp"

namespace softdrone::test {

// PROBLEM must outlive the result.
inline ScalarFunction as_scalar_function(const NewtonProblem& problem, bool project_psd = false) {
  return [&problem, project_psd](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    if (h) {
      LowRankHessian lr;
      problem.hessian(x, project_psd, false, lr);
      *h = Eigen::MatrixXd(lr.k).selfadjointView<Eigen::Lower>();
    }
    if (g) return problem.gradient(x, *g);
    return problem.energy(x);
  };
}

}  // namespace softdrone::test
