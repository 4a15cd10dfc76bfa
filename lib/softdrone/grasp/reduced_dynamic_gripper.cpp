#include "softdrone/grasp/reduced_dynamic_gripper.hpp"

#include <algorithm>
#include <cmath>

#include "softdrone/dynamics/mass_matrix.hpp"
#include "softdrone/dynamics/reduced_fictitious_forces.hpp"
#include "softdrone/fem/dense_cholesky_solver.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/finger_frame.hpp"

namespace softdrone {

ReducedDynamicGripper::ReducedDynamicGripper(const FemScene& scene, const Eigen::Isometry3d& mount,
                                             const ReducedModel& rom, const AffineBody& object,
                                             const Eigen::Isometry3d& object_pose,
                                             const DynamicGripperOptions& options)
    : CarriedFingersGripper(scene, mount, object_pose, options) {
  if (scene.bodies.empty()) throw InputError("grasp: the gripper scene has no bodies");
  std::vector<const NewtonProblem*> parts;
  std::vector<Eigen::Triplet<double>> mass_entries;
  int offset = 0;
  for (const FemBody& body : scene.bodies) {
    m_fingers.push_back(std::make_unique<ReducedFinger>(finger_frame_body(body), scene.material,
                                                        scene.pin_stiffness, scene.self_contact,
                                                        rom, scene.solver));
    const ReducedFinger& f = *m_fingers.back();
    parts.push_back(&f.problem());
    m_masses.push_back(consistent_mass_matrix(f.model().body(), scene.material.density));
    m_fingers_mass += scalar_mass_matrix(f.model().body(), scene.material.density).sum();
    const Eigen::MatrixXd reduced =
        rom.basis.transpose() * (m_masses.back().selfadjointView<Eigen::Lower>() * rom.basis);
    for (Eigen::Index j = 0; j < reduced.cols(); ++j)
      for (Eigen::Index i = j; i < reduced.rows(); ++i)
        mass_entries.emplace_back(offset + i, offset + j, 0.5 * (reduced(i, j) + reduced(j, i)));
    m_fictitious.push_back(std::make_unique<ReducedFictitiousForces>(m_masses.back(), rom.basis,
                                                                     f.model().rest_positions()));
    m_contact_nodes.push_back(surface_nodes(f.model().body()));
    m_maps.push_back(std::make_unique<ReducedNodeMap>(
        m_contact_nodes.back(), f.model().rest_positions(), rom.basis, offset));
    offset += rom.modes();
  }
  m_soft = std::make_unique<StackedProblem>(parts);
  m_frames.assign(m_fingers.size(), Eigen::Isometry3d::Identity());
  for (std::size_t b = 0; b < m_fingers.size(); ++b)
    m_momentum.add_finger(m_masses[b], m_fingers[b]->model().gravity_energy().masses(),
                          m_contact_nodes[b]);
  std::vector<const ContactNodeMap*> maps;
  for (const auto& m : m_maps) maps.push_back(m.get());
  m_nodes = std::make_unique<CombinedNodeMap>(maps);
  Eigen::SparseMatrix<double> soft_mass(offset, offset);
  soft_mass.setFromTriplets(mass_entries.begin(), mass_entries.end());
  GripperWorld w =
      make_gripper_world(*m_soft, *m_nodes, scene, m_fingers_mass, object, object_pose, options);
  m_object = std::move(w.object);
  m_world = std::move(w.world);
  NewtonOptions newton = w.newton;
  newton.reuse_factorization = false;  // small dense systems: a factor per iteration is cheap
  m_stepper =
      std::make_unique<TimeStepper>(*m_world, m_world->mass_lower(soft_mass), options.integration,
                                    newton, [] { return std::make_unique<DenseCholeskySolver>(); });
  Eigen::SparseMatrix<double> damping_mass = soft_mass;
  damping_mass.conservativeResize(m_world->num_dofs(), m_world->num_dofs());
  m_stepper->set_damping_mass(damping_mass);
}

ReducedDynamicGripper::~ReducedDynamicGripper() {
  release_world();
}

Eigen::Isometry3d ReducedDynamicGripper::finger_pose(std::size_t b,
                                                     const Eigen::Isometry3d& gripper) const {
  return gripper * m_scene.bodies[b].frame;
}

Eigen::VectorXd ReducedDynamicGripper::finger_lengths(std::size_t b,
                                                      const Eigen::VectorXd& lengths) const {
  const std::vector<int> groups = scene_groups(m_scene.bodies[b]);
  Eigen::VectorXd l(static_cast<Eigen::Index>(groups.size()));
  for (std::size_t k = 0; k < groups.size(); ++k)
    l[static_cast<Eigen::Index>(k)] = lengths[groups[k]];
  return l;
}

Eigen::VectorXd ReducedDynamicGripper::coordinates(std::size_t b, const Eigen::VectorXd& y) const {
  const int r = m_fingers[b]->problem().num_dofs();
  return y.segment(m_soft->offsets()[b], r);
}

SolveSummary ReducedDynamicGripper::initialise(double t, const RigidBodyState& base,
                                               const Eigen::VectorXd& lengths) {
  m_base = base;
  m_base_acceleration.setZero();
  m_base_angular_acceleration.setZero();
  const Eigen::Isometry3d gripper = drone_pose(base) * m_mount;
  const Eigen::Vector3d g_base = gripper.linear().transpose() * m_scene.gravity;
  Eigen::VectorXd y(m_world->num_dofs());
  SolveSummary worst;
  worst.status = SolveStatus::converged;
  for (std::size_t b = 0; b < m_fingers.size(); ++b) {
    const Eigen::Isometry3d pose = finger_pose(b, gripper);
    const Eigen::Vector3d g_finger = pose.linear().transpose() * m_scene.gravity;
    const SolveSummary s = m_fingers[b]->solve(finger_lengths(b, lengths), g_finger, g_base);
    if (!s.converged()) worst = s;
    y.segment(m_soft->offsets()[b], m_fingers[b]->problem().num_dofs()) =
        m_fingers[b]->coordinates();
    m_maps[b]->set_frame(pose);
    m_frames[b] = pose;
  }
  y.tail<12>() = settled_object(*m_object, m_object_start);
  require_clear_start(*m_world, y);
  m_stepper->reset({y, Eigen::VectorXd::Zero(y.size())}, t);
  record_world_positions(true, 0.0);
  return worst;
}

GripperAdvance ReducedDynamicGripper::advance_to(
    double t, const RigidBodyState& base, const std::function<Eigen::VectorXd(double)>& schedule) {
  GripperAdvance a;
  const double t0 = time();
  estimate_base_acceleration(t, base);
  const Eigen::Isometry3d from = drone_pose(m_base) * m_mount, to = drone_pose(base) * m_mount;
  while (time() < t - 1e-12) {
    const MotionState& state = m_stepper->state();
    const std::vector<Eigen::Isometry3d> start_frames = m_frames;
    // Each finger's loads and frame for the step ending at END; the held rotational forces.
    auto place = [&](double end) {
      const double s = t > t0 ? (end - t0) / (t - t0) : 1.0;
      const Eigen::Isometry3d gripper = interpolate_pose(from, to, s);
      const Eigen::Vector3d omega_body =
          (1.0 - s) * m_base.angular_velocity + s * base.angular_velocity;
      const Eigen::VectorXd l = schedule ? schedule(end) : m_scene.rest_lengths;
      FramePlacement placed;
      placed.external = Eigen::VectorXd::Zero(state.y.size());
      for (std::size_t b = 0; b < m_fingers.size(); ++b) {
        const Eigen::Isometry3d pose = finger_pose(b, gripper);
        const Eigen::Matrix3d body_to_finger =
            (m_mount * m_scene.bodies[b].frame).linear().transpose();
        FrameMotion motion;
        motion.effective_gravity =
            pose.linear().transpose() * (m_scene.gravity - m_base_acceleration);
        motion.angular_velocity = body_to_finger * omega_body;
        motion.angular_acceleration = body_to_finger * m_base_angular_acceleration;
        // The drone's centre of mass (the body origin), about which the frame turns.
        motion.rotation_centre = pose.inverse() * (gripper * m_mount.inverse()).translation();
        ReducedFinger& f = *m_fingers[b];
        f.set_loads(finger_lengths(b, l), motion.effective_gravity);
        const Eigen::VectorXd q = coordinates(b, state.y), qdot = coordinates(b, state.v);
        placed.external.segment(m_soft->offsets()[b], q.size()) =
            m_fictitious[b]->force(q, qdot, motion);
        m_maps[b]->set_frame(pose);
        m_frames[b] = pose;
      }
      placed.motion = m_frames[0] * start_frames[0].inverse();  // one rigid gripper
      return placed;
    };
    auto restore = [&](const std::vector<Eigen::Isometry3d>& frames) {
      for (std::size_t b = 0; b < m_fingers.size(); ++b) m_maps[b]->set_frame(frames[b]);
      m_frames = frames;
    };
    const FrameJumpStep r =
        step_with_frame_jump(*m_world, *m_stepper, std::min(m_options.time_step, t - time()), place,
                             [&] { restore(start_frames); });
    if (!account_frame_jump_step(r, time(), a)) break;
  }
  finish_advance(t0, base);
  return a;
}

Eigen::VectorXd ReducedDynamicGripper::world_positions(std::size_t b) const {
  const Eigen::VectorXd y =
      m_fingers[b]->problem().reconstruct(coordinates(b, m_stepper->state().y));
  Eigen::VectorXd x(y.size());
  for (Eigen::Index i = 0; i < y.size() / 3; ++i)
    x.segment<3>(3 * i) = m_frames[b] * Eigen::Vector3d(y.segment<3>(3 * i));
  return x;
}

}  // namespace softdrone
