#include "softdrone/metrics/fem_reach.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/fem/quadratic_body.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/mesh/cutout_faces.hpp"
#include "softdrone/rom/reduced_scene.hpp"
#include "softdrone/rom/rom_choice.hpp"
#include "softdrone/rom/rom_report.hpp"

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

const char* to_string(FemReachStatus status) {
  switch (status) {
    case FemReachStatus::ok:
      return "ok";
    case FemReachStatus::newton_failed:
      return "newton_failed";
    case FemReachStatus::cancelled:
      return "cancelled";
  }
  return "unknown";
}

const char* to_string(FemReachStop stop) {
  switch (stop) {
    case FemReachStop::none:
      return "none";
    case FemReachStop::contact:
      return "contact";
    case FemReachStop::joint_limit:
      return "joint_limit";
    case FemReachStop::rest_length_limit:
      return "rest_length_limit";
    case FemReachStop::newton_failed:
      return "newton_failed";
    case FemReachStop::cancelled:
      return "cancelled";
  }
  return "unknown";
}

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
  if (!rom.empty() && fingertip_stiffness)
    return fail("fingertip_stiffness needs the full FEM (no rom)");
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
  if (reader.has("rom")) options.rom = reader.path_or_keyword("rom", "auto").string();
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

namespace {

// The finger of a sweep: one body placed on the palm, its tendons in two groups (flexors 0,
// extensors 1) and the rest lengths at which each group is just slack.
struct SweepBody {
  FemBody body;
  std::vector<int> flexors;     // indices into body.tendons
  double flexor_slack = 0.0;    // m: the longest flexor's routed length, + 1 nm
  double extensor_slack = 0.0;  // m
};

SweepBody make_sweep_body(const FingerDesign& design, const FingerMesh& finger,
                          const FemReachOptions& options, const Eigen::Isometry3d& placement) {
  SweepBody out;
  FemBody& body = out.body;
  body.mesh = finger.mesh;
  for (Eigen::Index n = 0; n < finger.mesh.nodes.rows(); ++n)
    body.mesh.nodes.row(n) =
        (placement * Eigen::Vector3d(finger.mesh.nodes.row(n).transpose())).transpose();
  body.pins = finger.pins;
  body.fingertips = finger.fingertips;
  body.frame = placement;  // the finger as meshed, in its own frame (its reduced model's)
  body.frame_nodes = finger.mesh.nodes;
  if (options.self_contact.enabled) body.contact_surfaces = find_cutout_faces(design, finger.mesh);
  for (const auto& t : finger.tendons) {
    Tendon tendon;
    tendon.nodes = t.nodes;
    tendon.stiffness = options.tendon_stiffness;
    tendon.smoothing = options.tendon_smoothing;
    tendon.group = t.side == TendonSide::flexor ? 0 : 1;
    const double length = routed_length(finger.mesh.nodes, t.nodes);
    if (t.side == TendonSide::flexor) {
      out.flexor_slack = std::max(out.flexor_slack, length);
      out.flexors.push_back(static_cast<int>(body.tendons.size()));
    } else {
      out.extensor_slack = std::max(out.extensor_slack, length);
    }
    body.tendons.push_back(tendon);
  }
  if (out.flexors.empty())
    throw InputError(design.source, "tendons", "the mesh has no flexor tendon");
  // Strictly slack by 1 nm: at exactly its routed length round-off (the path is re-measured in
  // the placed frame) decides whether a flexor is taut, and a taut one adds its stiffness to the
  // straight finger's Hessian (Design 2's fingertip stiffness was 12.7 instead of 5.5 N/m).
  out.flexor_slack += 1e-9;
  if (body.fingertips.empty())
    throw InputError(design.source, "", "the mesh has no fingertip node");
  return out;
}

FemScene make_sweep_scene(FemBody body, const FemReachOptions& options) {
  FemScene scene;
  scene.bodies.push_back(options.element_order == 2 ? quadratic_body(body) : std::move(body));
  scene.material = options.material;
  scene.pin_stiffness = options.pin_stiffness;
  scene.gravity = options.gravity ? Eigen::Vector3d(0.0, 0.0, -9.81) : Eigen::Vector3d::Zero();
  scene.num_groups = 2;
  scene.solver = options.solver;
  scene.self_contact = options.self_contact;
  return scene;
}

// The reduced model of a sweep's finger: a file, or "auto": trained once over this sweep's
// loads (the flexors from the end length to slack, the extensors slack, the sweep's gravity
// within 1 m/s^2) and cached as <fingerprint>-reach.h5 (rom_choice.hpp).
LoadedRom sweep_rom(const FemScene& scene, const std::string& choice, double l_end,
                    const Eigen::VectorXd& slack_lengths) {
  if (choice != kAutoRom) return load_rom(choice, scene);
  RomTrainingOptions o;
  o.rest_length_min = Eigen::Vector2d(l_end, slack_lengths[1]);
  o.rest_length_max = slack_lengths;
  o.max_acceleration = 1.0;
  o.progress = log_info;
  return cached_rom(auto_rom_path(scene, "reach"), scene, o);
}

// The sweep: the straight finger, then the flexor rest length shortened in equal steps to
// L_END by continuation (predictor, halved sub-steps on failure), each equilibrium recorded.
class FemReachSweep {
 public:
  FemReachSweep(const FingerDesign& design, const FingerMesh& finger,
                const FemReachOptions& options, const Eigen::Isometry3d& placement, SweepBody body,
                double l_end)
      : m_design(design),
        m_finger(finger),
        m_options(options),
        m_placement(placement),
        m_inverse(placement.inverse()),
        m_flexors(std::move(body.flexors)),
        m_flexor_slack(body.flexor_slack),
        m_l_end(l_end) {
    // The extensors stay slack (1 m of extra rest length): only the flexors close the finger.
    m_rest_lengths.resize(2);
    m_rest_lengths << m_flexor_slack, body.extensor_slack + 1.0;
    const FemScene scene = make_sweep_scene(std::move(body.body), options);
    if (options.rom.empty()) {
      m_solver = std::make_unique<EquilibriumSolver>(scene);
    } else {
      const LoadedRom rom = sweep_rom(scene, options.rom, l_end, m_rest_lengths);
      m_reduced = std::make_unique<ReducedScene>(scene, *rom.model);
      m_rom_file = rom.file;
      m_rom = rom.model;
    }
    m_out.nodes = model().num_nodes();
    m_out.tets = static_cast<int>(finger.mesh.tets.rows());
    if (const SelfContactEnergy* contact = model().self_contact())
      m_out.contact_candidates = contact->num_elements();
    m_out.base = placement * Eigen::Vector3d(0.0, 0.0, 0.5 * design.thickness);
  }

