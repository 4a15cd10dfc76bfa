#pragma once
// The lowest vibration modes of a body about an equilibrium: the generalised eigenproblem
// K phi = omega^2 M phi (K the Hessian of the potential energy there, M the mass matrix), by
// subspace iteration with a Cholesky factor of K (Bathe 1971) and a Rayleigh-Ritz step per
// iteration; small systems are solved densely. K must be positive definite (a
// pinned body at a stable equilibrium).
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "softdrone/fem/fem_model.hpp"

namespace softdrone {

struct VibrationModes {
  Eigen::VectorXd frequencies_hz;  // omega / (2 pi), ascending
  Eigen::MatrixXd shapes;          // n by count, M-orthonormal
  int iterations = 0;              // subspace iterations (0: dense)
  double residual = 0.0;           // largest |K phi - omega^2 M phi| / |omega^2 M phi|
};

struct VibrationModeOptions {
  double tolerance = 1e-10;         // relative change of the eigenvalues between iterations
  Eigen::Index dense_limit = 1200;  // systems up to this size are solved densely
};

// The COUNT lowest modes (1 <= COUNT <= n) of the lower triangles K_LOWER and M_LOWER.
// ComputationError if K is not positive definite or the iteration does not converge within 200
// iterations.
VibrationModes lowest_vibration_modes(const Eigen::SparseMatrix<double>& k_lower,
                                      const Eigen::SparseMatrix<double>& m_lower, int count,
                                      const VibrationModeOptions& options = {});

// The lowest COUNT modes of MODEL's body about its equilibrium Y (3N; loads as set on the model):
// K the full Hessian there (elastic, pins, taut tendons, contact), M the consistent mass of
// DENSITY (kg/m^3).
VibrationModes body_vibration_modes(const FemModel& model, const Eigen::VectorXd& y, double density,
                                    int count, const VibrationModeOptions& options = {});

}  // namespace softdrone
