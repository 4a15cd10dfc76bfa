#include "softdrone/rom/rom_training.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <tuple>
#include <vector>

#include "softdrone/fem/dense_cholesky_solver.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/newton_loop.hpp"
#include "softdrone/fem/parallel_bodies.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/surface_topology.hpp"
#include "softdrone/rom/finger_frame.hpp"
#include "softdrone/rom/hyper_reduced_problem.hpp"
#include "softdrone/rom/load_samples.hpp"
#include "softdrone/rom/pod_basis.hpp"
#include "softdrone/rom/reduced_finger.hpp"

namespace softdrone {
namespace {

// The full equilibrium solver of the finger alone, in its frame.
class FullFinger {
 public:
  FullFinger(const FemScene& scene, const FemBody& finger_body, std::function<bool()> cancel,
             double time_limit_s)
      : m_scene(one_finger(scene, finger_body)), m_solver(m_scene) {
    NewtonOptions options = m_solver.options();
    options.cancel = std::move(cancel);
    options.time_limit_s = std::min(options.time_limit_s, time_limit_s);
    m_solver.set_options(options);
  }

  // Y (3N) of SAMPLE from WARM (3N; empty: the rest state), or false if it did not converge.
  bool solve(const LoadSample& sample, const Eigen::VectorXd& warm, Eigen::VectorXd& y,
             SolveSummary& summary) {
    m_solver.set_body_acceleration(m_scene.gravity - sample.g_finger);
    Eigen::MatrixXd start;
    if (warm.size() > 0) start = Eigen::Map<const RowMatrixXd>(warm.data(), warm.size() / 3, 3);
    summary = m_solver.solve(sample.lengths, Eigen::Isometry3d::Identity(),
                             warm.size() > 0 ? &start : nullptr);
    const RowMatrixXd p = m_solver.positions();
    y = Eigen::Map<const Eigen::VectorXd>(p.data(), p.size());
    return summary.converged();
  }
  // dY/dl (3N by #lengths) at the last, converged solve (6.20); empty if it cannot be had.
  Eigen::MatrixXd tangent() {
    try {
      return m_solver.actuator_jacobian();
    } catch (const ComputationError&) {
      return {};
    }
  }
  // dY/dg (3N by 3) at the last, converged solve: H^-1 (m_i e_d) for the effective gravity's
  // three components (the gravity term (6.19) is -sum m_i g^T y_i); empty if it cannot be had.
  Eigen::MatrixXd gravity_tangent() {
    const Eigen::VectorXd& m = m_solver.model(0).gravity_energy().masses();
    Eigen::MatrixXd f = Eigen::MatrixXd::Zero(3 * m.size(), 3);
    for (Eigen::Index i = 0; i < m.size(); ++i)
      for (int d = 0; d < 3; ++d) f(3 * i + d, d) = m[i];
    try {
      return respond(f);
    } catch (const ComputationError&) {
      return {};
    }
  }
  // H^-1 F (3N by k) with the exact Hessian at the last, converged solve.
  Eigen::MatrixXd respond(const Eigen::MatrixXd& forces) {
    return m_solver.solve_hessian(0, forces);
  }
  // Whether Y (3N) inverts no element.
  bool admissible(const Eigen::VectorXd& y) const {
    return m_solver.model(0).min_volume_ratio(y) > 0.0;
  }
  // The routed rest lengths at rest (every tendon just taut), one per local group.
  Eigen::VectorXd slack_lengths() const { return m_solver.model(0).rest_lengths(); }

