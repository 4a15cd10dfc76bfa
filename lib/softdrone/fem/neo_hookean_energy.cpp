#include "softdrone/fem/neo_hookean_energy.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;

// Shape-function gradients: row a is grad N_a, so that F = sum_a x_a grad N_a^T.
Eigen::Matrix<double, 4, 3> shape_gradients_of(const Eigen::Matrix3d& dm_inv) {
  Eigen::Matrix<double, 4, 3> grad;
  grad.bottomRows<3>() = dm_inv;
  grad.row(0) = -dm_inv.colwise().sum();
  return grad;
}

}  // namespace

Eigen::Matrix3d neo_hookean_stress(const Eigen::Matrix3d& F, double mu, double lambda) {
  const Eigen::Matrix3d f_inv_t = F.inverse().transpose();
  return mu * (F - f_inv_t) + lambda * std::log(F.determinant()) * f_inv_t;  // (6.6)
}

double neo_hookean_density(const Eigen::Matrix3d& F, double mu, double lambda) {
  const double j = F.determinant();
  if (!(j > 0.0)) return std::numeric_limits<double>::infinity();
  const double log_j = std::log(j);
  return 0.5 * mu * (F.squaredNorm() - 3.0) - mu * log_j + 0.5 * lambda * log_j * log_j;  // (6.5)
}

NeoHookeanEnergy::NeoHookeanEnergy(const TetMesh& mesh, const Material& material)
    : m_mu(material.mu()), m_lambda(material.lambda()) {
  const auto count = static_cast<std::size_t>(mesh.tets.rows());
  m_tets.resize(4 * count);
  m_dm_inv.resize(count);
  m_rest_volume.resize(count);
  for (int t = 0; t < static_cast<int>(count); ++t) {
    Eigen::Matrix3d dm;
    for (int a = 0; a < 4; ++a) {
      const int node = mesh.tets(t, a);
      if (node < 0 || node >= mesh.nodes.rows())
        throw InputError("tet " + std::to_string(t) + " has node index " + std::to_string(node) +
                         " outside [0, " + std::to_string(mesh.nodes.rows()) + ")");
      m_tets[static_cast<std::size_t>(4 * t + a)] = node;
    }
    for (int c = 0; c < 3; ++c)
      dm.col(c) =
          (mesh.nodes.row(mesh.tets(t, c + 1)) - mesh.nodes.row(mesh.tets(t, 0))).transpose();
    const double det = dm.determinant();
    if (!(det > 0.0))
      throw InputError("tet " + std::to_string(t) +
                       " is degenerate or not positively oriented (6 V = " + std::to_string(det) +
                       ")");
    m_dm_inv[static_cast<std::size_t>(t)] = dm.inverse();
    m_rest_volume[static_cast<std::size_t>(t)] = det / 6.0;  // (6.4)
  }
}

Eigen::Matrix<double, 4, 3> NeoHookeanEnergy::shape_gradients(int e) const {
  return shape_gradients_of(m_dm_inv[static_cast<std::size_t>(e)]);
}

Eigen::Matrix3d NeoHookeanEnergy::deformation_gradient(int e, const double* x) const {
  const Eigen::Map<const Eigen::Matrix<double, 3, 4>> nodes(x);
  Eigen::Matrix3d ds;
  ds.col(0) = nodes.col(1) - nodes.col(0);
  ds.col(1) = nodes.col(2) - nodes.col(0);
  ds.col(2) = nodes.col(3) - nodes.col(0);
  return ds * m_dm_inv[static_cast<std::size_t>(e)];  // (6.3)
}

