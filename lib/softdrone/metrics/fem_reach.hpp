#pragma once
// Reach from the FEM (issue 5; thesis Sec. 3.2.1, Fig. 3-4 top, "overlaid on a timelapse of a
// full FEM model"): one finger (finger 0 of the palm placement) is meshed, pinned at its
// mounting face, and its flexor tendons are shortened from slack to their winch limit in
// continuation steps, each equilibrium warm-started from the previous one. Recorded per step:
// the fingertip, the reach, the equivalent joint angles (rotation of each rigid segment) and
// the solver summary; then the path is compared with the 1-DOF kinematic approximation.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/fem/material.hpp"
#include "softdrone/fem/newton_solver.hpp"
#include "softdrone/fem/self_contact_energy.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/mesh/cgal_finger_mesher.hpp"
#include "softdrone/mesh/finger_mesh.hpp"
#include "softdrone/metrics/kinematic_reach.hpp"

namespace softdrone {

struct FemReachOptions {
  int steps = 30;  // continuation steps from slack to the end rest length, >= 1
  // Flexor rest length at the end of the sweep (m); <= 0: the design's rest_length_min.
  double flexor_rest_length_end = 0.0;
  double tendon_stiffness = 1.0e4;  // kappa_t of (6.12) (N/m; spring rate 2 kappa_t)
  double tendon_smoothing = 0.0;    // epsilon of (6.12) (m)
  Material material;                // Dragon Skin 30 (thesis Sec. 4.1.2) by default
  double pin_stiffness = 1.0e5;     // N/m, as FemScene
  bool gravity = false;  // false: compare joint kinematics only (the 1-DOF model has no load)
  bool stop_at_contact = true;     // stop once the fingertip reaches the mirror plane x = c
  double contact_clearance = 0.0;  // m, as KinematicReachOptions
  int max_step_halvings = 2;       // a failed step is retried as 2, 4, ... sub-steps
  NewtonOptions solver = [] {
    NewtonOptions o;
    o.max_iterations = 40;  // warm-started steps take 10-15; fail fast otherwise
    return o;
  }();
  // Newton tolerance (relative force residual) of the intermediate equilibria; the last one of
  // the sweep (at the end length or wherever it stops) is solved to solver.tolerance. 0: all to
  // solver.tolerance. 1e-3 moves the intermediate fingertips by 25 um at most against solving
  // every step to 1e-9 and saves about a third of the Newton iterations (docs/reach.md).
  double intermediate_tolerance = 1e-3;
  MeshingOptions meshing;  // used by the overload that meshes the design
  // 1: linear tets; 2: 10-node tets on the same mesh (quadratic_body). The default pairs with
  // meshing.edge_length as the FEM default resolution (kDefaultElementOrder).
  int element_order = kDefaultElementOrder;
  // Self-contact of the cutout faces (lib/softdrone/fem/self_contact_energy.hpp): with it the
  // joints close onto their faces; without it the sweep stops when a cutout's faces meet
  // ("joint_limit").
  ContactOptions self_contact;
  bool verbose = false;  // log each step to stderr
  // Continuation predictor: start each step's Newton solve from the linearisation
  // Y(l) + dY/dl dl (thesis (6.20)-(6.21), EquilibriumSolver::actuator_jacobian) instead of the
  // last equilibrium. Off: plain warm start (for comparison in bench_reach).
  bool tangent_predictor = true;
  // With two equilibria known, take the tangent from them instead (secant dY/dl ~ (Y_i -
  // Y_i-1) / (l_i - l_i-1)): no factorisation, and about as good for equal steps (BENCHMARKS.md).
  bool secant_predictor = true;
  // Also compute FemReachResult::fingertip_stiffness at the straight finger (one extra
  // factorisation).
  bool fingertip_stiffness = false;
  // The finger's reduced model (docs/rom.md): empty, the full FEM; "auto", the model of this
  // sweep's finger trained once over its loads and cached (<fingerprint>-reach.h5 in the
  // user's cache folder); or such a file. Every step is solved on it, the last is certified.
  std::string rom;
  // Polled before every equilibrium solve; returning true ends the sweep with status
  // "cancelled" (a study's per-evaluation time limit).
  std::function<bool()> cancelled;

