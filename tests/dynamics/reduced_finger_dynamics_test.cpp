// A finger's reduced model in time: its reduced mass is the projection of the consistent mass,
// its lowest mode is close to (and never below) the full FEM's, and released from a bent state
// it rings at its own first mode's frequency.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dynamics_test_util.hpp"
#include "softdrone/dynamics/mass_matrix.hpp"
#include "softdrone/dynamics/reduced_finger_dynamics.hpp"
#include "softdrone/rom/finger_frame.hpp"
#include "softdrone/rom/rom_training.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/coarse_design2_finger.hpp"

namespace softdrone {
namespace {

struct Fixture {
  FemScene scene;
  ReducedModel rom;
};

// One coarse Design 2 finger and a reduced model of it over a narrow box (trained once).
const Fixture& fixture() {
  static const Fixture f = [] {
    const test::TempDir dir("softdrone_reduced_dynamics");
    Fixture x;
    x.scene = test::coarse_design2_finger(dir);
    x.rom = train_reduced_model(x.scene, test::narrow_training_box(2));
    return x;
  }();
  return f;
}

TEST(ReducedFingerDynamics, RingsAtItsFirstModeCloseToTheFullFems) {
  const Fixture& f = fixture();
  const FemBody& body = f.scene.bodies[0];
  ReducedFinger finger(finger_frame_body(body), f.scene.material, f.scene.pin_stiffness,
                       f.scene.self_contact, f.rom);
  const Eigen::Vector2d lengths(0.208, 0.19);  // finger 0: flexor (group 2), extensor (group 0)
  const Eigen::Vector3d g_finger = body.frame.linear().transpose() * f.scene.gravity;
  ASSERT_TRUE(finger.solve(lengths, g_finger, f.scene.gravity).converged());
  const Eigen::VectorXd q_eq = finger.coordinates();
  ReducedFingerDynamics dynamics(finger, f.scene.material.density);
  // M_r = Phi^T M Phi.
  const Eigen::SparseMatrix<double> m =
      consistent_mass_matrix(finger.model().body(), f.scene.material.density);
  const Eigen::MatrixXd projected =
      f.rom.basis.transpose() * (m.selfadjointView<Eigen::Lower>() * f.rom.basis);
  EXPECT_LT((dynamics.reduced_mass() - projected).norm(), 1e-12 * projected.norm());
  // The first mode against the full FEM's at the reduced equilibrium.
  const VibrationModes reduced = dynamics.modes(q_eq, lengths, g_finger, 2);
  finger.set_loads(lengths, g_finger);
  const VibrationModes full =
      body_vibration_modes(finger.model(), finger.positions(), f.scene.material.density, 1);
  const double f1 = reduced.frequencies_hz[0];
  EXPECT_NEAR(f1 / full.frequencies_hz[0], 1.0, 0.05)
      << f1 << " Hz vs full " << full.frequencies_hz[0];
  EXPECT_GE(f1, full.frequencies_hz[0] * (1.0 - 1e-9));  // a Galerkin model is never softer
  // Bent along its first mode by the static force M_r phi omega^2 (1 mm of phi), released.
  const Eigen::VectorXd phi = reduced.shapes.col(0);
  const Eigen::VectorXd m_phi = dynamics.reduced_mass() * phi;
  const Eigen::VectorXd push = 1e-3 * std::pow(2.0 * std::numbers::pi * f1, 2) * m_phi;
  FrameMotion still;
  still.effective_gravity = g_finger;
  dynamics.reset(q_eq, Eigen::VectorXd::Zero(q_eq.size()));
  ASSERT_TRUE(dynamics.step(1e3, lengths, still, push).solve.converged());
  const Eigen::VectorXd bent = dynamics.state().y;
  dynamics.reset(bent, Eigen::VectorXd::Zero(q_eq.size()));
  const double dt = 1.0 / (100.0 * f1);
  std::vector<double> modal;
  for (int n = 0; n < 300; ++n) {
    const StepReport r = dynamics.step(dt, lengths, still);
    ASSERT_TRUE(r.solve.converged()) << "step " << n << ": " << r.solve.report();
    modal.push_back(m_phi.dot(dynamics.state().y - q_eq));
  }
  EXPECT_NEAR(test::measured_frequency(modal, dt) / f1, 1.0, 0.02);
}

}  // namespace
}  // namespace softdrone