  // Whether the straight finger was solved (else the result holds no step).
  bool started() const { return m_started; }
  // The reduced model's report of the sweep's last answer (certified now), else null.
  nlohmann::json rom_report() {
    if (!m_reduced) return nullptr;
    return rom_answer_report(m_rom_file, *m_rom, m_reduced->certificates(), m_extrapolated);
  }

  FemReachResult run() {
    if (!solve_straight_finger()) return std::move(m_out);
    m_started = true;
    m_out.stop_reason = FemReachStop::rest_length_limit;
    for (int i = 1; i <= m_options.steps; ++i) {
      const double target = m_flexor_slack + (m_l_end - m_flexor_slack) * i / m_options.steps;
      const int iterations_before = m_out.newton_iterations;
      set_tolerance(i == m_options.steps);
      if (!continue_to(target)) {
        if (m_cancelled) {
          cancel();
        } else {
          m_out.status = FemReachStatus::newton_failed;
          m_out.stop_reason = FemReachStop::newton_failed;
          log_info("fem reach: step " + std::to_string(i) +
                   " did not converge: " + m_summary.report());
        }
        break;
      }
      m_current = target;
      record(target, iterations_before);
      if (m_options.verbose) report_step(i);
      if (stopped(target, iterations_before)) break;
      if (i < m_options.steps) update_tangent();
    }
    return std::move(m_out);
  }

