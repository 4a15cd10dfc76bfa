#include "softdrone/study/design_parameters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "softdrone/geometry/design_parameter_registry.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {

std::vector<std::string> accepted_parameter_names() {
  std::vector<std::string> names;
  for (const auto& p : design_parameters()) names.push_back(p.name);
  return names;
}

std::string check_parameter_name(const std::string& name) {
  if (find_design_parameter(name) != nullptr) return "";
  std::ostringstream msg;
  msg << "unknown parameter \"" << name << "\"; accepted:";
  for (const auto& n : accepted_parameter_names()) msg << ' ' << n;
  return msg.str();
}

double parameter_value(const StudyDesign& design, const std::string& name) {
  const DesignParameter* p = find_design_parameter(name);
  if (p == nullptr) throw std::invalid_argument(name);
  return p->get(design);
}

StudyDesign apply_parameters(const StudyDesign& base, const std::vector<std::string>& names,
                             const std::vector<double>& values) {
  if (names.size() != values.size()) {
    throw std::invalid_argument("apply_parameters: names and values differ in size");
  }
  const std::filesystem::path& file = base.finger.source;
  std::vector<const DesignParameter*> parameters;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const DesignParameter* p = find_design_parameter(names[k]);
    if (p == nullptr) throw InputError(file, names[k], check_parameter_name(names[k]));
    if (!p->range.contains(values[k])) {
      std::ostringstream msg;
      msg << "value " << values[k] << " is outside the allowed range " << p->range.describe();
      throw InputError(file, names[k], msg.str());
    }
    parameters.push_back(p);
  }
  StudyDesign out = base;
  FingerDesign& d = out.finger;
  std::array<double, 2> split{};
  const bool moved = write_parameters(out, parameters, values, &split);
  if (const double p = split[0], q = split[1]; !std::isnan(p) && !(p + q < 1.0)) {
    std::ostringstream msg;
    msg << "proximal (" << p << ") and distal (" << q
        << ") fractions of the phalanges must be positive and leave a medial segment "
           "(sum below 1)";
    throw InputError(file, "segment_split", msg.str());
  }
  if (moved) {  // the joints sit at the segment boundaries the ratios imply (Fig. 3-2)
    const auto positions = d.ratio_joint_positions();
    for (std::size_t i = 0; i < 3; ++i) d.joints[i].position = positions[i];
  }
  validate_finger_design(d, file);
  return out;
}

}  // namespace softdrone
