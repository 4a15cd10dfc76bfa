#include "softdrone/grasp/dynamic_gripper.hpp"

#include <algorithm>
#include <cmath>

#include "softdrone/dynamics/mass_matrix.hpp"
#include "softdrone/fem/coupled_bodies_problem.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/fem_newton_problem.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {

Eigen::Isometry3d interpolate_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                   double t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = (1.0 - t) * a.translation() + t * b.translation();
  pose.linear() =
      Eigen::Quaterniond(a.linear()).slerp(t, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  return pose;
}

Eigen::Isometry3d drone_pose(const RigidBodyState& state) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = state.rotation;
  pose.translation() = state.position;
  return pose;
}

Vector12d settled_object(RigidObjectProblem& object, const Eigen::Isometry3d& pose) {
  TimeStepper settle(object, object.mass_lower(), {});
  settle.reset({affine_coordinates(pose), Eigen::VectorXd::Zero(12)});
  object.lag_friction(affine_coordinates(pose), 1e3);
  settle.step(1e3);
  return settle.state().y;
}

void require_clear_start(const WorldContactProblem& world, const Eigen::VectorXd& y) {
  const WorldContactReport start = world.report(y);
  if (!(start.min_object_gap > 0.0) || !(start.min_ground_gap > 0.0))
    throw InputError(
        "grasp: at the start the fingers (in equilibrium at the drone's initial pose) "
        "reach " +
        std::to_string(-std::min(start.min_object_gap, start.min_ground_gap)) + " m into the " +
        (start.min_object_gap <= 0.0 ? "object" : "ground") +
        ": move the object or the drone's initial position");
}

bool DynamicGripperOptions::is_valid(std::string* error) const {
  if (!(time_step > 0.0) || !std::isfinite(time_step)) {
    if (error) *error = "time_step must be positive and finite (s)";
    return false;
  }
  std::string e;
  for (const auto& [c, name] :
       {std::pair{&finger_object, "finger_object"}, std::pair{&finger_ground, "finger_ground"},
        std::pair{&object_ground, "object_ground"}})
    if (!c->is_valid(&e)) {
      if (error) *error = std::string("contact.") + name + ": " + e;
      return false;
    }
  return integration.is_valid(error);
}

GripperWorld make_gripper_world(const NewtonProblem& fingers, const ContactNodeMap& nodes,
                                const FemScene& scene, double fingers_mass,
                                const AffineBody& object, const Eigen::Isometry3d& object_pose,
                                const DynamicGripperOptions& options) {
  GripperWorld w;
  w.object =
      std::make_unique<RigidObjectProblem>(object, options.object_ground, options.ground_height);
  w.object->set_gravity(scene.gravity);
  if (!w.object->admissible(affine_coordinates(object_pose)))
    throw InputError("grasp: the object starts in or below the ground");
  w.world = std::make_unique<WorldContactProblem>(fingers, nodes, *w.object, options.finger_object,
                                                  options.finger_ground, options.ground_height);
  w.newton = scene.solver;
  w.newton.force_floor = std::max(w.newton.force_floor, 9.81 * std::max(fingers_mass, object.mass));
  return w;
}

DynamicGripper::DynamicGripper(const FemScene& scene, const Eigen::Isometry3d& mount,
                               const AffineBody& object, const Eigen::Isometry3d& object_pose,
                               const DynamicGripperOptions& options)
    : m_scene(scene), m_mount(mount), m_options(options), m_object_start(object_pose) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("grasp: " + error);
  if (scene.bodies.empty()) throw InputError("grasp: the gripper scene has no bodies");
  std::vector<FemModel*> models;
  m_offsets.push_back(0);
  for (const FemBody& body : scene.bodies) {
    m_models.push_back(std::make_unique<FemModel>(body, scene.material, scene.pin_stiffness,
                                                  scene.num_groups, scene.self_contact));
    models.push_back(m_models.back().get());
    m_offsets.push_back(m_offsets.back() + m_models.back()->num_dofs());
  }
  if (m_models.size() == 1)
    m_fingers = std::make_unique<FemNewtonProblem>(*m_models.front());
  else
    m_fingers = std::make_unique<CoupledBodiesProblem>(models, scene.material.youngs_modulus,
                                                       scene.finger_contact);
  // Contact nodes and the block-diagonal mass of the fingers.
  m_nodes = std::make_unique<PositionNodeMap>(std::vector<int>{}, 0);
  std::vector<Eigen::Triplet<double>> mass_entries;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    m_nodes->append(surface_nodes(scene.bodies[b]), m_offsets[b]);
    const Eigen::SparseMatrix<double> m =
        consistent_mass_matrix(scene.bodies[b], scene.material.density);
    for (Eigen::Index c = 0; c < m.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(m, c); it; ++it)
        mass_entries.emplace_back(m_offsets[b] + it.row(), m_offsets[b] + it.col(), it.value());
    m_fingers_mass += scalar_mass_matrix(scene.bodies[b], scene.material.density).sum();
  }
  Eigen::SparseMatrix<double> finger_mass(m_offsets.back(), m_offsets.back());
  finger_mass.setFromTriplets(mass_entries.begin(), mass_entries.end());
  GripperWorld w =
      make_gripper_world(*m_fingers, *m_nodes, scene, m_fingers_mass, object, object_pose, options);
  m_object = std::move(w.object);
  m_world = std::move(w.world);
  const NewtonOptions& newton = w.newton;
  m_stepper = std::make_unique<TimeStepper>(*m_world, m_world->mass_lower(finger_mass),
                                            options.integration, newton);
  // Rayleigh damping of the fingers only (none of the object's flight).
  Eigen::SparseMatrix<double> damping_mass = finger_mass;
  damping_mass.conservativeResize(m_world->num_dofs(), m_world->num_dofs());
  m_stepper->set_damping_mass(damping_mass);
}