 private:
  // The full model of the finger (the reduced one's own, in its frame, on the reduced model).
  const FemModel& model() const {
    return m_solver ? m_solver->model(0) : m_reduced->finger().model();
  }
  Eigen::MatrixXd positions() const {
    return m_solver ? m_solver->positions() : m_reduced->positions();
  }

  // Every equilibrium solve of the sweep goes through here (counts, cancellation); false if
  // the sweep was cancelled.
  bool solve(const Eigen::MatrixXd* guess) {
    if (m_options.cancelled && m_options.cancelled()) {
      m_cancelled = true;
      return false;
    }
    m_summary = m_solver ? m_solver->solve(m_rest_lengths, Eigen::Isometry3d::Identity(), guess)
                         : m_reduced->solve(m_rest_lengths);
    ++m_out.solves;
    m_out.newton_iterations += m_summary.iterations;
    if (m_reduced) m_extrapolated = m_extrapolated || m_reduced->extrapolated();
    return true;
  }

  void cancel() {
    m_out.status = FemReachStatus::cancelled;
    m_out.stop_reason = FemReachStop::cancelled;
  }

  // Intermediate equilibria to options.intermediate_tolerance, the last one (and the straight
  // finger) to options.solver.tolerance.
  void set_tolerance(bool final_point) {
    NewtonOptions o = m_options.solver;
    if (!final_point && m_options.intermediate_tolerance > 0.0)
      o.tolerance = std::max(m_options.intermediate_tolerance, m_options.solver.tolerance);
    // The reduced model solves every step to the scene's tolerance (its Newton is cheap).
    if (m_solver && o.tolerance != m_solver->options().tolerance) m_solver->set_options(o);
  }

  bool solve_straight_finger() {
    if (!solve(nullptr)) {
      cancel();
      return false;
    }
    if (!m_summary.converged()) {
      m_out.status = FemReachStatus::newton_failed;
      m_out.stop_reason = FemReachStop::newton_failed;
      log_info("fem reach: the straight finger did not converge: " + m_summary.report());
      return false;
    }
    record(m_flexor_slack, m_out.newton_iterations - m_summary.iterations);
    if (m_options.fingertip_stiffness) m_out.fingertip_stiffness = tip_face_stiffness();
    m_warm = positions();
    m_current = m_flexor_slack;
    return true;
  }

  // The force acts on the whole tip face (x = length in the finger frame), not on the single
  // fingertip node the mesher marks: a point load on one node of a linear tet mesh has no
  // mesh-independent stiffness (the local indentation grows as the mesh is refined). With
  // 10-node tets the face's edge nodes share the force too.
  double tip_face_stiffness() {
    const Eigen::MatrixXd rest = m_solver->rest_positions();
    std::vector<int> face;
    for (Eigen::Index n = 0; n < rest.rows(); ++n)
      if ((m_inverse * Eigen::Vector3d(rest.row(n).transpose())).x() >= m_design.length - 1e-6)
        face.push_back(static_cast<int>(n));
    if (face.empty()) face = m_finger.fingertips;
    return fingertip_stiffness(*m_solver, m_placement, face);
  }

  // From the equilibrium m_warm at m_current to TARGET: each sub-step starts from the
  // predictor Y + dY/dl dl (or the last equilibrium); a failed step is split in halves.
  bool continue_to(double target) {
    for (int halvings = 0; halvings <= m_options.max_step_halvings; ++halvings) {
      const int parts = 1 << halvings;
      Eigen::MatrixXd guess = m_warm;
      double from = m_current;
      bool ok = true;
      for (int p = 1; p <= parts && ok; ++p) {
        m_rest_lengths[0] = m_current + (target - m_current) * p / parts;
        if (!solve_from(guess, from)) return false;  // cancelled
        ok = m_summary.converged();
        if (ok) {
          guess = positions();
          from = m_rest_lengths[0];
        }
      }
      if (ok) {
        m_previous = m_warm;
        m_previous_length = m_current;
        m_warm = guess;
        return true;
      }
    }
    return false;
  }

