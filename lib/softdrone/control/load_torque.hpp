#pragma once
// Load torque models tau_load(theta) for the planar quadrotor of Theorem 2 (thesis App. 6.2).
// theta is the quadrotor pitch in the x-z plane (rad), with b_z = [-sin theta, cos theta]
// (6.24); tau_load is the torque the load exerts about the quadrotor's centre of mass (N m),
// positive in the sense of increasing theta. A rigid load of first moment of mass m_L (kg m)
// hanging below the centre of mass exerts tau = -m_L g sin(theta).
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "softdrone/rom/rom_choice.hpp"

namespace softdrone {

inline constexpr double standard_gravity = 9.81;  // m/s^2, the scene files' default

class LoadTorque {
 public:
  virtual ~LoadTorque() = default;
  // tau_load(theta), N m. @pre theta inside domain().
  virtual double torque(double theta) const = 0;
  // E_load(theta) of (6.28), J: the load's gravitational potential with dE/dtheta = -tau (6.29)
  // and E(0) = -m_L g (the level load hangs L_CM below the centre of mass).
  virtual double energy(double theta) const = 0;
  // m_L = m_load L_CM, kg m: the first moment of mass along -b_z with the quadrotor level.
  virtual double first_moment() const = 0;
  virtual std::string describe() const = 0;
  // The angles where the model is defined (rad); the whole of (-pi/2, pi/2) unless a table.
  virtual std::pair<double, double> domain() const;
  // What the model reports beside its description (the FEM gripper on a reduced model: the
  // certificate, rom_answer_report); null if nothing.
  virtual nlohmann::json report() const { return nullptr; }
  double gravity() const { return m_gravity; }

 protected:
  explicit LoadTorque(double gravity) : m_gravity(gravity) {}
  double m_gravity;
};

// tau = -m_L g sin(theta): the load of Fig. 6-1 that does not deform.
class RigidLoad final : public LoadTorque {
 public:
  // @pre first_moment >= 0 (kg m), gravity > 0 (m/s^2).
  explicit RigidLoad(double first_moment, double gravity = standard_gravity);
  double torque(double theta) const override;
  double energy(double theta) const override;
  double first_moment() const override { return m_first_moment; }
  std::string describe() const override;

 private:
  double m_first_moment;
};

// tau = -s m_L g sin(theta), s >= 0. s in [0, 1] is a soft load within (6.26); s > 1 is valid
// input that breaks (6.26) (a load whose torque exceeds the rigid one).
class ScaledLoad final : public LoadTorque {
 public:
  ScaledLoad(double first_moment, double scale, double gravity = standard_gravity);
  double torque(double theta) const override;
  double energy(double theta) const override;
  double first_moment() const override { return m_first_moment; }
  double scale() const { return m_scale; }
  std::string describe() const override;

 private:
  double m_first_moment;
  double m_scale;
};

// A tabulated tau(theta), linearly interpolated between strictly increasing angles. The energy
// is the exact integral of the interpolant, so dE/dtheta = -tau holds exactly and V_theta
// (6.33) is a true Lyapunov candidate for the interpolated model. Outside the table the
// torque is undefined (domain()); callers check the domain.
class TableLoad final : public LoadTorque {
 public:
  // @pre angles strictly increasing, |angle| <= pi/2, at least 2 points, 0 inside the table,
  // everything finite. Throws InputError naming SOURCE otherwise.
  TableLoad(std::vector<double> angles, std::vector<double> torques, double first_moment,
            double gravity = standard_gravity, std::string source = "table");
  double torque(double theta) const override;
  double energy(double theta) const override;
  double first_moment() const override { return m_first_moment; }
  std::string describe() const override;
  std::pair<double, double> domain() const override;
  const std::vector<double>& angles() const { return m_angles; }
  const std::vector<double>& torques() const { return m_torques; }
  nlohmann::json report() const override { return m_report; }
  void set_report(nlohmann::json report) { m_report = std::move(report); }

 private:
  std::size_t segment(double theta) const;
  double integral_from_zero(double theta) const;
  std::vector<double> m_angles;
  std::vector<double> m_torques;
  std::vector<double> m_cumulative;  // integral of tau from angles[0] to angles[i]
  double m_integral_at_zero = 0.0;
  double m_first_moment;
  std::string m_source;
  nlohmann::json m_report;
};

// Reads a table file: {"theta": [rad...], "torque": [N m...], "first_moment": kg m (optional;
// FALLBACK_FIRST_MOMENT when absent)}. Strict: unknown keys and bad values are InputErrors
// naming the file and field.
std::unique_ptr<TableLoad> load_torque_table(const std::filesystem::path& path,
                                             double fallback_first_moment,
                                             double gravity = standard_gravity);

// Parses "rigid", "soft:S", "table:FILE" or "fem:SCENE.json" (paths relative to BASE_DIR
// unless absolute) into a load model with first moment FIRST_MOMENT (a table's own
// first_moment and the FEM gripper's mass take precedence). OPTION names the flag or field in
// messages. CANCEL (optional) is polled by the FEM gripper's solves (FemLoadOptions::cancel).
// MODEL: the command's --rom / --full for the FEM gripper (else its scene's "rom").
std::unique_ptr<LoadTorque> make_load_torque(const std::string& spec, double first_moment,
                                             double gravity, const std::filesystem::path& base_dir,
                                             const std::string& option = "load",
                                             const std::function<bool()>& cancel = {},
                                             const ModelChoice& model = {});

}  // namespace softdrone
