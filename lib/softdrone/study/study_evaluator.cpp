#include "softdrone/study/study_evaluator.hpp"

#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <thread>

#include "softdrone/io/input_error.hpp"
#include "softdrone/io/units.hpp"
#include "softdrone/metrics/kinematic_reach.hpp"
#include "softdrone/study/fem_study_model.hpp"
#include "softdrone/study/grasp_study_model.hpp"

namespace softdrone {
namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::mutex g_fem_mutex;
FemStudyModel g_fem_model = fem_study_metrics;

// The reason without the base design's path, so that rows do not depend on where the study
// ran (shards from different machines merge).
std::string build_reason(const InputError& e) {
  std::string what = e.what();
  const std::string prefix = e.file().empty() ? "" : e.file() + ": ";
  if (!prefix.empty() && what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
  return "cannot be built: " + what;
}

std::vector<double> kinematic_metrics(const StudySpec& spec, const StudyDesign& design) {
  const KinematicFinger finger = kinematic_finger(design.finger);
  KinematicReachOptions options;
  options.samples = spec.reach_samples;
  if (spec.joint1_max_deg > 0.0) options.joint1_max = spec.joint1_max_deg * kDeg;
  const KinematicReachResult r = kinematic_reach(finger, options);
  std::vector<double> values;
  values.reserve(spec.metrics.size());
  for (const auto& m : spec.metrics) {
    switch (m.kind) {
      case MetricKind::workspace:
        values.push_back(r.workspace);
        break;
      case MetricKind::longest_rigid_segment:
        values.push_back(r.longest_rigid_segment);
        break;
      // Sec. 3.2.1: a longer metacarpal (palm / 2 + first segment) needs less tendon force.
      case MetricKind::tendon_force_proxy:
        values.push_back(1.0 / r.metacarpal_length);
        break;
      case MetricKind::closing_angle:
        values.push_back(r.stop_joint1 / kDeg);
        break;
      case MetricKind::reach_at:
        // Beyond the stop (contact or joint limits) the finger never gets there: NaN.
        values.push_back(m.angle_deg * kDeg <= r.stop_joint1 + 1e-12
                             ? reach_at_joint1(finger, m.angle_deg * kDeg)
                             : kNaN);
        break;
      default:  // FEM and grasp metrics
        values.push_back(kNaN);
    }
  }
  return values;
}

// A closed-form stand-in with the runner's contract (tests only): metric k of a design is
// sum_j (k + 1) (j + 1) x_j over the varied parameter values x.
std::vector<double> synthetic_metrics(const StudySpec& spec, const StudyDesign& design,
                                      long long index, const Deadline& deadline) {
  if (spec.synthetic_delay_s > 0.0) {
    std::this_thread::sleep_for(std::chrono::duration<double>(spec.synthetic_delay_s));
  }
  for (long long h : spec.synthetic_hang) {
    if (h != index) continue;
    while (!deadline.expired()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    throw DeadlineExceeded("did not finish within the time limit");
  }
  std::vector<double> values;
  for (std::size_t k = 0; k < spec.metrics.size(); ++k) {
    double v = 0.0;
    for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
      v +=
          static_cast<double>((k + 1) * (j + 1)) * parameter_value(design, spec.parameters[j].name);
    }
    values.push_back(v);
  }
  return values;
}
// A grasp trial's row: as evaluate_design's, but the sample's values vary the trial.
Evaluation evaluate_grasp_sample(const StudySpec& spec, long long index, const Deadline& deadline) {
  Evaluation out;
  try {
    out.metrics = grasp_study_metrics(spec, spec.samples.at(static_cast<std::size_t>(index)),
                                      deadline, &out.reason);
  } catch (const DeadlineExceeded& e) {
    out = {RowStatus::timeout, std::string("timeout: ") + e.what(), {}};
  } catch (const InputError& e) {
    out = {RowStatus::infeasible, build_reason(e), {}};
  } catch (const std::exception& e) {
    out = {RowStatus::failed, std::string("cannot be simulated: ") + e.what(), {}};
  }
  if (out.status != RowStatus::ok) out.metrics.assign(spec.metrics.size(), kNaN);
  return out;
}

}  // namespace

Deadline Deadline::after(double seconds) {
  Deadline d;
  const auto now = std::chrono::steady_clock::now();
  if (std::isfinite(seconds) && seconds < 1e9) {
    d.at = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(seconds));
  }
  return d;
}

void set_fem_study_model(FemStudyModel model) {
  std::lock_guard<std::mutex> lock(g_fem_mutex);
  g_fem_model = std::move(model);
}

bool has_fem_study_model() {
  std::lock_guard<std::mutex> lock(g_fem_mutex);
  return static_cast<bool>(g_fem_model);
}

Evaluation evaluate_design(const StudySpec& spec, const StudyDesign& design, long long index,
                           const Deadline& deadline) {
  Evaluation out;
  try {
    switch (spec.model) {
      case StudyModel::kinematic:
        out.metrics = kinematic_metrics(spec, design);
        break;
      case StudyModel::synthetic:
        out.metrics = synthetic_metrics(spec, design, index, deadline);
        break;
      case StudyModel::grasp:
        throw InputError("the grasp model evaluates samples (trial parameters), not designs");
      case StudyModel::fem: {
        FemStudyModel model;
        {
          std::lock_guard<std::mutex> lock(g_fem_mutex);
          model = g_fem_model;
        }
        if (!model) throw ComputationError("the FEM study model is not available in this build");
        out.metrics = model(spec, design, deadline);
        break;
      }
    }
    if (deadline.expired()) {
      out.status = RowStatus::timeout;
      out.reason = "finished after the time limit of " + std::to_string(spec.time_limit_s) + " s";
      out.metrics.assign(spec.metrics.size(), kNaN);
    }
  } catch (const DeadlineExceeded& e) {
    out = {RowStatus::timeout, std::string("timeout: ") + e.what(), {}};
  } catch (const InputError& e) {
    out = {RowStatus::infeasible, build_reason(e), {}};
  } catch (const InfeasibleDesign& e) {
    out = {RowStatus::infeasible, e.what(), {}};
  } catch (const std::exception& e) {
    out = {RowStatus::failed, std::string("cannot be solved: ") + e.what(), {}};
  }
  if (out.status != RowStatus::ok) out.metrics.assign(spec.metrics.size(), kNaN);
  return out;
}

Evaluation evaluate_sample(const StudySpec& spec, long long index, const Deadline& deadline) {
  if (spec.model == StudyModel::grasp) return evaluate_grasp_sample(spec, index, deadline);
  StudyDesign design;
  try {
    design = apply_parameters(spec.base, spec.parameter_names(),
                              spec.samples.at(static_cast<std::size_t>(index)));
  } catch (const InputError& e) {
    Evaluation out;
    out.status = RowStatus::infeasible;
    out.reason = build_reason(e);
    out.metrics.assign(spec.metrics.size(), kNaN);
    return out;
  }
  return evaluate_design(spec, design, index, deadline);
}

}  // namespace softdrone