  // One sub-step from GUESS (at flexor length FROM): the prediction along the tangent first, an
  // inverted prediction (a long step near a closing cutout) retried from GUESS itself.
  bool solve_from(const Eigen::MatrixXd& guess, double from) {
    if (m_tangent.size() > 0) {
      const Eigen::MatrixXd predicted = guess + m_tangent * (m_rest_lengths[0] - from);
      if (!solve(&predicted)) return false;
      if (m_summary.status != SolveStatus::inverted_input) return true;
    }
    return solve(&guess);
  }

  // dY/dl of the flexor group at m_warm (N x 3); empty when unavailable (a slack flexor has
  // zero sensitivity, thesis (6.20) with dsigma/dgamma = 0, so the first step from slack has
  // none).
  void update_tangent() {
    m_tangent.resize(0, 0);
    // The reduced model predicts along its own tangent dq/dl (ReducedScene).
    if (!m_options.tangent_predictor || !m_solver) return;
    if (m_options.secant_predictor && m_previous.size() > 0) {
      m_tangent = (m_warm - m_previous) / (m_current - m_previous_length);
      ++m_out.secant_predictions;
      return;
    }
    try {
      const Eigen::VectorXd j = m_solver->actuator_jacobian().col(0);
      ++m_out.predictor_solves;
      if (j.lpNorm<Eigen::Infinity>() > 0.0)
        m_tangent = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
            j.data(), j.size() / 3, 3);
    } catch (const ComputationError&) {
      // Not a strict minimum: fall back to the plain warm start.
    }
  }

  // Stops at fingertip contact, or (without self-contact) where a cutout's faces meet; the
  // last equilibrium of the sweep is then re-solved to the full tolerance.
  bool stopped(double target, int iterations_before) {
    const FemReachStep& last = m_out.steps.back();
    FemReachStop stop = FemReachStop::none;
    if (m_options.stop_at_contact && last.tip.x() <= m_options.contact_clearance)
      stop = FemReachStop::contact;
    // Without self-contact, once a cutout's faces meet (equivalent angle = wedge angle) the
    // model is no longer the finger (and the tendon span across the closed gap degenerates).
    if (stop == FemReachStop::none && model().self_contact() == nullptr)
      for (std::size_t j = 0; j < 3; ++j)
        if (last.joint_angles[static_cast<Eigen::Index>(j)] >= m_design.joints[j].wedge_angle)
          stop = FemReachStop::joint_limit;
    if (stop == FemReachStop::none) return false;
    m_out.stop_reason = stop;
    if (m_solver && m_solver->options().tolerance != m_options.solver.tolerance) {
      set_tolerance(true);
      if (solve(&m_warm) && m_summary.converged()) {
        m_out.steps.pop_back();
        record(target, iterations_before);
      }
    }
    return true;
  }

  // The equilibrium just solved, at flexor rest length FLEXOR_LENGTH, as a step of the sweep
  // (its Newton iterations: those since ITERATIONS_BEFORE).
  void record(double flexor_length, int iterations_before) {
    FemReachStep step;
    step.flexor_rest_length = flexor_length;
    step.summary = m_summary;
    step.newton_iterations = m_out.newton_iterations - iterations_before;
    step.tip = (m_solver ? m_solver->fingertip_positions() : m_reduced->fingertip_positions())
                   .colwise()
                   .mean()
                   .transpose();
    step.reach = (step.tip - m_out.base).norm();
    const Eigen::MatrixXd y = positions();
    // The checks in model()'s frame: the reduced finger's own (det F and contact are invariant).
    const Eigen::VectorXd yv = m_solver ? flatten(y) : m_reduced->finger_positions(0);
    step.min_volume_ratio = model().min_volume_ratio(yv);
    if (const SelfContactEnergy* contact = model().self_contact()) {
      const SelfContactState state = contact->state(yv);
      step.contact_pairs = state.active_pairs;
      step.contact_min_distance = state.min_distance;
    }
    const Eigen::Index vertices = m_finger.mesh.nodes.rows();  // 10-node tets append edge nodes
    Eigen::MatrixXd deformed(vertices, 3);
    for (Eigen::Index n = 0; n < vertices; ++n)
      deformed.row(n) = (m_inverse * Eigen::Vector3d(y.row(n).transpose())).transpose();
    step.joint_angles = equivalent_joint_angles(m_design, m_finger.mesh.nodes, deformed);
    const Eigen::VectorXd tension =
        m_solver ? m_solver->tendon_tensions() : m_reduced->tendon_tensions();
    for (int i : m_flexors)
      step.flexor_tension += tension[i] / static_cast<double>(m_flexors.size());
    m_out.steps.push_back(step);
  }

