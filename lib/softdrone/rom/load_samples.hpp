#pragma once
// The load samples a finger's reduced model is trained on (rom_training.hpp): each tendon
// group's rest length in the training box and the effective gravity in a ball around the
// nominal one, for one of the gripper's copies (its frame), placed by a Halton sequence; and the
// box's corners.
#include <Eigen/Core>
#include <vector>

#include "softdrone/rom/reduced_model.hpp"

namespace softdrone {

struct LoadSample {
  Eigen::VectorXd lengths;  // per local rest length (m)
  Eigen::Vector3d g_base;   // effective gravity, gripper frame (m/s^2)
  Eigen::Vector3d g_finger;
};

// Normalised distance of two samples (the box's extent is 1 in each direction).
double distance(const LoadSample& a, const LoadSample& b, const RomTrainingBox& box);

// Point INDEX (>= 1) of the box's Halton sequence, in the frame of copy INDEX mod #FRAMES
// (FRAMES: world-from-finger rotations of the copies).
LoadSample halton_sample(int index, const RomTrainingBox& box,
                         const std::vector<Eigen::Matrix3d>& frames);

// The 2^#lengths corners of the length box at the nominal gravity in FRAME.
std::vector<LoadSample> corner_samples(const RomTrainingBox& box, const Eigen::Matrix3d& frame);

}  // namespace softdrone
