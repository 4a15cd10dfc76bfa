#include "softdrone/grasp/carried_fingers.hpp"

#include <algorithm>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {
constexpr int kMaxFrameHalvings = 6;
}

FrameJumpStep step_with_frame_jump(WorldContactProblem& world, TimeStepper& stepper, double h,
                                   const std::function<FramePlacement(double end)>& place,
                                   const std::function<void()>& restore) {
  const MotionState& state = stepper.state();
  const double t0 = stepper.time(), smallest = h / (1 << kMaxFrameHalvings);
  int spent = 0;  // Newton iterations of carried attempts that did not converge
  for (;; h *= 0.5) {
    FrameJumpStep s;
    restore();
    world.begin_step(state.y, state.v, h);  // friction lagged with the start frames
    const FramePlacement placed = place(t0 + h);
    Eigen::VectorXd start;
    if (!world.admissible(state.y)) {
      start = world.with_object_moved(state.y, placed.motion);
      s.carried = world.admissible(start);
      if (!s.carried) {
        if (h > smallest) continue;
        restore();
        s.placed = false;
        s.failure =
            "the fingers' frames cannot move on without a node entering the object or the "
            "ground, even in 1/" +
            std::to_string(1 << kMaxFrameHalvings) + " of a step";
        return s;
      }
    }
    s.h = h;
    s.report =
        stepper.step(h, placed.external, Eigen::VectorXd(), s.carried ? start : Eigen::VectorXd());
    s.report.iterations += spent;
    // A carried start that did not converge even in substeps, the state not moved: split the
    // jump instead, as without the carry.
    if (!s.carried || s.report.solve.converged() || stepper.time() != t0 || !(h > smallest))
      return s;
    spent = s.report.iterations;
  }
}

bool account_frame_jump_step(const FrameJumpStep& r, double now, GripperAdvance& a) {
  if (!r.placed) {
    a.converged = false;
    a.jammed = true;
    a.jam_time = now;
    a.failure = r.failure;
    return false;
  }
  ++a.steps;
  if (r.carried) ++a.carried_steps;
  a.substeps += r.report.substeps;
  a.newton_iterations += r.report.iterations;
  if (!r.report.solve.converged()) {
    a.converged = false;
    a.failure = r.report.solve.report();
    return false;
  }
  return true;
}

void FingerMomentumBalance::add_finger(Eigen::SparseMatrix<double> mass_lower,
                                       Eigen::VectorXd node_masses,
                                       std::vector<int> contact_nodes) {
  Finger f;
  f.first_contact_row = m_fingers.empty()
                            ? 0
                            : m_fingers.back().first_contact_row +
                                  static_cast<int>(m_fingers.back().contact_nodes.size());
  f.mass = std::move(mass_lower);
  f.node_masses = std::move(node_masses);
  f.contact_nodes = std::move(contact_nodes);
  m_fingers.push_back(std::move(f));
}

void FingerMomentumBalance::record(const std::vector<Eigen::VectorXd>& world_positions, bool reset,
                                   double h) {
  for (std::size_t b = 0; b < m_fingers.size(); ++b) {
    auto& past = m_fingers[b].history;
    if (reset) {
      past = {world_positions[b], world_positions[b], world_positions[b]};
    } else {
      past[0] = std::move(past[1]);
      past[1] = std::move(past[2]);
      past[2] = world_positions[b];
    }
  }
  m_steps = reset ? Eigen::Vector2d::Zero() : Eigen::Vector2d(m_steps[1], h);
}

void FingerMomentumBalance::wrench(const Eigen::MatrixXd& contact, const Eigen::Vector3d& gravity,
                                   const RigidBodyState& base, Eigen::Vector3d& force_world,
                                   Eigen::Vector3d& torque_body) const {
  force_world.setZero();
  Eigen::Vector3d torque_world = Eigen::Vector3d::Zero();
  const double ha = m_steps[0], hb = m_steps[1];
  for (const Finger& finger : m_fingers) {
    const auto& x = finger.history;
    const Eigen::VectorXd a =
        ha > 0.0 && hb > 0.0
            ? Eigen::VectorXd(2.0 * ((x[2] - x[1]) / hb - (x[1] - x[0]) / ha) / (ha + hb))
            : Eigen::VectorXd::Zero(x[2].size());
    Eigen::VectorXd f = -(finger.mass.selfadjointView<Eigen::Lower>() * a);
    for (Eigen::Index i = 0; i < finger.node_masses.size(); ++i)
      f.segment<3>(3 * i) += finger.node_masses[i] * gravity;
    for (std::size_t k = 0; k < finger.contact_nodes.size(); ++k)
      f.segment<3>(3 * finger.contact_nodes[k]) +=
          contact.row(finger.first_contact_row + static_cast<int>(k)).transpose();
    for (Eigen::Index i = 0; i < f.size() / 3; ++i) {
      force_world += f.segment<3>(3 * i);
      torque_world +=
          (x[2].segment<3>(3 * i) - base.position).cross(Eigen::Vector3d(f.segment<3>(3 * i)));
    }
  }
  torque_body = base.rotation.transpose() * torque_world;
}

CarriedFingersGripper::CarriedFingersGripper(const FemScene& scene, const Eigen::Isometry3d& mount,
                                             const Eigen::Isometry3d& object_pose,
                                             const DynamicGripperOptions& options)
    : m_scene(scene), m_mount(mount), m_options(options), m_object_start(object_pose) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("grasp: " + error);
}

void CarriedFingersGripper::release_world() {
  m_stepper.reset();
  m_world.reset();
}

void CarriedFingersGripper::record_world_positions(bool reset, double h) {
  std::vector<Eigen::VectorXd> x;
  for (std::size_t b = 0; b < finger_count(); ++b) x.push_back(world_positions(b));
  m_momentum.record(x, reset, h);
}

void CarriedFingersGripper::estimate_base_acceleration(double t, const RigidBodyState& base) {
  const double t0 = time();
  if (t > t0) {
    m_base_acceleration = (base.velocity - m_base.velocity) / (t - t0);
    m_base_angular_acceleration = (base.angular_velocity - m_base.angular_velocity) / (t - t0);
  }
}

void CarriedFingersGripper::finish_advance(double t0, const RigidBodyState& base) {
  if (time() > t0) record_world_positions(false, time() - t0);
  m_base = base;
}

void CarriedFingersGripper::pin_wrench(Eigen::Vector3d& force_world,
                                       Eigen::Vector3d& torque_body) const {
  m_momentum.wrench(m_world->node_contact_forces(m_stepper->state().y), m_scene.gravity, m_base,
                    force_world, torque_body);
}

Eigen::Isometry3d CarriedFingersGripper::object_pose() const {
  return affine_pose(m_world->object_coordinates(m_stepper->state().y));
}

WorldContactReport CarriedFingersGripper::contact_report() const {
  return m_world->report(m_stepper->state().y);
}

Eigen::MatrixXd CarriedFingersGripper::finger_positions() const {
  std::vector<Eigen::VectorXd> x;
  Eigen::Index total = 0;
  for (std::size_t b = 0; b < finger_count(); ++b) {
    x.push_back(world_positions(b));
    total += x.back().size() / 3;
  }
  Eigen::MatrixXd p(total, 3);
  Eigen::Index row = 0;
  for (const Eigen::VectorXd& xb : x)
    for (Eigen::Index i = 0; i < xb.size() / 3; ++i)
      p.row(row++) = xb.segment<3>(3 * i).transpose();
  return p;
}

}  // namespace softdrone
