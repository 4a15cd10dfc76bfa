#pragma once
// A rigid object (an affine body, affine_body.hpp) under gravity on the ground, the plane
// z = ground height, as the potential energy of a NewtonProblem of its 12 coordinates:
//   E(q) = E_orth(q) - m g^T p + sum_k kappa b(d_k(q)) + sum_k D_k(q)   (contact_barrier.hpp),
// d_k the gaps of the object's support points to the ground (the box's corners, the cylinder's
// rims; the sphere's exact support p_z - r |A^T e_z|) and D_k the lagged friction of the
// contacts active at the step's start (lag_friction()). Its time steps go through
// IncrementalPotential with AffineBody::mass_matrix().
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "softdrone/dynamics/affine_body.hpp"
#include "softdrone/dynamics/contact_barrier.hpp"
#include "softdrone/fem/newton_problem.hpp"

namespace softdrone {

class RigidObjectProblem final : public NewtonProblem {
 public:
  // InputError for an invalid BODY or CONTACT.
  RigidObjectProblem(AffineBody body, const BarrierContactOptions& contact,
                     double ground_height = 0.0);
  void set_gravity(const Eigen::Vector3d& g) { m_gravity = g; }
  const AffineBody& body() const { return m_body; }
  // The lower triangle of the mass matrix (12 by 12) on hessian_pattern().
  Eigen::SparseMatrix<double> mass_lower() const;

  // Freezes the friction of the step of H from Q_N: the normal force, contact point and
  // position of every support point within the barrier distance (no friction: none).
  void lag_friction(const Vector12d& q_n, double h);
  // The gaps d_k at Q (m), one per support point.
  std::vector<double> ground_gaps(const Vector12d& q) const;
  // The total normal force of the ground at Q (N).
  double ground_force(const Vector12d& q) const;

  int num_dofs() const override { return 12; }
  double energy(const Eigen::VectorXd& q) const override {
    return evaluate(q, nullptr, nullptr, false);
  }
  double gradient(const Eigen::VectorXd& q, Eigen::VectorXd& g) const override;
  double last_energy_magnitude() const override { return m_magnitude; }
  double energy_noise() const override { return m_noise; }
  bool admissible(const Eigen::VectorXd& q) const override;
  void hessian(const Eigen::VectorXd& q, bool project_psd, bool low_rank,
               LowRankHessian& h) const override;
  const Eigen::SparseMatrix<double>& hessian_pattern(bool) const override { return m_pattern; }
  bool has_low_rank_terms() const override { return false; }
  double load_scale(const Eigen::VectorXd& q) const override;
  double reference_force() const override { return m_body.mass * 9.81; }
  double max_step_fraction(const Eigen::VectorXd& q, const Eigen::VectorXd& step) const override;

 private:
  // One support point's gap with its gradient (12) and Hessian (12 by 12) where non-null.
  double gap(int k, const Vector12d& q, Vector12d* g, Matrix12d* h) const;
  int num_supports() const;
  double evaluate(const Eigen::VectorXd& q, Eigen::VectorXd* g, Matrix12d* h,
                  bool project_psd) const;

  struct FrictionContact {
    Eigen::Vector3d body_point;  // X
    Eigen::Vector3d start;       // x(q_n)
    double mu_lambda = 0.0;      // N
  };
  AffineBody m_body;
  BarrierContactOptions m_contact;
  double m_ground = 0.0;
  Eigen::Vector3d m_gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  std::vector<Eigen::Vector3d> m_supports;  // body points (empty for the sphere)
  std::vector<FrictionContact> m_friction;
  double m_friction_eps = 0.0;  // eps_v h
  Eigen::SparseMatrix<double> m_pattern;
  double m_noise = 0.0;
  mutable double m_magnitude = 0.0;
};

}  // namespace softdrone
