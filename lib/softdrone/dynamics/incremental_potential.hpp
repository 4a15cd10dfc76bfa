#pragma once
// One implicit time step of a body as the minimisation of an incremental potential (the
// variational form of backward Euler and BDF2; Kane et al. 2000, Gast et al. 2015):
//   Phi(y) = E(y) + 1/(2 h_e^2) |y - y_hat|_M^2 + c/2 |y - y_p|_C^2 - f^T (y - y_n),
// E the potential energy of the quasi-static model (elastic, tendons, pins, gravity, contact:
// thesis (6.2)), M the mass matrix, C = alpha M + beta K_n the Rayleigh damping (K_n the
// PSD-projected Hessian of E at the step's start, without the tendons' rank-one terms), f an
// external force held over the step (the damping term reads c/2 |y - y_p - w/c|_C^2 when it acts
// on the velocity relative to a frame moving at w), and the velocity at the end v = c (y - y_p):
//   backward Euler  h_e = h,      y_hat = y_n + h v_n,                       c = 1/h,
//                   y_p = y_n;
//   BDF2            h_e = 2h/3,   y_hat = (4 y_n - y_{n-1})/3 + 2h/9 (4 v_n - v_{n-1}),
//                   c = 3/(2h),   y_p = (4 y_n - y_{n-1})/3.
// Its stationarity condition is the scheme's momentum balance
//   M (y - y_hat) / h_e^2 = -grad E(y) - C v + f,
// so the Newton loop of the quasi-static model solves a time step unchanged (same line search,
// same linear solvers, same statuses). The inner problem may be the full FEM or a reduced model
// (then y, M and f are in its reduced coordinates); the positions live in the frame the inner
// model's loads are given in (the gripper's, for a flying base: dynamic_body.hpp).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "softdrone/fem/newton_problem.hpp"

namespace softdrone {

enum class TimeScheme { backward_euler, bdf2 };
const char* to_string(TimeScheme scheme);
// "backward_euler" or "bdf2"; InputError naming FIELD otherwise.
TimeScheme time_scheme_from_string(const std::string& name, const std::string& field);

struct TimeIntegrationOptions {
  TimeScheme scheme = TimeScheme::backward_euler;
  double rayleigh_mass = 0.0;       // alpha (1/s) of C = alpha M + beta K
  double rayleigh_stiffness = 0.0;  // beta (s)
  bool is_valid(std::string* error = nullptr) const;
};

// Positions and velocities of a body (in the inner problem's coordinates).
struct MotionState {
  Eigen::VectorXd y, v;
};

class IncrementalPotential final : public NewtonProblem {
 public:
  // INNER must outlive this; MASS_LOWER: the lower triangle of M (n by n, n = inner's unknowns)
  // on a subset of inner's Hessian pattern. InputError for a size mismatch or invalid OPTIONS.
  IncrementalPotential(const NewtonProblem& inner, Eigen::SparseMatrix<double> mass_lower,
                       const TimeIntegrationOptions& options);

  // Sets up the step from CURRENT (y_n, v_n) over H (s, > 0): BDF2 with PREVIOUS (y_{n-1},
  // v_{n-1}, a step H before), backward Euler without (the start of a BDF2 run); EXTERNAL: f
  // (n; empty: none). With beta > 0 it assembles K_n at y_n.
  // FRAME_VELOCITY (n; empty: zero): the damping acts on v - FRAME_VELOCITY, the velocity
  // relative to a moving frame (the flying base's rigid motion at each node), so that Rayleigh
  // damping of a carried body does not act as a drag on its flight.
  void begin_step(double h, const MotionState& current, const MotionState* previous,
                  const Eigen::VectorXd& external = Eigen::VectorXd(),
                  const Eigen::VectorXd& frame_velocity = Eigen::VectorXd());
  // The mass matrix of the damping's alpha M term (lower triangle, n by n, on M's pattern or a
  // part of it), e.g. only the soft bodies' part of a problem that also holds a rigid object.
  // Default: M.
  void set_damping_mass(Eigen::SparseMatrix<double> lower);
  // v at the end of the step for the positions Y found.
  Eigen::VectorXd velocity(const Eigen::VectorXd& y) const { return m_c * (y - m_y_p); }
  // The scheme of the current step (backward Euler at a BDF2 run's first step).
  TimeScheme step_scheme() const { return m_step_scheme; }
  const Eigen::VectorXd& predicted() const { return m_y_hat; }  // y_hat
  // 1/2 v^T M v (J).
  double kinetic_energy(const Eigen::VectorXd& v) const;
  // M X (n by k).
  Eigen::MatrixXd mass_times(const Eigen::MatrixXd& x) const;
  const NewtonProblem& inner() const { return m_inner; }
  const TimeIntegrationOptions& options() const { return m_options; }

  int num_dofs() const override { return m_inner.num_dofs(); }
  double energy(const Eigen::VectorXd& y) const override;
  double gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const override;
  double last_energy_magnitude() const override { return m_magnitude; }
  double energy_noise() const override { return m_inner.energy_noise(); }
  bool admissible(const Eigen::VectorXd& y) const override { return m_inner.admissible(y); }
  void hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
               LowRankHessian& h) const override;
  const Eigen::SparseMatrix<double>& hessian_pattern(bool low_rank) const override {
    return m_inner.hessian_pattern(low_rank);
  }
  bool has_low_rank_terms() const override { return m_inner.has_low_rank_terms(); }
  // The largest of the inner model's loads, the inertial force M (y - y_hat) / h_e^2 and f.
  double load_scale(const Eigen::VectorXd& y) const override;
  double reference_force() const override { return m_inner.reference_force(); }
  void prepare(const Eigen::VectorXd& initial) const override { m_inner.prepare(initial); }
  double max_step_fraction(const Eigen::VectorXd& y, const Eigen::VectorXd& step) const override {
    return m_inner.max_step_fraction(y, step);
  }
  int pattern_version() const override { return m_inner.pattern_version(); }

 private:
  // Where each stored entry of FROM (a lower triangle) sits in the values of INTO's pattern.
  struct PatternMap {
    int version = -1;
    std::vector<int> positions;
  };
  const std::vector<int>& map_into(const Eigen::SparseMatrix<double>& from, bool low_rank,
                                   PatternMap (&maps)[2]) const;
  // The inertia, damping and external terms at Y, adding their gradient to G if non-null.
  double step_terms(const Eigen::VectorXd& y, Eigen::VectorXd* g) const;

  const NewtonProblem& m_inner;
  Eigen::SparseMatrix<double> m_mass;  // lower triangle of M
  TimeIntegrationOptions m_options;
  TimeScheme m_step_scheme = TimeScheme::backward_euler;
  double m_inertia_weight = 0.0;  // 1 / h_e^2
  double m_c = 0.0;
  Eigen::VectorXd m_y_hat, m_y_p, m_y_n, m_external;
  Eigen::VectorXd m_y_damped;                  // y_p + frame velocity / c: the damping's reference
  Eigen::SparseMatrix<double> m_damping_mass;  // lower triangle; empty: m_mass
  Eigen::SparseMatrix<double> m_damping;       // lower triangle of C (empty: none)
  mutable PatternMap m_mass_maps[2], m_damping_maps[2];
  mutable double m_magnitude = 0.0;
};

}  // namespace softdrone
