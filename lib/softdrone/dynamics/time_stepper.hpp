#pragma once
// A body advanced in time: one incremental potential (incremental_potential.hpp) minimised by
// the Newton loop per step, from the predicted positions y_hat, or as far towards them from y_n
// as the problem's collision filter allows (NewtonProblem::max_step_fraction), or y_n. A step that
// does not converge is retried as two half steps (backward Euler, down to 1/16 of the step); the
// state only advances by converged (sub)steps, so after a failed step time() tells how far it got.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

#include "softdrone/dynamics/incremental_potential.hpp"
#include "softdrone/fem/newton_loop.hpp"

namespace softdrone {

struct StepReport {
  SolveSummary solve;  // of the last (sub)step; converged() iff the whole step was taken
  int substeps = 1;    // steps the interval was divided into
  int iterations = 0;  // Newton iterations over all substeps
};

class TimeStepper {
 public:
  // INNER must outlive the stepper; MASS_LOWER, OPTIONS: as IncrementalPotential's;
  // MAKE_SOLVER: the Newton loop's (the dense Cholesky for a reduced model).
  TimeStepper(const NewtonProblem& inner, Eigen::SparseMatrix<double> mass_lower,
              const TimeIntegrationOptions& options, const NewtonOptions& newton = {},
              LinearSolverFactory make_solver = {});

  // Starts from STATE at time T (forgets the history BDF2 uses).
  void reset(const MotionState& state, double t = 0.0);
  // Advances by H under the external force EXTERNAL (empty: none) held over the step, the
  // damping acting on the velocity relative to FRAME_VELOCITY (empty: zero). START (empty: y_n):
  // an admissible point the solves from y_n start from instead (the step's, and a retried first
  // substep's; the state and the potential stay y_n's).
  StepReport step(double h, const Eigen::VectorXd& external = Eigen::VectorXd(),
                  const Eigen::VectorXd& frame_velocity = Eigen::VectorXd(),
                  const Eigen::VectorXd& start = Eigen::VectorXd());
  void set_damping_mass(Eigen::SparseMatrix<double> lower) {
    m_potential.set_damping_mass(std::move(lower));
  }
  const MotionState& state() const { return m_state; }
  double time() const { return m_time; }
  double kinetic_energy() const { return m_potential.kinetic_energy(m_state.v); }
  const IncrementalPotential& potential() const { return m_potential; }
  NewtonLoop& loop() { return *m_loop; }

 private:
  // One step of H with the scheme's history if it was taken at the same H; false if it failed.
  bool try_step(double h, const Eigen::VectorXd& external, const Eigen::VectorXd& frame_velocity,
                const Eigen::VectorXd& from, StepReport& report);

  IncrementalPotential m_potential;
  std::unique_ptr<NewtonLoop> m_loop;
  MotionState m_state, m_previous;
  double m_previous_h = 0.0;  // the step that led to m_state (0: none, no BDF2 history)
  double m_time = 0.0;
};

}  // namespace softdrone
