#pragma once
// What the Newton loop minimises: an energy E(y) of n unknowns with its gradient and its Hessian
// split as H = K + U D U^T (LowRankHessian; D > 0, U with few columns, none if the problem has
// no low-rank terms). FemNewtonProblem is the full FEM's (thesis (2.10)); a reduced-order model
// provides another.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "softdrone/fem/fem_model.hpp"

namespace softdrone {

class NewtonProblem {
 public:
  virtual ~NewtonProblem() = default;
  virtual int num_dofs() const = 0;
  // E(Y); not finite where Y is inadmissible (an inverted element).
  virtual double energy(const Eigen::VectorXd& y) const = 0;
  virtual double gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const = 0;
  // Round-off scale (J) of the last energy evaluation: energy differences below ~1e-13 of it
  // are noise.
  virtual double last_energy_magnitude() const = 0;
  // Absolute round-off floor of the energy (J), whatever the state.
  virtual double energy_noise() const = 0;
  // Whether Y may start a solve (no inverted element).
  virtual bool admissible(const Eigen::VectorXd& y) const = 0;
  // The Hessian at Y: with LOW_RANK its low-rank terms in U and D and the rest in K on
  // hessian_pattern(true), otherwise all of it in K on hessian_pattern(false) (U with no
  // columns). PROJECT_PSD: K's element terms projected onto positive semidefinite matrices.
  virtual void hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
                       LowRankHessian& h) const = 0;
  virtual const Eigen::SparseMatrix<double>& hessian_pattern(bool low_rank) const = 0;
  virtual bool has_low_rank_terms() const = 0;
  // The force scale (N) of the convergence test at Y: the largest load, or 0 if none acts.
  virtual double load_scale(const Eigen::VectorXd& y) const = 0;
  // The force unit (N) used when no load acts.
  virtual double reference_force() const = 0;
  // Called by the Newton loop before each solve from INITIAL: a problem whose couplings depend on
  // the configuration (contact between bodies) may widen its Hessian pattern here and bump
  // pattern_version(), after which the loop analyses the new pattern.
  virtual void prepare(const Eigen::VectorXd& /*initial*/) const {}
  // The largest fraction in (0, 1] of STEP from Y that the line search may try: a problem with
  // barrier contact returns where continuous collision detection finds the straight path from Y
  // first touching (scaled back a little), so that no trial state jumps through an obstacle
  // whose barrier it never saw. 1: no limit.
  virtual double max_step_fraction(const Eigen::VectorXd& /*y*/,
                                   const Eigen::VectorXd& /*step*/) const {
    return 1.0;
  }
  virtual int pattern_version() const { return 0; }
};

}  // namespace softdrone
