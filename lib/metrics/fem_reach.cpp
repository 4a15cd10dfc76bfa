#include "metrics/fem_reach.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "fem/equilibrium_solver.hpp"
#include "fem/fem_scene.hpp"
#include "fem/quadratic_body.hpp"
#include "io/input_error.hpp"
#include "io/log.hpp"
#include "mesh/cutout_faces.hpp"

namespace softdrone {
namespace {

// N x 3 positions as a node-major 3N vector.
Eigen::VectorXd flatten(const Eigen::MatrixXd& y) {
  Eigen::VectorXd v(3 * y.rows());
  for (Eigen::Index n = 0; n < y.rows(); ++n) v.segment<3>(3 * n) = y.row(n).transpose();
  return v;
}

double routed_length(const Eigen::MatrixXd& nodes, const std::vector<int>& path) {
  double length = 0.0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    length += (nodes.row(path[k + 1]) - nodes.row(path[k])).norm();
  }
  return length;
}

// The rigid parts of the four segments along x (finger frame): between the
// cutout openings.
std::array<std::pair<double, double>, 4> segment_spans(const FingerDesign& d) {
  std::array<std::pair<double, double>, 4> spans;
  double lo = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    spans[i] = {lo, d.joints[i].position - d.joints[i].half_width()};
    lo = d.joints[i].position + d.joints[i].half_width();
  }
  spans[3] = {lo, d.length};
  return spans;
}

// 1 / (w^T H^-1 w) at the last equilibrium of SOLVER (one body): w spreads a unit force equally
// over the TIPS nodes along the palm-side normal (finger-frame -z, placed by PLACEMENT).
double fingertip_stiffness(EquilibriumSolver& solver, const Eigen::Isometry3d& placement,
                           const std::vector<int>& tips) {
  const Eigen::Vector3d normal = placement.linear() * Eigen::Vector3d(0.0, 0.0, -1.0);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(solver.model(0).num_dofs());
  for (int t : tips) w.segment<3>(3 * t) = normal / static_cast<double>(tips.size());
  try {
    return 1.0 / w.dot(solver.solve_hessian(0, w).col(0));
  } catch (const ComputationError&) {
    throw ComputationError(
        "fingertip stiffness: the Hessian of the straight finger is not positive definite");
  }
}

}  // namespace

bool FemReachOptions::is_valid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (steps < 1) return fail("steps must be >= 1");
  if (!(tendon_stiffness > 0.0)) return fail("tendon_stiffness must be > 0 N/m");
  if (!(tendon_smoothing >= 0.0)) return fail("tendon_smoothing must be >= 0 m");
  if (!(pin_stiffness > 0.0)) return fail("pin_stiffness must be > 0 N/m");
  if (!(contact_clearance >= 0.0)) return fail("contact_clearance must be >= 0 m");
  if (max_step_halvings < 0 || max_step_halvings > 12) return fail("max_step_halvings in [0, 12]");
  std::string why;
  if (!material.is_valid(&why)) return fail("material: " + why);
  if (!solver.is_valid(&why)) return fail("solver: " + why);
  if (element_order != 1 && element_order != 2) return fail("element_order must be 1 or 2");
  if (!self_contact.is_valid(&why)) return fail("self_contact: " + why);
  if (!(intermediate_tolerance >= 0.0 && intermediate_tolerance < 1.0))
    return fail("intermediate_tolerance must be in [0, 1)");
  return true;
}

void read_fem_reach_options(JsonReader& reader, FemReachOptions& options) {
  options.steps = reader.integer_or("steps", options.steps, 1, 100000);
  options.flexor_rest_length_end = reader.number_or(
      "flexor_rest_length_end_m", options.flexor_rest_length_end, Range::non_negative());
  options.tendon_stiffness =
      reader.number_or("tendon_stiffness_n_per_m", options.tendon_stiffness, Range::positive());
  options.gravity = reader.boolean_or("gravity", options.gravity);
  options.meshing.edge_length =
      reader.number_or("edge_length_m", options.meshing.edge_length, Range::positive());
  options.element_order = reader.integer_or("element_order", options.element_order, 1, 2);
  options.solver.tolerance =
      reader.number_or("tolerance", options.solver.tolerance, Range::open(0.0, 1.0));
  options.intermediate_tolerance = reader.number_or(
      "intermediate_tolerance", options.intermediate_tolerance, Range{0.0, 1.0, false, true});
  options.self_contact.enabled = reader.boolean_or("self_contact", options.self_contact.enabled);
}

