#include "softdrone/rom/reduced_scene.hpp"

#include <chrono>
#include <string>

#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/finger_frame.hpp"

namespace softdrone {

ReducedScene::ReducedScene(const FemScene& scene, ReducedModel rom)
    : m_gravity(scene.gravity),
      m_acceleration(scene.body_acceleration),
      m_num_groups(scene.num_groups) {
  if (scene.bodies.empty()) throw InputError("reduced scene: the scene has no body");
  // The finger checks body 0's fingerprint against the model's; the others must match it too.
  const std::string trained = rom.fingerprint;
  m_finger = std::make_unique<ReducedFinger>(finger_frame_body(scene.bodies.front()),
                                             scene.material, scene.pin_stiffness,
                                             scene.self_contact, std::move(rom), scene.solver);
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const FemBody& body = scene.bodies[b];
    if (b > 0) {
      const std::string print = scene_body_fingerprint(scene, b);
      if (print != trained)
        throw InputError("the reduced model was trained on a finger with fingerprint " + trained +
                         ", the scene's body " + std::to_string(b) + " has " + print +
                         " (mesh, material, tendons, pins or contact differ): retrain it");
    }
    m_bodies.push_back({scene_groups(body), body.frame, body.fingertips});
  }
}

SolveSummary ReducedScene::solve(const Eigen::VectorXd& rest_lengths,
                                 const Eigen::Isometry3d& base_pose) {
  const auto start = std::chrono::steady_clock::now();
  m_summary = SolveSummary{};
  m_summary.status = SolveStatus::converged;
  m_certificates.clear();
  m_extrapolated = false;
  const Eigen::Vector3d g_base = base_pose.linear().transpose() * (m_gravity - m_acceleration);
  for (Body& b : m_bodies) {
    Eigen::VectorXd lengths(static_cast<Eigen::Index>(b.groups.size()));
    for (std::size_t k = 0; k < b.groups.size(); ++k) {
      if (b.groups[k] < 0 || b.groups[k] >= rest_lengths.size())
        throw InputError("reduced scene: expected " + std::to_string(b.groups[k] + 1) +
                         " or more rest lengths, got " + std::to_string(rest_lengths.size()));
      lengths[static_cast<Eigen::Index>(k)] = rest_lengths[b.groups[k]];
    }
    const Eigen::Vector3d g_finger = b.frame.linear().transpose() * g_base;
    SolveSummary s = m_finger->solve(lengths, g_finger, g_base, b.q.size() ? &b.q : nullptr);
    if (s.status == SolveStatus::inverted_input && b.q.size())  // a stale warm start
      s = m_finger->solve(lengths, g_finger, g_base);
    b.q = m_finger->coordinates();
    b.y = m_finger->positions();
    b.placement = base_pose * b.frame;
    b.tensions = m_finger->model().tendon_tensions(b.y);
    b.lengths = lengths;
    b.g_finger = g_finger;
    m_extrapolated = m_extrapolated || m_finger->extrapolated();
    if (!s.converged()) m_summary.status = s.status;
    m_summary.residual = std::max(m_summary.residual, s.residual);
    m_summary.load_scale = std::max(m_summary.load_scale, s.load_scale);
    m_summary.iterations += s.iterations;
    m_summary.projected_iterations += s.projected_iterations;
    m_summary.factorizations += s.factorizations;
    m_summary.pcg_iterations += s.pcg_iterations;
  }
  m_summary.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return m_summary;
}

const std::vector<RomCertificate>& ReducedScene::certificates() {
  if (m_certificates.empty())
    for (Body& b : m_bodies)
      if (b.y.size() > 0)
        m_certificates.push_back(m_finger->certificate(b.lengths, b.g_finger, b.y));
  return m_certificates;
}

Eigen::MatrixXd ReducedScene::finger_jacobian(int b) {
  const Body& x = body(b);
  return m_finger->actuator_jacobian(x.lengths, x.g_finger, x.q);
}

Eigen::MatrixXd ReducedScene::actuator_jacobian() {
  Eigen::Index rows = 0;
  for (const Body& b : m_bodies) rows += b.y.size();
  if (rows == 0) throw ComputationError("reduced scene: actuator_jacobian before a solve");
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(rows, m_num_groups);
  Eigen::Index row = 0;
  for (int b = 0; b < num_bodies(); ++b) {
    const Body& x = body(b);
    const Eigen::MatrixXd local = finger_jacobian(b);  // finger frame, local lengths
    const Eigen::Matrix3d r = x.placement.linear();
    for (Eigen::Index i = 0; i < local.rows() / 3; ++i)
      for (std::size_t k = 0; k < x.groups.size(); ++k)
        j.block<3, 1>(row + 3 * i, x.groups[k]) +=
            r * local.block<3, 1>(3 * i, static_cast<Eigen::Index>(k));
    row += local.rows();
  }
  return j;
}

Eigen::MatrixXd ReducedScene::positions() const {
  Eigen::Index rows = 0;
  for (const Body& b : m_bodies) rows += b.y.size() / 3;
  Eigen::MatrixXd p(rows, 3);
  Eigen::Index row = 0;
  for (const Body& b : m_bodies)
    for (Eigen::Index i = 0; i < b.y.size() / 3; ++i)
      p.row(row++) = (b.placement * Eigen::Vector3d(b.y.segment<3>(3 * i))).transpose();
  return p;
}

Eigen::MatrixXd ReducedScene::fingertip_positions() const {
  std::vector<Eigen::Vector3d> tips;
  for (const Body& b : m_bodies)
    for (int f : b.fingertips) tips.push_back(b.placement * Eigen::Vector3d(b.y.segment<3>(3 * f)));
  Eigen::MatrixXd p(static_cast<Eigen::Index>(tips.size()), 3);
  for (std::size_t k = 0; k < tips.size(); ++k) p.row(static_cast<Eigen::Index>(k)) = tips[k];
  return p;
}

Eigen::VectorXd ReducedScene::tendon_tensions() const {
  std::vector<double> t;
  for (const Body& b : m_bodies)
    t.insert(t.end(), b.tensions.data(), b.tensions.data() + b.tensions.size());
  return Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
}

}  // namespace softdrone
