#pragma once
// The hyper-reduced elastic term of linear (4-node) neo-Hookean tets, evaluated without node
// positions. On y(q) = x + Phi q each sampled tet's deformation gradient is affine in q,
//   vec F_e(q) = vec F_e(x) + G_e q,   G_e = d vec F_e / dq = sum_a (Phi_a kron grad N_a) (9 by r),
// precomputed once. With A = F^-T, the element's reduced Hessian (thesis (6.9), the contraction
// of NeoHookeanEnergy) is
//   w V [mu G^T G + (mu - lambda ln J) S + lambda t t^T],  t = G^T vec A,  S_jk = tr(M_j M_k),
// M_j = A^T dF_j the j-th column's deformation pulled back. The first term is constant (summed
// once); the rest of every element is stacked into two tall matrices X (scaled) and Y, whose
// one product X^T Y is the sum (a single large GEMM instead of one small pair per element).
#include <Eigen/Core>

#include "softdrone/fem/neo_hookean_energy.hpp"
#include "softdrone/rom/ecsw.hpp"

namespace softdrone {

class ReducedLinearTets {
 public:
  // ENERGY: the model's elastic term; REST: its rest positions (3N); BASIS: Phi (3N by r);
  // SAMPLE: its elements and weights.
  ReducedLinearTets(const NeoHookeanEnergy& energy, const Eigen::VectorXd& rest,
                    const Eigen::MatrixXd& basis, const ElementSample& sample);

  // The weighted energy at Q (+inf if an element is inverted); adds the reduced gradient to G
  // and the reduced Hessian's lower triangle to H where non-null, and the weighted |E_e| to
  // MAGNITUDE.
  double evaluate(const Eigen::VectorXd& q, Eigen::VectorXd* g, Eigen::MatrixXd* h,
                  double& magnitude) const;

 private:
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  double m_mu, m_lambda;
  RowMajorMatrix m_g;         // G_e stacked (9 E by r)
  Eigen::VectorXd m_f0;       // vec F_e(x) stacked (9 E)
  Eigen::VectorXd m_volume;   // w_e V_e
  Eigen::MatrixXd m_k_shear;  // sum w V mu G^T G (r by r)
  // Work space of evaluate (10 E by r each): scaled M_j and lambda t rows, and their partners.
  mutable RowMajorMatrix m_x, m_y;
  mutable Eigen::VectorXd m_f, m_p;
};

}  // namespace softdrone