std::vector<double> FemReachResult::joint1() const {
  std::vector<double> out;
  for (const auto& s : steps) out.push_back(s.joint_angles[0]);
  return out;
}

std::vector<double> FemReachResult::reach_values() const {
  std::vector<double> out;
  for (const auto& s : steps) out.push_back(s.reach);
  return out;
}

std::vector<Eigen::Vector2d> FemReachResult::tip_path_xz() const {
  std::vector<Eigen::Vector2d> out;
  for (const auto& s : steps) out.emplace_back(s.tip.x(), s.tip.z());
  return out;
}

Eigen::Vector3d equivalent_joint_angles(const FingerDesign& design, const Eigen::MatrixXd& rest,
                                        const Eigen::MatrixXd& deformed) {
  const auto spans = segment_spans(design);
  std::array<double, 4> rotation{};
  for (std::size_t k = 0; k < 4; ++k) {
    Eigen::Vector2d rc = Eigen::Vector2d::Zero(), dc = Eigen::Vector2d::Zero();
    int count = 0;
    for (Eigen::Index n = 0; n < rest.rows(); ++n) {
      const double x = rest(n, 0);
      if (x < spans[k].first || x > spans[k].second) continue;
      rc += Eigen::Vector2d(rest(n, 0), rest(n, 2));
      dc += Eigen::Vector2d(deformed(n, 0), deformed(n, 2));
      ++count;
    }
    if (count < 3) throw ComputationError("equivalent joint angles: segment without nodes");
    rc /= count;
    dc /= count;
    double cross = 0.0, dot = 0.0;
    for (Eigen::Index n = 0; n < rest.rows(); ++n) {
      const double x = rest(n, 0);
      if (x < spans[k].first || x > spans[k].second) continue;
      const Eigen::Vector2d r = Eigen::Vector2d(rest(n, 0), rest(n, 2)) - rc;
      const Eigen::Vector2d d = Eigen::Vector2d(deformed(n, 0), deformed(n, 2)) - dc;
      cross += r.x() * d.y() - r.y() * d.x();
      dot += r.dot(d);
    }
    // Closing turns +x towards the palm side -z: a negative angle in (x, z).
    rotation[k] = -std::atan2(cross, dot);
  }
  return {rotation[1] - rotation[0], rotation[2] - rotation[1], rotation[3] - rotation[2]};
}

double distance_to_path(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& path) {
  if (path.empty()) return std::numeric_limits<double>::infinity();
  double best = (p - path.front()).norm();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Eigen::Vector2d a = path[k], ab = path[k + 1] - path[k];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return best;
}

FemReachResult fem_reach(const FingerDesign& design, const FemReachOptions& options) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("", "fem reach options", error);
  options.meshing.validate();
  return fem_reach(design, mesh_finger(design, options.meshing), options);
}

