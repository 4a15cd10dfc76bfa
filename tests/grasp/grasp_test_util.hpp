#pragma once
// Fixtures of the grasp tests: a two-finger gripper of tendon-driven box fingers hanging from
// the palm (gripper frame z = 0), 7 cm apart, and small helpers.
#include <Eigen/Core>

#include "softdrone/grasp/dynamic_gripper.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"

namespace softdrone::test {

inline constexpr double kFingerLength = 0.12, kFingerWidth = 0.02;

// A box finger hanging from the palm (z = 0 of the gripper frame) with its inner face at
// x = SIDE * INNER, pinned at the top, with a flexor tendon along the inner face's centre line.
inline FemBody box_finger(double side, double inner) {
  const Eigen::Vector3i cells(2, 2, 8);
  FemBody body;
  body.mesh = structured_box_mesh({kFingerWidth, kFingerWidth, kFingerLength}, cells);
  auto index = [&](int i, int j, int k) { return i + (cells.x() + 1) * (j + (cells.y() + 1) * k); };
  for (Eigen::Index n = 0; n < body.mesh.nodes.rows(); ++n) {
    const Eigen::Vector3d p = body.mesh.nodes.row(n).transpose();
    // Box x in [0, w]: inner face at local x = 0, mirrored for the finger on the -x side.
    body.mesh.nodes.row(n) << side * (inner + p.x()), p.y() - 0.5 * kFingerWidth,
        p.z() - kFingerLength;
  }
  if (side < 0.0) body.mesh.tets.col(0).swap(body.mesh.tets.col(1));  // the mirror flips them
  for (int j = 0; j <= cells.y(); ++j)
    for (int i = 0; i <= cells.x(); ++i) body.pins.push_back(index(i, j, cells.z()));
  Tendon t;
  for (int k = 0; k <= cells.z(); ++k) t.nodes.push_back(index(0, cells.y() / 2, k));
  t.stiffness = 200.0;
  t.group = 0;
  body.tendons.push_back(t);
  body.fingertips = {index(0, cells.y() / 2, 0)};
  return body;
}

inline FemScene two_finger_scene() {
  FemScene scene;
  scene.bodies = {box_finger(1.0, 0.035), box_finger(-1.0, 0.035)};
  scene.material.youngs_modulus = 1e5;
  scene.material.density = 1000.0;
  scene.pin_stiffness = 1e5;
  scene.num_groups = 1;
  scene.rest_lengths = Eigen::VectorXd::Constant(1, kFingerLength + 0.01);  // slack
  scene.solver.tolerance = 1e-8;
  return scene;
}

inline RigidBodyState hovering_at(double z) {
  RigidBodyState s;
  s.position = Eigen::Vector3d(0.0, 0.0, z);
  return s;
}

inline AffineBody sphere(double radius, double density) {
  RigidShape s;
  s.kind = ShapeKind::sphere;
  s.dimensions = Eigen::Vector3d(radius, 0, 0);
  return AffineBody::from_density(s, density);
}

}  // namespace softdrone::test
