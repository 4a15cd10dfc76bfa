#include "softdrone/grasp/rigid_hinged_gripper.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "softdrone/dynamics/mass_matrix.hpp"
#include "softdrone/dynamics/reduced_finger_dynamics.hpp"
#include "softdrone/fem/dense_cholesky_solver.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// The stiffness of |z| = 1 relative to the stiffest servo: the hinge's radial give under a
// torque tau is about tau / (2 kappa), micrometres at the fingertips.
constexpr double kOrthogonalityPerServoStiffness = 1e4;

Eigen::Vector3d pin_centroid(const FemBody& body) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const int n : body.pins) c += body.mesh.nodes.row(n).transpose();
  return c / static_cast<double>(body.pins.size());
}

// The unit hinge axis n of a finger, the sign such that a positive turn closes it: a designed
// finger bends about its frame's y axis toward its palm side (finger frame: x along the finger,
// z the palm side's normal; geometry/finger_design.hpp); a mesh without a frame turns toward the
// gripper's axis, n = e_z x (its horizontal radial direction). Zero if there is neither.
Eigen::Vector3d hinge_axis(const FemBody& body, const Eigen::Vector3d& hinge,
                           const Eigen::Vector3d& centroid) {
  Eigen::Vector3d n;
  if (!body.frame.isApprox(Eigen::Isometry3d::Identity())) {
    // R_y(theta) turns the finger's x toward -z, its palm side.
    n = body.frame.linear().col(1);
    return n.cross(body.frame.linear().col(0)).dot(body.frame.linear().col(2)) < 0.0 ? n : -n;
  }
  const Eigen::Vector3d radial(hinge.x(), hinge.y(), 0.0);
  if (radial.norm() < 1e-6) return Eigen::Vector3d::Zero();
  n = Eigen::Vector3d::UnitZ().cross(radial.normalized());
  // Closing moves the finger's centroid toward the axis.
  return n.cross(centroid - hinge).dot(radial) > 0.0 ? -n : n;
}

}  // namespace

bool RigidGripperOptions::is_valid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!angles) return fail("rigid gripper: no angle schedule");
  if (!(bandwidth_hz > 0.0) || !std::isfinite(bandwidth_hz))
    return fail("rigid gripper: bandwidth_hz must be > 0");
  if (!(damping_ratio >= 0.0) || !std::isfinite(damping_ratio))
    return fail("rigid gripper: damping_ratio must be >= 0");
  if (!(max_torque > 0.0) || !std::isfinite(max_torque))
    return fail("rigid gripper: max_torque must be > 0");
  return true;
}

