// The incremental potential of backward Euler and BDF2: its derivatives against finite
// differences (with gravity, a tendon, Rayleigh damping and an external force), a free body's
// fall against the schemes' closed forms, and backward Euler's dissipation.
#include <gtest/gtest.h>

#include <cmath>

#include "dynamics_test_util.hpp"
#include "softdrone/dynamics/incremental_potential.hpp"
#include "softdrone/dynamics/time_stepper.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/io/input_error.hpp"
#include "support/problem_function.hpp"

namespace softdrone {
namespace {

class IncrementalPotentialScheme : public ::testing::TestWithParam<TimeScheme> {};

TEST_P(IncrementalPotentialScheme, DerivativesMatchFiniteDifferencesWithDampingAndForces) {
  test::BeamModel b = test::beam_model({3, 1, 1}, true, {0.0, 0.0, -9.81}, true);
  b.model->set_rest_lengths(Eigen::VectorXd::Constant(1, 0.19));  // taut: a smooth state
  TimeIntegrationOptions options;
  options.scheme = GetParam();
  options.rayleigh_mass = 0.7;
  options.rayleigh_stiffness = 0.003;
  const IncrementalPotential potential(*b.problem, b.mass, options);
  const Eigen::VectorXd rest = b.model->rest_positions();
  MotionState previous{test::perturbed(rest, 1e-4, 1), test::perturbed(rest * 0.0, 0.05, 2)};
  MotionState current{test::perturbed(rest, 1e-4, 3), test::perturbed(rest * 0.0, 0.05, 4)};
  const Eigen::VectorXd force = test::perturbed(rest * 0.0, 0.01, 5);
  const_cast<IncrementalPotential&>(potential).begin_step(0.004, current, &previous, force);
  EXPECT_EQ(potential.step_scheme(), GetParam());
  DerivativeCheckOptions check;
  check.step = 1e-7;
  check.tolerance = 1e-5;
  const DerivativeCheckResult r =
      check_derivatives(test::as_scalar_function(potential), test::perturbed(rest, 2e-4, 6), check);
  EXPECT_TRUE(r.ok) << r.report();
}

// Free particles under gravity: E(y) = -sum_i m_i g^T y_i, a zero Hessian on the diagonal.
class ParticlesUnderGravity final : public NewtonProblem {
 public:
  ParticlesUnderGravity(Eigen::VectorXd masses, const Eigen::Vector3d& g)
      : m_masses(std::move(masses)), m_g(g), m_pattern(3 * m_masses.size(), 3 * m_masses.size()) {
    m_pattern.setIdentity();
  }
  Eigen::SparseMatrix<double> mass_lower() const {
    Eigen::SparseMatrix<double> m = m_pattern;
    for (Eigen::Index i = 0; i < m.rows(); ++i) m.coeffRef(i, i) = m_masses[i / 3];
    return m;
  }
  int num_dofs() const override { return static_cast<int>(3 * m_masses.size()); }
  double energy(const Eigen::VectorXd& y) const override {
    double e = 0.0;
    for (Eigen::Index i = 0; i < m_masses.size(); ++i)
      e -= m_masses[i] * m_g.dot(y.segment<3>(3 * i));
    return e;
  }
  double gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const override {
    g.resize(y.size());
    for (Eigen::Index i = 0; i < m_masses.size(); ++i) g.segment<3>(3 * i) = -m_masses[i] * m_g;
    return energy(y);
  }
  double last_energy_magnitude() const override { return 1.0; }
  double energy_noise() const override { return 1e-15; }
  bool admissible(const Eigen::VectorXd&) const override { return true; }
  void hessian(const Eigen::VectorXd&, bool, bool, LowRankHessian& h) const override {
    h.k = m_pattern * 0.0;
    h.u.resize(num_dofs(), 0);
    h.d.resize(0);
  }
  const Eigen::SparseMatrix<double>& hessian_pattern(bool) const override { return m_pattern; }
  bool has_low_rank_terms() const override { return false; }
  double load_scale(const Eigen::VectorXd&) const override { return m_masses.sum() * m_g.norm(); }
  double reference_force() const override { return 1.0; }

