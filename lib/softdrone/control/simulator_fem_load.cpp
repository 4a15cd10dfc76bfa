#include "softdrone/control/simulator_fem_load.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>

#include "softdrone/control/fem_gripper_nodes.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/rom/gripper_equilibrium.hpp"

namespace softdrone {
namespace {

struct FemLoadState {
  std::unique_ptr<GripperEquilibrium> solver;
  Eigen::MatrixXd warm;  // last converged equilibrium (body frame), empty before the first
  LoadWrench last;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  // the scene's gravity
  std::vector<int> pins;                              // assembled node indices
  Eigen::MatrixXd pin_rest;                           // #pins by 3, gripper frame
  double stiffness = 0.0;
  double mass = 0.0;
  Eigen::VectorXd masses;  // lumped nodal masses, assembled
  Eigen::VectorXd rest_lengths;
  int solves = 0;
  int certified_at = -1;  // the solve count when the last reduced answer was certified
  bool last_converged = false;
};

constexpr std::size_t kDrawnNodes = 2000;

// A reduced answer is certified every kCertifyEvery solves (from the first) and at the end.
constexpr int kCertifyEvery = 100;

}  // namespace

LoadModel fem_gripper_load(const FemScene& scene, const Eigen::Isometry3d& mount,
                           std::function<Eigen::VectorXd(double)> schedule,
                           std::shared_ptr<FemLoadStats> stats, double force_scale) {
  // The FEM's load scale is at least |g| |m|_2 (nodal weights) of each body; a FORCE_SCALE above
  // it loosens the relative tolerance so that tolerance * load scale >= tolerance * FORCE_SCALE.
  FemScene tuned = scene;
  const Eigen::VectorXd masses = lumped_node_masses(scene);
  double weight = std::numeric_limits<double>::infinity();
  Eigen::Index first = 0;
  for (const FemBody& body : scene.bodies) {
    const Eigen::Index n = body.mesh.nodes.rows();
    weight = std::min(weight, scene.gravity.norm() * masses.segment(first, n).norm());
    first += n;
  }
  if (force_scale > 0.0 && weight > 0.0 && force_scale > weight) {
    tuned.solver.tolerance = scene.solver.tolerance * force_scale / weight;
  }
  if (stats) stats->tolerance = tuned.solver.tolerance;
  auto st = std::make_shared<FemLoadState>();
  st->solver = make_gripper_equilibrium(tuned, tuned.rom.string(), log_info);
  st->stiffness = scene.pin_stiffness;
  st->gravity = scene.gravity;
  st->rest_lengths = scene.rest_lengths;
  // The mass and rest inertia about the drone's centre of mass (lumped nodal masses), and the
  // pins, in assembled numbering.
  LoadModel load;
  load.name = "fem_gripper";
  std::vector<Eigen::Vector3d> pin_rest;
  std::vector<Eigen::Vector3d> points;
  st->masses = masses;
  int offset = 0;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const FemBody& body = scene.bodies[b];
    const Eigen::MatrixXd& x = body.mesh.nodes;
    const auto m = st->masses.segment(offset, x.rows());
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const Eigen::Vector3d r = mount * Eigen::Vector3d(x.row(i).transpose());
      load.mass += m(i);
      load.inertia += m(i) * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
      points.push_back(r);
    }
    for (int p : body.pins) {
      st->pins.push_back(offset + p);
      pin_rest.push_back(x.row(p).transpose());
    }
    offset += static_cast<int>(x.rows());
  }
  st->mass = load.mass;
  st->pin_rest.resize(static_cast<Eigen::Index>(pin_rest.size()), 3);
  for (std::size_t i = 0; i < pin_rest.size(); ++i) {
    st->pin_rest.row(static_cast<Eigen::Index>(i)) = pin_rest[i].transpose();
  }
  // The drone's VTU frames draw the gripper's rest shape: every node up to kDrawnNodes, else
  // every k-th (a 10-node-tet gripper has ~50000, which made the frames the run's cost).
  const std::size_t stride = (points.size() + kDrawnNodes - 1) / kDrawnNodes;
  load.points_body.resize(static_cast<Eigen::Index>((points.size() + stride - 1) / stride), 3);
  for (std::size_t i = 0; i < points.size(); i += stride) {
    load.points_body.row(static_cast<Eigen::Index>(i / stride)) = points[i].transpose();
  }
  load.wrench = [st, mount, schedule, stats](const LoadInput& in) {
    // The equilibrium is solved in the body frame (thesis Sec. 2.3.2: the gripper in the body
    // frame under gravity and the base acceleration). Energy (6.2) is invariant under a rigid
    // motion of the base that also rotates gravity, so the world equilibrium at the drone pose
    // under g - a is the body-frame one (base at MOUNT, effective gravity R^T (g - a)) carried
    // rigidly. In the body frame the previous equilibrium is the warm start as it is (no rigid
    // carry of a configuration expressed at the last pose), and the coordinates stay of the
    // gripper's size wherever the drone flies.
    const Eigen::Matrix3d& r = in.state.rotation;
    const Eigen::Vector3d g_body = r.transpose() * (in.gravity - in.acceleration);
    st->solver->set_body_acceleration(st->gravity - g_body);  // effective gravity = g_body
    const Eigen::VectorXd l = schedule ? schedule(in.t) : st->rest_lengths;
    const SolveSummary s = st->solver->solve(l, mount, st->warm.size() ? &st->warm : nullptr);
    st->last_converged = s.converged();
    if (st->solves++ % kCertifyEvery == 0 && s.converged()) {
      st->solver->certify();
      st->certified_at = st->solves;
    }
    if (stats) {
      ++stats->solves;
      stats->newton_iterations += s.iterations;
      stats->solve_seconds += s.solve_seconds;
      stats->worst_residual = std::max(stats->worst_residual, s.residual);
    }
    LoadSolveInfo info;
    info.solved = true;
    info.converged = s.converged();
    info.iterations = s.iterations;
    info.residual = s.residual;
    info.seconds = s.solve_seconds;
    if (!s.converged()) {
      // Never use a non-converged configuration: hold the last wrench and say so.
      if (stats) {
        ++stats->failed_solves;
        stats->last_failure = s.report();
      }
      LoadWrench held = st->last;
      held.solve = info;
      return held;
    }
    st->warm = st->solver->positions();
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    if (st->solver->reduced()) {
      // Equal to the pin reactions at any equilibrium (the tendons are internal): the weight
      // of the deformed mass, sum m_i g_body at the nodes y_i. The reduced model's pin
      // displacements (micrometres behind a 1e6 N/m spring) are not resolved, its positions are.
      for (Eigen::Index i = 0; i < st->warm.rows(); ++i) {
        const Eigen::Vector3d f = st->masses[i] * g_body;
        force += f;
        torque += Eigen::Vector3d(st->warm.row(i).transpose()).cross(f);
      }
    } else {
      // Pin springs (6.18), quadratic reading: force kappa (y - x) on the base at pin point x.
      for (std::size_t i = 0; i < st->pins.size(); ++i) {
        const Eigen::Vector3d x =
            mount * Eigen::Vector3d(st->pin_rest.row(static_cast<Eigen::Index>(i)).transpose());
        const Eigen::Vector3d y = st->warm.row(st->pins[i]).transpose();
        const Eigen::Vector3d f = st->stiffness * (y - x);
        force += f;
        torque += x.cross(f);  // body frame, about the base centre of mass (the body origin)
      }
    }
    LoadWrench w;
    w.force = r * (force - st->mass * g_body);  // world; the weight m_L (g - a) is lumped
    w.torque = torque;
    w.solve = info;
    st->last = w;
    return w;
  };
  // A copy has a solver of its own (no statistics: they are this load's).
  if (!stats) {
    load.copy = [scene, mount, schedule, force_scale] {
      return fem_gripper_load(scene, mount, schedule, nullptr, force_scale);
    };
  }
  if (st->solver->reduced()) {
    load.report = [st] {
      if (st->certified_at != st->solves && st->last_converged) {
        st->solver->certify();  // the last answer
        st->certified_at = st->solves;
      }
      return nlohmann::json{{"rom", st->solver->rom_report()}};
    };
  }
  return load;
}

std::function<Eigen::VectorXd(double)> linear_schedule(std::vector<double> times,
                                                       Eigen::MatrixXd rest_lengths) {
  return [times, rest_lengths](double t) -> Eigen::VectorXd {
    if (t <= times.front()) return rest_lengths.row(0).transpose();
    if (t >= times.back()) return rest_lengths.bottomRows(1).transpose();
    const auto it = std::upper_bound(times.begin(), times.end(), t);
    const auto k = static_cast<Eigen::Index>(it - times.begin()) - 1;
    const double s = (t - times[static_cast<std::size_t>(k)]) /
                     (times[static_cast<std::size_t>(k) + 1] - times[static_cast<std::size_t>(k)]);
    return ((1.0 - s) * rest_lengths.row(k) + s * rest_lengths.row(k + 1)).transpose();
  };
}

}  // namespace softdrone
