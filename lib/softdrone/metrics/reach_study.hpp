#pragma once
// Reach comparisons of several finger designs (thesis Fig. 3-4): the study file, the curves
// and the outputs (JSON, CSV, gnuplot PNGs) that `softdrone reach` writes. See docs/reach.md.
//
// Study file (JSON, SI units, paths relative to the file):
//   {"study": "reach", "description": "...",
//    "designs": [{"design": "../geometry/design2.json"},            // a design file, or
//                {"name": "x", "length_m": 0.2, "palm_width_m": 0.14, // plain parameters
//                 "mount_angle_deg": 45, "segment_ratios": [3.5, 2.5, 1.5, 1],
//                 "joint_ranges_deg": [90, 90, 30], "thickness_m": 0.025}],
//    "model": "kinematic" | "fem", "samples": 100, "joint1_max_deg": 180,
//    "contact_clearance_m": 0, "stop_at_contact": true,
//    "pose_fractions": [0, 0.25, 0.5, 0.75, 1], "report_joint1_deg": [0, 30, 60],
//    "fem": {"steps": 30, "flexor_rest_length_end_m": 0.15, "tendon_stiffness_n_per_m": 1e4,
//            "gravity": false, "edge_length_m": 0.004}}   // used when "model" is "fem"
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/metrics/fem_reach.hpp"
#include "softdrone/metrics/kinematic_reach.hpp"

namespace softdrone {

struct ReachDesign {
  std::string name;
  KinematicFinger finger;
  std::optional<FingerDesign> design;  // present when read from a design file (needed by FEM)
};

struct ReachStudy {
  std::filesystem::path source;  // empty when built from the command line
  std::string description;
  std::vector<ReachDesign> designs;
  std::string model = "kinematic";  // "kinematic" or "fem"
  KinematicReachOptions options;
  std::vector<double> pose_fractions{0.0, 0.25, 0.5, 0.75, 1.0};  // of the motion, for outlines
  std::vector<double> report_joint1{0.0, 0.5235987755982988, 1.0471975511965976};  // rad
  FemReachOptions fem;  // the FEM sweep, when model == "fem"
};

// A design file as a reach design. Throws InputError (file, field, range) if invalid.
ReachDesign load_reach_design(const std::filesystem::path& path);
// Reads and validates a study file; throws InputError naming the file and field.
ReachStudy load_reach_study(const std::filesystem::path& path);

struct ReachCurve {
  std::string model;                      // "kinematic" or "fem"
  std::vector<double> joint1;             // rad
  std::vector<double> reach;              // m
  std::vector<Eigen::Vector2d> tip_path;  // m, gripper (x, z) plane of finger 0
};

struct ReachEvaluation {
  const ReachDesign* design = nullptr;
  KinematicReachResult kinematic;
  std::optional<FemReachResult> fem;  // when study.model == "fem"
};

// Evaluates every design of STUDY with the kinematic model and, if study.model is "fem", the
// FEM sweep too (meshing each design; designs must then come from design files).
std::vector<ReachEvaluation> evaluate_reach_study(const ReachStudy& study);

// The reach at each of study.report_joint1 (null past the stop), m.
nlohmann::json reach_at_report_angles(const ReachEvaluation& evaluation, const ReachStudy& study);
// The `designs` list of the reach JSON (docs/reach.md).
nlohmann::json reach_designs_json(const std::vector<ReachEvaluation>& evaluations,
                                  const ReachStudy& study);

// The FEM sweep as a curve (joint 1 = the equivalent joint-1 angle).
ReachCurve fem_curve(const FemReachResult& fem);
// The JSON of one FEM sweep (docs/reach.md).
nlohmann::json fem_reach_json(const FemReachResult& fem);

// Writes reach_curves.csv, reach_vs_joint1.png, fingertip_paths.png and <name>_motion.png into
// DIR (each atomically). FEM sweeps and EXTRA_CURVES (optional, one list per evaluation) are
// drawn over the kinematic curves. Returns the written paths.
std::vector<std::filesystem::path> write_reach_outputs(
    const std::filesystem::path& dir, const std::vector<ReachEvaluation>& evaluations,
    const ReachStudy& study, const std::vector<std::vector<ReachCurve>>& extra_curves = {});

}  // namespace softdrone
