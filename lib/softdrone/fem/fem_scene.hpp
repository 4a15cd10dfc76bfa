#pragma once
// A scene: the bodies (one per finger, or one pinned mesh), the material, the loads and the
// solver options, as plain data; scene/scene_file.hpp reads one from a scene file
// (docs/fem.md, "Scene file").
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/material.hpp"
#include "softdrone/fem/newton_solver.hpp"

namespace softdrone {

struct FemScene {
  std::vector<FemBody> bodies;  // rest positions in the base (gripper) frame
  Material material;
  double pin_stiffness = 1.0e5;                                 // N/m
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};                     // m/s^2, world frame
  Eigen::Vector3d body_acceleration = Eigen::Vector3d::Zero();  // of the base, m/s^2, world
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();  // world from base
  int num_groups = 0;                                           // actuators (coupled rest lengths)
  Eigen::VectorXd rest_lengths;                                 // one per group (m)
  NewtonOptions solver;
  // Self-contact of the bodies' contact_surfaces (a design scene's cutout faces; on by default).
  ContactOptions self_contact;
  // Contact between different bodies (the fingers of a gripper meet at full closure; on by
  // default; fem/body_contact_energy.hpp).
  ContactOptions finger_contact;
  // The design file a design scene's fingers were meshed from (empty for other meshes).
  std::filesystem::path design;
  // "rom": a reduced model of the scene's finger (docs/rom.md), a file or "auto", that the
  // loops (solve, ik, plan-grasp, simulate, stability, reach) use unless told --full; empty:
  // the full FEM.
  std::filesystem::path rom;
};

}  // namespace softdrone
