#pragma once
// Training a finger's reduced model from full-FEM equilibria (docs/rom.md "Training"):
// space-filling samples of the training box (each tendon's rest length over the winch travel,
// the effective gravity within max_acceleration of the nominal one, for every copy's frame),
// solved one after the other by the full EquilibriumSolver, each warm-started from the nearest
// solved sample (and continued from there when the direct solve stalls); the POD basis of their
// displacements, the ECSW sample of the elastic term on them, and the errors of the result
// against full solves of held-out samples.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/rom/reduced_model.hpp"

namespace softdrone {

struct RomTrainingOptions {
  int samples = 32;                // training equilibria: the box's corners, then Halton points
  int validation = 8;              // held-out equilibria for the errors
  int modes = 0;                   // > 0: exactly this many POD modes, else by energy_tolerance
  int max_modes = 40;              // cap of the energy criterion
  double energy_tolerance = 1e-8;  // uncaptured fraction of the snapshots' squared norm
  double ecsw_tolerance = 1e-3;    // relative error of the sampled reduced elastic forces
  bool ecsw_per_snapshot = false;  // that error relative to each snapshot's own forces
  // Per tendon of the finger (body order), m: the training box's rest lengths.
  Eigen::VectorXd rest_length_min, rest_length_max;
  double max_acceleration = 5.0;  // m/s^2, see RomTrainingBox
  // Wall time of one full solve of a sample (s; the scene's solver.time_limit_s if smaller):
  // a sample not solved by then is left out, as one that does not converge.
  double sample_time_limit_s = 60.0;
  // Contact deformations in the basis (the dynamic grasp): at up to four training states (the
  // box's corners first), the static responses H^-1 f to a force of CONTACT_FORCE (N) in each
  // direction at CONTACT_POINTS surface nodes spread over the finger (farthest-point sampling)
  // join the snapshots. 0: none.
  int contact_points = 0;
  double contact_force = 1.0;
  // Each training state's tangents join the POD snapshots: y + h dY/dl (h a quarter of the
  // box's lengths) and y + a dY/dg (a the largest acceleration), from the state's own factor.
  bool tangent_snapshots = false;
  // The POD in the energy norm of the stiffness at rest (pod_basis with an inner product)
  // instead of the Euclidean one: the modes are chosen by the strain energy they carry.
  bool energy_norm_pod = false;
  // One line per solved sample and stage (stderr in the CLI); empty: quiet.
  std::function<void(const std::string&)> progress;
  // Polled by the full solves (NewtonOptions::cancel) and before each sample: once true, the
  // training throws ComputationError ("cancelled") and returns nothing.
  std::function<bool()> cancel;
  bool is_valid(int tendons, std::string* error = nullptr) const;
};

// The training box's rest lengths for every tendon of SCENE's finger: RANGE (min, max in m) if
// given, else the winch travel of the scene's design; InputError naming RANGE_FIELD for a scene
// without a design and no range.
void set_rest_length_box(RomTrainingOptions& options, const FemScene& scene,
                         const std::optional<std::pair<double, double>>& range,
                         const std::string& range_field);

// The reduced model of SCENE's body 0 (every body must be a copy of it: same fingerprint in its
// own frame). InputError for invalid options or bodies that are not copies; ComputationError
// if fewer than two training samples converge.
ReducedModel train_reduced_model(const FemScene& scene, const RomTrainingOptions& options);

}  // namespace softdrone