 private:
  static FemScene one_finger(const FemScene& scene, const FemBody& finger_body) {
    FemScene one;
    one.bodies = {finger_body};
    one.material = scene.material;
    one.pin_stiffness = scene.pin_stiffness;
    one.gravity = scene.gravity;
    one.num_groups = static_cast<int>(scene_groups(finger_body).size());
    one.rest_lengths = Eigen::VectorXd::Zero(one.num_groups);
    one.solver = scene.solver;
    one.self_contact = scene.self_contact;
    one.finger_contact.enabled = false;
    return one;
  }
  FemScene m_scene;
  EquilibriumSolver m_solver;
};

void report(const RomTrainingOptions& o, const std::string& line) {
  if (o.progress) o.progress(line);
}

// VALUE with DIGITS significant digits.
std::string num(double value, int digits = 3) {
  std::ostringstream out;
  out << std::setprecision(digits) << value;
  return out.str();
}

// The POD basis of STATES' displacements from MODEL's rest positions (in the inner product
// INNER, or the Euclidean one if INNER is empty) and the ECSW sample of its elastic term on them.
struct FittedBasis {
  PodBasis pod;
  ElementSample sample;
};
FittedBasis fit(const FemModel& model, const std::vector<Eigen::VectorXd>& states,
                const RomTrainingOptions& o, const Eigen::SparseMatrix<double>& inner) {
  const Eigen::VectorXd rest = model.rest_positions();
  Eigen::MatrixXd u(rest.size(), static_cast<Eigen::Index>(states.size()));
  for (std::size_t s = 0; s < states.size(); ++s)
    u.col(static_cast<Eigen::Index>(s)) = states[s] - rest;
  FittedBasis f;
  if (inner.rows() > 0)
    f.pod = pod_basis(u, inner, o.energy_tolerance, o.max_modes, o.modes);
  else
    f.pod = pod_basis(u, o.energy_tolerance, o.max_modes, o.modes);
  f.sample = ecsw_sample(model.elastic_energy(), f.pod.modes, states, o.ecsw_tolerance,
                         o.ecsw_per_snapshot);
  return f;
}

// Solved samples: the loads, the equilibrium (3N) and its tangent dY/dl (empty if unknown).
struct Solved {
  std::vector<LoadSample> samples;
  std::vector<Eigen::VectorXd> states;
  std::vector<Eigen::MatrixXd> tangents;
  std::vector<Eigen::MatrixXd> gravity_tangents;  // dY/dg (3N by 3), empty if unknown
};

// The start of a solve of SAMPLE from solved state K: the tangent predictor
// y_k + dY/dl (l - l_k) (halved until it inverts no element), else y_k itself.
Eigen::VectorXd predicted_start(FullFinger& full, const Solved& solved, std::size_t k,
                                const LoadSample& sample) {
  const Eigen::MatrixXd& t = solved.tangents[k];
  if (t.cols() != sample.lengths.size()) return solved.states[k];
  const Eigen::VectorXd step = t * (sample.lengths - solved.samples[k].lengths);
  for (double f = 1.0; f >= 0.25; f *= 0.5) {
    Eigen::VectorXd y = solved.states[k] + f * step;
    if (full.admissible(y)) return y;
  }
  return solved.states[k];
}

// The reduced model of the samples solved so far, refitted whenever their number has doubled;
// its answer for the next sample starts that sample's full solve.
class RomPredictor {
 public:
  RomPredictor(FemModel& model, const RomTrainingOptions& o) : m_model(model), m_options(o) {}
  void update(const std::vector<Eigen::VectorXd>& states) {
    if (states.size() < 4 || states.size() < 2 * m_fitted) return;
    FittedBasis f = fit(m_model, states, m_options, {});
    m_problem = std::make_unique<HyperReducedProblem>(m_model, f.pod.modes, std::move(f.sample));
    NewtonOptions options;
    options.reuse_factorization = false;
    options.max_iterations = 40;
    m_loop = std::make_unique<NewtonLoop>(*m_problem, options,
                                          [] { return std::make_unique<DenseCholeskySolver>(); });
    m_fitted = states.size();
  }
  // The reduced answer for SAMPLE from the full equilibrium FROM (3N), or empty if there is no
  // model yet, it did not converge or it inverts an element of the full mesh.
  Eigen::VectorXd predict(const LoadSample& sample, const Eigen::VectorXd& from) {
    if (!m_problem) return {};
    m_model.set_base(Eigen::Isometry3d::Identity(), sample.g_finger);
    m_model.set_rest_lengths(sample.lengths);
    if (!m_loop->solve(m_problem->project(from)).converged()) return {};
    Eigen::VectorXd y = m_problem->reconstruct(m_loop->positions());
    if (!(m_model.min_volume_ratio(y) > 0.0)) return {};
    return y;
  }

