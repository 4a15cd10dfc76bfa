#include "softdrone/study/fem_study_model.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "softdrone/io/input_error.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/io/units.hpp"
#include "softdrone/mesh/cgal_finger_mesher.hpp"
#include "softdrone/metrics/kinematic_reach.hpp"

namespace softdrone {
namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

FemReachResult fem_design_sweep(const StudyDesign& design, FemReachOptions options,
                                const Deadline* deadline) {
  options.material.youngs_modulus = design.material.youngs_modulus;
  options.material.poisson_ratio = design.material.poisson_ratio;
  options.material.density = design.material.density;
  if (deadline != nullptr) options.cancelled = [deadline] { return deadline->expired(); };
  FingerMesh mesh;
  try {
    mesh = mesh_finger(design.finger, options.meshing);
  } catch (const ComputationError& e) {
    throw InfeasibleDesign(std::string("cannot be meshed: ") + e.what());
  }
  if (deadline != nullptr && deadline->expired())
    throw DeadlineExceeded("meshing finished after the time limit");
  FemReachResult r = fem_reach(design.finger, mesh, options);
  if (r.status == FemReachStatus::cancelled) {
    throw DeadlineExceeded("the FEM sweep reached the time limit after " +
                           std::to_string(r.steps.size()) + " equilibria");
  }
  // The straight finger and at least one closing step: otherwise there is nothing to measure.
  if (r.steps.size() < 2) {
    throw InfeasibleDesign("cannot be solved: the FEM sweep " +
                           std::string(r.steps.empty() ? "found no straight equilibrium"
                                                       : "did not converge in its first step") +
                           " (" + to_string(r.stop_reason) + ")");
  }
  return r;
}

double fem_reach_at_joint1(const FemReachResult& sweep, double angle) {
  const auto& s = sweep.steps;
  if (s.empty() || angle > s.back().joint_angles[0] + 1e-12) return kNaN;
  if (angle <= s.front().joint_angles[0]) return s.front().reach;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const double a = s[i].joint_angles[0], b = s[i + 1].joint_angles[0];
    if (angle <= b && b > a) {
      const double t = (angle - a) / (b - a);
      return s[i].reach + t * (s[i + 1].reach - s[i].reach);
    }
  }
  return s.back().reach;
}

std::vector<double> fem_study_metrics(const StudySpec& spec, const StudyDesign& design,
                                      const Deadline& deadline) {
  FemReachOptions options = spec.fem;
  for (const auto& m : spec.metrics)
    options.fingertip_stiffness =
        options.fingertip_stiffness || m.kind == MetricKind::fingertip_stiffness;
  const FemReachResult r = fem_design_sweep(design, options, &deadline);
  const KinematicReachResult k = kinematic_reach(kinematic_finger(design.finger));
  std::vector<double> values;
  values.reserve(spec.metrics.size());
  for (const auto& m : spec.metrics) {
    switch (m.kind) {
      case MetricKind::workspace:
        values.push_back(r.workspace);
        break;
      case MetricKind::longest_rigid_segment:
        values.push_back(k.longest_rigid_segment);
        break;
      case MetricKind::tendon_force_proxy:  // Sec. 3.2.1, as the kinematic model
        values.push_back(1.0 / k.metacarpal_length);
        break;
      case MetricKind::closing_angle:
        values.push_back(r.final_joint1 / kDeg);
        break;
      case MetricKind::reach_at:
        values.push_back(fem_reach_at_joint1(r, m.angle_deg * kDeg));
        break;
      case MetricKind::fingertip_stiffness:
        values.push_back(r.fingertip_stiffness);
        break;
      case MetricKind::closing_tension:
        values.push_back(r.steps.back().flexor_tension);
        break;
      default:  // the grasp model's metrics (a grasp study never asks the FEM model)
        values.push_back(std::numeric_limits<double>::quiet_NaN());
    }
  }
  return values;
}

FemObjectiveOptions read_fem_objective_options(const nlohmann::json& options,
                                               const std::filesystem::path& file) {
  FemObjectiveOptions o;
  if (options.is_null()) return o;
  JsonReader reader(options, file, "fem_refinement.options");
  read_fem_reach_options(reader, o.sweep);
  o.reach = reader.one_of_or("objective", "workspace_m2", {"workspace_m2", "reach_m"}) == "reach_m";
  if (o.reach) o.joint1_deg = reader.number("joint1_deg", Range::open(0.0, 180.0));
  reader.finish();
  return o;
}

double fem_design_objective(const StudyDesign& design, const nlohmann::json& options) {
  const FemObjectiveOptions o = read_fem_objective_options(options);
  try {
    const FemReachResult r = fem_design_sweep(design, o.sweep, nullptr);
    return o.reach ? fem_reach_at_joint1(r, o.joint1_deg * kDeg) : r.workspace;
  } catch (const InfeasibleDesign&) {
    return kNaN;  // cannot be meshed, or the sweep did not start
  } catch (const ComputationError&) {
    return kNaN;
  }
}

}  // namespace softdrone
