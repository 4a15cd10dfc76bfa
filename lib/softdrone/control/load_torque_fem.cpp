#include "softdrone/control/load_torque_fem.hpp"

#include <chrono>
#include <cmath>

#include "softdrone/control/fem_gripper_nodes.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/rom/gripper_equilibrium.hpp"

namespace softdrone {
namespace {

// World from base with the base pitched by THETA (b_z = [-sin, 0, cos], b_x = [cos, 0, sin]).
Eigen::Isometry3d pitched(const FemScene& scene, double theta) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitY())) * scene.base_pose;
}

}  // namespace

FemTorqueCurve fem_load_torque_curve(const FemScene& scene, const FemLoadOptions& o) {
  if (o.angles < 3 || o.angles % 2 == 0) {
    throw InputError("", "angles", "must be an odd number >= 3 (the grid contains theta = 0)");
  }
  if (!(o.theta_max > 0.0 && o.theta_max <= 1.5707963267948966 + 1e-12)) {
    throw InputError("", "theta_max", "must be in (0, pi/2] rad");
  }
  const auto start = std::chrono::steady_clock::now();
  FemTorqueCurve out;
  FemScene cancellable = scene;
  if (o.cancel) cancellable.solver.cancel = o.cancel;
  const std::unique_ptr<GripperEquilibrium> solver =
      make_gripper_equilibrium(cancellable, scene.rom.string(), log_info);
  const Eigen::VectorXd mass = lumped_node_masses(scene);
  out.gripper_mass = mass.sum();
  const Eigen::MatrixXd rest = rest_node_positions(scene);  // base frame
  const double g = scene.gravity.norm();
  const int half = o.angles / 2;
  out.theta.assign(static_cast<std::size_t>(o.angles), 0.0);
  out.torque.assign(static_cast<std::size_t>(o.angles), 0.0);
  double lever = 0.0;  // a length scale for the torque check
  for (int i = 0; i < rest.rows(); ++i)
    lever = std::max(lever, (rest.row(i).transpose() - o.center_of_mass).norm());
  auto solve_at = [&](int index, const Eigen::MatrixXd* warm) {
    const double theta = o.theta_max * (index - half) / half;
    const Eigen::Isometry3d pose = pitched(scene, theta);
    const SolveSummary s = solver->solve(scene.rest_lengths, pose, warm);
    if (s.status == SolveStatus::cancelled) throw ComputationError("FEM load torque: cancelled");
    if (!s.converged()) {
      out.converged = false;
      out.worst_status = "theta = " + std::to_string(theta) + ": " + s.report();
    } else {
      solver->certify();  // every answer of the curve (the reduced model only)
    }
    const Eigen::MatrixXd y = solver->positions();
    const Eigen::Vector3d c = pose * o.center_of_mass;
    Eigen::Vector3d pin_force = Eigen::Vector3d::Zero(), pin_torque = Eigen::Vector3d::Zero();
    Eigen::Index offset = 0;
    for (const FemBody& body : scene.bodies) {
      for (int p : body.pins) {
        const Eigen::Vector3d x = pose * Eigen::Vector3d(rest.row(offset + p).transpose());
        // The pin spring kappa/2 |y - x|^2 pulls the base point x towards the node y.
        const Eigen::Vector3d node = y.row(offset + p).transpose();
        const Eigen::Vector3d f = scene.pin_stiffness * (node - x);
        pin_force += f;
        pin_torque += (x - c).cross(f);
      }
      offset += body.mesh.nodes.rows();
    }
    Eigen::Vector3d weight = Eigen::Vector3d::Zero(), gravity_torque = Eigen::Vector3d::Zero();
    const Eigen::Vector3d effective = scene.gravity - scene.body_acceleration;
    for (int j = 0; j < y.rows(); ++j) {
      const Eigen::Vector3d f = mass[j] * effective;
      weight += f;
      const Eigen::Vector3d r = y.row(j).transpose() - c;
      gravity_torque += r.cross(f);
    }
    const double w = std::max(weight.norm(), 1e-300);
    out.max_force_balance_error =
        std::max(out.max_force_balance_error, (pin_force - weight).norm() / w);
    out.max_torque_balance_error =
        std::max(out.max_torque_balance_error,
                 (pin_torque - gravity_torque).norm() / (w * std::max(lever, 1e-300)));
    const auto k = static_cast<std::size_t>(index);
    out.theta[k] = theta;
    // Planar sense: theta grows by a rotation about -y. The pin reactions on the full FEM; on
    // the reduced model the weight's moment of the deformed mass, equal at any equilibrium (the
    // tendons are internal; the balance errors above check it on the full model), since the
    // reduced pins' micrometre displacements behind their stiff springs are not resolved.
    out.torque[k] = solver->reduced() ? -gravity_torque.y() : -pin_torque.y();
    if (index == half) {
      // m_L = sum m_j (c - y_j) . e_z with the quadrotor level (Theorem 2).
      for (int j = 0; j < y.rows(); ++j) out.first_moment += mass[j] * (c.z() - y(j, 2));
    }
    return y;
  };
  const Eigen::MatrixXd level = solve_at(half, nullptr);
  Eigen::MatrixXd warm = level;
  for (int i = half + 1; i < o.angles; ++i) warm = solve_at(i, &warm);
  warm = level;
  for (int i = half - 1; i >= 0; --i) warm = solve_at(i, &warm);
  (void)g;
  out.rom = solver->rom_report();
  out.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::unique_ptr<TableLoad> make_fem_load_torque(const FemScene& scene, const FemLoadOptions& o,
                                                const std::string& source) {
  const FemTorqueCurve c = fem_load_torque_curve(scene, o);
  if (!c.converged) throw ComputationError("FEM load torque: " + c.worst_status);
  auto table = std::make_unique<TableLoad>(c.theta, c.torque, std::max(c.first_moment, 0.0),
                                           scene.gravity.norm(), source);
  // The curve itself (what the analysis interpolates), its checks, and the reduced model's
  // certificate if solved on one.
  nlohmann::json report = {{"theta", c.theta},
                           {"torque", c.torque},
                           {"first_moment", c.first_moment},
                           {"gripper_mass", c.gripper_mass},
                           {"max_force_balance_error", c.max_force_balance_error},
                           {"max_torque_balance_error", c.max_torque_balance_error},
                           {"solve_s", c.solve_seconds}};
  if (!c.rom.is_null()) report["rom"] = c.rom;
  table->set_report(std::move(report));
  return table;
}

}  // namespace softdrone
