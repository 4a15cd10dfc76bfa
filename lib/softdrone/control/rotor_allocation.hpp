#pragma once
// Mapping of the thrust f and torque tau to the four rotor forces (Lee et al. 2010, written for
// world z up): rotors 1..4 at +x, +y, -x, -y of the body at arm length d, each pushing along b3
// with a reaction torque +-c_tf f_i about b3 (rotors 1, 3 one way, 2, 4 the other):
//   f = f1 + f2 + f3 + f4,  tau_x = d (f2 - f4),  tau_y = d (f3 - f1),
//   tau_z = c_tf (-f1 + f2 - f3 + f4).
#include <Eigen/Core>
#include <limits>

namespace softdrone {

struct RotorConfig {
  double arm_length = 0.315;                                   // d (m), Lee et al. 2010
  double torque_coefficient = 8.004e-4;                        // c_tf (m), Lee et al. 2010
  double min_force = 0.0;                                      // N per rotor (propellers only push)
  double max_force = std::numeric_limits<double>::infinity();  // N per rotor
  // false: the exact forces are applied (ideal actuators, as in Lee et al. 2010 and the thesis'
  // SOFA runs) and saturation against the limits is only reported.
  bool enforce_limits = true;
};

struct RotorCommand {
  Eigen::Vector4d forces = Eigen::Vector4d::Zero();  // after saturation (N)
  int saturated = 0;                                 // how many rotors hit a limit
  double thrust = 0.0;                               // achieved f (N)
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // achieved tau (N m)
};

// The 4x4 matrix mapping rotor forces to (f, tau_x, tau_y, tau_z).
Eigen::Matrix4d rotor_mixer(const RotorConfig& config);

// Exact inverse of the mixer when every force fits in [min_force, max_force]. Otherwise the
// priorities are roll/pitch torque, then collective thrust, then yaw torque: roll/pitch is
// scaled down only if it cannot fit at any collective, the collective moves only as far as
// roll/pitch needs, and the yaw differential is scaled down to fit. SATURATED counts the rotors
// whose exact force was out of range; the achieved thrust and torque are those of the returned
// forces.
RotorCommand allocate_rotors(const RotorConfig& config, double thrust,
                             const Eigen::Vector3d& torque);

}  // namespace softdrone
