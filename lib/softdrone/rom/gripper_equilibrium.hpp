#pragma once
// A gripper's quasi-static equilibria for the loops that need many of one design (the flight's
// FEM load, the Theorem-2 torque curve): on the full FEM (EquilibriumSolver) or on a reduced
// model of its finger (ReducedScene, docs/rom.md), behind one interface. On the reduced model
// the answers a loop asks to be certified (certify()) are checked by the full model, and the
// report names the worst certificate and whether any load left the training box.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/fem/newton_solver.hpp"
#include "softdrone/rom/reduced_model.hpp"
#include "softdrone/rom/reduced_problem.hpp"

namespace softdrone {

class EquilibriumSolver;
class ReducedScene;

class GripperEquilibrium {
 public:
  // The full FEM of SCENE (its solver options, cancel included).
  explicit GripperEquilibrium(const FemScene& scene);
  // The reduced model ROM (read from FILE) of SCENE's finger; InputError naming both
  // fingerprints if a body is not that finger.
  GripperEquilibrium(const FemScene& scene, std::shared_ptr<const ReducedModel> rom,
                     std::string file);
  ~GripperEquilibrium();
  GripperEquilibrium(const GripperEquilibrium&) = delete;
  GripperEquilibrium& operator=(const GripperEquilibrium&) = delete;

  bool reduced() const { return m_reduced != nullptr; }
  // The base's uniform acceleration (world frame): effective gravity g - a.
  void set_body_acceleration(const Eigen::Vector3d& acceleration);
  // Equilibrium at REST_LENGTHS (one per group) with the base at BASE_POSE. The full model
  // starts from WARM (assembled positions) if given, else from rest; the reduced model from its
  // own last answer moved along its tangent (WARM unused).
  SolveSummary solve(const Eigen::VectorXd& rest_lengths, const Eigen::Isometry3d& base_pose,
                     const Eigen::MatrixXd* warm = nullptr);
  // Assembled world positions of the last answer (num_nodes() by 3; bodies in order).
  Eigen::MatrixXd positions() const;
  // Reduced model: the full model's certificate of the last answer joins the report (about one
  // full gradient per finger). Full model: nothing to do.
  void certify();
  // Reduced model: rom_answer_report over every certified answer (the worst certificate), with
  // "extrapolated" true if any solve's loads left the training box and "certified_answers".
  // Full model: null.
  nlohmann::json rom_report() const;
  // Whether any solve so far left the training box (false on the full model).
  bool extrapolated() const { return m_extrapolated; }

 private:
  std::unique_ptr<EquilibriumSolver> m_full;
  std::unique_ptr<ReducedScene> m_reduced;
  std::shared_ptr<const ReducedModel> m_rom;
  std::string m_file;
  std::vector<RomCertificate> m_certificates;  // per finger of every certified answer
  int m_certified = 0;
  bool m_extrapolated = false;
};

// GripperEquilibrium on the full FEM (ROM empty) or on the reduced model ROM names (a file or
// "auto", rom_choice.hpp); PROGRESS reports an "auto" training.
std::unique_ptr<GripperEquilibrium> make_gripper_equilibrium(
    const FemScene& scene, const std::string& rom,
    const std::function<void(const std::string&)>& progress = {});

}  // namespace softdrone
