#include "softdrone/ik/tendon_schedule.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "softdrone/io/input_error.hpp"

namespace softdrone::ik {

TendonSchedule::TendonSchedule(Eigen::VectorXd initial, Eigen::VectorXd approach,
                               Eigen::VectorXd grasp, double t_a, double t_g, double t_f)
    : m_l0(std::move(initial)),
      m_la(std::move(approach)),
      m_lg(std::move(grasp)),
      m_ta(t_a),
      m_tg(t_g),
      m_tf(t_f) {
  if (!(0.0 < m_ta && m_ta < m_tg && m_tg <= m_tf)) {
    throw std::invalid_argument("tendon schedule: need 0 < t_a < t_g <= t_f");
  }
  if (m_l0.size() != m_la.size() || m_la.size() != m_lg.size() || m_l0.size() == 0) {
    throw std::invalid_argument("tendon schedule: length vectors differ in size");
  }
}

Eigen::VectorXd TendonSchedule::at(double t) const {
  if (t <= 0.0) return m_l0;
  if (t < m_ta) return m_l0 + (m_la - m_l0) * (t / m_ta);
  if (t < m_tg) return m_la + (m_lg - m_la) * ((t - m_ta) / (m_tg - m_ta));
  return m_lg;
}

Eigen::VectorXd TendonSchedule::rate(double t) const {
  if (t > 0.0 && t < m_ta) return (m_la - m_l0) / m_ta;
  if (t >= m_ta && t < m_tg) return (m_lg - m_la) / (m_tg - m_ta);
  return Eigen::VectorXd::Zero(m_l0.size());
}

double TendonSchedule::max_rate() const {
  // (2.5) for the piecewise-linear schedule: the steeper of its two ramps.
  return std::max((m_la - m_l0).lpNorm<Eigen::Infinity>() / m_ta,
                  (m_lg - m_la).lpNorm<Eigen::Infinity>() / (m_tg - m_ta));
}

std::vector<double> TendonSchedule::sample_times(double rate_hz) const {
  if (!(rate_hz > 0.0)) throw std::invalid_argument("tendon schedule: rate must be > 0");
  std::vector<double> t;
  const auto n = static_cast<long>(std::floor(m_tf * rate_hz + 1e-9));
  for (long k = 0; k <= n; ++k) t.push_back(static_cast<double>(k) / rate_hz);
  for (double key : {m_ta, m_tg, m_tf}) t.push_back(key);
  std::sort(t.begin(), t.end());
  t.erase(
      std::unique(t.begin(), t.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }),
      t.end());
  return t;
}

std::vector<std::uint8_t> encode_setpoints(const Eigen::Vector4d& rest_lengths_m) {
  std::vector<std::uint8_t> frame{setpoint_header};
  for (int k = 0; k < 4; ++k) {
    const double mm = rest_lengths_m[k] * 1e3;
    const double rounded = std::round(mm);
    if (!std::isfinite(mm) || rounded < 0.0 || rounded > 255.0) {
      char value[64];
      std::snprintf(value, sizeof value, "%.2f", mm);
      throw InputError("byte stream: setpoint " + std::to_string(k) + " = " + value +
                       " mm is outside the 0-255 mm a single byte can carry (never wrapped)");
    }
    frame.push_back(static_cast<std::uint8_t>(rounded));
  }
  frame.push_back(setpoint_footer);
  return frame;
}

std::vector<std::uint8_t> encode_schedule(const TendonSchedule& schedule, double rate_hz) {
  if (schedule.initial().size() != 4) {
    throw InputError("byte stream: the microcontroller takes exactly four setpoints");
  }
  if (!(rate_hz > 0.0)) throw InputError("byte stream: rate must be > 0 Hz");
  std::vector<std::uint8_t> bytes;
  const auto n = static_cast<long>(std::floor(schedule.t_f() * rate_hz + 1e-9));
  for (long k = 0; k <= n; ++k) {
    const Eigen::Vector4d l = schedule.at(static_cast<double>(k) / rate_hz);
    const auto frame = encode_setpoints(l);
    bytes.insert(bytes.end(), frame.begin(), frame.end());
  }
  return bytes;
}

std::vector<std::array<int, 4>> decode_setpoints(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() % setpoint_frame_size != 0) {
    throw InputError(
        "", "setpoint stream",
        std::to_string(bytes.size()) + " bytes is not a whole number of 6-byte frames");
  }
  std::vector<std::array<int, 4>> frames;
  for (std::size_t offset = 0; offset < bytes.size(); offset += setpoint_frame_size) {
    if (bytes[offset] != setpoint_header || bytes[offset + 5] != setpoint_footer) {
      throw InputError("", "setpoint stream, byte " + std::to_string(offset),
                       "expected the frame markers 0xA5 ... 0x5A");
    }
    frames.push_back({bytes[offset + 1], bytes[offset + 2], bytes[offset + 3], bytes[offset + 4]});
  }
  return frames;
}

}  // namespace softdrone::ik
