// Vibration: the lowest modes of the clamped beam (subspace iteration against the dense
// eigensolver, the first against Euler-Bernoulli), and the beam released from a bent state
// ringing at its first mode's frequency under both schemes (the issue's 2 % criterion).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dynamics_test_util.hpp"
#include "softdrone/dynamics/mass_matrix.hpp"
#include "softdrone/dynamics/time_stepper.hpp"
#include "softdrone/dynamics/vibration_modes.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/design_scene.hpp"

namespace softdrone {
namespace {

Eigen::SparseMatrix<double> stiffness_at(const FemNewtonProblem& problem,
                                         const Eigen::VectorXd& y) {
  LowRankHessian h;
  problem.hessian(y, false, false, h);
  return h.k;
}

TEST(VibrationModes, SubspaceIterationAgreesWithTheDenseSolverAndBeamTheory) {
  const test::BeamModel b = test::beam_model({10, 1, 1});
  const Eigen::SparseMatrix<double> k = stiffness_at(*b.problem, b.model->rest_positions());
  const VibrationModes dense = lowest_vibration_modes(k, b.mass, 3);
  VibrationModeOptions sparse_options;
  sparse_options.dense_limit = 0;
  const VibrationModes sparse = lowest_vibration_modes(k, b.mass, 3, sparse_options);
  EXPECT_EQ(dense.iterations, 0);
  EXPECT_GT(sparse.iterations, 1);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(sparse.frequencies_hz[i] / dense.frequencies_hz[i], 1.0, 1e-8) << "mode " << i;
  EXPECT_LT(dense.residual, 1e-8);
  EXPECT_LT(sparse.residual, 1e-4);
  // The first mode bends across the thin side (0.02 m): f = 1.8751^2 / (2 pi)
  // sqrt(E I / (rho A L^4)), I = h b^3 / 12; the coarse 3D clamped beam is a little stiffer.
  const double e = b.scene.material.youngs_modulus, rho = b.scene.material.density;
  const double area = test::kBeamWidth * test::kBeamHeight;
  const double inertia = test::kBeamHeight * std::pow(test::kBeamWidth, 3) / 12.0;
  const double euler_bernoulli =
      1.8751 * 1.8751 / (2.0 * std::numbers::pi) *
      std::sqrt(e * inertia / (rho * area * std::pow(test::kBeamLength, 4)));
  EXPECT_NEAR(dense.frequencies_hz[0] / euler_bernoulli, 1.0, 0.02)
      << dense.frequencies_hz[0] << " Hz vs " << euler_bernoulli << " Hz";
}

class Ringing : public ::testing::TestWithParam<TimeScheme> {};

TEST_P(Ringing, ABeamReleasedFromABentStateRingsAtItsFirstModeFrequency) {
  const test::BeamModel b = test::beam_model({10, 1, 1});
  const Eigen::VectorXd rest = b.model->rest_positions();
  const VibrationModes modes = lowest_vibration_modes(stiffness_at(*b.problem, rest), b.mass, 1);
  const double f1 = modes.frequencies_hz[0];
  // Bent by a small sideways force on the free end (a static step: h far above the period).
  const int tip = b.scene.bodies[0].fingertips[0];
  Eigen::VectorXd push = Eigen::VectorXd::Zero(rest.size());
  push[3 * tip + 1] = 2e-3;  // N, +y (across the thin side)
  TimeIntegrationOptions options;
  options.scheme = GetParam();
  NewtonOptions newton;
  newton.force_floor = 0.1;  // N, about the beam's weight: above the pins' round-off
  TimeStepper stepper(*b.problem, b.mass, options, newton);
  stepper.reset({rest, Eigen::VectorXd::Zero(rest.size())});
  ASSERT_TRUE(stepper.step(1e3, push).solve.converged());
  const Eigen::VectorXd bent = stepper.state().y;
  const double amplitude = bent[3 * tip + 1] - rest[3 * tip + 1];
  ASSERT_GT(amplitude, 1e-4);
  ASSERT_LT(amplitude, 5e-3);  // small: the linear regime of the modes
  stepper.reset({bent, Eigen::VectorXd::Zero(rest.size())});
  const double dt = 1.0 / (f1 * 100.0);  // 100 steps per period
  std::vector<double> tip_y;
  for (int n = 0; n < 500; ++n) {
    const StepReport r = stepper.step(dt);
    ASSERT_TRUE(r.solve.converged()) << "step " << n << ": " << r.solve.report();
    tip_y.push_back(stepper.state().y[3 * tip + 1] - rest[3 * tip + 1]);
  }
  const double measured = test::measured_frequency(tip_y, dt);
  EXPECT_NEAR(measured / f1, 1.0, 0.02) << measured << " Hz vs mode 1 " << f1 << " Hz";
}

INSTANTIATE_TEST_SUITE_P(Schemes, Ringing,
                         ::testing::Values(TimeScheme::backward_euler, TimeScheme::bdf2),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST(Ringing, ADesign2FingerReleasedFromABentStateRingsAtItsFirstModeFrequency) {
  // One Design 2 finger (16 mm linear tets) at the calibrated lengths under gravity: bent from
  // its equilibrium by the static force M phi_1 (which bends it along its first mode), then
  // released; its modal coordinate phi_1^T M (y - y_eq) rings at f_1 (BDF2, 100 steps a period).
  const test::TempDir dir("softdrone_finger_ringing");
  const FemScene scene = load_fem_scene(test::write_design2_scene(
      dir, R"("fingers": [0], "edge_length_m": 0.016, "facet_distance_m": 0.002)", 1,
      "0.19, 0.19, 0.208, 0.208"));
  EquilibriumSolver equilibrium(scene);
  ASSERT_TRUE(equilibrium.solve(scene.rest_lengths).converged());
  const Eigen::MatrixXd p = equilibrium.positions();
  Eigen::VectorXd y_eq(3 * p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i) y_eq.segment<3>(3 * i) = p.row(i).transpose();
  const FemModel& model = equilibrium.model(0);
  const VibrationModes modes = body_vibration_modes(model, y_eq, scene.material.density, 2);
  EXPECT_LT(modes.residual, 1e-6);
  const double f1 = modes.frequencies_hz[0];
  ASSERT_GT(f1, 0.5);
  const FemNewtonProblem problem(model);
  const Eigen::SparseMatrix<double> mass =
      consistent_mass_matrix(model.body(), scene.material.density);
  TimeIntegrationOptions options;
  options.scheme = TimeScheme::bdf2;
  NewtonOptions newton;
  newton.force_floor = 0.1;
  TimeStepper stepper(problem, mass, options, newton);
  const Eigen::VectorXd phi = modes.shapes.col(0);
  const Eigen::VectorXd m_phi = mass.selfadjointView<Eigen::Lower>() * phi;
  const Eigen::VectorXd push = 1e-3 * std::pow(2.0 * std::numbers::pi * f1, 2) * m_phi;
  stepper.reset({y_eq, Eigen::VectorXd::Zero(y_eq.size())});
  ASSERT_TRUE(stepper.step(1e3, push).solve.converged());
  const Eigen::VectorXd bent = stepper.state().y;
  auto modal = [&](const Eigen::VectorXd& y) { return m_phi.dot(y - y_eq); };
  EXPECT_NEAR(modal(bent), 1e-3, 1e-4);  // the static response to M phi_1 is phi_1 / omega_1^2
  stepper.reset({bent, Eigen::VectorXd::Zero(y_eq.size())});
  const double dt = 1.0 / (100.0 * f1);
  std::vector<double> q;
  for (int n = 0; n < 300; ++n) {
    const StepReport r = stepper.step(dt);
    ASSERT_TRUE(r.solve.converged()) << "step " << n << ": " << r.solve.report();
    q.push_back(modal(stepper.state().y));
  }
  const double measured = test::measured_frequency(q, dt);
  EXPECT_NEAR(measured / f1, 1.0, 0.02) << measured << " Hz vs mode 1 " << f1 << " Hz";
}

}  // namespace
}  // namespace softdrone
