#pragma once
// The trajectory file (JSON, SI units, strict keys):
//   { "degree": 7,                      // optional, odd in [7, 15]
//     "time_allocation": false,         // optional: re-time interior waypoints, total kept
//     "waypoints": [ { "t": 0, "p": [x, y, z], "v": [..], "a": [..], "j": [..],
//                      "yaw": rad, "yaw_rate": rad/s }, ... ] }
// p is required at every waypoint; v, a, j, yaw, yaw_rate are optional. The first and last
// waypoints are at rest unless they say otherwise (v = a = j = 0, yaw rate and its derivatives
// 0); yaw is 0 at the first waypoint unless given, and free elsewhere unless given.
#include <filesystem>

#include "softdrone/trajectory/min_snap.hpp"

namespace softdrone {

struct TrajectorySpec {
  MinSnapProblem problem;
  bool time_allocation = false;
};

// Throws InputError naming the file and field for bad input (non-increasing times, missing p,
// wrong shapes, unknown keys).
TrajectorySpec load_trajectory_spec(const std::filesystem::path& path);

// Solves SPEC (with time allocation if asked); InputError messages are prefixed with FILE.
MinSnapResult solve_trajectory_spec(const TrajectorySpec& spec,
                                    const std::filesystem::path& file = {});

}  // namespace softdrone
