#include "softdrone/rom/reduced_scene.hpp"

#include <algorithm>
#include <chrono>
#include <string>

#include "softdrone/fem/parallel_bodies.hpp"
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
  m_make_finger = [finger = finger_frame_body(scene.bodies.front()), material = scene.material,
                   pins = scene.pin_stiffness, contact = scene.self_contact, rom = std::move(rom),
                   options = scene.solver] {
    return std::make_unique<ReducedFinger>(finger, material, pins, contact, rom, options);
  };
  m_fingers.push_back(m_make_finger());
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const FemBody& body = scene.bodies[b];
    if (b > 0)
      require_trained_finger(trained, scene_body_fingerprint(scene, b),
                             "the scene's body " + std::to_string(b));
    m_bodies.push_back({scene_groups(body), body.frame, body.fingertips});
    for (std::size_t a = 0; a < b; ++a)
      if (m_bodies[a].twin < 0 && m_bodies[a].groups == m_bodies.back().groups &&
          m_bodies[a].frame.linear() == body.frame.linear()) {
        m_bodies.back().twin = static_cast<int>(a);
        break;
      }
  }
  for (std::size_t b = 0; b < m_bodies.size(); ++b)
    if (m_bodies[b].twin < 0) m_solved_bodies.push_back(static_cast<int>(b));
}

void ReducedScene::copy_twin(Body& b, const Eigen::Isometry3d& base_pose) {
  const Body& a = m_bodies[static_cast<std::size_t>(b.twin)];
  b.q = a.q;
  b.dq_dl = a.dq_dl;
  b.y = a.y;
  b.tensions = a.tensions;
  b.lengths = a.lengths;
  b.g_finger = a.g_finger;
  b.extrapolated = a.extrapolated;
  b.placement = base_pose * b.frame;
}

void ReducedScene::add_fingers(int workers) {
  while (static_cast<int>(m_fingers.size()) < workers) m_fingers.push_back(m_make_finger());
}

SolveSummary ReducedScene::solve_body(Body& b, ReducedFinger& finger,
                                      const Eigen::VectorXd& rest_lengths,
                                      const Eigen::Vector3d& g_base,
                                      const Eigen::Isometry3d& base_pose) {
  Eigen::VectorXd lengths(static_cast<Eigen::Index>(b.groups.size()));
  for (std::size_t k = 0; k < b.groups.size(); ++k) {
    if (b.groups[k] < 0 || b.groups[k] >= rest_lengths.size())
      throw InputError("reduced scene: expected " + std::to_string(b.groups[k] + 1) +
                       " or more rest lengths, got " + std::to_string(rest_lengths.size()));
    lengths[static_cast<Eigen::Index>(k)] = rest_lengths[b.groups[k]];
  }
  const Eigen::Vector3d g_finger = b.frame.linear().transpose() * g_base;
  // From the last answer moved along its tangent to the new lengths (retried from the last
  // answer itself if that does not converge), else from the last answer, else from the nearest
  // training state.
  SolveSummary s;
  bool solved = false;
  if (b.q.size() > 0 && b.dq_dl.cols() == lengths.size()) {
    const Eigen::VectorXd predicted = b.q + b.dq_dl * (lengths - b.lengths);
    s = finger.solve(lengths, g_finger, g_base, &predicted);
    solved = s.converged();
  }
  if (!solved && b.q.size() > 0) {
    s = finger.solve(lengths, g_finger, g_base, &b.q);
    solved = s.status != SolveStatus::inverted_input;  // else a stale warm start
  }
  if (!solved) s = finger.solve(lengths, g_finger, g_base);
  b.q = finger.coordinates();
  // A solve that took no step keeps the tangent of the state it started (and ended) at.
  if (Eigen::MatrixXd tangent = finger.coordinate_tangent(); tangent.size() > 0)
    b.dq_dl = std::move(tangent);
  else if (!s.converged() || s.iterations > 0)
    b.dq_dl.resize(0, 0);
  b.y = finger.positions();
  b.placement = base_pose * b.frame;
  b.tensions = finger.model().tendon_tensions(b.y);
  b.lengths = lengths;
  b.g_finger = g_finger;
  return s;
}

SolveSummary ReducedScene::solve(const Eigen::VectorXd& rest_lengths,
                                 const Eigen::Isometry3d& base_pose) {
  const auto start = std::chrono::steady_clock::now();
  m_certificates.clear();
  const Eigen::Vector3d g_base = base_pose.linear().transpose() * (m_gravity - m_acceleration);
  const auto solved = static_cast<int>(m_solved_bodies.size());
  add_fingers(body_workers(solved));
  std::vector<SolveSummary> summaries(m_solved_bodies.size());
  for_each_body(solved, [&](int i, int worker) {
    ReducedFinger& finger = *m_fingers[static_cast<std::size_t>(worker)];
    Body& b = m_bodies[static_cast<std::size_t>(m_solved_bodies[static_cast<std::size_t>(i)])];
    summaries[static_cast<std::size_t>(i)] = solve_body(b, finger, rest_lengths, g_base, base_pose);
    b.extrapolated = finger.extrapolated();
  });
  for (Body& b : m_bodies)
    if (b.twin >= 0) copy_twin(b, base_pose);
  m_summary = combine_body_summaries(summaries);
  m_summary.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return m_summary;
}

const std::vector<RomCertificate>& ReducedScene::certificates() {
  if (!m_certificates.empty() || m_bodies.front().y.size() == 0) return m_certificates;
  const auto solved = static_cast<int>(m_solved_bodies.size());
  add_fingers(body_workers(solved));
  std::vector<RomCertificate> certificates(m_bodies.size());
  for_each_body(solved, [&](int i, int worker) {
    const int b = m_solved_bodies[static_cast<std::size_t>(i)];
    const Body& x = body(b);
    certificates[static_cast<std::size_t>(b)] =
        m_fingers[static_cast<std::size_t>(worker)]->certificate(x.lengths, x.g_finger, x.y);
  });
  for (std::size_t b = 0; b < m_bodies.size(); ++b)
    if (m_bodies[b].twin >= 0)
      certificates[b] = certificates[static_cast<std::size_t>(m_bodies[b].twin)];
  m_certificates = std::move(certificates);
  return m_certificates;
}

bool ReducedScene::extrapolated() const {
  return std::any_of(m_bodies.begin(), m_bodies.end(),
                     [](const Body& b) { return b.extrapolated; });
}

Eigen::MatrixXd ReducedScene::finger_jacobian(int b) {
  const Body& x = body(b);
  return m_fingers.front()->actuator_jacobian(x.lengths, x.g_finger, x.q);
}

Eigen::MatrixXd ReducedScene::finger_coordinate_jacobian(int b) {
  const Body& x = body(b);
  return m_fingers.front()->coordinate_jacobian(x.lengths, x.g_finger, x.q);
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