FemReachResult fem_reach(const FingerDesign& design, const FingerMesh& finger,
                         const FemReachOptions& options) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("", "fem reach options", error);
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Isometry3d placement = design.finger_placements().front();
  const Eigen::MatrixXd& rest_finger = finger.mesh.nodes;

  FemBody body;
  body.mesh = finger.mesh;
  for (Eigen::Index n = 0; n < rest_finger.rows(); ++n) {
    body.mesh.nodes.row(n) =
        (placement * Eigen::Vector3d(rest_finger.row(n).transpose())).transpose();
  }
  body.pins = finger.pins;
  body.fingertips = finger.fingertips;
  if (options.self_contact.enabled) body.contact_surfaces = find_cutout_faces(design, finger.mesh);
  const auto vertices = rest_finger.rows();  // 10-node tets append edge nodes after these
  double flexor_slack = 0.0, extensor_slack = 0.0;
  std::vector<int> flexor_index;
  for (const auto& t : finger.tendons) {
    Tendon tendon;
    tendon.nodes = t.nodes;
    tendon.stiffness = options.tendon_stiffness;
    tendon.smoothing = options.tendon_smoothing;
    tendon.group = t.side == TendonSide::flexor ? 0 : 1;
    const double length = routed_length(rest_finger, t.nodes);
    if (t.side == TendonSide::flexor) {
      flexor_slack = std::max(flexor_slack, length);
      flexor_index.push_back(static_cast<int>(body.tendons.size()));
    } else {
      extensor_slack = std::max(extensor_slack, length);
    }
    body.tendons.push_back(tendon);
  }
  if (flexor_index.empty())
    throw InputError(design.source, "tendons", "the mesh has no flexor tendon");
  // Strictly slack by 1 nm: at exactly its routed length round-off (the path is re-measured in
  // the placed frame) decides whether a flexor is taut, and a taut one adds its stiffness to the
  // straight finger's Hessian (Design 2's fingertip stiffness was 12.7 instead of 5.5 N/m).
  flexor_slack += 1e-9;
  if (body.fingertips.empty())
    throw InputError(design.source, "", "the mesh has no fingertip node");
  const double l_end = options.flexor_rest_length_end > 0.0 ? options.flexor_rest_length_end
                                                            : design.tendons.rest_length_min;
  if (!(l_end < flexor_slack)) {
    std::ostringstream msg;
    msg << "the end flexor rest length " << l_end << " m must be shorter than the slack length "
        << flexor_slack << " m (the routed length of the straight finger)";
    throw InputError(design.source, "tendons.rest_length_min_m", msg.str());
  }

  FemScene scene;
  scene.bodies.push_back(options.element_order == 2 ? quadratic_body(body) : std::move(body));
  scene.material = options.material;
  scene.pin_stiffness = options.pin_stiffness;
  scene.gravity = options.gravity ? Eigen::Vector3d(0.0, 0.0, -9.81) : Eigen::Vector3d::Zero();
  scene.num_groups = 2;
  scene.solver = options.solver;
  scene.self_contact = options.self_contact;
  EquilibriumSolver solver(scene);

  FemReachResult out;
  out.nodes = solver.model(0).num_nodes();
  out.tets = static_cast<int>(finger.mesh.tets.rows());
  if (const SelfContactEnergy* contact = solver.model(0).self_contact())
    out.contact_candidates = contact->num_elements();
  out.base = placement * Eigen::Vector3d(0.0, 0.0, 0.5 * design.thickness);
  // The extensors stay slack (1 m of extra rest length): only the flexors close
  // the finger.
  Eigen::VectorXd rest_lengths(2);
  rest_lengths << flexor_slack, extensor_slack + 1.0;
  const Eigen::Isometry3d inverse = placement.inverse();

  auto record = [&](double flexor_length) {
    FemReachStep step;
    step.flexor_rest_length = flexor_length;
    step.summary = solver.summary();
    const Eigen::MatrixXd tips = solver.fingertip_positions();
    step.tip = tips.colwise().mean().transpose();
    step.reach = (step.tip - out.base).norm();
    const Eigen::MatrixXd y = solver.positions();
    const Eigen::VectorXd yv = flatten(y);
    step.min_volume_ratio = solver.model(0).min_volume_ratio(yv);
    if (const SelfContactEnergy* contact = solver.model(0).self_contact()) {
      const SelfContactState state = contact->state(yv);
      step.contact_pairs = state.active_pairs;
      step.contact_min_distance = state.min_distance;
    }
    Eigen::MatrixXd deformed(vertices, 3);
    for (Eigen::Index n = 0; n < vertices; ++n) {
      deformed.row(n) = (inverse * Eigen::Vector3d(y.row(n).transpose())).transpose();
    }
    step.joint_angles = equivalent_joint_angles(design, rest_finger, deformed);
    const Eigen::VectorXd tension = solver.tendon_tensions();
    for (int i : flexor_index)
      step.flexor_tension += tension[i] / static_cast<double>(flexor_index.size());
    out.steps.push_back(step);
  };

  // Intermediate equilibria to options.intermediate_tolerance, the last one (and the straight
  // finger) to options.solver.tolerance.
  auto set_tolerance = [&](bool final_point) {
    NewtonOptions o = options.solver;
    if (!final_point && options.intermediate_tolerance > 0.0)
      o.tolerance = std::max(options.intermediate_tolerance, options.solver.tolerance);
    if (o.tolerance != solver.options().tolerance) solver.set_options(o);
  };
  // Every equilibrium solve of the sweep goes through here (counts, cancellation).
  SolveSummary summary;
  auto solve = [&](const Eigen::MatrixXd* guess) {
    if (options.cancelled && options.cancelled()) return false;
    summary = solver.solve(rest_lengths, Eigen::Isometry3d::Identity(), guess);
    ++out.solves;
    out.newton_iterations += summary.iterations;
    return true;
  };
  auto cancel = [&] {
    out.status = "cancelled";
    out.stop_reason = "cancelled";
  };
  if (!solve(nullptr)) {
    cancel();
    return out;
  }
  if (!summary.converged()) {
    out.status = "newton_failed";
    out.stop_reason = "newton_failed";
    log_info("fem reach: the straight finger did not converge: " + summary.report());
    return out;
  }
  record(flexor_slack);
  out.steps.back().newton_iterations = summary.iterations;
  if (options.fingertip_stiffness) {
    // The force acts on the whole tip face (x = length in the finger frame), not on the single
    // fingertip node the mesher marks: a point load on one node of a linear tet mesh has no
    // mesh-independent stiffness (the local indentation grows as the mesh is refined).
    // With 10-node tets the face's edge nodes share the force too.
    const Eigen::MatrixXd rest = solver.rest_positions();
    std::vector<int> face;
    for (Eigen::Index n = 0; n < rest.rows(); ++n)
      if ((inverse * Eigen::Vector3d(rest.row(n).transpose())).x() >= design.length - 1e-6)
        face.push_back(static_cast<int>(n));
    if (face.empty()) face = finger.fingertips;
    out.fingertip_stiffness = fingertip_stiffness(solver, placement, face);
  }
  out.stop_reason = "rest_length_limit";
  Eigen::MatrixXd warm = solver.positions();
  // dY/dl of the flexor group at WARM (N x 3); empty when unavailable (a slack flexor has zero
  // sensitivity, thesis (6.20) with dsigma/dgamma = 0, so the first step from slack has none).
  Eigen::MatrixXd tangent;
  double current = flexor_slack;  // flexor rest length of WARM
  Eigen::MatrixXd previous;       // the equilibrium before WARM, at flexor length PREVIOUS_LENGTH
  double previous_length = 0.0;
  auto update_tangent = [&] {
    tangent.resize(0, 0);
    if (!options.tangent_predictor) return;
    if (options.secant_predictor && previous.size() > 0) {
      tangent = (warm - previous) / (current - previous_length);
      ++out.secant_predictions;
      return;
    }
    try {
      const Eigen::VectorXd j = solver.actuator_jacobian().col(0);
      ++out.predictor_solves;
      if (j.lpNorm<Eigen::Infinity>() > 0.0) {
        tangent = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
            j.data(), j.size() / 3, 3);
      }
    } catch (const ComputationError&) {
      // Not a strict minimum: fall back to the plain warm start.
    }
  };
  bool cancelled = false;
  for (int i = 1; i <= options.steps && !cancelled; ++i) {
    const double target = flexor_slack + (l_end - flexor_slack) * i / options.steps;
    set_tolerance(i == options.steps);
    bool ok = false;
    const int iterations_before = out.newton_iterations;
    // Continuation: each sub-step starts from the predictor Y + dY/dl dl (or the last
    // equilibrium); a failed step is split in halves.
    for (int halvings = 0; halvings <= options.max_step_halvings && !ok && !cancelled; ++halvings) {
      const int parts = 1 << halvings;
      Eigen::MatrixXd guess = warm;
      const Eigen::MatrixXd step_tangent = tangent;
      double from = current;
      ok = true;
      for (int p = 1; p <= parts; ++p) {
        rest_lengths[0] = current + (target - current) * p / parts;
        bool solved = false;
        if (step_tangent.size() > 0) {
          const Eigen::MatrixXd predicted = guess + step_tangent * (rest_lengths[0] - from);
          if (!solve(&predicted)) {
            cancelled = true;
            break;
          }
          // An inverted prediction (a long step near a closing cutout) is retried from GUESS.
          solved = summary.status != SolveStatus::inverted_input;
        }
        if (!solved && !solve(&guess)) {
          cancelled = true;
          break;
        }
        if (!summary.converged()) {
          ok = false;
          break;
        }
        guess = solver.positions();
        from = rest_lengths[0];
      }
      ok = ok && !cancelled;
      if (ok) {
        previous = warm;
        previous_length = current;
        warm = guess;
      }
    }
    if (cancelled) {
      cancel();
      break;
    }
    if (!ok) {
      out.status = "newton_failed";
      out.stop_reason = "newton_failed";
      log_info("fem reach: step " + std::to_string(i) + " did not converge: " + summary.report());
      break;
    }
    current = target;
    record(target);
    out.steps.back().newton_iterations = out.newton_iterations - iterations_before;
    if (options.verbose) {
      std::ostringstream msg;
      msg << "fem reach: step " << i << "/" << options.steps << " flexor " << target
          << " m, joint 1 " << out.steps.back().joint_angles[0] * 180.0 / 3.141592653589793
          << " deg, " << out.steps.back().newton_iterations << " Newton iterations, "
          << out.steps.back().contact_pairs << " contact pairs (closest "
          << out.steps.back().contact_min_distance * 1e3 << " mm), min det F "
          << out.steps.back().min_volume_ratio << ", " << summary.report();
      log_info(msg.str());
    }
    std::string stop;
    if (options.stop_at_contact && out.steps.back().tip.x() <= options.contact_clearance)
      stop = "contact";
    // Without self-contact, once a cutout's faces meet (equivalent angle = wedge angle) the model
    // is no longer the finger (and the tendon span across the closed gap degenerates).
    if (stop.empty() && solver.model(0).self_contact() == nullptr)
      for (std::size_t j = 0; j < 3; ++j)
        if (out.steps.back().joint_angles[static_cast<Eigen::Index>(j)] >=
            design.joints[j].wedge_angle)
          stop = "joint_limit";
    if (!stop.empty()) {
      out.stop_reason = stop;
      // The last equilibrium of the sweep is always solved to the full tolerance.
      if (solver.options().tolerance != options.solver.tolerance) {
        set_tolerance(true);
        if (solve(&warm) && summary.converged()) {
          out.steps.pop_back();
          record(target);
          out.steps.back().newton_iterations = out.newton_iterations - iterations_before;
        }
      }
      break;
    }
    if (i < options.steps) update_tangent();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Against the 1-DOF model over its whole range (no stop, so the paths can be
  // compared).
  const KinematicFinger kin = kinematic_finger(design);
  KinematicReachOptions ko;
  ko.samples = 2001;
  ko.stop_at_contact = false;
  const auto k = kinematic_reach(kin, ko);
  for (std::size_t i = 0; i + 1 < out.steps.size(); ++i) {
    const Eigen::Vector2d a(out.steps[i].tip.x() - out.base.x(),
                            out.steps[i].tip.z() - out.base.z());
    const Eigen::Vector2d b(out.steps[i + 1].tip.x() - out.base.x(),
                            out.steps[i + 1].tip.z() - out.base.z());
    out.workspace += 0.5 * (a.x() * b.y() - a.y() * b.x());
  }
  out.workspace = std::abs(out.workspace);
  double sum2 = 0.0;
  for (const auto& s : out.steps) {
    const double d = distance_to_path({s.tip.x(), s.tip.z()}, k.tip_path);
    out.max_path_distance = std::max(out.max_path_distance, d);
    sum2 += d * d;
    const double sv = std::clamp(s.joint_angles[0] / kin.joint_ranges[0], 0.0, 1.0);
    out.max_reach_difference =
        std::max(out.max_reach_difference, std::abs(s.reach - reach_at(kin, sv)));
    out.max_tip_offplane = std::max(out.max_tip_offplane, std::abs(s.tip.y() - out.base.y()));
  }
  out.rms_path_distance =
      out.steps.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(out.steps.size()));
  out.final_joint1 = out.steps.empty() ? 0.0 : out.steps.back().joint_angles[0];
  return out;
}

}  // namespace softdrone
