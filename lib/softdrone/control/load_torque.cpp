#include "softdrone/control/load_torque.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "softdrone/control/load_torque_fem.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/scene/scene_file.hpp"

namespace softdrone {
namespace {

void require_first_moment(double first_moment, double gravity) {
  if (!(first_moment >= 0.0) || !std::isfinite(first_moment)) {
    std::ostringstream s;
    s << "must be in [0, inf) kg m, got " << first_moment;
    throw InputError("", "m_L", s.str());
  }
  if (!(gravity > 0.0) || !std::isfinite(gravity)) {
    std::ostringstream s;
    s << "must be in (0, inf) m/s^2, got " << gravity;
    throw InputError("", "gravity", s.str());
  }
}

}  // namespace

std::pair<double, double> LoadTorque::domain() const {
  return {-std::numbers::pi / 2, std::numbers::pi / 2};
}

RigidLoad::RigidLoad(double first_moment, double gravity)
    : LoadTorque(gravity), m_first_moment(first_moment) {
  require_first_moment(first_moment, gravity);
}

double RigidLoad::torque(double theta) const {
  return -m_first_moment * m_gravity * std::sin(theta);
}

double RigidLoad::energy(double theta) const {
  return -m_first_moment * m_gravity * std::cos(theta);  // (6.28) with equality
}

std::string RigidLoad::describe() const {
  return "rigid";
}

ScaledLoad::ScaledLoad(double first_moment, double scale, double gravity)
    : LoadTorque(gravity), m_first_moment(first_moment), m_scale(scale) {
  require_first_moment(first_moment, gravity);
  if (!(scale >= 0.0) || !std::isfinite(scale)) {
    std::ostringstream s;
    s << "soft load scale must be in [0, inf), got " << scale;
    throw InputError("", "load", s.str());
  }
}

double ScaledLoad::torque(double theta) const {
  return -m_scale * m_first_moment * m_gravity * std::sin(theta);
}

double ScaledLoad::energy(double theta) const {
  // E(0) - integral_0^theta tau = -m_L g + s m_L g (1 - cos theta).
  return -m_first_moment * m_gravity +
         m_scale * m_first_moment * m_gravity * (1.0 - std::cos(theta));
}

std::string ScaledLoad::describe() const {
  std::ostringstream s;
  s << "soft:" << m_scale;
  return s.str();
}

TableLoad::TableLoad(std::vector<double> angles, std::vector<double> torques, double first_moment,
                     double gravity, std::string source)
    : LoadTorque(gravity),
      m_angles(std::move(angles)),
      m_torques(std::move(torques)),
      m_first_moment(first_moment),
      m_source(std::move(source)) {
  require_first_moment(first_moment, gravity);
  if (m_angles.size() != m_torques.size()) {
    throw InputError(m_source, "torque",
                     "must have as many entries as theta (" + std::to_string(m_angles.size()) +
                         "), got " + std::to_string(m_torques.size()));
  }
  if (m_angles.size() < 2) {
    throw InputError(m_source, "theta", "needs at least 2 angles");
  }
  for (std::size_t i = 0; i < m_angles.size(); ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    if (!std::isfinite(m_angles[i]) || std::abs(m_angles[i]) > std::numbers::pi / 2 + 1e-12) {
      throw InputError(m_source, "theta" + at, "must be finite and in [-pi/2, pi/2] rad");
    }
    if (!std::isfinite(m_torques[i])) {
      throw InputError(m_source, "torque" + at, "must be finite");
    }
    if (i > 0 && !(m_angles[i] > m_angles[i - 1])) {
      throw InputError(m_source, "theta" + at, "angles must be strictly increasing");
    }
  }
  if (!(m_angles.front() <= 0.0 && m_angles.back() >= 0.0)) {
    throw InputError(m_source, "theta", "the table must contain theta = 0 in its range");
  }
  m_cumulative.assign(m_angles.size(), 0.0);
  for (std::size_t i = 1; i < m_angles.size(); ++i) {
    m_cumulative[i] = m_cumulative[i - 1] +
                      0.5 * (m_torques[i] + m_torques[i - 1]) * (m_angles[i] - m_angles[i - 1]);
  }
  m_integral_at_zero = 0.0;
  m_integral_at_zero = integral_from_zero(0.0);  // integral from angles[0] to 0
}

std::size_t TableLoad::segment(double theta) const {
  const auto it = std::upper_bound(m_angles.begin(), m_angles.end(), theta);
  std::size_t i = static_cast<std::size_t>(std::distance(m_angles.begin(), it));
  i = std::clamp<std::size_t>(i, 1, m_angles.size() - 1);
  return i - 1;
}

double TableLoad::torque(double theta) const {
  const std::size_t i = segment(theta);
  const double t = (theta - m_angles[i]) / (m_angles[i + 1] - m_angles[i]);
  return (1.0 - t) * m_torques[i] + t * m_torques[i + 1];
}

// Integral of the interpolant from angles[0] to THETA, minus m_integral_at_zero.
double TableLoad::integral_from_zero(double theta) const {
  const std::size_t i = segment(theta);
  const double d = theta - m_angles[i];
  const double partial = 0.5 * (m_torques[i] + torque(theta)) * d;  // exact for a linear piece
  return m_cumulative[i] + partial - m_integral_at_zero;
}

double TableLoad::energy(double theta) const {
  return -m_first_moment * m_gravity - integral_from_zero(theta);  // (6.29)
}

std::string TableLoad::describe() const {
  return m_source.rfind("fem:", 0) == 0 ? m_source : "table:" + m_source;
}

std::pair<double, double> TableLoad::domain() const {
  return {m_angles.front(), m_angles.back()};
}

std::unique_ptr<TableLoad> load_torque_table(const std::filesystem::path& path,
                                             double fallback_first_moment, double gravity) {
  JsonReader reader = JsonReader::from_file(path);
  std::vector<double> angles = reader.numbers("theta");
  std::vector<double> torques = reader.numbers("torque");
  const double first_moment =
      reader.number_or("first_moment", fallback_first_moment, Range::non_negative());
  reader.finish();
  return std::make_unique<TableLoad>(std::move(angles), std::move(torques), first_moment, gravity,
                                     path.string());
}

std::unique_ptr<LoadTorque> make_load_torque(const std::string& spec, double first_moment,
                                             double gravity, const std::filesystem::path& base_dir,
                                             const std::string& option,
                                             const std::function<bool()>& cancel,
                                             const ModelChoice& model) {
  if (spec == "rigid") return std::make_unique<RigidLoad>(first_moment, gravity);
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string arg = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (kind == "soft" && !arg.empty()) {
    double s = 0.0;
    try {
      std::size_t used = 0;
      s = std::stod(arg, &used);
      if (used != arg.size()) throw std::invalid_argument(arg);
    } catch (const std::exception&) {
      throw InputError("", option, "soft:S needs a number S >= 0, got \"" + spec + "\"");
    }
    if (!(s >= 0.0) || !std::isfinite(s)) {
      throw InputError("", option, "soft:S needs S in [0, inf), got \"" + spec + "\"");
    }
    return std::make_unique<ScaledLoad>(first_moment, s, gravity);
  }
  if (kind == "table" && !arg.empty()) {
    std::filesystem::path p(arg);
    if (p.is_relative()) p = base_dir / p;
    return load_torque_table(p, first_moment, gravity);
  }
  if (kind == "fem" && !arg.empty()) {
    // The FEM gripper (load_torque_fem.hpp): 31 angles over [-pi/2, pi/2], the quadrotor's
    // centre of mass at the origin of the scene's base frame; m_L from the gripper's mass.
    std::filesystem::path p(arg);
    if (p.is_relative()) p = base_dir / p;
    FemLoadOptions options;
    options.cancel = cancel;
    FemScene scene = load_fem_scene(p);
    scene.rom = chosen_rom(model, scene);
    return make_fem_load_torque(scene, options, "fem:" + p.string());
  }
  throw InputError(
      "", option,
      "expected rigid, soft:S (S >= 0), table:FILE or fem:SCENE.json, got \"" + spec + "\"");
}

}  // namespace softdrone
