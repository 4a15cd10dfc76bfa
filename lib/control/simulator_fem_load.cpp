#include "control/simulator_fem_load.hpp"

#include <Eigen/Dense>
#include <algorithm>

#include "fem/equilibrium_solver.hpp"

namespace softdrone {
namespace {

struct FemLoadState {
  explicit FemLoadState(const FemScene& s) : solver(s) {}
  EquilibriumSolver solver;
  Eigen::MatrixXd warm;  // last equilibrium (world), empty before the first solve
  Eigen::Isometry3d warm_pose = Eigen::Isometry3d::Identity();  // the base pose of WARM
  LoadWrench last;
  std::vector<int> pins;     // assembled node indices
  Eigen::MatrixXd pin_rest;  // #pins by 3, gripper frame
  double stiffness = 0.0;
  double mass = 0.0;
  Eigen::VectorXd rest_lengths;
};

}  // namespace

LoadModel fem_gripper_load(const FemScene& scene, const Eigen::Isometry3d& mount,
                           std::function<Eigen::VectorXd(double)> schedule,
                           std::shared_ptr<FemLoadStats> stats) {
  auto st = std::make_shared<FemLoadState>(scene);
  st->stiffness = scene.pin_stiffness;
  st->rest_lengths = scene.rest_lengths;
  // Lumped nodal masses (density * tet volume / 4), the mass and rest inertia about the drone's
  // centre of mass, and the pins, in assembled numbering.
  LoadModel load;
  load.name = "fem_gripper";
  std::vector<Eigen::Vector3d> pin_rest;
  std::vector<Eigen::Vector3d> points;
  const std::vector<int>& offsets = st->solver.body_offsets();
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const FemBody& body = scene.bodies[b];
    const Eigen::MatrixXd& x = body.mesh.nodes;
    Eigen::VectorXd m = Eigen::VectorXd::Zero(x.rows());
    for (Eigen::Index e = 0; e < body.mesh.tets.rows(); ++e) {
      const Eigen::Vector3d a = x.row(body.mesh.tets(e, 0)).transpose();
      Eigen::Matrix3d d;
      for (int k = 0; k < 3; ++k) d.col(k) = x.row(body.mesh.tets(e, k + 1)).transpose() - a;
      const double v = std::abs(d.determinant()) / 6.0;
      for (int k = 0; k < 4; ++k) m(body.mesh.tets(e, k)) += scene.material.density * v / 4.0;
    }
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const Eigen::Vector3d r = mount * Eigen::Vector3d(x.row(i).transpose());
      load.mass += m(i);
      load.inertia += m(i) * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
      points.push_back(r);
    }
    for (int p : body.pins) {
      st->pins.push_back(offsets[b] + p);
      pin_rest.push_back(x.row(p).transpose());
    }
  }
  st->mass = load.mass;
  st->pin_rest.resize(static_cast<Eigen::Index>(pin_rest.size()), 3);
  for (std::size_t i = 0; i < pin_rest.size(); ++i) {
    st->pin_rest.row(static_cast<Eigen::Index>(i)) = pin_rest[i].transpose();
  }
  load.points_body.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) {
    load.points_body.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  }
  load.wrench = [st, mount, schedule, stats](const LoadInput& in) {
    Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
    body.linear() = in.state.rotation;
    body.translation() = in.state.position;
    const Eigen::Isometry3d pose = body * mount;
    const Eigen::VectorXd l = schedule ? schedule(in.t) : st->rest_lengths;
    st->solver.set_body_acceleration(in.acceleration);
    // Warm start: the last equilibrium carried rigidly to the new base pose.
    Eigen::MatrixXd start;
    if (st->warm.size()) {
      const Eigen::Isometry3d move = pose * st->warm_pose.inverse();
      start = (st->warm * move.linear().transpose()).rowwise() + move.translation().transpose();
    }
    const SolveSummary s = st->solver.solve(l, pose, start.size() ? &start : nullptr);
    if (stats) {
      ++stats->solves;
      stats->newton_iterations += s.iterations;
      stats->solve_seconds += s.solve_seconds;
    }
    if (!s.converged()) {
      if (stats) {
        ++stats->failed_solves;
        stats->last_failure = s.report();
      }
      return st->last;
    }
    st->warm = st->solver.positions();
    st->warm_pose = pose;
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < st->pins.size(); ++i) {
      const Eigen::Vector3d x =
          pose * Eigen::Vector3d(st->pin_rest.row(static_cast<Eigen::Index>(i)).transpose());
      const Eigen::Vector3d y = st->warm.row(st->pins[i]).transpose();
      const Eigen::Vector3d f = st->stiffness * (y - x);  // the pin spring pulls the base
      force += f;
      torque += (x - in.state.position).cross(f);
    }
    LoadWrench w;
    w.force = force - st->mass * (in.gravity - in.acceleration);  // the rest is lumped
    w.torque = in.state.rotation.transpose() * torque;
    st->last = w;
    return w;
  };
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
