#pragma once
// Internal to the tendon IK (tendon_ik.cpp, tendon_ik_trust_region.cpp): what both strategies
// share, and the model-based trust region of IkStrategy::trust_region.
#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <string>

#include "softdrone/ik/tendon_ik.hpp"

namespace softdrone::ik::detail {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

inline std::string scientific(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2e", value);
  return buffer;
}

// F by 3 dC/dfingertips as the 3F vector of fingertip_jacobian()'s rows (3i + k).
inline Eigen::VectorXd flatten(const Eigen::MatrixXd& per_tip) {
  const Eigen::MatrixXd t = per_tip.transpose();
  return Eigen::Map<const Eigen::VectorXd>(t.data(), t.size());
}

inline double projected_gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& g,
                                 const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  return (x - (x - g).cwiseMax(lower).cwiseMin(upper)).lpNorm<Eigen::Infinity>();
}

// What both strategies share: the problem as lib/softdrone/optim sees it and the settings of a
// backend.
struct Setup {
  optim::Problem problem;  // the true objective C(Y(l)) on the travel
  optim::Options options;  // backend options with the absolute gradient tolerance
};

// Model-based trust region (IkStrategy::trust_region, see tendon_ik.hpp).
IkResult solve_trust_region(FingertipModel& model, const IkProblem& problem,
                            const IkOptions& options, const Setup& setup);

}  // namespace softdrone::ik::detail
