#include "softdrone/dynamics/time_stepper.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {
constexpr int kMaxHalvings = 4;
}

TimeStepper::TimeStepper(const NewtonProblem& inner, Eigen::SparseMatrix<double> mass_lower,
                         const TimeIntegrationOptions& options, const NewtonOptions& newton,
                         LinearSolverFactory make_solver)
    : m_potential(inner, std::move(mass_lower), options),
      m_loop(std::make_unique<NewtonLoop>(m_potential, newton, std::move(make_solver))) {}

void TimeStepper::reset(const MotionState& state, double t) {
  if (state.y.size() != m_potential.num_dofs() || state.v.size() != m_potential.num_dofs())
    throw InputError("time stepper: the state has " + std::to_string(state.y.size()) +
                     " positions and " + std::to_string(state.v.size()) +
                     " velocities for a model of " + std::to_string(m_potential.num_dofs()) +
                     " unknowns");
  m_state = state;
  m_previous = MotionState{};
  m_previous_h = 0.0;
  m_time = t;
}

bool TimeStepper::try_step(double h, const Eigen::VectorXd& external,
                           const Eigen::VectorXd& frame_velocity, const Eigen::VectorXd& from,
                           StepReport& report) {
  const bool history = m_previous_h > 0.0 && std::abs(m_previous_h - h) <= 1e-12 * h;
  m_potential.begin_step(h, m_state, history ? &m_previous : nullptr, external, frame_velocity);
  // Start at the prediction, or as far towards it as the collision filter lets the straight
  // path from FROM (y_n by default) go (a start beyond an obstacle would skip it: tunnelling).
  const Eigen::VectorXd& base = from.size() == m_state.y.size() ? from : m_state.y;
  const Eigen::VectorXd toward = m_potential.predicted() - base;
  const double reach = std::clamp(m_potential.max_step_fraction(base, toward), 0.0, 1.0);
  Eigen::VectorXd start = base + reach * toward;
  if (!m_potential.admissible(start)) start = base;
  report.solve = m_loop->solve(start);
  report.iterations += report.solve.iterations;
  if (!report.solve.converged()) return false;
  const Eigen::VectorXd y = m_loop->positions();
  m_previous = m_state;
  m_state.v = m_potential.velocity(y);
  m_state.y = y;
  m_previous_h = h;
  m_time += h;
  return true;
}

StepReport TimeStepper::step(double h, const Eigen::VectorXd& external,
                             const Eigen::VectorXd& frame_velocity, const Eigen::VectorXd& start) {
  if (m_state.y.size() == 0) throw ComputationError("time stepper: step() before reset()");
  if (start.size() != 0 && start.size() != m_state.y.size())
    throw ComputationError("time stepper: a start of " + std::to_string(start.size()) +
                           " coordinates for a state of " + std::to_string(m_state.y.size()));
  StepReport report;
  if (try_step(h, external, frame_velocity, start, report)) return report;
  // Halve until the substeps converge; the remaining interval is then covered at that step. A
  // substep from the step's own y_n starts from START too.
  const double begin = m_time, end = m_time + h;
  for (int halvings = 1; halvings <= kMaxHalvings; ++halvings) {
    const int pieces = 1 << halvings;
    const double sub = h / pieces;
    report.substeps = pieces;
    bool ok = true;
    while (ok && m_time < end - 0.5 * sub)
      ok = try_step(sub, external, frame_velocity, m_time == begin ? start : Eigen::VectorXd(),
                    report);
    if (ok) {
      m_time = end;  // no drift from summing the substeps
      return report;
    }
  }
  return report;
}

}  // namespace softdrone
