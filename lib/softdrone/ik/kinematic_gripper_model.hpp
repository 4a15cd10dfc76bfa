#pragma once
// A closed-form stand-in for the FEM gripper with a known Jacobian: each finger of the design
// is a chain of its four rigid segments (FingerDesign::segment_lengths) along the neutral axis,
// bending at its three joints in proportion to their wedge angles. The total bend follows the
// tendon length difference over the moment arms,
//   theta = a tanh(u / a),   u = (l_extensor - l_flexor - bias) / (r_flexor + r_extensor),
// where l_* is the mean rest length of the finger's flexors / extensors and r_* their
// distances from the neutral axis, saturating smoothly at a = the sum of the joints' wedge
// angles (their range of motion): shortening the flexors closes the finger, shortening the
// extensors opens it. It ignores gravity, contact and the one-sidedness of tendons; it is what
// the IK and grasp-plan tests use where a known, smooth l -> Y is wanted.
#include <vector>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/ik/fingertip_model.hpp"
#include "softdrone/ik/tendon_coupling.hpp"

namespace softdrone::ik {

class KinematicGripperModel : public FingertipModel {
 public:
  // BIAS (m): the length difference at which a finger is straight.
  KinematicGripperModel(const FingerDesign& design, TendonCoupling coupling, double bias = 0.0);

  int num_rest_lengths() const override { return m_coupling.num_groups(); }
  int num_fingertips() const override { return static_cast<int>(m_placements.size()); }
  bool solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) override;
  Eigen::MatrixXd fingertips() const override { return m_tips; }
  Eigen::VectorXd adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) override;
  Eigen::MatrixXd fingertip_jacobian() override { return jacobian(); }
  int equilibrium_solves() const override { return m_solves; }
  // Each finger as a chain of line segments base - joints - tip (world frame).
  VtuGrid grid() override;

  // Total bend angle of each finger at the last solve (rad; positive closes).
  const Eigen::VectorXd& bend_angles() const { return m_theta; }
  // d fingertips / d rest lengths at the last solve (3F by num_rest_lengths(), row 3i + k is
  // coordinate k of fingertip i): the Jacobian the adjoint must reproduce.
  Eigen::MatrixXd jacobian() const;
  const TendonCoupling& coupling() const { return m_coupling; }

 private:
  // dC/dl from dC/dfingertips at the last solve.
  Eigen::VectorXd chain_rule(const Eigen::MatrixXd& dc_dfingertips) const;
  // Tip in the finger frame and its derivative with respect to theta.
  // CHAIN (optional) receives the five chain points in the finger frame.
  void finger_tip(double theta, Eigen::Vector3d& tip, Eigen::Vector3d& d_tip,
                  Eigen::Matrix<double, 5, 3>* chain = nullptr) const;

  TendonCoupling m_coupling;
  double m_bias;
  double m_thickness;
  double m_moment_arm;
  double m_bend_limit = 1.0;           // rad
  std::vector<double> m_segments;      // four segment lengths (m)
  std::vector<double> m_joint_shares;  // three joint shares of the bend, summing to 1
  std::vector<Eigen::Isometry3d> m_placements;
  Eigen::MatrixXd m_tips;
  Eigen::MatrixXd m_chain;   // 5F by 3: base, three joints and tip of each finger (world)
  Eigen::MatrixXd m_d_tips;  // F by 3: d tip_i / d u_i (world)
  Eigen::VectorXd m_theta;
  int m_solves = 0;
};

}  // namespace softdrone::ik
