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

nlohmann::json ReducedModel::summary() const {
  const RomErrors& e = errors;
  return {{"fingerprint", fingerprint},
          {"nodes", num_nodes},
          {"modes", modes()},
          {"sampled_elements", sample.elements.size()},
          {"elements", sample.num_elements},
          {"training_samples", e.training_samples},
          {"validation_samples", e.validation_samples},
          {"pod_captured", e.pod_captured},
          {"ecsw_training_error", e.ecsw_training_error},
          {"validation_fingertip_error_m", e.validation_fingertip_error},
          {"validation_position_error_m", e.validation_position_error},
          {"validation_residual", e.validation_residual},
          {"validation_projection_error_m", e.validation_projection_error},
          {"training_s", e.training_seconds}};
}

}  // namespace softdrone