 private:
  FemModel& m_model;
  const RomTrainingOptions& m_options;
  std::unique_ptr<HyperReducedProblem> m_problem;
  std::unique_ptr<NewtonLoop> m_loop;
  std::size_t m_fitted = 0;
};

// The full finger of each worker of the training (one, or two side by side).
using FullFingers = std::vector<std::unique_ptr<FullFinger>>;

// Solves SAMPLES on the workers' full fingers side by side, adding them to SOLVED in the order
// they finish. A free worker takes the unsolved sample nearest to a solved one (while none is
// solved, the one nearest to the finger's slack lengths, from rest) and starts it from the
// predictor's answer, else from the tangent predictor of that neighbour. With one worker the
// order is the greedy one; with two it depends on which solve ends first, but every snapshot
// is an equilibrium to the solver's tolerance whatever its start, so the model does not.
void solve_samples(FullFingers& fulls, const std::vector<LoadSample>& samples,
                   const RomTrainingBox& box, const RomTrainingOptions& o, const char* stage,
                   RomPredictor& predictor, Solved& solved) {
  std::mutex mutex;  // guards everything below, SOLVED and PREDICTOR
  std::vector<char> taken(samples.size(), 0);
  std::size_t finished = 0;
  bool stop = false;  // a worker failed or was cancelled: the others take nothing more
  LoadSample slack;
  slack.lengths = fulls.front()->slack_lengths();
  slack.g_finger = samples.empty() ? Eigen::Vector3d::Zero() : samples.front().g_finger;
  // The next sample and its start, under the lock; false when none is left.
  auto take = [&](FullFinger& full, std::size_t& next, Eigen::VectorXd& start, const char*& how) {
    if (stop) return false;
    if (o.cancel && o.cancel()) throw ComputationError("rom train: cancelled");
    std::size_t from = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (taken[i]) continue;
      if (solved.samples.empty()) {
        if (const double d = distance(samples[i], slack, box); d < best) {
          best = d;
          next = i;
        }
        continue;
      }
      for (std::size_t j = 0; j < solved.samples.size(); ++j)
        if (const double d = distance(samples[i], solved.samples[j], box); d < best) {
          best = d;
          next = i;
          from = j;
        }
    }
    if (!(best < std::numeric_limits<double>::infinity())) return false;
    taken[next] = 1;
    start.resize(0);
    how = "from rest";
    if (!solved.samples.empty()) {
      start = predictor.predict(samples[next], solved.states[from]);
      how = "from the reduced model's answer";
      if (start.size() == 0) {
        start = predicted_start(full, solved, from, samples[next]);
        how = "from the nearest solved sample";
      }
    }
    return true;
  };
  const int workers = static_cast<int>(fulls.size());
  for_each_body(workers, [&](int, int w) {
    FullFinger& full = *fulls[static_cast<std::size_t>(w)];
    try {
      for (;;) {
        std::size_t next = 0;
        Eigen::VectorXd start, y;
        const char* how = nullptr;
        {
          const std::lock_guard<std::mutex> lock(mutex);
          if (!take(full, next, start, how)) return;
        }
        SolveSummary s;
        const bool ok = full.solve(samples[next], start, y, s);
        if (s.status == SolveStatus::cancelled) throw ComputationError("rom train: cancelled");
        Eigen::MatrixXd tangent = ok ? full.tangent() : Eigen::MatrixXd();
        Eigen::MatrixXd gravity_tangent =
            ok && o.tangent_snapshots ? full.gravity_tangent() : Eigen::MatrixXd();
        const std::lock_guard<std::mutex> lock(mutex);
        report(o, std::string("rom train: ") + stage + " " + std::to_string(++finished) + "/" +
                      std::to_string(samples.size()) + " (" + how + "): " + s.report());
        if (!ok) continue;
        solved.samples.push_back(samples[next]);
        solved.states.push_back(std::move(y));
        solved.tangents.push_back(std::move(tangent));
        solved.gravity_tangents.push_back(std::move(gravity_tangent));
        predictor.update(solved.states);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      stop = true;
      throw;
    }
  });
}

// Full fingers for the training's workers: two side by side where two threads are available
// (parallel_bodies.hpp), else one.
FullFingers full_fingers(const FemScene& scene, const FemBody& finger,
                         const RomTrainingOptions& o) {
  FullFingers fulls;
  for (int w = 0; w < body_workers(2); ++w)
    fulls.push_back(std::make_unique<FullFinger>(scene, finger, o.cancel, o.sample_time_limit_s));
  return fulls;
}

// The errors of ROM on the held-out VALIDATION samples: each solved by the full model (from the
// training's predictor) and by ROM (from its nearest training state), into rom.errors.
void validate(const FemScene& scene, const FemBody& finger,
              const std::vector<LoadSample>& validation, FullFingers& fulls,
              RomPredictor& predictor, const Solved& solved, const RomTrainingOptions& o,
              ReducedModel& rom) {
  ReducedFinger reduced(finger, scene.material, scene.pin_stiffness, scene.self_contact, rom,
                        scene.solver);
  const Eigen::VectorXd rest = reduced.model().rest_positions();
  Solved checked = solved;
  solve_samples(fulls, validation, rom.box, o, "validation sample", predictor, checked);
  for (std::size_t v = solved.states.size(); v < checked.states.size(); ++v) {
    const LoadSample& s = checked.samples[v];
    const SolveSummary r = reduced.solve(s.lengths, s.g_finger, s.g_base);
    const Eigen::VectorXd diff = reduced.positions() - checked.states[v];
    double tip = 0.0, node = 0.0;
    for (Eigen::Index i = 0; i < diff.size() / 3; ++i)
      node = std::max(node, diff.segment<3>(3 * i).norm());
    for (int f : finger.fingertips) tip = std::max(tip, diff.segment<3>(3 * f).norm());
    const RomCertificate c = reduced.certificate();
    // What the basis alone misses: the full answer against its projection on the basis.
    const Eigen::VectorXd u = checked.states[v] - rest;
    const Eigen::VectorXd missed = rom.basis * (rom.basis.transpose() * u) - u;
    double projection = 0.0;
    for (int f : finger.fingertips)
      projection = std::max(projection, missed.segment<3>(3 * f).norm());
    rom.errors.validation_projection_error =
        std::max(rom.errors.validation_projection_error, projection);
    rom.errors.validation_fingertip_error = std::max(rom.errors.validation_fingertip_error, tip);
    rom.errors.validation_position_error = std::max(rom.errors.validation_position_error, node);
    rom.errors.validation_residual = std::max(rom.errors.validation_residual, c.residual);
    ++rom.errors.validation_samples;
    report(o, "rom train: validation: fingertip error " + num(1e3 * tip) + " mm, largest node " +
                  num(1e3 * node) + " mm (the basis' projection " + num(1e3 * projection) +
                  " mm), certificate residual " + num(c.residual) + ", reduced solve " +
                  num(1e3 * r.solve_seconds) + " ms (" + r.report() + ")");
  }
}

// COUNT surface vertices of FINGER spread over it: farthest-point sampling from the fingertip.
std::vector<int> spread_surface_nodes(const FemBody& finger, int count) {
  const TriMesh surface = boundary_surface(finger.mesh);
  std::vector<int> nodes;
  for (Eigen::Index f = 0; f < surface.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) nodes.push_back(surface.faces(f, k));
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  std::vector<int> chosen;
  if (nodes.empty() || count <= 0) return chosen;
  const Eigen::MatrixXd& x = finger.mesh.nodes;
  chosen.push_back(finger.fingertips.empty() ? nodes.front() : finger.fingertips.front());
  std::vector<double> distance(nodes.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(chosen.size()) < count) {
    std::size_t farthest = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      distance[i] = std::min(distance[i], (x.row(nodes[i]) - x.row(chosen.back())).norm());
      if (distance[i] > distance[farthest]) farthest = i;
    }
    if (!(distance[farthest] > 0.0)) break;
    chosen.push_back(nodes[farthest]);
  }
  return chosen;
}

// The static responses of the first (up to four) solved training states to CONTACT_FORCE in
// each direction at O.contact_points spread surface nodes: states y + H^-1 f (each state solved
// again so that its factor is at hand).
std::vector<Eigen::VectorXd> contact_snapshots(const FemBody& finger, FullFinger& full,
                                               const Solved& solved, const RomTrainingOptions& o) {
  std::vector<Eigen::VectorXd> snapshots;
  const std::vector<int> points = spread_surface_nodes(finger, o.contact_points);
  if (points.empty()) return snapshots;
  const Eigen::Index n = 3 * finger.mesh.nodes.rows();
  Eigen::MatrixXd forces = Eigen::MatrixXd::Zero(n, 3 * static_cast<Eigen::Index>(points.size()));
  for (std::size_t p = 0; p < points.size(); ++p)
    for (int d = 0; d < 3; ++d)
      forces(3 * points[p] + d, 3 * static_cast<Eigen::Index>(p) + d) = o.contact_force;
  for (std::size_t k = 0; k < std::min<std::size_t>(4, solved.states.size()); ++k) {
    Eigen::VectorXd y;
    SolveSummary s;
    if (!full.solve(solved.samples[k], solved.states[k], y, s)) continue;
    Eigen::MatrixXd response;
    try {
      response = full.respond(forces);
    } catch (const ComputationError&) {
      continue;  // not a strict minimum: no linear response there
    }
    for (Eigen::Index c = 0; c < response.cols(); ++c) {
      const Eigen::VectorXd state = y + response.col(c);
      if (full.admissible(state)) snapshots.push_back(state);
    }
    report(o, "rom train: contact responses at training sample " + std::to_string(k + 1) + ": " +
                  std::to_string(response.cols()) + " (" + std::to_string(points.size()) +
                  " surface nodes, " + num(o.contact_force) + " N each way)");
  }
  return snapshots;
}

}  // namespace