 private:
  Eigen::VectorXd m_masses;
  Eigen::Vector3d m_g;
  Eigen::SparseMatrix<double> m_pattern;
};

TEST_P(IncrementalPotentialScheme, FreeParticlesFallAtExactlyGravityAsTheSchemesClosedFormsSay) {
  // Uniform acceleration g: v_n = v_0 + n h g for both schemes (BDF2 starts with a backward
  // Euler step); for backward Euler y_n = y_0 + n h v_0 + h^2 g n (n + 1) / 2.
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  const ParticlesUnderGravity particles(Eigen::Vector3d(0.1, 0.5, 2.0), g);
  TimeIntegrationOptions options;
  options.scheme = GetParam();
  TimeStepper stepper(particles, particles.mass_lower(), options);
  Eigen::VectorXd y0(9), v0(9);
  y0 << 0, 0, 1, 0.5, 0, 2, -1, 0.3, 0;
  v0 << 0.5, 0, 0, 0, -1, 2, 0, 0, -3;
  stepper.reset({y0, v0});
  const double h = 0.01;
  const int steps = 20;
  for (int n = 1; n <= steps; ++n) ASSERT_TRUE(stepper.step(h).solve.converged());
  const MotionState& s = stepper.state();
  for (Eigen::Index i = 0; i < 3; ++i) {
    const Eigen::Vector3d expected_v = v0.segment<3>(3 * i) + steps * h * g;
    EXPECT_LT((s.v.segment<3>(3 * i) - expected_v).norm(), 1e-9) << "particle " << i;
    if (GetParam() == TimeScheme::backward_euler) {
      const Eigen::Vector3d expected_y = y0.segment<3>(3 * i) + steps * h * v0.segment<3>(3 * i) +
                                         h * h * g * steps * (steps + 1) / 2.0;
      EXPECT_LT((s.y.segment<3>(3 * i) - expected_y).norm(), 1e-11) << "particle " << i;
    } else {
      // BDF2 is exact for the parabola P of y_0, v_0 and g, so y_n - P(t_n) = e_n solves
      // 3 e_{n+1} - 4 e_n + e_{n-1} = 0 from e_0 = 0 and the backward Euler start's
      // e_1 = h^2 g / 2: e_n = 3/4 h^2 g (1 - 3^-n).
      const double t = steps * h;
      const Eigen::Vector3d parabola =
          y0.segment<3>(3 * i) + t * v0.segment<3>(3 * i) + 0.5 * t * t * g;
      const Eigen::Vector3d offset = 0.75 * h * h * g * (1.0 - std::pow(3.0, -steps));
      EXPECT_LT((s.y.segment<3>(3 * i) - parabola - offset).norm(), 1e-11) << "particle " << i;
    }
  }
  EXPECT_NEAR(stepper.time(), steps * h, 1e-12);
}

TEST(TimeStepper, AStepStartedElsewhereEndsWhereTheStepFromYnEnds) {
  // The start only moves Newton's first iterate: the state and the potential stay y_n's, so on
  // this convex potential both solves meet at its one minimiser. A start of the wrong size is
  // refused.
  const ParticlesUnderGravity particles(Eigen::Vector3d(0.1, 0.5, 2.0),
                                        Eigen::Vector3d(0.0, 0.0, -9.81));
  Eigen::VectorXd y0(9), v0(9), elsewhere(9);
  y0 << 0, 0, 1, 0.5, 0, 2, -1, 0.3, 0;
  v0 << 0.5, 0, 0, 0, -1, 2, 0, 0, -3;
  elsewhere << 0.2, -0.1, 1.3, 0.4, 0.1, 2.2, -1.1, 0.5, 0.2;
  TimeStepper plain(particles, particles.mass_lower(), {}),
      moved(particles, particles.mass_lower(), {});
  plain.reset({y0, v0});
  moved.reset({y0, v0});
  ASSERT_TRUE(plain.step(0.01).solve.converged());
  const StepReport r = moved.step(0.01, Eigen::VectorXd(), Eigen::VectorXd(), elsewhere);
  ASSERT_TRUE(r.solve.converged());
  EXPECT_LT((moved.state().y - plain.state().y).norm(), 1e-10);
  EXPECT_LT((moved.state().v - plain.state().v).norm(), 1e-8);
  EXPECT_THROW(moved.step(0.01, Eigen::VectorXd(), Eigen::VectorXd(), Eigen::VectorXd::Zero(3)),
               ComputationError);
}

INSTANTIATE_TEST_SUITE_P(Schemes, IncrementalPotentialScheme,
                         ::testing::Values(TimeScheme::backward_euler, TimeScheme::bdf2),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST(IncrementalPotential, BackwardEulerNeverGainsEnergyOnAFreeVibration) {
  // Kinetic plus elastic energy of a released beam decreases at every backward Euler step
  // (its numerical dissipation), and Rayleigh damping takes more.
  auto total_energy_after = [](double alpha, std::vector<double>* history) {
    test::BeamModel b = test::beam_model({6, 1, 1}, true);
    TimeIntegrationOptions options;
    options.rayleigh_mass = alpha;
    TimeStepper stepper(*b.problem, b.mass, options);
    const Eigen::VectorXd rest = b.model->rest_positions();
    Eigen::VectorXd v = Eigen::VectorXd::Zero(rest.size());
    for (Eigen::Index i = 0; i < rest.size(); i += 3) v[i + 2] = 0.2 * rest[i] / 0.2;
    stepper.reset({rest, v});
    double e = 0.0;
    for (int n = 0; n < 40; ++n) {
      EXPECT_TRUE(stepper.step(0.002).solve.converged());
      e = stepper.kinetic_energy() + b.model->energy(stepper.state().y);
      if (history) history->push_back(e);
    }
    return e;
  };
  std::vector<double> history;
  const double undamped = total_energy_after(0.0, &history);
  for (std::size_t i = 1; i < history.size(); ++i)
    EXPECT_LE(history[i], history[i - 1] * (1 + 1e-9));
  EXPECT_LT(total_energy_after(5.0, nullptr), 0.9 * undamped);
}

TEST(IncrementalPotential, RefusesBadSizesStepsAndOptions) {
  test::BeamModel b = test::beam_model({2, 1, 1}, false);
  TimeIntegrationOptions bad;
  bad.rayleigh_mass = -1.0;
  EXPECT_THROW(IncrementalPotential(*b.problem, b.mass, bad), InputError);
  EXPECT_THROW(IncrementalPotential(*b.problem, Eigen::SparseMatrix<double>(3, 3), {}), InputError);
  IncrementalPotential p(*b.problem, b.mass, {});
  const Eigen::VectorXd rest = b.model->rest_positions();
  const MotionState s{rest, Eigen::VectorXd::Zero(rest.size())};
  EXPECT_THROW(p.begin_step(0.0, s, nullptr), InputError);
  EXPECT_THROW(p.begin_step(0.01, {rest, Eigen::VectorXd::Zero(3)}, nullptr), InputError);
  EXPECT_THROW(time_scheme_from_string("rk4", "dynamics.scheme"), InputError);
  EXPECT_EQ(time_scheme_from_string("bdf2", "x"), TimeScheme::bdf2);
}

}  // namespace
}  // namespace softdrone