DynamicGripper::~DynamicGripper() = default;

void DynamicGripper::place_base(const Eigen::Isometry3d& gripper_pose) {
  for (auto& m : m_models) m->set_base(gripper_pose, m_scene.gravity);
}

SolveSummary DynamicGripper::initialise(double t, const RigidBodyState& base,
                                        const Eigen::VectorXd& lengths) {
  m_base = base;
  const Eigen::Isometry3d gripper = drone_pose(base) * m_mount;
  FemScene scene = m_scene;
  scene.rest_lengths = lengths;
  scene.body_acceleration.setZero();
  EquilibriumSolver fingers(scene);
  const SolveSummary s = fingers.solve(lengths, gripper);
  const Eigen::MatrixXd p = fingers.positions();
  Eigen::VectorXd y(m_world->num_dofs());
  for (Eigen::Index i = 0; i < p.rows(); ++i) y.segment<3>(3 * i) = p.row(i).transpose();
  y.tail<12>() = settled_object(*m_object, m_object_start);
  place_base(gripper);
  for (auto& m : m_models) m->set_rest_lengths(lengths);
  require_clear_start(*m_world, y);
  m_stepper->reset({y, Eigen::VectorXd::Zero(y.size())}, t);
  return s;
}

GripperAdvance DynamicGripper::advance_to(double t, const RigidBodyState& base,
                                          const std::function<Eigen::VectorXd(double)>& schedule) {
  GripperAdvance a;
  const double t0 = time();
  const Eigen::Isometry3d from = drone_pose(m_base) * m_mount, to = drone_pose(base) * m_mount;
  while (time() < t - 1e-12) {
    const double h = std::min(m_options.time_step, t - time());
    const double end = time() + h;
    const Eigen::Isometry3d start_pose =
        interpolate_pose(from, to, t > t0 ? (time() - t0) / (t - t0) : 1.0);
    const Eigen::Isometry3d end_pose =
        interpolate_pose(from, to, t > t0 ? (end - t0) / (t - t0) : 1.0);
    place_base(end_pose);
    // The base's rigid motion over the step at each finger node: what the damping is relative to.
    const Eigen::Isometry3d carry = end_pose * start_pose.inverse();
    const Eigen::VectorXd& y = m_stepper->state().y;
    Eigen::VectorXd frame_velocity = Eigen::VectorXd::Zero(y.size());
    for (int i = 0; i < m_offsets.back() / 3; ++i) {
      const Eigen::Vector3d x = y.segment<3>(3 * i);
      frame_velocity.segment<3>(3 * i) = (carry * x - x) / h;
    }
    if (schedule) {
      const Eigen::VectorXd l = schedule(end);
      for (auto& m : m_models) m->set_rest_lengths(l);
    }
    m_world->begin_step(m_stepper->state().y, m_stepper->state().v, h);
    const StepReport r = m_stepper->step(h, Eigen::VectorXd(), frame_velocity);
    ++a.steps;
    a.substeps += r.substeps;
    a.newton_iterations += r.iterations;
    if (!r.solve.converged()) {
      a.converged = false;
      a.failure = r.solve.report();
      break;
    }
  }
  m_base = base;
  return a;
}

void DynamicGripper::pin_wrench(Eigen::Vector3d& force_world, Eigen::Vector3d& torque_body) const {
  force_world.setZero();
  Eigen::Vector3d torque_world = Eigen::Vector3d::Zero();
  const Eigen::VectorXd& y = m_stepper->state().y;
  for (std::size_t b = 0; b < m_models.size(); ++b) {
    const FemModel& m = *m_models[b];
    const Eigen::MatrixXd& targets = m.pin_energy().targets();
    const std::vector<int>& pins = m.body().pins;
    for (std::size_t i = 0; i < pins.size(); ++i) {
      const Eigen::Vector3d x = targets.row(static_cast<Eigen::Index>(i)).transpose();
      const Eigen::Vector3d f =
          m.pin_energy().stiffness() * (y.segment<3>(m_offsets[b] + 3 * pins[i]) - x);
      force_world += f;
      torque_world += (x - m_base.position).cross(f);
    }
  }
  torque_body = m_base.rotation.transpose() * torque_world;
}

Eigen::Isometry3d DynamicGripper::object_pose() const {
  return affine_pose(m_world->object_coordinates(m_stepper->state().y));
}

Eigen::Vector3d DynamicGripper::object_velocity() const {
  return m_stepper->state().v.tail<12>().head<3>();
}

WorldContactReport DynamicGripper::contact_report() const {
  return m_world->report(m_stepper->state().y);
}

Eigen::MatrixXd DynamicGripper::finger_positions() const {
  const Eigen::VectorXd& y = m_stepper->state().y;
  const Eigen::Index n = m_offsets.back() / 3;
  Eigen::MatrixXd p(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) p.row(i) = y.segment<3>(3 * i).transpose();
  return p;
}

}  // namespace softdrone
