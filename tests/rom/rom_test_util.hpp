#pragma once
// Shared by the reduced-model tests: a NewtonProblem as the derivative checker's function.
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/newton_problem.hpp"

namespace softdrone::test {

// E, its gradient and the whole (symmetric) Hessian of PROBLEM, which must outlive the result.
inline ScalarFunction as_scalar_function(const NewtonProblem& problem) {
  return [&problem](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    if (h) {
      LowRankHessian lr;
      problem.hessian(x, false, false, lr);
      *h = Eigen::MatrixXd(lr.k).selfadjointView<Eigen::Lower>();
    }
    if (g) return problem.gradient(x, *g);
    return problem.energy(x);
  };
}

}  // namespace softdrone::test
