#pragma once
// The compressible neo-Hookean law at one material point (thesis (6.5), (6.6), (6.9)), shared
// by element kernels that integrate it over several points (neo_hookean_p2_energy.hpp):
//   psi(F) = mu/2 (tr(F^T F) - 3) - mu ln J + lambda/2 ln^2 J,   J = det F.
// mu, lambda in Pa (Material::mu(), Material::lambda()).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace softdrone {

struct NeoHookeanPoint {
  double psi = 0.0;                     // J/m^3; +inf if det F <= 0 (nothing else set)
  Eigen::Matrix3d stress;               // first Piola P (6.6), Pa
  Eigen::Matrix<double, 9, 9> tangent;  // dvec(P)/dvec(F) (6.9), column-major vec, Pa
};

// Evaluates psi and, on request, P and dP/dF at F. PROJECT_PSD clamps the negative eigenvalues
// of dP/dF to zero (then V G^T C G is PSD for any G).
inline NeoHookeanPoint neo_hookean_point(const Eigen::Matrix3d& F, double mu, double lambda,
                                         bool want_stress, bool want_tangent,
                                         bool project_psd = false) {
  NeoHookeanPoint out;
  const double j = F.determinant();
  if (!(j > 0.0)) {
    out.psi = std::numeric_limits<double>::infinity();
    return out;
  }
  const double log_j = std::log(j);
  out.psi =
      0.5 * mu * (F.squaredNorm() - 3.0) - mu * log_j + 0.5 * lambda * log_j * log_j;  // (6.5)
  if (!want_stress && !want_tangent) return out;
  const Eigen::Matrix3d a = F.inverse().transpose();                // F^-T
  if (want_stress) out.stress = mu * (F - a) + lambda * log_j * a;  // (6.6)
  if (want_tangent) {
    // dP_ij/dF_kl = mu d_ik d_jl + (mu - lambda ln J) A_il A_kj + lambda A_ij A_kl   (6.9)
    const double s = mu - lambda * log_j;
    for (int l = 0; l < 3; ++l)
      for (int k = 0; k < 3; ++k)
        for (int jj = 0; jj < 3; ++jj)
          for (int i = 0; i < 3; ++i)
            out.tangent(i + 3 * jj, k + 3 * l) = (i == k && jj == l ? mu : 0.0) +
                                                 s * a(i, l) * a(k, jj) +
                                                 lambda * a(i, jj) * a(k, l);
    if (project_psd) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(out.tangent);
      if (eig.eigenvalues().minCoeff() < 0.0)
        out.tangent = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
                      eig.eigenvectors().transpose();
    }
  }
  return out;
}

}  // namespace softdrone
