#include "softdrone/study/grasp_study_model.hpp"

#include <cmath>
#include <limits>
#include <mutex>
#include <random>

#include "softdrone/grasp/grasp_rom.hpp"
#include "softdrone/grasp/grasp_spec.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/rom/finger_frame.hpp"
#include "softdrone/rom/reduced_model_file.hpp"

namespace softdrone {
namespace {

double outcome_code(GraspOutcome o) {
  switch (o) {
    case GraspOutcome::success:
      return 0.0;
    case GraspOutcome::miss:
      return 1.0;
    case GraspOutcome::knocked_away:
      return 2.0;
    case GraspOutcome::post_grasp_failure:
      return 3.0;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// A uniform offset in +-JITTER per axis for repeat R (the same for every other parameter).
Eigen::Vector3d repeat_offset(const StudySpec& spec, double repeat) {
  std::seed_seq seq{static_cast<std::uint32_t>(spec.grasp_seed & 0xffffffffu),
                    static_cast<std::uint32_t>(spec.grasp_seed >> 32),
                    static_cast<std::uint32_t>(std::llround(repeat))};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Vector3d d;
  for (int k = 0; k < 3; ++k) d[k] = spec.grasp_jitter_m[static_cast<std::size_t>(k)] * unit(rng);
  return d;
}

}  // namespace

std::shared_ptr<const ReducedModel> grasp_reduced_model_for(
    const std::vector<std::filesystem::path>& files, const FemScene& gripper) {
  const std::string finger = scene_body_fingerprint(gripper, 0);
  std::string trained;
  for (const auto& file : files) {
    auto model = std::make_shared<const ReducedModel>(read_reduced_model(file));
    if (model->fingerprint == finger) return model;
    trained += (trained.empty() ? "" : ", ") + file.string() + " (" + model->fingerprint + ")";
  }
  throw InputError(
      "grasp.rom: none of the study's reduced models was trained on this trial's "
      "finger (fingerprint " +
      finger + "; the models: " + trained +
      "): train one with softdrone rom train on the trial's scene");
}

std::shared_ptr<const ReducedModel> trial_reduced_model(const StudySpec& spec,
                                                        const FemScene& gripper) {
  if (!spec.grasp_roms.empty()) return grasp_reduced_model_for(spec.grasp_roms, gripper);
  const std::string choice = spec.grasp_rom_auto ? std::string(kAutoRom) : gripper.rom.string();
  if (choice.empty()) return nullptr;
  // The samples of a run share the cache: one trains a finger's model, the others then read it.
  static std::mutex training;
  const std::lock_guard<std::mutex> lock(training);
  return load_grasp_rom(choice, gripper, log_info).model;
}

GraspVariation grasp_sample_variation(const StudySpec& spec, const std::vector<double>& values,
                                      std::size_t* trial) {
  GraspVariation v;
  std::size_t chosen = 0;
  std::array<std::optional<double>, 3> start;
  for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
    const std::string& name = spec.parameters[j].name;
    const double x = values.at(j);
    if (name == "trial") chosen = static_cast<std::size_t>(std::llround(x));
    if (name == "start.x") start[0] = x;
    if (name == "start.y") start[1] = x;
    if (name == "start.z") start[2] = x;
    if (name == "grasp_speed_m_s") v.grasp_speed = x;
    if (name == "repeat") v.start_jitter = repeat_offset(spec, x);
    if (name == "gripper.youngs_modulus") v.youngs_modulus = x;
    if (name == "gripper.winch_speed_m_s") v.winch_speed = x;
  }
  if (start[0] || start[1] || start[2]) {
    // The axes not varied are resolved against the trial's own start in vary_grasp_trial: NaN
    // marks them.
    Eigen::Vector3d s;
    for (int k = 0; k < 3; ++k)
      s[k] = start[static_cast<std::size_t>(k)].value_or(std::numeric_limits<double>::quiet_NaN());
    v.start_offset = s;
  }
  if (trial) *trial = chosen;
  return v;
}

std::vector<double> grasp_study_metrics(const StudySpec& spec, const std::vector<double>& values,
                                        const Deadline& deadline, std::string* reason) {
  std::size_t trial = 0;
  const GraspVariation variation = grasp_sample_variation(spec, values, &trial);
  GraspTrialSpec t = vary_grasp_trial(
      load_grasp_trial_spec(spec.grasp_trials.at(trial), spec.grasp_meshes.get()), variation);
  if (!t.rigid) t.rom = trial_reduced_model(spec, t.gripper);
  t.cancel = [&deadline] { return deadline.expired(); };
  const GraspTrialResult r = run_grasp_trial(t);
  if (r.cancelled) throw DeadlineExceeded("the trial did not finish within the time limit");
  if (!r.gripper_converged) throw ComputationError(r.verdict.reason);
  if (reason) *reason = r.verdict.reason;
  std::vector<double> out;
  for (const StudyMetric& m : spec.metrics) {
    switch (m.kind) {
      case MetricKind::grasp_success:
        out.push_back(r.verdict.outcome == GraspOutcome::success ? 1.0 : 0.0);
        break;
      case MetricKind::post_grasp_failure:
        out.push_back(r.verdict.outcome == GraspOutcome::post_grasp_failure ? 1.0 : 0.0);
        break;
      case MetricKind::grasp_outcome:
        out.push_back(outcome_code(r.verdict.outcome));
        break;
      case MetricKind::object_lift:
        out.push_back(r.object_lift_m);
        break;
      case MetricKind::max_penetration:
        out.push_back(r.max_penetration_m);
        break;
      case MetricKind::max_contact_force:
        out.push_back(r.max_contact_force_N);
        break;
      case MetricKind::min_gap:
        out.push_back(r.min_gap_m);
        break;
      default:
        out.push_back(std::numeric_limits<double>::quiet_NaN());
    }
  }
  return out;
}

}  // namespace softdrone
