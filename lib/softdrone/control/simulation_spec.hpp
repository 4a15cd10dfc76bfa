#pragma once
// The simulation file (JSON, SI units, strict keys; all sections optional except reference):
//   { "duration": 5, "time_step": 0.001, "control_rate_hz": 100,   // 0: continuous control
//     "body": {"mass": 1, "inertia": [0.08, 0.08, 0.14], "drag": 0, "gravity": [0, 0, -9.81]},
//     "rotors": {"arm_length": 0.17, "torque_coefficient": 0.016, "min_force": 0,
//                "max_force": 1e9, "enforce_limits": true},
//     "controller": {"type": "geometric" | "adaptive" | "feedforward", "k_p": 16, "k_v": 5.6,
//                    "k_r": 8.81, "k_omega": 2.54, "scale_with_mass": true, "knows_load": true,
//                    "gamma_f": 10, "gamma_tau": 10, "c_f": 2, "c_tau": 2,
//                    "bound_f": 20, "bound_tau": 2, "acceleration_filter_hz": 0},
//     "reference": {"type": "setpoint", "position": [x, y, z], "yaw": 0}
//                | {"type": "trajectory", "file": "trajectory.json"}   // a trajectory spec
//                | {"type": "lee2010_case1"},
//     "initial": {"position", "velocity", "rpy_deg" | "rotation" (9, row-major),
//                 "angular_velocity", "nominal": false},  // nominal: start on the reference
//     "targets": {"count": 20, "radius": 1, "center": [0, 0, 0], "seed": 1},  // setpoint runs
//     "load": {"type": "none"} | {"type": "point_mass", "mass": kg, "offset": [0, 0, -0.1]}
//           | {"type": "rigid_gripper", "density": kg/m^3, "volume": m^3, "offset": [..]}
//           | {"type": "fem", "scene": "scene.json", "mount_offset": [..] (body frame, m),
//              "force_scale_N": base weight (the FEM tolerance is relative to at least this),
//              "tendon_schedule": {"times": [..], "rest_lengths": [[..], ..]}},
//     "disturbance": {"force": [..] (world, N), "torque": [..] (body, N m)},
//     "output": {"vtu_stride": 10} }
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "softdrone/control/simulator.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/rom/rom_choice.hpp"
#include "softdrone/trajectory/trajectory_spec.hpp"

namespace softdrone {

struct SimulationSpec {
  SimulationConfig config;               // the template of every run
  std::vector<Eigen::Vector3d> targets;  // setpoint runs; empty: one run with the reference
  std::string reference_type;
  // "trajectory" references: the trajectory as read (studies move its waypoints) and its file.
  std::optional<TrajectorySpec> trajectory;
  std::filesystem::path trajectory_file;
  bool nominal_start = false;  // "initial": {"nominal": true}
  std::string load_type = "none";
  int vtu_stride = 10;
};

// Throws InputError naming the file and field for bad input. MODEL: the command's --rom / --full
// for an FEM load (else the load's "rom", else its scene's).
SimulationSpec load_simulation_spec(const std::filesystem::path& path,
                                    const ModelChoice& model = {});

// A "tendon_schedule" object: strictly increasing "times" (s), one row of NUM_GROUPS
// "rest_lengths" (m) per time, linear in between and held at the ends (linear_schedule).
std::function<Eigen::VectorXd(double)> read_tendon_schedule(JsonReader& schedule, int num_groups);
// The same for any row values: "times" and KEY (rows of COLUMNS values, or of the first row's
// count if COLUMNS < 0), each value times SCALE; WHAT names the values in errors.
std::function<Eigen::VectorXd(double)> read_row_schedule(JsonReader& schedule,
                                                         const std::string& key, int columns,
                                                         const std::string& what,
                                                         double scale = 1.0);

// The configurations to run (one per target, or the template).
std::vector<SimulationConfig> simulation_runs(const SimulationSpec& spec);

}  // namespace softdrone
