#pragma once
// The design parameters a study or an optimizer may vary, and how a value of each is written
// into a base design. A varied design is the base design file with these fields overridden;
// it is then checked by validate_finger_design like any design file, so a combination that
// cannot be built is rejected with the same message a hand-written file would get.
#include <string>
#include <vector>

#include "softdrone/geometry/study_design.hpp"

namespace softdrone {

// Names accepted for varied parameters (SI units unless the name says _deg; the registry of
// design_parameter_registry.hpp):
//   length_m, width_m, thickness_m, palm_width_m, mount_angle_deg,
//   segment_ratios.metacarpal|proximal|medial|distal   (the raw ratio of one segment),
//   segment_split.proximal|distal   (fraction of the phalanges' ratio sum given to that segment;
//       the medial segment takes the rest, so the split varies at fixed total length),
//   joints[i].wedge_angle_deg, joints[i].depth_m   (i = 0, 1, 2),
//   material.youngs_modulus, material.poisson_ratio, material.density.
// Returns an empty string if NAME is accepted, otherwise a message listing the accepted names.
std::string check_parameter_name(const std::string& name);
std::vector<std::string> accepted_parameter_names();

// The value of parameter NAME in DESIGN (the inverse of apply_parameters for one name).
double parameter_value(const StudyDesign& design, const std::string& name);

// Writes VALUES[k] into parameter NAMES[k] of BASE, then places the joints at the segment
// boundaries the ratios imply (thesis Fig. 3-2) whenever a length, ratio or palm width changed,
// and validates. Throws InputError (file = BASE's source, field = the design field) if the
// combination cannot be built.
StudyDesign apply_parameters(const StudyDesign& base, const std::vector<std::string>& names,
                             const std::vector<double>& values);

}  // namespace softdrone
