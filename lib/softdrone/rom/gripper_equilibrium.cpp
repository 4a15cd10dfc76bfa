#include "softdrone/rom/gripper_equilibrium.hpp"

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/rom/reduced_scene.hpp"
#include "softdrone/rom/rom_choice.hpp"
#include "softdrone/rom/rom_report.hpp"

namespace softdrone {

GripperEquilibrium::GripperEquilibrium(const FemScene& scene)
    : m_full(std::make_unique<EquilibriumSolver>(scene)) {}

GripperEquilibrium::GripperEquilibrium(const FemScene& scene,
                                       std::shared_ptr<const ReducedModel> rom, std::string file)
    : m_reduced(std::make_unique<ReducedScene>(scene, *rom)),
      m_rom(std::move(rom)),
      m_file(std::move(file)) {}

GripperEquilibrium::~GripperEquilibrium() = default;

void GripperEquilibrium::set_body_acceleration(const Eigen::Vector3d& acceleration) {
  if (m_full) m_full->set_body_acceleration(acceleration);
  if (m_reduced) m_reduced->set_body_acceleration(acceleration);
}

SolveSummary GripperEquilibrium::solve(const Eigen::VectorXd& rest_lengths,
                                       const Eigen::Isometry3d& base_pose,
                                       const Eigen::MatrixXd* warm) {
  if (m_full) return m_full->solve(rest_lengths, base_pose, warm);
  SolveSummary s = m_reduced->solve(rest_lengths, base_pose);
  if (m_reduced->extrapolated() && !m_extrapolated)
    log_info("warning: the loads leave the reduced model's training box (extrapolated; " + m_file +
             ")");
  m_extrapolated = m_extrapolated || m_reduced->extrapolated();
  return s;
}

Eigen::MatrixXd GripperEquilibrium::positions() const {
  return m_full ? m_full->positions() : m_reduced->positions();
}

void GripperEquilibrium::certify() {
  if (!m_reduced) return;
  const std::vector<RomCertificate>& c = m_reduced->certificates();
  m_certificates.insert(m_certificates.end(), c.begin(), c.end());
  ++m_certified;
}

nlohmann::json GripperEquilibrium::rom_report() const {
  if (!m_reduced) return nullptr;
  nlohmann::json report = rom_answer_report(m_file, *m_rom, m_certificates, m_extrapolated);
  report["certified_answers"] = m_certified;
  return report;
}

std::unique_ptr<GripperEquilibrium> make_gripper_equilibrium(
    const FemScene& scene, const std::string& rom,
    const std::function<void(const std::string&)>& progress) {
  if (rom.empty()) return std::make_unique<GripperEquilibrium>(scene);
  LoadedRom loaded = load_rom(rom, scene, progress, scene.solver.cancel);
  return std::make_unique<GripperEquilibrium>(scene, std::move(loaded.model), loaded.file);
}

}  // namespace softdrone
