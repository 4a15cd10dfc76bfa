#pragma once
// The FEM model of design studies and of the optimizer's FEM refinement (issue 6): each design
// is meshed by the CGAL mesher (lib/softdrone/mesh) and its flexors are swept from slack by the FEM
// reach continuation of lib/softdrone/metrics (thesis Sec. 3.2.1, the FEM counterpart of the 1-DOF
// model), with the design's material. A design that cannot be meshed or whose straight or first
// closing equilibrium does not converge throws InfeasibleDesign with the reason; the sweep polls
// the per-evaluation deadline between equilibria.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "softdrone/metrics/fem_reach.hpp"
#include "softdrone/study/study_evaluator.hpp"
#include "softdrone/study/study_spec.hpp"

namespace softdrone {

// Meshes DESIGN with OPTIONS.meshing and sweeps it with OPTIONS (material from DESIGN). DEADLINE
// may be null. Throws InfeasibleDesign (meshing failed, fewer than two equilibria) or
// DeadlineExceeded.
FemReachResult fem_design_sweep(const StudyDesign& design, FemReachOptions options,
                                const Deadline* deadline);

// Reach (m) at joint-1 angle ANGLE (rad) of a sweep, linear between equilibria; NaN past the
// last equilibrium (the sweep stopped before the finger got there).
double fem_reach_at_joint1(const FemReachResult& sweep, double angle);

// The study model: SPEC.metrics of DESIGN from one sweep with SPEC.fem. workspace_m2 = area swept
// by base-to-tip until the sweep stops; closing_angle_deg = equivalent joint-1 angle there;
// closing_tension_n = mean flexor tension there; fingertip_stiffness_n_per_m = the straight
// finger's (FemReachResult::fingertip_stiffness); reach_<a>deg_m at the equivalent joint-1
// angle a; longest_rigid_segment_m and tendon_force_proxy_per_m are geometric (as kinematic).
std::vector<double> fem_study_metrics(const StudySpec& spec, const StudyDesign& design,
                                      const Deadline& deadline);

// The FEM refinement's options: the sweep keys of read_fem_reach_options and "objective":
// "workspace_m2" (default) or "reach_m" with "joint1_deg". InputError names FILE and the field.
struct FemObjectiveOptions {
  FemReachOptions sweep;
  bool reach = false;       // false: workspace_m2
  double joint1_deg = 0.0;  // reach_m only
};
FemObjectiveOptions read_fem_objective_options(const nlohmann::json& options,
                                               const std::filesystem::path& file = "");

// The FEM refinement objective (maximised) of DESIGN under OPTIONS (read_fem_objective_options);
// NaN if the design cannot be meshed or solved.
double fem_design_objective(const StudyDesign& design, const nlohmann::json& options);

}  // namespace softdrone
