#pragma once
// A trained reduced-order model of one finger (the content of a ROM file, docs/rom.md "File"):
// the POD basis in the finger frame, the ECSW sample of the elastic term, the box of loads it
// was trained over, its training states and the errors measured against the full FEM.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "softdrone/rom/ecsw.hpp"

namespace softdrone {

// The loads a model was trained over. Rest lengths per tendon of the finger (finger-frame body
// order); the effective gravity g - a of the gripper, in the gripper (base) frame, within
// MAX_ACCELERATION of GRAVITY (the nominal gravity with the base level): body accelerations
// and base tilts alike move it.
struct RomTrainingBox {
  Eigen::VectorXd rest_length_min, rest_length_max;  // m
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};          // m/s^2, base frame
  double max_acceleration = 0.0;                     // m/s^2
  // Whether LENGTHS (per tendon) and EFFECTIVE_GRAVITY (base frame) lie inside, up to a
  // relative SLACK of the box's extent.
  bool contains(const Eigen::VectorXd& lengths, const Eigen::Vector3d& effective_gravity,
                double slack = 1e-6) const;
};

// Errors against the full FEM, measured by the training.
struct RomErrors {
  int training_samples = 0;
  int validation_samples = 0;
  double pod_captured = 0.0;         // fraction of the snapshots' squared norm in the basis
  double ecsw_training_error = 0.0;  // relative error of the sampled reduced forces
  // Over the validation samples (held out of the training): largest fingertip distance between
  // the ROM and the full answer (m), largest node distance (m), largest certificate residual.
  double validation_fingertip_error = 0.0;
  double validation_position_error = 0.0;
  double validation_residual = 0.0;
  // The largest fingertip distance of a validation answer of the full model from its projection
  // on the basis (m): what the basis alone misses; the rest of validation_fingertip_error is the
  // reduction's (Galerkin and ECSW). NaN in files written before it was recorded.
  double validation_projection_error = 0.0;
  double training_seconds = 0.0;  // wall, snapshots to file
};

struct ReducedModel {
  std::string fingerprint;  // body_fingerprint of the finger it was trained on
  int num_nodes = 0;
  Eigen::MatrixXd basis;  // Phi, 3N by r, displacements from the finger-frame rest positions
  Eigen::VectorXd singular_values;
  ElementSample sample;  // of the finger's elastic term
  RomTrainingBox box;
  // The training states: per sample its rest lengths (S by #tendons), its effective gravity in
  // the finger frame (S by 3) and its projected coordinates Phi^T (y - x) (S by r), for warm
  // starts from the nearest one.
  Eigen::MatrixXd training_lengths, training_gravity, training_coordinates;
  RomErrors errors;
  int modes() const { return static_cast<int>(basis.cols()); }
  // Its size and errors as `rom train --json` prints them (fingerprint, nodes, modes,
  // sampled_elements, elements, the RomErrors with units in the key names).
  nlohmann::json summary() const;
};

}  // namespace softdrone
