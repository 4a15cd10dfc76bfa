#pragma once
// The drone's nominal trajectory as the grasp plan reads it: timed positions and velocities
// (world frame, SI), from a CSV file or a built-in straight line, interpolated by cubic Hermite
// segments (C1; position, velocity and a piecewise-linear acceleration).
//
// CSV format (also written by the min-snap trajectory tools): a header line
//   t,x,y,z,vx,vy,vz
// then one row per sample, comma separated, times strictly increasing (s, m, m/s). Blank lines
// and lines starting with '#' are ignored.
#include <Eigen/Core>
#include <filesystem>
#include <vector>

namespace softdrone::ik {

class DroneTrajectory {
 public:
  // TIMES (strictly increasing, at least 2), POSITIONS and VELOCITIES (#times by 3).
  // Throws std::invalid_argument otherwise.
  DroneTrajectory(std::vector<double> times, Eigen::MatrixXd positions, Eigen::MatrixXd velocities);

  // Constant velocity from START (t = 0) to END (t = DURATION).
  static DroneTrajectory straight_line(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                                       double duration);

  double start_time() const { return m_times.front(); }
  double end_time() const { return m_times.back(); }
  const std::vector<double>& times() const { return m_times; }
  const Eigen::MatrixXd& positions() const { return m_positions; }
  const Eigen::MatrixXd& velocities() const { return m_velocities; }

  // Hermite interpolation; T is clamped to [start_time(), end_time()].
  Eigen::Vector3d position(double t) const;
  Eigen::Vector3d velocity(double t) const;
  Eigen::Vector3d acceleration(double t) const;

 private:
  // Segment index and local parameter of T.
  void locate(double t, std::size_t& segment, double& s, double& h) const;
  std::vector<double> m_times;
  Eigen::MatrixXd m_positions;
  Eigen::MatrixXd m_velocities;
};

// Reads the CSV format above; throws InputError naming the file, line and column.
DroneTrajectory load_trajectory_csv(const std::filesystem::path& path);
// Writes TRAJECTORY in the CSV format above (atomically).
void write_trajectory_csv(const std::filesystem::path& path, const DroneTrajectory& trajectory);

}  // namespace softdrone::ik
