#pragma once
// The one list of design parameters that studies and the optimizer vary and the design writer
// writes (issue #16): each entry has its name, unit, bounds, a getter and a setter on a
// StudyDesign and, where the kinematic optimizer varies it, its derivative in the ratio
// parameterization of lib/softdrone/metrics (thesis Fig. 3-2). The joint entries are generated for
// i = 0, 1, 2.
#include <functional>
#include <string>
#include <vector>

#include "softdrone/io/json_reader.hpp"
#include "softdrone/metrics/kinematic_reach.hpp"
#include "softdrone/study/design_parameters.hpp"

namespace softdrone {

// d(ratio parameters) / d(parameter value), in the coordinates of RatioParameter.
using RatioColumn = Eigen::Matrix<double, kRatioParameterCount, 1>;

struct DesignParameter {
  enum class Kind {
    value,           // written by set
    ratio,           // segment_ratios.*, written by set
    split_proximal,  // segment_split.*: written together after every value (write_parameters)
    split_distal
  };
  std::string name;
  std::string unit;  // "m", "deg", "1" (a ratio or a fraction), "Pa", "kg/m^3"
  Range range;       // the value's own bounds; cross-field ones are validate_finger_design's
  Kind kind = Kind::value;
  bool moves_joints = false;  // a length, ratio or the palm: the joints follow the ratios
  // The design file key ("/finger/length_m", in the parameter's unit); empty for the material.
  std::string file_key;
  std::function<double(const StudyDesign&)> get;
  std::function<void(StudyDesign&, double)> set;  // Kind::value only
  // For the kinematic optimizer's chain rule, at the base design; empty where it does not vary
  // the parameter (lengths at fixed total length, depths, material).
  std::function<RatioColumn(const FingerDesign&)> ratio_derivative;
};

// Every parameter, in the order of docs/study.md.
const std::vector<DesignParameter>& design_parameters();
// The entry named NAME, or nullptr.
const DesignParameter* find_design_parameter(const std::string& name);

// Writes VALUES[k] into PARAMETERS[k] of DESIGN without any check (the optimizer evaluates
// everywhere), the segment splits last, on the phalanges' ratio sum after the other values.
// Returns true if the joints should follow the ratios (a length, ratio, split or palm moved).
// SPLIT (optional) receives the proximal and distal fractions written, NaN without a split.
bool write_parameters(StudyDesign& design, const std::vector<const DesignParameter*>& parameters,
                      const std::vector<double>& values, std::array<double, 2>* split = nullptr);

}  // namespace softdrone
