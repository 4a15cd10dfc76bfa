#pragma once
// The scales of a contact penalty (self-contact inside a finger's cutouts, contact between
// fingers): margin = margin_scale h and stiffness k = stiffness_scale E / margin_scale (Pa), with
// h the mean edge length of the contact surfaces and E Young's modulus. The penalty force on a
// node at an overlap delta is k delta^2 and its stiffness 2 k delta: at an overlap of one margin,
// 2 stiffness_scale E h, i.e. stiffness_scale times twice the stiffness E h of a cube of material
// with the mesh's edge length (independent of the mesh size).
#include <string>

namespace softdrone {

struct ContactOptions {
  bool enabled = true;            // on unless disabled (where the scene has surfaces to touch)
  double stiffness_scale = 10.0;  // dimensionless, see above; > 0
  double margin_scale = 0.125;    // margin / mean contact edge length; in (0, 1)
  bool is_valid(std::string* error = nullptr) const;
};

}  // namespace softdrone