RigidHingedGripper::RigidHingedGripper(const FemScene& scene, const Eigen::Isometry3d& mount,
                                       const RigidGripperOptions& rigid, const AffineBody& object,
                                       const Eigen::Isometry3d& object_pose,
                                       const DynamicGripperOptions& options)
    : CarriedFingersGripper(scene, mount, object_pose, options), m_rigid(rigid) {
  std::string error;
  if (!rigid.is_valid(&error)) throw InputError("grasp: " + error);
  if (scene.bodies.empty()) throw InputError("grasp: the gripper scene has no bodies");
  const std::size_t count = scene.bodies.size();
  std::vector<Eigen::Vector3d> hinge(count), axis(count), closing(count);
  for (std::size_t b = 0; b < count; ++b) {
    const FemBody& body = scene.bodies[b];
    if (body.pins.empty())
      throw InputError("grasp: finger " + std::to_string(b) + " has no pins to hinge it on");
    hinge[b] = pin_centroid(body);
    const Eigen::Vector3d centroid = body.mesh.nodes.colwise().mean().transpose();
    axis[b] = hinge_axis(body, hinge[b], centroid);
    if (axis[b].squaredNorm() == 0.0)
      throw InputError("grasp: finger " + std::to_string(b) +
                       " has no frame and its pins are on the gripper's axis: no closing "
                       "direction for its hinge");
    // Where the finger's centroid starts to move when it closes, horizontally.
    const Eigen::Vector3d c = axis[b].cross(centroid - hinge[b]);
    closing[b] = Eigen::Vector3d(c.x(), c.y(), 0.0).normalized();
  }
  // Opposing fingers share a hinge: each finger with the unpaired one that closes against it
  // in the same plane (the horizontal closing directions opposite, the hinge axes on a line).
  m_finger_hinge.assign(count, -1);
  int hinges = 0;
  for (std::size_t b = 0; b < count; ++b) {
    if (m_finger_hinge[b] >= 0) continue;
    m_finger_hinge[b] = hinges;
    std::size_t best = count;
    double best_offset = 0.25 * (hinge[b] - Eigen::Vector3d(0, 0, hinge[b].z())).norm() + 1e-9;
    for (std::size_t o = b + 1; o < count; ++o) {
      if (m_finger_hinge[o] >= 0 || closing[b].dot(closing[o]) > -0.9) continue;
      const double offset = std::abs(axis[b].dot(hinge[o] - hinge[b]));
      if (offset < best_offset) {
        best_offset = offset;
        best = o;
      }
    }
    if (best < count) m_finger_hinge[best] = hinges;
    ++hinges;
  }
  // Each finger's affine map x = c + J z about its hinge's axis n.
  std::vector<Eigen::Matrix2d> hinge_mass(static_cast<std::size_t>(hinges),
                                          Eigen::Matrix2d::Zero());
  std::vector<const ContactNodeMap*> maps;
  for (std::size_t b = 0; b < count; ++b) {
    const FemBody& body = scene.bodies[b];
    const Eigen::Index n_nodes = body.mesh.nodes.rows();
    const Eigen::Vector3d& n = axis[b];
    Finger f;
    f.hinge = m_finger_hinge[b];
    f.rest.resize(3 * n_nodes);
    f.basis.resize(3 * n_nodes, 2);
    for (Eigen::Index i = 0; i < n_nodes; ++i) {
      const Eigen::Vector3d r = body.mesh.nodes.row(i).transpose() - hinge[b];
      const Eigen::Vector3d along = n.dot(r) * n;
      f.rest.segment<3>(3 * i) = hinge[b] + along;
      f.basis.block<3, 1>(3 * i, 0) = r - along;
      f.basis.block<3, 1>(3 * i, 1) = n.cross(r);
    }
    f.mass = consistent_mass_matrix(body, scene.material.density);
    const Eigen::VectorXd weights =
        scalar_mass_matrix(body, scene.material.density) * Eigen::VectorXd::Ones(n_nodes);
    m_fingers_mass += weights.sum();
    const Eigen::MatrixXd mj = f.mass.selfadjointView<Eigen::Lower>() * f.basis;
    hinge_mass[static_cast<std::size_t>(f.hinge)] += f.basis.transpose() * mj;
    std::vector<int> contact = surface_nodes(body);
    m_maps.push_back(std::make_unique<ReducedNodeMap>(contact, f.rest, f.basis, 2 * f.hinge));
    maps.push_back(m_maps.back().get());
    m_momentum.add_finger(f.mass, weights, contact);
    m_fingers.push_back(std::move(f));
  }
  m_nodes = std::make_unique<CombinedNodeMap>(maps);
  // The servos: stiffness I (2 pi f)^2, damping 2 zeta sqrt(K I) on the hinge's own motion.
  std::vector<Eigen::Triplet<double>> mass_entries, damping_entries;
  double stiffest = 0.0;
  for (int k = 0; k < hinges; ++k) {
    const Eigen::Matrix2d& m = hinge_mass[static_cast<std::size_t>(k)];
    const double inertia = 0.5 * m.trace();  // |r_perp|^2 weighted: J^T M J = I x identity
    const double omega = 2.0 * std::numbers::pi * rigid.bandwidth_hz;
    HingeServo servo;
    servo.stiffness = inertia * omega * omega;
    servo.max_torque = rigid.max_torque;
    stiffest = std::max(stiffest, servo.stiffness);
    m_inertias.push_back(inertia);
    m_servos.push_back(servo);
    const double damping = 2.0 * rigid.damping_ratio * std::sqrt(servo.stiffness * inertia);
    for (int j = 0; j < 2; ++j)
      for (int i = j; i < 2; ++i) {
        mass_entries.emplace_back(2 * k + i, 2 * k + j, m(i, j));
        damping_entries.emplace_back(2 * k + i, 2 * k + j, damping / inertia * m(i, j));
      }
  }
  m_hinges =
      std::make_unique<HingeServoProblem>(m_servos, kOrthogonalityPerServoStiffness * stiffest);
  GripperWorld w =
      make_gripper_world(*m_hinges, *m_nodes, scene, m_fingers_mass, object, object_pose, options);
  m_object = std::move(w.object);
  m_world = std::move(w.world);
  Eigen::SparseMatrix<double> hinge_mass_lower(2 * hinges, 2 * hinges);
  hinge_mass_lower.setFromTriplets(mass_entries.begin(), mass_entries.end());
  NewtonOptions newton = w.newton;
  newton.reuse_factorization = false;
  // The servos' damping is the Rayleigh mass term with alpha = 1 on a scaled damping mass.
  TimeIntegrationOptions integration = options.integration;
  integration.rayleigh_mass = 1.0;
  integration.rayleigh_stiffness = 0.0;
  m_stepper =
      std::make_unique<TimeStepper>(*m_world, m_world->mass_lower(hinge_mass_lower), integration,
                                    newton, [] { return std::make_unique<DenseCholeskySolver>(); });
  Eigen::SparseMatrix<double> damping_mass(m_world->num_dofs(), m_world->num_dofs());
  damping_mass.setFromTriplets(damping_entries.begin(), damping_entries.end());
  m_stepper->set_damping_mass(damping_mass);
}

