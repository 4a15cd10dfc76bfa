#include "softdrone/rom/reduced_model.hpp"

#include <algorithm>

namespace softdrone {

bool RomTrainingBox::contains(const Eigen::VectorXd& lengths, const Eigen::Vector3d& g,
                              double slack) const {
  if (lengths.size() != rest_length_min.size()) return false;
  for (Eigen::Index t = 0; t < lengths.size(); ++t) {
    const double pad = slack * std::max(rest_length_max[t] - rest_length_min[t], 1e-3);
    if (lengths[t] < rest_length_min[t] - pad || lengths[t] > rest_length_max[t] + pad)
      return false;
  }
  return (g - gravity).norm() <= max_acceleration * (1.0 + slack) + 1e-9;
}

}  // namespace softdrone
