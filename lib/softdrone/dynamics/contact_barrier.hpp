#pragma once
// Barrier contact with lagged, smoothed Coulomb friction (Li et al., "Incremental Potential
// Contact", SIGGRAPH 2020, Sec. 4-5), the contact model of the dynamic grasp:
//   barrier   B(d) = kappa b(d),  b(d) = -(d - dhat)^2 ln(d / dhat) for 0 < d < dhat, else 0,
//             infinite for d <= 0: no state with an interpenetration is ever admissible, and
//             the force kappa |b'(d)| grows without bound as the gap closes, whatever the step;
//   friction  D(u) = mu lambda f0(|u|), u the tangential displacement of the contact point over
//             the step in a tangent basis frozen at the step's start, lambda = kappa |b'(d_n)|
//             the normal force there, and f0 the C1 smoothing of |u| below eps = eps_v h
//             (f0(y) = -y^3 / (3 eps^2) + y^2 / eps + eps / 3), so the friction force is
//             mu lambda f1(|u|) <= mu lambda and a contact "sticks" below the slip velocity
//             eps_v.
#include <Eigen/Core>
#include <string>

namespace softdrone {

struct BarrierContactOptions {
  double distance = 1e-3;       // dhat (m): the barrier acts on gaps below this
  double stiffness = 1e4;       // kappa (N/m): the force at half the gap is about 1.19 kappa dhat
  double friction = 0.5;        // mu (Coulomb)
  double slip_velocity = 1e-3;  // eps_v (m/s)
  bool is_valid(std::string* error = nullptr) const;
};

// kappa b(d) and its first two derivatives in d (0 for d >= dhat; value +inf for d <= 0).
struct BarrierTerms {
  double value = 0.0, first = 0.0, second = 0.0;
};
BarrierTerms contact_barrier(double d, const BarrierContactOptions& options);

// f0(y), f1(y) = f0'(y) and f1'(y) of the friction smoothing with threshold EPS (m).
struct FrictionSmoothing {
  double f0 = 0.0, f1 = 0.0, f1_prime = 0.0;
};
FrictionSmoothing friction_smoothing(double y, double eps);

// The friction potential mu lambda f0(|u|) of a 2D tangential displacement U, adding its
// gradient (2) and PSD Hessian (2 by 2) where non-null:
//   grad = mu lambda f1 u / |u|,  H = mu lambda (f1' uu^T / |u|^2 + f1 / |u| (I - uu^T / |u|^2)),
// both PSD since f1' >= 0 and f1 >= 0 (at |u| = 0: the limit 2 mu lambda / eps I).
double friction_potential(const Eigen::Vector2d& u, double mu_lambda, double eps,
                          Eigen::Vector2d* gradient, Eigen::Matrix2d* hessian);

// The largest step fraction t in (0, 1] keeping a gap that changes linearly from D0 to D1 at
// or above a tenth of D0 (the line search's collision filter for one contact).
double gap_step_fraction(double d0, double d1);

}  // namespace softdrone
