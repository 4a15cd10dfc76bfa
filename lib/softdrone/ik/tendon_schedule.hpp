#pragma once
// The open-loop tendon schedule of Sec. 2.2.4: l(t) linear from the initial rest lengths l0 at
// t = 0 to l*(t_a) at t_a, then linear to l*(t_g) at t_g, then held until t_f. This is the
// minimiser of J_tendon = max_t |dl/dt|_inf (2.5) among schedules that meet l*(t_a) and l*(t_g).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace softdrone::ik {

class TendonSchedule {
 public:
  // @pre 0 < t_a < t_g <= t_f; all length vectors of one size (m); a broken
  // precondition is an internal error (std::invalid_argument): callers validate their input.
  TendonSchedule(Eigen::VectorXd initial, Eigen::VectorXd approach, Eigen::VectorXd grasp,
                 double t_a, double t_g, double t_f);

  Eigen::VectorXd at(double t) const;  // l(t) (m), held constant outside [0, t_f]
  // dl/dt (m/s) on (0, t_a), (t_a, t_g) and after t_g.
  Eigen::VectorXd rate(double t) const;
  // (2.5): max_t |dl/dt|_inf (m/s).
  double max_rate() const;
  // Sample times 0, 1/rate, ... up to t_f (always including t_a, t_g and t_f).
  std::vector<double> sample_times(double rate_hz) const;

  double t_a() const { return m_ta; }
  double t_g() const { return m_tg; }
  double t_f() const { return m_tf; }
  const Eigen::VectorXd& initial() const { return m_l0; }
  const Eigen::VectorXd& approach() const { return m_la; }
  const Eigen::VectorXd& grasp() const { return m_lg; }

 private:
  Eigen::VectorXd m_l0, m_la, m_lg;
  double m_ta, m_tg, m_tf;
};

// The gripper microcontroller's serial messages (Sec. 3.3): fixed 6-byte frames
//   [0xA5, l0, l1, l2, l3, 0x5A]
// header 0xA5, four setpoints of one byte each (rest length in whole millimetres, 0-255),
// footer 0x5A. The fixed length plus header and footer let a reader resynchronise; setpoint
// bytes may take any value, so a frame is only accepted with both markers in place.
inline constexpr std::uint8_t setpoint_header = 0xA5;
inline constexpr std::uint8_t setpoint_footer = 0x5A;
inline constexpr int setpoint_frame_size = 6;

// One frame for four rest lengths (m), rounded to the nearest millimetre. Throws InputError if a
// length is not finite or rounds outside 0-255 mm: lengths are never wrapped or clamped.
std::vector<std::uint8_t> encode_setpoints(const Eigen::Vector4d& rest_lengths_m);
// Frames of SCHEDULE sampled at RATE_HZ from t = 0 to t_f, concatenated.
std::vector<std::uint8_t> encode_schedule(const TendonSchedule& schedule, double rate_hz);
// Splits BYTES into frames and returns the setpoints (mm) of each; throws InputError naming the
// byte offset if the length is not a multiple of 6 or a marker is wrong.
std::vector<std::array<int, 4>> decode_setpoints(const std::vector<std::uint8_t>& bytes);

}  // namespace softdrone::ik
