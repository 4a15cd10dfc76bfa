#pragma once
// The rotational fictitious forces of a turning frame on a reduced body in reduced form: with
// y = x0 + Phi q and v = Phi q', the nodal field A (y - c) + 2 W v (A = [alpha]x + [w]x^2,
// W = [w]x) is affine in q and q', so
//   F = -Phi^T M (A (y - c) + 2 W v)
//     = -sum_jk A_jk (P_jk q + p_jk - c_k m_j) - 2 sum_jk W_jk P_jk q'
// with P_jk = Phi^T M Phi^(j<-k) (Phi^(j<-k): coordinate k's rows of Phi moved to coordinate
// j's), p_jk = Phi^T M x0^(j<-k) and m_j = Phi^T M 1^(j), precomputed once: nine r by r
// products per evaluation instead of two passes over the 3N nodes (the same forces as
// rotational_fictitious_force, reduced_finger_dynamics.hpp).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>

#include "softdrone/dynamics/reduced_finger_dynamics.hpp"

namespace softdrone {

class ReducedFictitiousForces {
 public:
  // MASS_LOWER: the body's consistent mass (3N, lower); BASIS: Phi (3N by r); REST: x0 (3N).
  ReducedFictitiousForces(const Eigen::SparseMatrix<double>& mass_lower,
                          const Eigen::MatrixXd& basis, const Eigen::VectorXd& rest);

  // The reduced force at coordinates Q with velocities Q_VELOCITY in a frame moving as MOTION
  // (r; zero for a frame that does not turn).
  Eigen::VectorXd force(const Eigen::VectorXd& q, const Eigen::VectorXd& q_velocity,
                        const FrameMotion& motion) const;

 private:
  std::array<Eigen::MatrixXd, 9> m_p;   // P_jk at 3 j + k
  std::array<Eigen::VectorXd, 9> m_px;  // p_jk at 3 j + k
  std::array<Eigen::VectorXd, 3> m_m;   // m_j
};

}  // namespace softdrone
