#pragma once
// One reduced model serves every finger of a gripper: the fingers of a design scene are
// rigid-motion copies of one meshed finger (FemBody::frame places each on the palm), with the
// same node numbering, so the model is built and trained on the finger in its own frame, and
// each copy's loads are mapped into that frame (docs/rom.md "One model, four fingers").
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "softdrone/fem/contact_options.hpp"
#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/fem/material.hpp"

namespace softdrone {

// BODY in its own frame: nodes frame^-1 mesh.nodes, frame the identity, and its tendons'
// groups renumbered 0, 1, ... in the order they first appear (a Design 2 finger: its two
// flexors share one rest length, its two extensors another).
FemBody finger_frame_body(const FemBody& body);
// The scene groups of BODY's tendons in that order: local rest length k of the finger-frame
// body is the scene's rest length scene_groups(body)[k].
std::vector<int> scene_groups(const FemBody& body);

// What a reduced model depends on: the finger-frame mesh (nodes to 1e-9 m), elements, pins,
// tendons, cutout surfaces, material, pin stiffness and self-contact options, hashed
// (FNV-1a, 64 bits) to 16 hex digits. Equal for the copies of one finger.
std::string body_fingerprint(const FemBody& finger_body, const Material& material,
                             double pin_stiffness, const ContactOptions& self_contact);

// body_fingerprint of SCENE's body B in its own frame, with the scene's material, pin stiffness
// and self-contact options.
std::string scene_body_fingerprint(const FemScene& scene, std::size_t b);

// InputError unless PRINT (the fingerprint of WHAT, e.g. "the scene's finger") is TRAINED, the
// reduced model's: the message names both.
void require_trained_finger(const std::string& trained, const std::string& print,
                            const std::string& what);

// The world from finger-frame placement of BODY at BASE_POSE (world from base).
inline Eigen::Isometry3d finger_placement(const FemBody& body, const Eigen::Isometry3d& base_pose) {
  return base_pose * body.frame;
}

}  // namespace softdrone
