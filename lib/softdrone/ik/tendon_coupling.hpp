#pragma once
// The coupling of the gripper's tendons to its actuators (thesis Sec. 3.1): 16 tendons, two on
// each side of each finger, but only four unique rest lengths. Tendons on the same side of a
// finger are coupled (no twist), and so are those on the same side of each pair of fingers
// facing the same way (planarity). With FingerDesign's numbering (fingers 0, 1 on the +x palm
// edge, 2, 3 on the -x edge; per finger flexor y<0, flexor y>0, extensor y<0, extensor y>0)
// the default groups follow the thesis' own numbering (its Sec. 4.2 lengths: calibrated
// {190, 190, 208, 208} mm, approach {162, 190, 233, 208}, grasp {225, 225, 190, 190})
//   0: extensors of fingers 0, 1 (leading pair, +x)   1: extensors of fingers 2, 3
//   2: flexors of fingers 0, 1                         3: flexors of fingers 2, 3
// which is also the "group" numbering of geometry/design2_scene.json.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace softdrone::ik {

class TendonCoupling {
 public:
  // The default above for FINGER_COUNT fingers (even; pairs (0, 1), (2, 3), ...), four tendons
  // per finger: 2 * finger_count / 2 groups (flexor and extensor group per pair).
  static TendonCoupling thesis_default(int finger_count = 4);
  // GROUPS[t]: the actuator of tendon t, numbered 0 .. num_groups - 1 without gaps.
  // Throws std::invalid_argument otherwise.
  static TendonCoupling from_groups(std::vector<int> groups);

  int num_tendons() const { return static_cast<int>(m_groups.size()); }
  int num_groups() const { return m_num_groups; }
  int group(int tendon) const { return m_groups[static_cast<std::size_t>(tendon)]; }
  const std::vector<int>& groups() const { return m_groups; }

  // Per-tendon rest lengths from per-group ones: l_t = l_group(t) (num_tendons()).
  Eigen::VectorXd expand(const Eigen::VectorXd& group_lengths) const;
  // The chain rule back: dC/dl_g = sum_{t in g} dC/dl_t (num_groups()).
  Eigen::VectorXd reduce(const Eigen::VectorXd& tendon_gradient) const;
  // The num_tendons() by num_groups() 0/1 matrix B with l_tendons = B l_groups.
  Eigen::MatrixXd matrix() const;
  // "group 0: tendons 0 1 4 5; group 1: ..."
  std::string describe() const;

 private:
  std::vector<int> m_groups;
  int m_num_groups = 0;
};

}  // namespace softdrone::ik
