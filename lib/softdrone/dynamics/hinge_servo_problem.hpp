#pragma once
// Rigid fingers on hinges driven by torque-limited position servos (the rigid comparator of
// thesis Sec. 4.1.2), as the potential energy of a NewtonProblem. Hinge k turns its fingers by
// theta_k; its unknowns are z_k = (u_k, v_k) ~ (cos theta_k, sin theta_k), so that every point
// of a finger is an affine function of z_k (R(n, theta) r = (n.r) n + u r_perp + v n x r) and
// the kinetic energy is exactly quadratic, as for an affine body (affine_body.hpp). Per hinge:
//   E_k(z) = kappa/4 (|z|^2 - 1)^2 + S(w),   w = v cos(theta_c) - u sin(theta_c),
// w = sin(theta - theta_c) on the unit circle and S the servo: K w^2 / 2 for |w| <= tau/K and
// tau (|w| - tau / (2 K)) beyond, so it pulls with stiffness K near the command theta_c and
// with at most the torque tau (a stalled servo). Gravity and the frame's fictitious forces come
// as the external force of the time step.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "softdrone/fem/newton_problem.hpp"

namespace softdrone {

struct HingeServo {
  double stiffness = 10.0;  // K, N m / rad
  double max_torque = 1.0;  // tau, N m (the stall torque)
  bool is_valid(std::string* error = nullptr) const;
};

class HingeServoProblem final : public NewtonProblem {
 public:
  // One hinge per servo of SERVOS; KAPPA (N m) the stiffness of |z_k| = 1. InputError if invalid.
  HingeServoProblem(std::vector<HingeServo> servos, double kappa);
  // The commanded angles theta_c (rad, one per hinge).
  void set_commands(const Eigen::VectorXd& angles);
  const Eigen::VectorXd& commands() const { return m_commands; }
  // theta_k of Z, and the unknowns of ANGLES on the unit circle.
  static Eigen::VectorXd angles(const Eigen::VectorXd& z);
  static Eigen::VectorXd unknowns(const Eigen::VectorXd& angles);
  // The servos' torques at Z (N m, -dS/dtheta: positive turns toward larger theta).
  Eigen::VectorXd torques(const Eigen::VectorXd& z) const;

  int num_dofs() const override { return 2 * m_hinges; }
  double energy(const Eigen::VectorXd& z) const override { return evaluate(z, nullptr, nullptr); }
  double gradient(const Eigen::VectorXd& z, Eigen::VectorXd& g) const override;
  double last_energy_magnitude() const override { return m_magnitude; }
  double energy_noise() const override { return m_noise; }
  bool admissible(const Eigen::VectorXd&) const override { return true; }
  void hessian(const Eigen::VectorXd& z, bool project_psd, bool low_rank,
               LowRankHessian& h) const override;
  const Eigen::SparseMatrix<double>& hessian_pattern(bool) const override { return m_pattern; }
  bool has_low_rank_terms() const override { return false; }
  double load_scale(const Eigen::VectorXd&) const override { return m_torque_scale; }
  double reference_force() const override { return m_torque_scale; }

 private:
  // E with its gradient and the 2 by 2 blocks of the Hessian (where non-null).
  double evaluate(const Eigen::VectorXd& z, Eigen::VectorXd* g, Eigen::MatrixXd* blocks,
                  bool project_psd = false) const;

  int m_hinges = 0;
  std::vector<HingeServo> m_servos;
  double m_torque_scale = 0.0;  // the largest stall torque
  double m_kappa = 0.0;
  Eigen::VectorXd m_commands;
  Eigen::SparseMatrix<double> m_pattern;
  double m_noise = 0.0;
  mutable double m_magnitude = 0.0;
};

}  // namespace softdrone
