#pragma once
// Every finger of a scene on one reduced model (reduced_finger.hpp): the bodies must be copies
// of the finger the model was trained on. Each copy's loads are mapped into the finger frame
// (effective gravity g_f = (X F_b)^T (g - a), its own rest lengths by its tendon groups), each
// is solved from its previous answer moved along its tangent dq/dl to the new lengths (or the
// nearest training state), and the answers are placed back by X F_b. The fingers are solved
// side by side (parallel_bodies.hpp), one ReducedFinger per worker. A copy with the tendon groups
// and the frame rotation of an earlier one (Design 2's fingers 1 and 3: the same edge and groups
// as 0 and 2, moved sideways) has that one's loads in its frame at every solve, hence its
// answer bit for bit: it is not solved again but given it (a Design 2 gripper solves two fingers,
// not four). Contact between fingers is not part of the reduced model: the full
// EquilibriumSolver has it.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <vector>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/rom/reduced_finger.hpp"

namespace softdrone {

class ReducedScene {
 public:
  // InputError naming both fingerprints if a body is not the model's finger.
  ReducedScene(const FemScene& scene, ReducedModel rom);

  int num_bodies() const { return static_cast<int>(m_bodies.size()); }
  int num_groups() const { return m_num_groups; }
  void set_body_acceleration(const Eigen::Vector3d& acceleration) { m_acceleration = acceleration; }
  // Every finger at REST_LENGTHS (one per scene group) with the base at BASE_POSE; the summary
  // combines the fingers' as EquilibriumSolver does (combine_body_summaries).
  SolveSummary solve(const Eigen::VectorXd& rest_lengths,
                     const Eigen::Isometry3d& base_pose = Eigen::Isometry3d::Identity());
  const SolveSummary& summary() const { return m_summary; }

  // Assembled world positions of the last solve (nodes of body 0, then body 1, ...).
  Eigen::MatrixXd positions() const;
  Eigen::MatrixXd fingertip_positions() const;
  Eigen::VectorXd tendon_tensions() const;  // body 0's tendons, then body 1's, ...
  // Per finger, the full model's certificate of the last answer (computed at the first call
  // after a solve: about one full assembly per finger, so loops certify their final answer).
  const std::vector<RomCertificate>& certificates();
  // Whether any finger's loads left the training box in the last solve.
  bool extrapolated() const;
  const ReducedFinger& finger() const { return *m_fingers.front(); }
  // Body B at the last answer: finger-frame positions (3N), world from finger-frame placement,
  // the scene group of each local rest length, and its finger-frame dy/dl (3N by local
  // lengths; ReducedFinger::actuator_jacobian, computed on each call).
  const Eigen::VectorXd& finger_positions(int b) const { return body(b).y; }
  const Eigen::Isometry3d& placement(int b) const { return body(b).placement; }
  const std::vector<int>& groups(int b) const { return body(b).groups; }
  Eigen::MatrixXd finger_jacobian(int b);
  // Its dq/dl (r by local lengths; finger_jacobian is the basis times it).
  Eigen::MatrixXd finger_coordinate_jacobian(int b);
  // dY/dl of the last answer in the world frame, assembled: 3 rows per node (x, y, z; bodies in
  // order) by the scene's groups, as EquilibriumSolver::actuator_jacobian.
  Eigen::MatrixXd actuator_jacobian();

 private:
  struct Body {
    std::vector<int> groups;  // scene group of each local rest length
    Eigen::Isometry3d frame;  // base from finger frame
    std::vector<int> fingertips;
    Eigen::VectorXd q;         // last answer (empty before the first)
    Eigen::MatrixXd dq_dl;     // its tangent (empty if unknown)
    Eigen::VectorXd y;         // finger-frame positions of the last answer
    Eigen::VectorXd tensions;  // of its tendons at the last answer (N)
    Eigen::VectorXd lengths;   // its loads at the last answer
    Eigen::Vector3d g_finger = Eigen::Vector3d::Zero();
    Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();  // world from finger frame
    bool extrapolated = false;  // its loads left the training box in the last solve
    int twin = -1;  // an earlier body of the same groups and frame rotation, whose answer it takes
  };
  // Body B given its twin's last answer, placed by its own frame at BASE_POSE.
  void copy_twin(Body& b, const Eigen::Isometry3d& base_pose);
  const Body& body(int b) const { return m_bodies.at(static_cast<std::size_t>(b)); }
  // Body B's equilibrium for REST_LENGTHS and the base-frame effective gravity G_BASE on FINGER.
  SolveSummary solve_body(Body& b, ReducedFinger& finger, const Eigen::VectorXd& rest_lengths,
                          const Eigen::Vector3d& g_base, const Eigen::Isometry3d& base_pose);
  // At least WORKERS fingers (the first is built by the constructor).
  void add_fingers(int workers);
  std::function<std::unique_ptr<ReducedFinger>()> m_make_finger;
  std::vector<std::unique_ptr<ReducedFinger>> m_fingers;  // one per worker
  std::vector<Body> m_bodies;
  std::vector<int> m_solved_bodies;  // the bodies without a twin, each solved by a worker
  Eigen::Vector3d m_gravity;
  Eigen::Vector3d m_acceleration;
  int m_num_groups = 0;
  SolveSummary m_summary;
  std::vector<RomCertificate> m_certificates;
};

}  // namespace softdrone
