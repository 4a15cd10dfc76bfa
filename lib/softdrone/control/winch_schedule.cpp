#include "softdrone/control/winch_schedule.hpp"

#include <cmath>
#include <vector>

#include "softdrone/control/simulator_fem_load.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {

std::function<Eigen::VectorXd(double)> winch_limited_schedule(
    const std::function<Eigen::VectorXd(double)>& setpoints, double max_speed, double t_end,
    double dt) {
  if (!(max_speed > 0.0)) throw InputError("winch speed must be positive (m/s)");
  if (!(dt > 0.0)) throw InputError("winch sampling interval must be positive (s)");
  if (!(t_end >= 0.0)) throw InputError("winch schedule end must not be negative (s)");
  const auto samples = static_cast<Eigen::Index>(std::ceil(t_end / dt)) + 1;
  Eigen::VectorXd l = setpoints(0.0);
  std::vector<double> times(static_cast<std::size_t>(samples));
  Eigen::MatrixXd rows(samples, l.size());
  const double step = max_speed * dt;
  for (Eigen::Index k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * dt;
    times[static_cast<std::size_t>(k)] = t;
    if (k > 0) l += (setpoints(t) - l).cwiseMax(-step).cwiseMin(step);
    rows.row(k) = l.transpose();
  }
  if (samples == 1) {  // linear_schedule wants two knots
    times.push_back(dt);
    rows.conservativeResize(2, Eigen::NoChange);
    rows.row(1) = rows.row(0);
  }
  return linear_schedule(std::move(times), std::move(rows));
}

}  // namespace softdrone