double NeoHookeanEnergy::element_eval(int e, const double* x, double* gradient, double* hessian,
                                      bool project_psd) const {
  const Eigen::Matrix3d F = deformation_gradient(e, x);
  const double j = F.determinant();
  if (!(j > 0.0)) return std::numeric_limits<double>::infinity();
  const double volume = m_rest_volume[static_cast<std::size_t>(e)];
  const double log_j = std::log(j);
  const double energy = volume * (0.5 * m_mu * (F.squaredNorm() - 3.0) - m_mu * log_j +
                                  0.5 * m_lambda * log_j * log_j);
  if (!gradient && !hessian) return energy;

  const Eigen::Matrix3d a = F.inverse().transpose();  // F^-T
  const Eigen::Matrix<double, 4, 3> grad_n =
      shape_gradients_of(m_dm_inv[static_cast<std::size_t>(e)]);
  if (gradient) {
    const Eigen::Matrix3d p = m_mu * (F - a) + m_lambda * log_j * a;  // (6.6)
    Eigen::Map<Eigen::Matrix<double, 3, 4>> g(gradient);
    g.noalias() = volume * p * grad_n.transpose();  // (6.7), with the sign of a gradient
  }
  if (hessian && !project_psd) {
    // (6.9)-(6.10) contracted by hand: with dF = dx_a g_a^T (g_a = grad N_a) and w_a = A g_a,
    // the 3 x 3 block of nodes a, b is
    //   H_ab = V [mu (g_a . g_b) I + (mu - lambda ln J) w_b w_a^T + lambda w_a w_b^T],
    // some 5 times fewer flops than forming the 9 x 9 dP/dF and V G^T C G.
    const Eigen::Matrix<double, 3, 4> w = a * grad_n.transpose();
    const Eigen::Matrix4d gg = grad_n * grad_n.transpose();
    const double vs = volume * (m_mu - m_lambda * log_j), vl = volume * m_lambda,
                 vm = volume * m_mu;
    Eigen::Map<Matrix12d> h(hessian);
    for (int b = 0; b < 4; ++b)
      for (int na = 0; na < 4; ++na) {
        Eigen::Matrix3d block =
            vs * w.col(b) * w.col(na).transpose() + vl * w.col(na) * w.col(b).transpose();
        block.diagonal().array() += vm * gg(na, b);
        h.block<3, 3>(3 * na, 3 * b) = block;
      }
  } else if (hessian) {
    // dP_ij/dF_kl = mu d_ik d_jl + (mu - lambda ln J) A_il A_kj + lambda A_ij A_kl   (6.9),
    // projected onto PSD matrices (its negative eigenvalues clamped).
    Matrix9d c;
    const double s = m_mu - m_lambda * log_j;
    for (int l = 0; l < 3; ++l)
      for (int k = 0; k < 3; ++k)
        for (int jj = 0; jj < 3; ++jj)
          for (int i = 0; i < 3; ++i)
            c(i + 3 * jj, k + 3 * l) = (i == k && jj == l ? m_mu : 0.0) + s * a(i, l) * a(k, jj) +
                                       m_lambda * a(i, jj) * a(k, l);
    const Eigen::SelfAdjointEigenSolver<Matrix9d> eig(c);
    c = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
        eig.eigenvectors().transpose();
    // H = V G^T C G with dvec(F)_{i+3j} / dx_{3a+m} = d_im gradN_a,j (6.8), (6.10); G is
    // sparse, so form C G (9 x 12) and then G^T (C G) directly.
    Eigen::Matrix<double, 9, 12> cg;
    for (int b = 0; b < 4; ++b)
      for (int n = 0; n < 3; ++n)
        cg.col(3 * b + n) =
            c.col(n) * grad_n(b, 0) + c.col(n + 3) * grad_n(b, 1) + c.col(n + 6) * grad_n(b, 2);
    Eigen::Map<Matrix12d> h(hessian);
    for (int node = 0; node < 4; ++node)
      for (int m = 0; m < 3; ++m)
        h.row(3 * node + m) =
            volume * (grad_n(node, 0) * cg.row(m) + grad_n(node, 1) * cg.row(m + 3) +
                      grad_n(node, 2) * cg.row(m + 6));
  }
  return energy;
}

Eigen::VectorXd NeoHookeanEnergy::lumped_masses(int num_nodes, double density) const {
  Eigen::VectorXd masses = Eigen::VectorXd::Zero(num_nodes);
  for (int t = 0; t < num_elements(); ++t)
    for (int a = 0; a < 4; ++a)
      masses[m_tets[static_cast<std::size_t>(4 * t + a)]] +=
          0.25 * density * m_rest_volume[static_cast<std::size_t>(t)];
  return masses;
}

}  // namespace softdrone
