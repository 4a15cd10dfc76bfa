#include "softdrone/trajectory/trajectory_spec.hpp"

#include "softdrone/io/json_reader.hpp"

namespace softdrone {

TrajectorySpec load_trajectory_spec(const std::filesystem::path& path) {
  JsonReader root = JsonReader::from_file(path);
  TrajectorySpec spec;
  spec.problem.degree = root.integer_or("degree", 7, 7, 15);
  if (spec.problem.degree % 2 == 0) root.fail("degree", "must be odd (7, 9, ..., 15)");
  spec.time_allocation = root.boolean_or("time_allocation", false);
  std::vector<JsonReader> points = root.objects("waypoints");
  if (points.size() < 2) root.fail("waypoints", "needs at least 2 waypoints");
  const int r = spec.problem.shared_derivatives();
  for (std::size_t i = 0; i < points.size(); ++i) {
    JsonReader& w = points[i];
    const bool end = i == 0 || i + 1 == points.size();
    Waypoint wp;
    wp.t = w.number("t");
    if (i > 0 && !(wp.t > spec.problem.waypoints.back().t)) {
      w.fail("t", "times must increase strictly; " + std::to_string(wp.t) +
                      " is not greater than the previous waypoint's " +
                      std::to_string(spec.problem.waypoints.back().t) +
                      " (repeated points need time between them)");
    }
    wp.fixed.assign(static_cast<std::size_t>(r), {});
    const char* keys[] = {"p", "v", "a", "j"};
    for (int d = 0; d < 4; ++d) {
      auto& row = wp.fixed[static_cast<std::size_t>(d)];
      if (w.has(keys[d])) {
        const Eigen::Vector3d v = w.vector3(keys[d]);
        for (int k = 0; k < 3; ++k) row[static_cast<std::size_t>(k)] = v(k);
      } else if (d == 0) {
        w.fail("p", "required key is missing (every waypoint fixes its position)");
      } else if (end) {
        for (int k = 0; k < 3; ++k) row[static_cast<std::size_t>(k)] = 0.0;  // rest at the ends
      }
    }
    if (w.has("yaw")) {
      wp.fixed[0][3] = w.number("yaw");
    } else if (i == 0) {
      wp.fixed[0][3] = 0.0;
    }
    if (w.has("yaw_rate")) wp.fixed[1][3] = w.number("yaw_rate");
    if (end) {
      if (!wp.fixed[1][3]) wp.fixed[1][3] = 0.0;
      for (int d = 2; d < r; ++d) wp.fixed[static_cast<std::size_t>(d)][3] = 0.0;
      for (int d = 4; d < r; ++d) {
        for (int k = 0; k < 3; ++k)
          wp.fixed[static_cast<std::size_t>(d)][static_cast<std::size_t>(k)] = 0.0;
      }
    }
    w.finish();
    spec.problem.waypoints.push_back(std::move(wp));
  }
  root.finish();
  return spec;
}

MinSnapResult solve_trajectory_spec(const TrajectorySpec& spec, const std::filesystem::path& file) {
  try {
    const MinSnapProblem problem =
        spec.time_allocation ? allocate_times(spec.problem) : spec.problem;
    return solve_min_snap(problem);
  } catch (const InputError& e) {
    if (file.empty() || !e.file().empty()) throw;
    throw InputError(file, "", e.what());
  }
}

}  // namespace softdrone
