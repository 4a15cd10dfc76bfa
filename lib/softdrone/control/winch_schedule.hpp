#pragma once
// The tendon rest lengths a winch delivers when it follows open-loop setpoints at a bounded
// speed. The thesis' winches are DC gearmotors under proportional position control (Sec. 3.3):
// a setpoint step is wound at the motor's speed, not at once. The setpoints are sampled every
// DT from 0 to T_END and each group moves toward its setpoint by at most MAX_SPEED * DT per
// sample (a rate limiter); linear between the samples, held after T_END (and before 0).
#include <Eigen/Core>
#include <functional>

namespace softdrone {

// Throws InputError for a non-positive MAX_SPEED or DT, or a negative T_END.
std::function<Eigen::VectorXd(double)> winch_limited_schedule(
    const std::function<Eigen::VectorXd(double)>& setpoints, double max_speed, double t_end,
    double dt = 1e-3);

}  // namespace softdrone
