#include "softdrone/rom/rom_training.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/finger_frame.hpp"
#include "softdrone/rom/pod_basis.hpp"
#include "softdrone/rom/reduced_finger.hpp"

namespace softdrone {
namespace {

// The radical inverse of INDEX in BASE (a Halton coordinate in [0, 1)).
double halton(int index, int base) {
  double f = 1.0, r = 0.0;
  for (int i = index; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

struct LoadSample {
  Eigen::VectorXd lengths;  // per tendon
  Eigen::Vector3d g_base;   // effective gravity, gripper frame
  Eigen::Vector3d g_finger;
};

// Normalised distance of two samples (the box's extent is 1 in each direction).
double distance(const LoadSample& a, const LoadSample& b, const RomTrainingBox& box) {
  const Eigen::VectorXd extent = (box.rest_length_max - box.rest_length_min).cwiseMax(1e-3);
  const double g_extent = std::max(box.max_acceleration, 1e-3);
  return std::sqrt((a.lengths - b.lengths).cwiseQuotient(extent).squaredNorm() +
                   (a.g_finger - b.g_finger).squaredNorm() / (g_extent * g_extent));
}

// Point INDEX of the box's Halton sequence (bases 2, 3 for the first two tendons, then 5, 7,
// 11 for the acceleration in the ball), in the frame of copy INDEX mod #frames.
LoadSample halton_sample(int index, const RomTrainingBox& box,
                         const std::vector<Eigen::Matrix3d>& frames) {
  static constexpr int kBases[] = {2, 3, 13, 17, 5, 7, 11};
  const Eigen::Index t = box.rest_length_min.size();
  LoadSample s;
  s.lengths.resize(t);
  for (Eigen::Index k = 0; k < t; ++k)
    s.lengths[k] = box.rest_length_min[k] + halton(index, kBases[std::min<Eigen::Index>(k, 3)]) *
                                                (box.rest_length_max[k] - box.rest_length_min[k]);
  const double radius = box.max_acceleration * std::cbrt(halton(index, 5));
  const double z = 2.0 * halton(index, 7) - 1.0;
  const double phi = 2.0 * std::numbers::pi * halton(index, 11);
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  s.g_base = box.gravity + radius * Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z);
  s.g_finger = frames[static_cast<std::size_t>(index) % frames.size()].transpose() * s.g_base;
  return s;
}

// The 2^T corners of the length box at the nominal gravity (copy 0's frame).
std::vector<LoadSample> corner_samples(const RomTrainingBox& box, const Eigen::Matrix3d& frame) {
  const auto t = static_cast<int>(box.rest_length_min.size());
  std::vector<LoadSample> corners;
  for (int mask = 0; mask < (1 << t); ++mask) {
    LoadSample s;
    s.lengths.resize(t);
    for (int k = 0; k < t; ++k)
      s.lengths[k] = (mask >> k) & 1 ? box.rest_length_max[k] : box.rest_length_min[k];
    s.g_base = box.gravity;
    s.g_finger = frame.transpose() * s.g_base;
    corners.push_back(s);
  }
  return corners;
}

// The full equilibrium solver of the finger alone, in its frame.
class FullFinger {
 public:
  FullFinger(const FemScene& scene, const FemBody& finger_body)
      : m_scene(one_finger(scene, finger_body)), m_solver(m_scene) {}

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

// Solves SAMPLES, each from the nearest of SOLVED (samples with their equilibria), adding them.
void solve_samples(FullFinger& full, const std::vector<LoadSample>& samples,
                   const RomTrainingBox& box, const RomTrainingOptions& o, const char* stage,
                   std::vector<LoadSample>& solved, std::vector<Eigen::VectorXd>& states) {
  std::vector<char> done(samples.size(), 0);
  for (std::size_t count = 0; count < samples.size(); ++count) {
    // The unsolved sample nearest to a solved one (the first if none is solved yet).
    std::size_t next = 0, from = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (done[i]) continue;
      for (std::size_t j = 0; j < solved.size(); ++j)
        if (const double d = distance(samples[i], solved[j], box); d < best) {
          best = d;
          next = i;
          from = j;
        }
      if (solved.empty()) {
        next = i;
        break;
      }
    }
    done[next] = 1;
    Eigen::VectorXd y;
    SolveSummary s;
    const bool ok =
        full.solve(samples[next], solved.empty() ? Eigen::VectorXd() : states[from], y, s);
    report(o, std::string("rom train: ") + stage + " " + std::to_string(count + 1) + "/" +
                  std::to_string(samples.size()) + ": " + s.report());
    if (!ok) continue;
    solved.push_back(samples[next]);
    states.push_back(std::move(y));
  }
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
  if (rest_length_min.size() != tendons || rest_length_max.size() != tendons)
    return fail("expected a rest-length range for each of the finger's " + std::to_string(tendons) +
                " tendons");
  for (int t = 0; t < tendons; ++t)
    if (!(rest_length_min[t] > 0.0 && rest_length_max[t] >= rest_length_min[t]))
      return fail("rest-length range " + std::to_string(t) + " must satisfy 0 < min <= max");
  return true;
}

ReducedModel train_reduced_model(const FemScene& scene, const RomTrainingOptions& o) {
  const auto start_time = std::chrono::steady_clock::now();
  if (scene.bodies.empty()) throw InputError("rom train: the scene has no body");
  const FemBody finger = finger_frame_body(scene.bodies.front());
  const int tendons = static_cast<int>(scene_groups(finger).size());  // local rest lengths
  std::string error;
  if (!o.is_valid(tendons, &error)) throw InputError("rom train: " + error);
  ReducedModel rom;
  rom.fingerprint =
      body_fingerprint(finger, scene.material, scene.pin_stiffness, scene.self_contact);
  rom.num_nodes = static_cast<int>(finger.mesh.nodes.rows());
  std::vector<Eigen::Matrix3d> frames;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const std::string print = body_fingerprint(finger_frame_body(scene.bodies[b]), scene.material,
                                               scene.pin_stiffness, scene.self_contact);
    if (print != rom.fingerprint)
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

  FullFinger full(scene, finger);
  std::vector<LoadSample> solved;
  std::vector<Eigen::VectorXd> states;
  solve_samples(full, training, rom.box, o, "training sample", solved, states);
  if (solved.size() < 2)
    throw ComputationError("rom train: only " + std::to_string(solved.size()) + " of " +
                           std::to_string(training.size()) + " training samples converged");
  const FemModel model(finger, scene.material, scene.pin_stiffness, tendons, scene.self_contact);
  const Eigen::VectorXd rest = model.rest_positions();
  Eigen::MatrixXd u(rest.size(), static_cast<Eigen::Index>(states.size()));
  for (std::size_t s = 0; s < states.size(); ++s)
    u.col(static_cast<Eigen::Index>(s)) = states[s] - rest;
  const PodBasis pod = pod_basis(u, o.energy_tolerance, o.max_modes, o.modes);
  rom.basis = pod.modes;
  rom.singular_values = pod.singular_values;
  report(o, "rom train: " + std::to_string(pod.size()) + " POD modes capture all but " +
                num(1.0 - pod.captured) + " of the snapshots");
  rom.sample = ecsw_sample(model.elastic_energy(), rom.basis, states, o.ecsw_tolerance);
  report(o, "rom train: ECSW keeps " + std::to_string(rom.sample.elements.size()) + " of " +
                std::to_string(rom.sample.num_elements) + " elements (training error " +
                num(rom.sample.training_error) + ")");
  const auto n = static_cast<Eigen::Index>(solved.size());
  rom.training_lengths.resize(n, tendons);
  rom.training_gravity.resize(n, 3);
  rom.training_coordinates.resize(n, rom.basis.cols());
  for (Eigen::Index s = 0; s < n; ++s) {
    rom.training_lengths.row(s) = solved[static_cast<std::size_t>(s)].lengths.transpose();
    rom.training_gravity.row(s) = solved[static_cast<std::size_t>(s)].g_finger.transpose();
    rom.training_coordinates.row(s) =
        (rom.basis.transpose() * (states[static_cast<std::size_t>(s)] - rest)).transpose();
  }
  rom.errors.training_samples = static_cast<int>(n);
  rom.errors.pod_captured = pod.captured;
  rom.errors.ecsw_training_error = rom.sample.training_error;

  // Validation: held-out samples, full (from the nearest training state) against reduced.
  ReducedFinger reduced(finger, scene.material, scene.pin_stiffness, scene.self_contact, rom,
                        scene.solver);
  std::vector<LoadSample> checked = solved;
  std::vector<Eigen::VectorXd> checked_states = states;
  solve_samples(full, validation, rom.box, o, "validation sample", checked, checked_states);
  for (std::size_t v = solved.size(); v < checked.size(); ++v) {
    const LoadSample& s = checked[v];
    const SolveSummary r = reduced.solve(s.lengths, s.g_finger, s.g_base);
    const Eigen::VectorXd y = reduced.positions();
    const Eigen::VectorXd diff = y - checked_states[v];
    double tip = 0.0, node = 0.0;
    for (Eigen::Index i = 0; i < diff.size() / 3; ++i)
      node = std::max(node, diff.segment<3>(3 * i).norm());
    for (int f : finger.fingertips) tip = std::max(tip, diff.segment<3>(3 * f).norm());
    const RomCertificate c = reduced.certificate();
    rom.errors.validation_fingertip_error = std::max(rom.errors.validation_fingertip_error, tip);
    rom.errors.validation_position_error = std::max(rom.errors.validation_position_error, node);
    rom.errors.validation_residual = std::max(rom.errors.validation_residual, c.residual);
    ++rom.errors.validation_samples;
    report(o, "rom train: validation: fingertip error " + num(1e3 * tip) + " mm, largest node " +
                  num(1e3 * node) + " mm, certificate residual " + num(c.residual) +
                  ", reduced solve " + num(1e3 * r.solve_seconds) + " ms (" + r.report() + ")");
  }
  rom.errors.training_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return rom;
}

}  // namespace softdrone
