#include "softdrone/dynamics/vibration_modes.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "softdrone/dynamics/mass_matrix.hpp"
#include "softdrone/fem/fem_newton_problem.hpp"
#include "softdrone/fem/sparse_cholesky_solver.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

constexpr int kMaxIterations = 200;

Eigen::MatrixXd symmetric(const Eigen::SparseMatrix<double>& lower) {
  return Eigen::MatrixXd(lower).selfadjointView<Eigen::Lower>();
}

// The generalised eigenpairs of the small pencil (A, B), B positive definite, ascending.
Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> small_pencil(const Eigen::MatrixXd& a,
                                                                       const Eigen::MatrixXd& b) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(a, b);
  if (eig.info() != Eigen::Success)
    throw ComputationError("vibration modes: the Rayleigh-Ritz eigenproblem failed");
  return eig;
}

VibrationModes finish(const Eigen::SparseMatrix<double>& k_lower,
                      const Eigen::SparseMatrix<double>& m_lower, const Eigen::VectorXd& lambda,
                      Eigen::MatrixXd shapes, int iterations) {
  VibrationModes modes;
  modes.iterations = iterations;
  modes.frequencies_hz.resize(lambda.size());
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    if (!(lambda[i] > 0.0))
      throw ComputationError(
          "vibration modes: a non-positive eigenvalue (the stiffness is not "
          "positive definite: is the body pinned?)");
    modes.frequencies_hz[i] = std::sqrt(lambda[i]) / (2.0 * std::numbers::pi);
  }
  const Eigen::MatrixXd kx = k_lower.selfadjointView<Eigen::Lower>() * shapes;
  const Eigen::MatrixXd mx = m_lower.selfadjointView<Eigen::Lower>() * shapes;
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    modes.residual = std::max(modes.residual, (kx.col(i) - lambda[i] * mx.col(i)).norm() /
                                                  (lambda[i] * mx.col(i).norm()));
  modes.shapes = std::move(shapes);
  return modes;
}

}  // namespace

VibrationModes lowest_vibration_modes(const Eigen::SparseMatrix<double>& k_lower,
                                      const Eigen::SparseMatrix<double>& m_lower, int count,
                                      const VibrationModeOptions& options) {
  const Eigen::Index n = k_lower.rows();
  if (k_lower.cols() != n || m_lower.rows() != n || m_lower.cols() != n)
    throw InputError("vibration modes: K and M must be square and of one size");
  if (count < 1 || count > n)
    throw InputError("vibration modes: count must be in 1.." + std::to_string(n));
  if (n <= options.dense_limit) {
    const auto eig = small_pencil(symmetric(k_lower), symmetric(m_lower));
    return finish(k_lower, m_lower, eig.eigenvalues().head(count),
                  eig.eigenvectors().leftCols(count), 0);
  }
  SparseCholeskySolver factor(std::numeric_limits<double>::infinity());
  factor.analyse(k_lower);
  if (!factor.factorise(k_lower))
    throw ComputationError(
        "vibration modes: the stiffness is not positive definite (is the "
        "body pinned, at a stable equilibrium?)");
  // Bathe's subspace size, seeded start vectors (deterministic).
  const int p = std::min<int>(static_cast<int>(n), std::max(2 * count, count + 8));
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd x(n, p);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = u(rng);
  Eigen::VectorXd lambda = Eigen::VectorXd::Constant(count, 0.0);
  for (int it = 1; it <= kMaxIterations; ++it) {
    const Eigen::MatrixXd y = factor.solve(m_lower.selfadjointView<Eigen::Lower>() * x);
    const Eigen::MatrixXd ky = y.transpose() * (k_lower.selfadjointView<Eigen::Lower>() * y);
    const Eigen::MatrixXd my = y.transpose() * (m_lower.selfadjointView<Eigen::Lower>() * y);
    const auto eig = small_pencil(0.5 * (ky + ky.transpose()), 0.5 * (my + my.transpose()));
    x = y * eig.eigenvectors();
    const Eigen::VectorXd next = eig.eigenvalues().head(count);
    const double change = ((next - lambda).array().abs() / next.array().abs()).maxCoeff();
    lambda = next;
    if (change <= options.tolerance) return finish(k_lower, m_lower, lambda, x.leftCols(count), it);
  }
  throw ComputationError("vibration modes: the subspace iteration did not converge in " +
                         std::to_string(kMaxIterations) + " iterations");
}

VibrationModes body_vibration_modes(const FemModel& model, const Eigen::VectorXd& y, double density,
                                    int count, const VibrationModeOptions& options) {
  const FemNewtonProblem problem(model);
  LowRankHessian h;
  problem.hessian(y, false, false, h);
  return lowest_vibration_modes(h.k, consistent_mass_matrix(model.body(), density), count, options);
}

}  // namespace softdrone
