#pragma once
// The grasp trial file (JSON, SI units, strict keys; docs/grasping.md):
//   { "simulation": "flight.json",          // a simulation file (drone, controller, reference,
//                                           // duration, initial state); its load must be none
//     "gripper": {"scene": "scene.json", "mount_offset": [0, 0, -0.05],
//                 "tendon_schedule": {"times": [..], "rest_lengths": [[..], ..]}
//                 | "plan_schedule": "schedule.h5"    // plan-grasp's schedule file
//                 "winch_speed_m_s": 0.1,             // the winches' speed limit (default none)
//                 | "rigid": {"times": [..], "angles_deg": [[..], ..], // the rigid comparator
//                             "bandwidth_hz": 10, "damping_ratio": 1, "max_torque": 1},
//                 "youngs_modulus": Pa},             // overrides the scene's
//     "object": {"shape": "sphere" | "box" | "cylinder", "dimensions": [..] (m: radius; half
//                extents; radius and half length), "density": kg/m^3 | "mass": kg,
//                "position": [x, y, z] (centre, world), "yaw_deg": 0},
//     "contact": {"finger_object" | "finger_ground" | "object_ground":
//                 {"distance": 1e-3, "stiffness": 1e4, "friction": 0.5, "slip_velocity": 1e-3}},
//     "dynamics": {"time_step": 0.005, "scheme": "backward_euler" | "bdf2",
//                  "rayleigh_mass": 0, "rayleigh_stiffness": 0, "ground_height": 0},
//     "outcome": {"lift_m": 0.05, "held_radius_m": 0.15, "knocked_m": 0.03,
//                 "stable_error_m": 0.5},
//     "output": {"history_rate_hz": 50} }
#include <filesystem>

#include "softdrone/grasp/grasp_trial.hpp"
#include "softdrone/scene/finger_mesh_cache.hpp"

namespace softdrone {

// Throws InputError naming the file and field for bad input. The gripper's design is meshed
// through MESHES when given (a study's trials share one cache).
GraspTrialSpec load_grasp_trial_spec(const std::filesystem::path& path,
                                     FingerMeshCache* meshes = nullptr);

}  // namespace softdrone
