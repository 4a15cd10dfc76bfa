#pragma once
// The one list of design parameters (issue #16): the design file reader (load_finger_design)
// and writer (design_to_json), studies and the optimizer name, bound, read and write a design's
// values through it. Each entry has its name, unit, bounds, a getter and a setter on a
// StudyDesign, its design file key and how it is read there, and, where the kinematic optimizer
// varies it, its derivative in the ratio parameterization (thesis Fig. 3-2). The joint entries
// are generated for i = 0, 1, 2.
#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/geometry/ratio_parameters.hpp"
#include "softdrone/geometry/study_design.hpp"
#include "softdrone/io/json_reader.hpp"

namespace softdrone {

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
  // The design file key (a JSON pointer, "/finger/length_m", in the parameter's unit); empty for
  // the segment splits and the material, which design files do not hold.
  std::string file_key;
  std::function<double(const StudyDesign&)> get;
  std::function<void(StudyDesign&, double)> set;  // Kind::value only
  // The value in the design file (entries with a file key): from SECTION, the object holding
  // the key, after the entries before this one were set in DESIGN. Checks RANGE; throws
  // InputError naming the file, the field and the range.
  std::function<double(JsonReader& section, const StudyDesign& design)> read;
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

// Reads into DESIGN every entry whose file key lies in SECTION, the object at SECTION_POINTER of
// a design file ("/finger", "/joints/1"), in registry order (DesignParameter::read).
void read_file_parameters(JsonReader& section, const std::string& section_pointer,
                          StudyDesign& design);
// Writes every entry with a file key into FILE at that key, in the entry's unit.
void write_file_parameters(const StudyDesign& design, nlohmann::json& file);

}  // namespace softdrone