  bool is_valid(std::string* error) const;
};

struct FemReachStep {
  double flexor_rest_length = 0.0;                         // m
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();           // fingertip in the gripper frame (m)
  double reach = 0.0;                                      // |tip - base| (m)
  Eigen::Vector3d joint_angles = Eigen::Vector3d::Zero();  // equivalent joint angles (rad)
  double flexor_tension = 0.0;                             // N, mean of the two flexors
  SolveSummary summary;                                    // of the last solve of the step
  int newton_iterations = 0;          // of the step, over its sub-steps and retries
  double min_volume_ratio = 1.0;      // smallest det F over the tets (> 0: none inverted)
  int contact_pairs = 0;              // active self-contact pairs
  double contact_min_distance = 0.0;  // m, smallest node-to-face distance of an active pair
};

// How a sweep ended: ok, a step that did not converge, or options.cancelled.
enum class FemReachStatus { ok, newton_failed, cancelled };
const char* to_string(FemReachStatus status);
// Why it stopped: fingertip contact, a cutout closed (joint_limit), the end rest length, a step
// that did not converge, or cancelled; none before the sweep starts.
enum class FemReachStop { none, contact, joint_limit, rest_length_limit, newton_failed, cancelled };
const char* to_string(FemReachStop stop);

struct FemReachResult {
  FemReachStatus status = FemReachStatus::ok;
  FemReachStop stop_reason = FemReachStop::none;
  int nodes = 0, tets = 0;     // mesh size
  int contact_candidates = 0;  // node-triangle pairs of the self-contact (0 without it)
  double seconds = 0.0;        // wall time of the sweep (without meshing)
  int newton_iterations = 0;   // all Newton iterations of the sweep (failed attempts included)
  int solves = 0;              // equilibrium solves (sub-steps and retries included)
  int predictor_solves = 0;    // actuator-Jacobian evaluations (one factorisation each)
  int secant_predictions = 0;  // steps predicted from the last two equilibria
  // Fingertip stiffness of the straight finger (N/m), options.fingertip_stiffness: a force on
  // the nodes of the tip face (shared equally), normal to the palm-side face (the closing
  // direction), per mean displacement of those nodes along it, linearised at the equilibrium:
  // 1 / (w^T H^-1 w).
  // NaN when not computed.
  double fingertip_stiffness = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // mounting-face centre, gripper frame
  std::vector<FemReachStep> steps;                 // converged steps, the straight rest state first
  // On the reduced model (FemReachOptions::rom): rom_answer_report of the last step (the full
  // model's certificate) with "extrapolated" if any step left the training box; else null.
  nlohmann::json rom;

  // Area swept by the base-to-tip segment (m^2): the fan of triangles (base, tip_i, tip_i+1),
  // i.e. the exact swept area of the piecewise-linear tip path between the equilibria.
  double workspace = 0.0;

  // Against the 1-DOF kinematic model of the same design (see docs/reach.md):
  double max_path_distance = 0.0;     // m, largest distance of a FEM tip to the kinematic path
  double rms_path_distance = 0.0;     // m
  double max_reach_difference = 0.0;  // m, |reach_fem - reach_kin| at the same joint-1 angle
  double max_tip_offplane = 0.0;      // m, largest |y - y_base| of the tip (the model is planar)
  double final_joint1 = 0.0;          // rad, equivalent joint-1 angle at the last step

  std::vector<double> joint1() const;                // rad, per step
  std::vector<double> reach_values() const;          // m
  std::vector<Eigen::Vector2d> tip_path_xz() const;  // m, gripper (x, z)
};

// Reads the sweep keys of a study's "fem" object into OPTIONS (reach studies, design studies and
// the FEM refinement share them): steps, flexor_rest_length_end_m, tendon_stiffness_n_per_m,
// gravity, edge_length_m, element_order, tolerance (Newton, relative force residual, of the last
// equilibrium), intermediate_tolerance (of the others), self_contact (bool). Leaves other keys to
// the caller, who calls finish().
void read_fem_reach_options(JsonReader& reader, FemReachOptions& options);

// The sweep on a given mesh of DESIGN (finger frame, as mesh_finger returns it).
// Throws InputError for invalid options; a non-converging step ends the sweep with
// status "newton_failed" (the steps before it are kept).
FemReachResult fem_reach(const FingerDesign& design, const FingerMesh& mesh,
                         const FemReachOptions& options = {});
// Meshes DESIGN with options.meshing first (CGAL), then sweeps.
FemReachResult fem_reach(const FingerDesign& design, const FemReachOptions& options = {});

// Equivalent joint angles (rad, closing positive) of a deformed finger: each rigid segment's
// rotation in the finger's bending plane (2-D Procrustes fit of its nodes between the cutouts),
// joint i = rotation of segment i minus that of segment i - 1. REST and DEFORMED are N x 3 in
// the finger frame.
Eigen::Vector3d equivalent_joint_angles(const FingerDesign& design, const Eigen::MatrixXd& rest,
                                        const Eigen::MatrixXd& deformed);

// Distance (m) from POINT to the polyline PATH.
double distance_to_path(const Eigen::Vector2d& point, const std::vector<Eigen::Vector2d>& path);

}  // namespace softdrone
