#pragma once
// Tendons as one-sided springs through ordered via-point nodes (thesis (6.11)-(6.17)).
// gamma = sum_k |y_{k+1} - y_k| - l (6.11); the energy (6.12) is kappa_t gamma^2 (+ const)
// for gamma >= eps, zero for gamma <= -eps, and the C2 cubic blend of (6.12) in between;
// eps = 0 gives E = kappa_t max(gamma, 0)^2. The tension (6.13) is sigma = dE/dgamma (N).
// Note that kappa_t is the coefficient of gamma^2 as in the thesis, so the tendon's spring
// rate is 2 kappa_t (N/m).
#include <Eigen/Core>
#include <span>
#include <vector>

#include "softdrone/fem/element_energy.hpp"

namespace softdrone {

struct Tendon {
  std::vector<int> nodes;  // via-point nodes, in order along the tendon (at least 2)
  double stiffness = 0.0;  // kappa_t (N/m), >= 0
  double smoothing = 0.0;  // epsilon of (6.12) (m), >= 0
  int group = 0;           // actuator (rest-length) index this tendon is coupled to
  // > 0: the attachment (nodes[0]) is anchored to the nodes this close (m), which carry its
  // tension (tendon_anchor_energy.hpp); 0: a point load on the attachment node.
  double anchor_radius = 0.0;
};

// The rest length at and above which TENDON is slack at the positions NODES (rows: nodes, its
// node k at row FIRST_ROW + nodes[k]): its routed length sum_k |y_{k+1} - y_k| (6.11) plus the
// smoothing epsilon of (6.12).
double slack_length(const Tendon& tendon, const Eigen::MatrixXd& nodes, int first_row = 0);

// E(gamma) of (6.12) with its first two derivatives (sigma and dsigma/dgamma).
struct TendonLaw {
  double energy = 0.0;
  double tension = 0.0;
  double tension_derivative = 0.0;
};
TendonLaw tendon_law(double gamma, double stiffness, double smoothing);

class TendonEnergy final : public ElementEnergy {
 public:
  // Throws InputError if a tendon has fewer than 2 nodes or negative stiffness/smoothing.
  explicit TendonEnergy(std::vector<Tendon> tendons);

  int num_elements() const override { return static_cast<int>(m_tendons.size()); }
  std::span<const int> element_nodes(int e) const override {
    return m_tendons[static_cast<std::size_t>(e)].nodes;
  }
  double element_eval(int e, const double* x, double* gradient, double* hessian,
                      bool project_psd) const override;

  const std::vector<Tendon>& tendons() const { return m_tendons; }
  // Rest length of each tendon (m), one per tendon.
  void set_rest_lengths(const Eigen::VectorXd& rest_lengths);
  double rest_length(int e) const { return m_rest_lengths[e]; }
  // Current routed length sum_k |y_{k+1} - y_k| of tendon E at local coordinates X (m).
  double routed_length(int e, const double* x) const;
  // Tension sigma (6.13) (N) and dsigma/dgamma (N/m) of tendon E at local coordinates X.
  TendonLaw law(int e, const double* x) const;
  // Writes dgamma/dx (6.14) of tendon E at local coordinates X into GRADIENT (3n).
  void length_gradient(int e, const double* x, double* gradient) const;
  // The two parts of tendon E's Hessian (6.15) at local coordinates X (n via points): the dense
  // rank-one sigma' dgamma dgamma^T, given as DGAMMA (3n, written) and the returned law's
  // tension_derivative sigma', and the local terms (6.16)-(6.17), one 3 x 3 block per segment,
  // SEGMENTS[k] = sigma (I - u u^T) / |q| for q = y_{k+1} - y_k, u = q / |q| (n - 1 blocks,
  // written when non-null; zero for sigma = 0 or |q| = 0), which enters the Hessian as
  // [B -B; -B B] on nodes k and k + 1.
  TendonLaw hessian_parts(int e, const double* x, double* dgamma, Eigen::Matrix3d* segments) const;

 private:
  std::vector<Tendon> m_tendons;
  Eigen::VectorXd m_rest_lengths;
};

}  // namespace softdrone
