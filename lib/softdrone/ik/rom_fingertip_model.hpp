#pragma once
// The tendon IK's forward model on a finger's reduced-order model (lib/softdrone/rom,
// docs/rom.md): every finger of a gripper scene on one trained ROM, fingertip i the mean of
// finger i's fingertip nodes (as FemFingertipModel), dtip/dl from the reduced actuator Jacobian.
// The full model certifies the final answer (certificates()).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/ik/fingertip_model.hpp"
#include "softdrone/rom/reduced_scene.hpp"

namespace softdrone::ik {

class RomFingertipModel : public FingertipModel {
 public:
  // InputError if a body of SCENE is not ROM's finger (both fingerprints named).
  RomFingertipModel(const FemScene& scene, ReducedModel rom);

  int num_rest_lengths() const override { return m_num_groups; }
  int num_fingertips() const override { return m_scene.num_bodies(); }
  bool solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) override;
  Eigen::MatrixXd fingertips() const override;
  Eigen::VectorXd adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) override;
  Eigen::MatrixXd fingertip_jacobian() override;
  Eigen::VectorXd taut_lengths() const override;
  int equilibrium_solves() const override { return m_solves; }
  std::string last_error() const override { return m_error; }
  VtuGrid grid() override;

  // Assembled world positions of the last solve (N by 3, bodies in order).
  Eigen::MatrixXd positions() const;
  // Reduced Newton iterations summed over all solves.
  int newton_iterations() const { return m_newton_iterations; }
  // The full model's certificates of the last answer, one per finger.
  const std::vector<RomCertificate>& certificates() { return m_scene.certificates(); }
  bool extrapolated() const { return m_scene.extrapolated(); }

 private:
  void require_solution() const;
  ReducedScene m_scene;
  std::vector<std::vector<int>> m_tip_nodes;  // per body, its fingertip nodes
  std::vector<Tendon> m_tendons;              // the finger-frame body's (local groups)
  Eigen::MatrixXi m_tets;                     // the finger's corner tets
  int m_num_groups = 0;
  bool m_solved = false;
  Eigen::MatrixXd m_jacobian;  // 3F by groups at the last solve; empty until asked for
  int m_solves = 0, m_newton_iterations = 0;
  std::string m_error;
};

}  // namespace softdrone::ik
