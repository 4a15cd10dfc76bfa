#include "softdrone/ik/grasp_objective.hpp"

#include <stdexcept>

#include "softdrone/io/input_error.hpp"

namespace softdrone::ik {

std::string to_string(IkObjective objective) {
  switch (objective) {
    case IkObjective::grasp:
      return "grasp";
    case IkObjective::approach_c1:
      return "approach-c1";
    case IkObjective::approach_c2:
      return "approach-c2";
  }
  return "grasp";
}

std::vector<std::string> objective_names() {
  return {"grasp", "approach-c1", "approach-c2"};
}

IkObjective objective_from_string(const std::string& name, const std::string& field) {
  if (name == "grasp") return IkObjective::grasp;
  if (name == "approach-c1") return IkObjective::approach_c1;
  if (name == "approach-c2") return IkObjective::approach_c2;
  throw unknown_name_error(field, "IK objective", name, objective_names());
}

bool is_approach(IkObjective objective) {
  return objective != IkObjective::grasp;
}

double fingertip_objective(IkObjective objective, const Eigen::MatrixXd& fingertips,
                           const Eigen::Vector3d& target, Eigen::MatrixXd* d_fingertips) {
  const Eigen::Index f = fingertips.rows();
  if (f < 1 || fingertips.cols() != 3) {
    throw std::invalid_argument("fingertip_objective: fingertips must be F by 3 with F >= 1");
  }
  if (d_fingertips) d_fingertips->setZero(f, 3);
  double c = 0.0;
  if (objective == IkObjective::approach_c2) {
    if (f % 2 != 0) throw std::invalid_argument("approach-c2 needs an even number of fingertips");
    for (Eigen::Index i = 0; i < f; i += 2) {
      const Eigen::Vector3d a = (fingertips.row(i).transpose() - target).eval();
      const Eigen::Vector3d b = (fingertips.row(i + 1).transpose() - target).eval();
      const Eigen::Vector3d axb = a.cross(b);
      c -= axb.squaredNorm();  // (2.8)
      if (d_fingertips) {
        // d|a x b|^2 / da = 2 b x (a x b), d/db = 2 (a x b) x a
        d_fingertips->row(i) -= 2.0 * b.cross(axb).transpose();
        d_fingertips->row(i + 1) -= 2.0 * axb.cross(a).transpose();
      }
    }
    return c;
  }
  const double sign = objective == IkObjective::grasp ? 1.0 : -1.0;  // (2.6) or (2.7)
  for (Eigen::Index i = 0; i < f; ++i) {
    const Eigen::Vector3d d = fingertips.row(i).transpose() - target;
    c += sign * d.squaredNorm();
    if (d_fingertips) d_fingertips->row(i) = 2.0 * sign * d.transpose();
  }
  return c;
}

}  // namespace softdrone::ik
