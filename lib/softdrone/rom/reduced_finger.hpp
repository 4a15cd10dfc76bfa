#pragma once
// One finger solved on its reduced model (hyper_reduced_problem.hpp), in the finger frame: the
// loads of a copy on the palm are given in that frame (finger_frame.hpp). Every answer carries
// the full model's certificate and whether its loads left the training box.
#include <Eigen/Core>
#include <memory>

#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/newton_loop.hpp"
#include "softdrone/fem/newton_solver.hpp"
#include "softdrone/rom/hyper_reduced_problem.hpp"
#include "softdrone/rom/reduced_model.hpp"
#include "softdrone/rom/reduced_problem.hpp"

namespace softdrone {

class ReducedFinger {
 public:
  // FINGER_BODY: a finger-frame body (finger_frame_body); its fingerprint with MATERIAL,
  // PIN_STIFFNESS and SELF_CONTACT must be ROM's (InputError naming both otherwise).
  ReducedFinger(FemBody finger_body, const Material& material, double pin_stiffness,
                const ContactOptions& self_contact, ReducedModel rom,
                const NewtonOptions& options = {});

  // The equilibrium for LENGTHS (one per tendon, finger-frame body order) and the effective
  // gravity G_FINGER (finger frame), from Q_START (r) or, without one, the nearest training
  // state. EXTRAPOLATED: whether the loads leave the training box, with G_BASE the same
  // effective gravity in the gripper frame.
  SolveSummary solve(const Eigen::VectorXd& lengths, const Eigen::Vector3d& g_finger,
                     const Eigen::Vector3d& g_base, const Eigen::VectorXd* q_start = nullptr);
  const Eigen::VectorXd& coordinates() const { return m_loop->positions(); }
  // Finger-frame positions of the last answer (3N).
  Eigen::VectorXd positions() const { return m_problem->reconstruct(coordinates()); }
  // The full model's residual and smallest det F at positions() for the loads of the last
  // solve (a full gradient and det F over every element: about a full assembly's cost).
  RomCertificate certificate() const;
  // The same for finger-frame positions Y under LENGTHS and G_FINGER (sets the model's loads).
  RomCertificate certificate(const Eigen::VectorXd& lengths, const Eigen::Vector3d& g_finger,
                             const Eigen::VectorXd& y);
  bool extrapolated() const { return m_extrapolated; }
  // dy/dl (3N by #lengths, finger frame) at the reduced equilibrium Q under LENGTHS and
  // G_FINGER (sets the model's loads): Phi dq/dl with H_r dq/dl = -Phi^T d2E/dY dl (6.20) on
  // the reduced Hessian. ComputationError if H_r is not positive definite.
  Eigen::MatrixXd actuator_jacobian(const Eigen::VectorXd& lengths, const Eigen::Vector3d& g_finger,
                                    const Eigen::VectorXd& q);
  // dq/dl (r by #lengths) of the same: actuator_jacobian() is basis() times it.
  Eigen::MatrixXd coordinate_jacobian(const Eigen::VectorXd& lengths,
                                      const Eigen::Vector3d& g_finger, const Eigen::VectorXd& q);
  // dq/dl (r by #lengths) at the last answer from its last Newton factor, for predicting the
  // start of a solve at nearby lengths; empty if the last solve did not converge or took no
  // iteration.
  Eigen::MatrixXd coordinate_tangent() const;
  // The training state nearest to LENGTHS and G_FINGER (in units of the box's extent).
  Eigen::VectorXd nearest_training_state(const Eigen::VectorXd& lengths,
                                         const Eigen::Vector3d& g_finger) const;

  const FemModel& model() const { return *m_model; }
  const HyperReducedProblem& problem() const { return *m_problem; }
  const ReducedModel& rom() const { return m_rom; }
  // The finger-frame loads of the model (the base at the identity, where the basis lives): what
  // solve() sets, for a caller that evaluates problem() itself (the reduced finger in time).
  void set_loads(const Eigen::VectorXd& lengths, const Eigen::Vector3d& g_finger);

 private:
  ReducedModel m_rom;
  std::unique_ptr<FemModel> m_model;
  std::unique_ptr<HyperReducedProblem> m_problem;
  std::unique_ptr<NewtonLoop> m_loop;
  bool m_extrapolated = false;
};

}  // namespace softdrone
