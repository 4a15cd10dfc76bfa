#include "softdrone/ik/drone_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone::ik {

DroneTrajectory::DroneTrajectory(std::vector<double> times, Eigen::MatrixXd positions,
                                 Eigen::MatrixXd velocities)
    : m_times(std::move(times)),
      m_positions(std::move(positions)),
      m_velocities(std::move(velocities)) {
  const auto n = static_cast<Eigen::Index>(m_times.size());
  if (n < 2) throw std::invalid_argument("trajectory: at least two samples are needed");
  if (m_positions.rows() != n || m_positions.cols() != 3 || m_velocities.rows() != n ||
      m_velocities.cols() != 3) {
    throw std::invalid_argument("trajectory: positions and velocities must be #times by 3");
  }
  for (std::size_t i = 1; i < m_times.size(); ++i) {
    if (!(m_times[i] > m_times[i - 1])) {
      throw std::invalid_argument("trajectory: times must increase strictly (sample " +
                                  std::to_string(i) + ")");
    }
  }
  if (!m_positions.allFinite() || !m_velocities.allFinite()) {
    throw std::invalid_argument("trajectory: non-finite position or velocity");
  }
}

DroneTrajectory DroneTrajectory::straight_line(const Eigen::Vector3d& start,
                                               const Eigen::Vector3d& end, double duration) {
  if (!(duration > 0.0)) throw std::invalid_argument("straight line: duration must be > 0");
  Eigen::MatrixXd p(2, 3), v(2, 3);
  p.row(0) = start.transpose();
  p.row(1) = end.transpose();
  v.row(0) = v.row(1) = ((end - start) / duration).transpose();
  return DroneTrajectory({0.0, duration}, p, v);
}

void DroneTrajectory::locate(double t, std::size_t& segment, double& s, double& h) const {
  t = std::clamp(t, m_times.front(), m_times.back());
  const auto it = std::upper_bound(m_times.begin(), m_times.end(), t);
  segment = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - m_times.begin() - 1));
  segment = std::min(segment, m_times.size() - 2);
  h = m_times[segment + 1] - m_times[segment];
  s = (t - m_times[segment]) / h;
}

// Cubic Hermite basis on [0, 1] and its derivatives (d/ds).
Eigen::Vector3d DroneTrajectory::position(double t) const {
  std::size_t k;
  double s, h;
  locate(t, k, s, h);
  const auto i = static_cast<Eigen::Index>(k);
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  return (h00 * m_positions.row(i) + h10 * h * m_velocities.row(i) + h01 * m_positions.row(i + 1) +
          h11 * h * m_velocities.row(i + 1))
      .transpose();
}

Eigen::Vector3d DroneTrajectory::velocity(double t) const {
  std::size_t k;
  double s, h;
  locate(t, k, s, h);
  const auto i = static_cast<Eigen::Index>(k);
  const double d00 = 6 * s * s - 6 * s, d10 = 3 * s * s - 4 * s + 1;
  const double d01 = -6 * s * s + 6 * s, d11 = 3 * s * s - 2 * s;
  return ((d00 * m_positions.row(i) + d01 * m_positions.row(i + 1)) / h +
          d10 * m_velocities.row(i) + d11 * m_velocities.row(i + 1))
      .transpose();
}

Eigen::Vector3d DroneTrajectory::acceleration(double t) const {
  std::size_t k;
  double s, h;
  locate(t, k, s, h);
  const auto i = static_cast<Eigen::Index>(k);
  const double a00 = 12 * s - 6, a10 = 6 * s - 4, a01 = -12 * s + 6, a11 = 6 * s - 2;
  return ((a00 * m_positions.row(i) + a01 * m_positions.row(i + 1)) / (h * h) +
          (a10 * m_velocities.row(i) + a11 * m_velocities.row(i + 1)) / h)
      .transpose();
}

DroneTrajectory load_trajectory_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the trajectory file");
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  std::vector<double> times;
  std::vector<Eigen::Matrix<double, 1, 6>> rows;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      cell.erase(0, cell.find_first_not_of(" \t"));
      cell.erase(cell.find_last_not_of(" \t") + 1);
      cells.push_back(cell);
    }
    const std::string where = "line " + std::to_string(line_number);
    if (!header_seen) {
      const std::vector<std::string> expected{"t", "x", "y", "z", "vx", "vy", "vz"};
      if (cells != expected) {
        throw InputError(path, where, "the header must be t,x,y,z,vx,vy,vz");
      }
      header_seen = true;
      continue;
    }
    if (cells.size() != 7) {
      throw InputError(path, where,
                       "expected 7 comma-separated numbers, found " + std::to_string(cells.size()));
    }
    Eigen::Matrix<double, 1, 7> v;
    for (int c = 0; c < 7; ++c) {
      std::size_t used = 0;
      double value = 0.0;
      try {
        value = std::stod(cells[static_cast<std::size_t>(c)], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cells[static_cast<std::size_t>(c)].size() || !std::isfinite(value)) {
        throw InputError(path, where + ", column " + std::to_string(c + 1),
                         "'" + cells[static_cast<std::size_t>(c)] + "' is not a finite number");
      }
      v[c] = value;
    }
    if (!times.empty() && !(v[0] > times.back())) {
      throw InputError(path, where + ", column 1", "times must increase strictly");
    }
    times.push_back(v[0]);
    rows.push_back(v.tail<6>());
  }
  if (!header_seen) throw InputError(path, "", "empty file: expected the header t,x,y,z,vx,vy,vz");
  if (times.size() < 2) throw InputError(path, "", "at least two samples are needed");
  Eigen::MatrixXd p(static_cast<Eigen::Index>(times.size()), 3), vel(p.rows(), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    p.row(static_cast<Eigen::Index>(i)) = rows[i].head<3>();
    vel.row(static_cast<Eigen::Index>(i)) = rows[i].tail<3>();
  }
  return DroneTrajectory(times, p, vel);
}

void write_trajectory_csv(const std::filesystem::path& path, const DroneTrajectory& trajectory) {
  std::ostringstream out;
  out << std::setprecision(17) << "t,x,y,z,vx,vy,vz\n";
  for (std::size_t i = 0; i < trajectory.times().size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    out << trajectory.times()[i];
    for (int c = 0; c < 3; ++c) out << ',' << trajectory.positions()(r, c);
    for (int c = 0; c < 3; ++c) out << ',' << trajectory.velocities()(r, c);
    out << '\n';
  }
  write_text_atomically(path, out.str());
}

}  // namespace softdrone::ik
