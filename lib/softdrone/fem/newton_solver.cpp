#include "softdrone/fem/newton_solver.hpp"

#include <string>
#include <utility>

#include "softdrone/fem/sparse_cholesky_solver.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {

NewtonSolver::NewtonSolver(const FemModel& model, const NewtonOptions& options,
                           LinearSolverFactory make_solver)
    : m_problem(model), m_loop(m_problem, options, std::move(make_solver)) {
  m_loop.set_positions(model.rest_positions());
}

bool NewtonSolver::splits_factor() const {
  const auto* sparse = dynamic_cast<const SparseCholeskySolver*>(&linear_solver());
  return sparse && sparse->splits();
}

Eigen::MatrixXd NewtonSolver::actuator_jacobian() {
  const Eigen::MatrixXd b = m_problem.model().rest_length_mixed_derivative(positions());
  return -solve_at_solution(b);  // (6.20)
}

Eigen::VectorXd NewtonSolver::adjoint_gradient(const Eigen::VectorXd& dc_dy) {
  if (dc_dy.size() != m_problem.model().num_dofs())
    throw InputError("dC/dY: expected " + std::to_string(m_problem.model().num_dofs()) +
                     " entries, got " + std::to_string(dc_dy.size()));
  const Eigen::VectorXd adjoint = solve_at_solution(dc_dy);
  return -m_problem.model().rest_length_mixed_derivative(positions()).transpose() * adjoint;
}

}  // namespace softdrone