bool RomTrainingOptions::is_valid(int tendons, std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (samples < 2) return fail("samples must be at least 2");
  if (validation < 0) return fail("validation must be >= 0");
  if (modes < 0 || max_modes < 0) return fail("modes and max_modes must be >= 0");
  if (!(energy_tolerance >= 0.0 && energy_tolerance < 1.0))
    return fail("energy_tolerance must be in [0, 1)");
  if (!(ecsw_tolerance > 0.0 && ecsw_tolerance < 1.0))
    return fail("ecsw_tolerance must be in (0, 1)");
  if (!(max_acceleration >= 0.0 && std::isfinite(max_acceleration)))
    return fail("max_acceleration must be >= 0 m/s^2");
  if (contact_points < 0) return fail("contact_points must be >= 0");
  if (!(sample_time_limit_s > 0.0)) return fail("sample_time_limit_s must be positive (s)");
  if (!(contact_force > 0.0 && std::isfinite(contact_force)))
    return fail("contact_force must be positive and finite (N)");
  if (rest_length_min.size() != tendons || rest_length_max.size() != tendons)
    return fail("expected a rest-length range for each of the finger's " + std::to_string(tendons) +
                " tendons");
  for (int t = 0; t < tendons; ++t)
    if (!(rest_length_min[t] > 0.0 && rest_length_max[t] >= rest_length_min[t]))
      return fail("rest-length range " + std::to_string(t) + " must satisfy 0 < min <= max");
  return true;
}

