#pragma once
// The dynamic gripper on the fingers' reduced model (docs/rom.md): each finger's r reduced
// coordinates in its own frame, which the flying base carries (dynamics/
// reduced_finger_dynamics.hpp: the exact reduced mass, the base's linear acceleration in the
// effective gravity, the rotational fictitious forces held over the step), the four fingers
// side by side (StackedProblem), their surface nodes placed in the world through the basis
// rows (ReducedNodeMap) against the object and the ground, one incremental potential for all.
// The pins' reaction is the fingers' momentum balance (carried_fingers.hpp). No contact between
// fingers (the reduced model has none).
#include <array>
#include <memory>
#include <vector>

#include "softdrone/dynamics/reduced_fictitious_forces.hpp"
#include "softdrone/dynamics/stacked_problem.hpp"
#include "softdrone/grasp/carried_fingers.hpp"
#include "softdrone/grasp/dynamic_gripper.hpp"
#include "softdrone/rom/reduced_finger.hpp"

namespace softdrone {

class ReducedDynamicGripper final : public CarriedFingersGripper {
 public:
  // ROM: the reduced model of SCENE's finger (its fingerprint is checked, InputError naming
  // both otherwise); the rest as DynamicGripper's.
  ReducedDynamicGripper(const FemScene& scene, const Eigen::Isometry3d& mount,
                        const ReducedModel& rom, const AffineBody& object,
                        const Eigen::Isometry3d& object_pose, const DynamicGripperOptions& options);
  ~ReducedDynamicGripper() override;

  // Each finger's reduced equilibrium (from the nearest training state).
  SolveSummary initialise(double t, const RigidBodyState& base,
                          const Eigen::VectorXd& lengths) override;
  GripperAdvance advance_to(double t, const RigidBodyState& base,
                            const std::function<Eigen::VectorXd(double)>& schedule) override;

 private:
  std::size_t finger_count() const override { return m_fingers.size(); }
  Eigen::VectorXd world_positions(std::size_t b) const override;
  // Finger B's frame in the world with the gripper at GRIPPER.
  Eigen::Isometry3d finger_pose(std::size_t b, const Eigen::Isometry3d& gripper) const;
  Eigen::VectorXd finger_lengths(std::size_t b, const Eigen::VectorXd& lengths) const;
  Eigen::VectorXd coordinates(std::size_t b, const Eigen::VectorXd& y) const;

  std::vector<std::unique_ptr<ReducedFinger>> m_fingers;
  std::vector<Eigen::SparseMatrix<double>> m_masses;  // each finger's full consistent mass
  std::vector<std::unique_ptr<ReducedFictitiousForces>> m_fictitious;  // each finger's
  std::unique_ptr<StackedProblem> m_soft;
  std::vector<std::unique_ptr<ReducedNodeMap>> m_maps;
  std::vector<std::vector<int>> m_contact_nodes;  // each finger's surface nodes
  std::vector<Eigen::Isometry3d> m_frames;        // each finger's frame in the world now
  std::unique_ptr<CombinedNodeMap> m_nodes;
};

}  // namespace softdrone
