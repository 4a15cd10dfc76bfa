#pragma once
// A design study file (JSON, strict): what to vary, how to sample it, which model evaluates a
// design and which metrics each result row records. See docs/study.md for the format.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/metrics/fem_reach.hpp"
#include "softdrone/scene/finger_mesh_cache.hpp"
#include "softdrone/study/design_parameters.hpp"

namespace softdrone {

enum class SamplingMethod { grid, latin_hypercube, sobol };
enum class StudyModel {
  kinematic,  // the thesis' 1-DOF chain (Sec. 3.2.1 footnote), lib/softdrone/metrics
  fem,        // quasi-static FEM of the meshed finger
  synthetic,  // a closed-form stand-in for tests of the runner (no physics)
  grasp       // dynamic grasp trials (lib/softdrone/grasp; thesis Sec. 4.1, Figs. 4-3 to 4-5)
};

// A varied parameter: either explicit levels, or a range [min, max] (with a level count for
// grids; LHS and Sobol sample the range continuously, or pick among explicit levels).
struct StudyParameter {
  std::string name;
  std::vector<double> levels;  // explicit or evenly spaced; empty for a continuous range
  double min = 0.0;
  double max = 0.0;
};

// A recorded metric: a column of the result table.
enum class MetricKind {
  reach_at,               // reach (m) at a joint-1 angle (the angle is a parameter)
  workspace,              // area swept by the base-to-fingertip segment (m^2)
  longest_rigid_segment,  // adaptability indicator (m), smaller is more adaptable
  tendon_force_proxy,     // 1 / metacarpal length (1/m): larger needs more tendon force
  closing_angle,          // joint-1 angle where the motion stops (contact or limits), deg
  fingertip_stiffness,    // FEM: fingertip force per displacement, N/m
  closing_tension,        // FEM: flexor tension needed to close the finger, N
  // grasp model (study/grasp_study_model.hpp)
  grasp_success,       // 1 if the trial's outcome is success, else 0
  post_grasp_failure,  // 1 if it is a post-grasp failure, else 0
  grasp_outcome,       // 0 success, 1 miss, 2 knocked away, 3 post-grasp failure
  object_lift,         // m, the object's rise at the end
  max_penetration,     // m
  max_contact_force,   // N
  min_gap              // m, the closest any contact came
};

struct StudyMetric {
  MetricKind kind = MetricKind::workspace;
  double angle_deg = 0.0;  // reach_at only
  std::string column;      // the table column name
};

struct StudySpec {
  std::string name;
  std::filesystem::path file;         // the study file
  std::filesystem::path base_design;  // resolved path (none for the grasp model)
  StudyDesign base;                   // the base design (loaded) and material
  StudyModel model = StudyModel::kinematic;
  std::vector<StudyParameter> parameters;
  SamplingMethod sampling = SamplingMethod::grid;
  int sample_count = 0;    // LHS / Sobol; grids: the product of the level counts
  std::uint64_t seed = 0;  // LHS / Sobol
  std::vector<StudyMetric> metrics;
  int reach_samples = 100;      // kinematic: samples of each reach curve
  double joint1_max_deg = 0.0;  // kinematic: stop angle override (0: contact / joint limits)
  // fem: the flexor sweep of each design (lib/softdrone/metrics FEM reach; the study's "fem"
  // object) and its mesh (edge_length_m); the material comes from the design
  // (StudyDesign::material).
  FemReachOptions fem;
  double time_limit_s = 60.0;  // per evaluation
  // grasp: the trial files (the parameter "trial" picks one by index; one file: no parameter
  // needed), the random start offsets of the parameter "repeat" (uniform in +-jitter per
  // axis, seeded by the seed and the repeat number, so every grasp speed and gripper sees the
  // same offsets), and the fingers' reduced models for soft trials (empty: the full FEM; each
  // soft trial uses the one trained on its finger, so a study of two moduli lists two).
  std::vector<std::filesystem::path> grasp_trials;
  std::array<double, 3> grasp_jitter_m{0.0, 0.0, 0.0};
  std::uint64_t grasp_seed = 0;
  std::vector<std::filesystem::path> grasp_roms;
  // "rom": "auto": each soft trial on its finger's grasp model (grasp_rom.hpp), trained once.
  // Neither: a trial's own gripper.rom, else the full FEM.
  bool grasp_rom_auto = false;
  // The trials' finger meshes, shared by the samples of one run (meshing is deterministic, so
  // every trial of a design gets the same mesh without meshing it again).
  std::shared_ptr<FingerMeshCache> grasp_meshes = std::make_shared<FingerMeshCache>();
  // synthetic model only (tests): sleep per evaluation, and samples that fail or hang.
  double synthetic_delay_s = 0.0;
  std::vector<long long> synthetic_hang;
  // Summary options: the heat map axes and value, the Pareto pair, the reference designs.
  std::string heat_x, heat_y, heat_value;
  std::string pareto_maximize, pareto_minimize;
  // grasp: the outcome map's axes and panel parameter (one map per level; empty: one map), and
  // the outcome rates' bar axis and group parameter (study/grasp_summary.hpp).
  std::string outcome_x, outcome_y, outcome_panels;
  std::string rates_x, rates_group;
  std::vector<std::filesystem::path> reference_designs;
  std::string fingerprint;  // FNV-1a hash of the study content and the base design's content
  std::string source_json;  // the study file's JSON (stored in result tables)
  // sample_count by #parameters: the parameter values of every sample, in index order.
  std::vector<std::vector<double>> samples;

  std::vector<std::string> parameter_names() const;
  std::vector<std::string> metric_columns() const;
};

// Reads and validates a study file; InputError names the file, field and allowed range.
StudySpec load_study(const std::filesystem::path& path);
// The same from already-parsed JSON (as stored in a result table); FILE resolves relative paths.
StudySpec load_study_json(const nlohmann::json& json, const std::filesystem::path& file);
// A grasp study's soft trials on the reduced models FILES instead of the study's "rom" (each
// trial takes the one trained on its finger), or FILES = {"auto"}: each finger's grasp model
// (grasp_rom.hpp); the fingerprint then covers the files' contents (or "auto"), so a table is
// resumed only with the same models. InputError for another model or a missing file.
void use_grasp_roms(StudySpec& spec, const std::vector<std::filesystem::path>& files);

const char* to_string(StudyModel model);
const char* to_string(SamplingMethod method);

}  // namespace softdrone