void set_rest_length_box(RomTrainingOptions& o, const FemScene& scene,
                         const std::optional<std::pair<double, double>>& range,
                         const std::string& range_field) {
  if (scene.bodies.empty()) throw InputError("rom train: the scene has no body");
  const auto tendons = static_cast<Eigen::Index>(scene_groups(scene.bodies.front()).size());
  double low = 0.0, high = 0.0;
  if (range) {
    std::tie(low, high) = *range;
  } else if (!scene.design.empty()) {
    const FingerDesign design = load_finger_design(scene.design);
    low = design.tendons.rest_length_min;
    high = design.tendons.rest_length_max;
  } else {
    throw InputError("", range_field,
                     "not a design scene: give the training box's rest lengths MIN,MAX (m)");
  }
  o.rest_length_min = Eigen::VectorXd::Constant(tendons, low);
  o.rest_length_max = Eigen::VectorXd::Constant(tendons, high);
}

ReducedModel train_reduced_model(const FemScene& scene, const RomTrainingOptions& o) {
  const auto start_time = std::chrono::steady_clock::now();
  if (scene.bodies.empty()) throw InputError("rom train: the scene has no body");
  const FemBody finger = finger_frame_body(scene.bodies.front());
  const int tendons = static_cast<int>(scene_groups(finger).size());  // local rest lengths
  std::string error;
  if (!o.is_valid(tendons, &error)) throw InputError("rom train: " + error);
  ReducedModel rom;
  rom.num_nodes = static_cast<int>(finger.mesh.nodes.rows());
  std::vector<Eigen::Matrix3d> frames;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const std::string print = scene_body_fingerprint(scene, b);
    if (b == 0)
      rom.fingerprint = print;
    else if (print != rom.fingerprint)
      throw InputError("rom train: body " + std::to_string(b) + " (fingerprint " + print +
                       ") is not a copy of body 0 (" + rom.fingerprint + ")");
    frames.push_back((scene.base_pose * scene.bodies[b].frame).linear());
  }
  rom.box.rest_length_min = o.rest_length_min;
  rom.box.rest_length_max = o.rest_length_max;
  rom.box.gravity = scene.base_pose.linear().transpose() * scene.gravity;
  rom.box.max_acceleration = o.max_acceleration;
  // The samples: corners first, then Halton points; validation points further on the sequence.
  std::vector<LoadSample> training = corner_samples(rom.box, frames.front());
  for (int k = 1; static_cast<int>(training.size()) < o.samples; ++k)
    training.push_back(halton_sample(k, rom.box, frames));
  training.resize(static_cast<std::size_t>(o.samples));
  std::vector<LoadSample> validation;
  for (int k = 0; k < o.validation; ++k)
    validation.push_back(halton_sample(1000 + 7 * k, rom.box, frames));

  FullFingers fulls = full_fingers(scene, finger, o);
  FemModel model(finger, scene.material, scene.pin_stiffness, tendons, scene.self_contact);
  // The energy norm of the POD: the Hessian at rest with every tendon slack (elastic and pins).
  Eigen::SparseMatrix<double> inner;
  if (o.energy_norm_pod) {
    model.set_rest_lengths(fulls.front()->slack_lengths() +
                           Eigen::VectorXd::Constant(tendons, 0.01));
    model.hessian(model.rest_positions(), false, inner);
  }
  RomPredictor predictor(model, o);
  Solved solved;
  solve_samples(fulls, training, rom.box, o, "training sample", predictor, solved);
  const std::vector<Eigen::VectorXd>& states = solved.states;
  if (states.size() < 2)
    throw ComputationError("rom train: only " + std::to_string(states.size()) + " of " +
                           std::to_string(training.size()) + " training samples converged");
  std::vector<Eigen::VectorXd> snapshots = states;
  if (o.tangent_snapshots) {
    // Each state moved along its tangents by a quarter of the box's lengths and by the largest
    // acceleration: y_k + h dY/dl, y_k + a dY/dg (first-order neighbours of the state).
    const Eigen::VectorXd h = 0.25 * (o.rest_length_max - o.rest_length_min);
    const double a = std::max(o.max_acceleration, 1.0);
    for (std::size_t k = 0; k < states.size(); ++k) {
      const Eigen::MatrixXd& t = solved.tangents[k];
      if (t.cols() == h.size())
        for (Eigen::Index c = 0; c < t.cols(); ++c)
          snapshots.push_back(states[k] + h[c] * t.col(c));
      const Eigen::MatrixXd& tg = solved.gravity_tangents[k];
      for (Eigen::Index c = 0; c < tg.cols(); ++c) snapshots.push_back(states[k] + a * tg.col(c));
    }
  }
  for (Eigen::VectorXd& c : contact_snapshots(finger, *fulls.front(), solved, o))
    snapshots.push_back(std::move(c));
  const auto fit_start = std::chrono::steady_clock::now();
  FittedBasis fitted = fit(model, snapshots, o, inner);
  const double fit_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
  const PodBasis& pod = fitted.pod;
  rom.basis = pod.modes;
  rom.singular_values = pod.singular_values;
  rom.sample = std::move(fitted.sample);
  report(o, "rom train: " + std::to_string(pod.size()) + " POD modes capture all but " +
                num(1.0 - pod.captured) + " of the snapshots; ECSW keeps " +
                std::to_string(rom.sample.elements.size()) + " of " +
                std::to_string(rom.sample.num_elements) + " elements (training error " +
                num(rom.sample.training_error) + "), " + num(fit_seconds) + " s");
  const Eigen::VectorXd rest = model.rest_positions();
  const auto n = static_cast<Eigen::Index>(states.size());
  rom.training_lengths.resize(n, tendons);
  rom.training_gravity.resize(n, 3);
  rom.training_coordinates.resize(n, rom.basis.cols());
  for (Eigen::Index s = 0; s < n; ++s) {
    rom.training_lengths.row(s) = solved.samples[static_cast<std::size_t>(s)].lengths.transpose();
    rom.training_gravity.row(s) = solved.samples[static_cast<std::size_t>(s)].g_finger.transpose();
    rom.training_coordinates.row(s) =
        (rom.basis.transpose() * (states[static_cast<std::size_t>(s)] - rest)).transpose();
  }
  rom.errors.training_samples = static_cast<int>(n);
  rom.errors.pod_captured = pod.captured;
  rom.errors.ecsw_training_error = rom.sample.training_error;

  validate(scene, finger, validation, fulls, predictor, solved, o, rom);
  rom.errors.training_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return rom;
}

}  // namespace softdrone