RigidHingedGripper::~RigidHingedGripper() {
  release_world();
}

Eigen::VectorXd RigidHingedGripper::world_positions(std::size_t f) const {
  const Finger& finger = m_fingers[f];
  const Eigen::VectorXd local = finger.rest + finger.basis * hinge_state(f, m_stepper->state().y);
  Eigen::VectorXd x(local.size());
  for (Eigen::Index i = 0; i < local.size() / 3; ++i)
    x.segment<3>(3 * i) = m_gripper * Eigen::Vector3d(local.segment<3>(3 * i));
  return x;
}

SolveSummary RigidHingedGripper::initialise(double t, const RigidBodyState& base,
                                            const Eigen::VectorXd&) {
  m_base = base;
  m_base_acceleration.setZero();
  m_base_angular_acceleration.setZero();
  m_gripper = drone_pose(base) * m_mount;
  for (auto& map : m_maps) map->set_frame(m_gripper);
  const Eigen::VectorXd commands = m_rigid.angles(t);
  if (commands.size() != num_hinges())
    throw InputError("grasp: the rigid gripper's angle schedule gives " +
                     std::to_string(commands.size()) + " angles, its fingers make " +
                     std::to_string(num_hinges()) + " hinges");
  m_hinges->set_commands(commands);
  Eigen::VectorXd y(m_world->num_dofs());
  y.head(2 * num_hinges()) = HingeServoProblem::unknowns(commands);
  y.tail<12>() = settled_object(*m_object, m_object_start);
  require_clear_start(*m_world, y);
  m_stepper->reset({y, Eigen::VectorXd::Zero(y.size())}, t);
  record_world_positions(true, 0.0);
  SolveSummary s;
  s.status = SolveStatus::converged;
  return s;
}

GripperAdvance RigidHingedGripper::advance_to(double t, const RigidBodyState& base,
                                              const std::function<Eigen::VectorXd(double)>&) {
  GripperAdvance a;
  const double t0 = time();
  estimate_base_acceleration(t, base);
  const Eigen::Isometry3d from = drone_pose(m_base) * m_mount, to = drone_pose(base) * m_mount;
  while (time() < t - 1e-12) {
    const MotionState& state = m_stepper->state();
    const Eigen::Isometry3d start = m_gripper;
    // The gripper's frame and the servos' commands at END; gravity in that frame and the
    // rotational fictitious forces at the step's start, held over the step.
    auto place = [&](double end) {
      const double s = t > t0 ? (end - t0) / (t - t0) : 1.0;
      m_gripper = interpolate_pose(from, to, s);
      for (auto& map : m_maps) map->set_frame(m_gripper);
      m_hinges->set_commands(m_rigid.angles(end));
      const Eigen::Vector3d omega_body =
          (1.0 - s) * m_base.angular_velocity + s * base.angular_velocity;
      const Eigen::Matrix3d body_to_gripper = m_mount.linear().transpose();
      FrameMotion motion;
      motion.effective_gravity =
          m_gripper.linear().transpose() * (m_scene.gravity - m_base_acceleration);
      motion.angular_velocity = body_to_gripper * omega_body;
      motion.angular_acceleration = body_to_gripper * m_base_angular_acceleration;
      motion.rotation_centre = m_mount.inverse().translation();
      FramePlacement placed;
      placed.external = Eigen::VectorXd::Zero(state.y.size());
      placed.motion = m_gripper * start.inverse();
      for (std::size_t f = 0; f < m_fingers.size(); ++f) {
        const Finger& finger = m_fingers[f];
        const Eigen::Vector2d z = hinge_state(f, state.y), zdot = hinge_state(f, state.v);
        const Eigen::VectorXd x = finger.rest + finger.basis * z;
        Eigen::VectorXd gravity(x.size());
        for (Eigen::Index i = 0; i < x.size() / 3; ++i)
          gravity.segment<3>(3 * i) = motion.effective_gravity;
        placed.external.segment<2>(2 * finger.hinge) +=
            finger.basis.transpose() * (finger.mass.selfadjointView<Eigen::Lower>() * gravity) +
            rotational_fictitious_force(finger.mass, finger.basis, x, finger.basis * zdot, motion);
      }
      return placed;
    };
    auto restore = [&] {
      m_gripper = start;
      for (auto& map : m_maps) map->set_frame(start);
    };
    const FrameJumpStep r = step_with_frame_jump(
        *m_world, *m_stepper, std::min(m_options.time_step, t - time()), place, restore);
    if (!account_frame_jump_step(r, time(), a)) break;
  }
  finish_advance(t0, base);
  return a;
}

Eigen::VectorXd RigidHingedGripper::hinge_angles() const {
  return HingeServoProblem::angles(m_stepper->state().y.head(2 * num_hinges()));
}

Eigen::VectorXd RigidHingedGripper::hinge_torques() const {
  return m_hinges->torques(m_stepper->state().y.head(2 * num_hinges()));
}

}  // namespace softdrone