  void report_step(int i) const {
    const FemReachStep& last = m_out.steps.back();
    std::ostringstream msg;
    msg << "fem reach: step " << i << "/" << m_options.steps << " flexor "
        << last.flexor_rest_length << " m, joint 1 "
        << last.joint_angles[0] * 180.0 / std::numbers::pi << " deg, " << last.newton_iterations
        << " Newton iterations, " << last.contact_pairs << " contact pairs (closest "
        << last.contact_min_distance * 1e3 << " mm), min det F " << last.min_volume_ratio << ", "
        << m_summary.report();
    log_info(msg.str());
  }

  const FingerDesign& m_design;
  const FingerMesh& m_finger;
  const FemReachOptions& m_options;
  const Eigen::Isometry3d m_placement, m_inverse;
  const std::vector<int> m_flexors;
  const double m_flexor_slack, m_l_end;
  std::unique_ptr<EquilibriumSolver> m_solver;  // the full FEM, or
  std::unique_ptr<ReducedScene> m_reduced;      // the finger's reduced model (options.rom)
  std::string m_rom_file;
  std::shared_ptr<const ReducedModel> m_rom;
  Eigen::VectorXd m_rest_lengths;
  SolveSummary m_summary;
  bool m_cancelled = false;
  bool m_started = false;
  bool m_extrapolated = false;  // a reduced solve's loads left the training box
  FemReachResult m_out;
  Eigen::MatrixXd m_warm;  // the last equilibrium, at flexor rest length m_current
  double m_current = 0.0;
  Eigen::MatrixXd m_previous;  // the one before, at m_previous_length
  double m_previous_length = 0.0;
  Eigen::MatrixXd m_tangent;  // the predictor's dY/dl at m_warm, or empty
};

// The sweep against the 1-DOF model over its whole range (no stop, so the paths can be
// compared): the enclosed workspace, path distances, reach differences.
void compare_with_kinematic_model(const FingerDesign& design, FemReachResult& out) {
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
}

}  // namespace

FemReachResult fem_reach(const FingerDesign& design, const FingerMesh& finger,
                         const FemReachOptions& options) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("", "fem reach options", error);
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Isometry3d placement = design.finger_placements().front();
  SweepBody body = make_sweep_body(design, finger, options, placement);
  const double l_end = options.flexor_rest_length_end > 0.0 ? options.flexor_rest_length_end
                                                            : design.tendons.rest_length_min;
  if (!(l_end < body.flexor_slack)) {
    std::ostringstream msg;
    msg << "the end flexor rest length " << l_end << " m must be shorter than the slack length "
        << body.flexor_slack << " m (the routed length of the straight finger)";
    throw InputError(design.source, "tendons.rest_length_min_m", msg.str());
  }
  FemReachSweep sweep(design, finger, options, placement, std::move(body), l_end);
  FemReachResult out = sweep.run();
  if (!sweep.started()) return out;  // the straight finger was cancelled or did not converge
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.rom = sweep.rom_report();
  compare_with_kinematic_model(design, out);
  return out;
}

}  // namespace softdrone
