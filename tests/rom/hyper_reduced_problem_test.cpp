// The hyper-reduced problem (lib/softdrone/rom/hyper_reduced_problem.hpp) on a tendon-bent beam
// under gravity: with every mode (the identity basis) and every element at weight 1 it is the
// full model, so Newton finds the full equilibrium to round-off; its gradient and Hessian pass
// the finite-difference checker on a POD basis with an ECSW sample; and between training
// snapshots its answer is as close to the full one as the unsampled Galerkin model's.
#include <gtest/gtest.h>

#include <memory>
#include <numeric>

#include "fem/fem_test_util.hpp"
#include "rom/rom_test_util.hpp"
#include "softdrone/fem/dense_cholesky_solver.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/newton_loop.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/ecsw.hpp"
#include "softdrone/rom/hyper_reduced_problem.hpp"
#include "softdrone/rom/pod_basis.hpp"
#include "softdrone/rom/reduced_problem.hpp"

namespace softdrone {
namespace {

using test::flat;

// ANCHOR_RADIUS > 0: the tendon's attachment anchored to the nodes that close (m).
FemScene beam(double anchor_radius = 0.0) {
  FemScene scene = test::box_scene({0.1, 0.01, 0.01}, {10, 2, 2}, true, 0);
  scene.bodies[0].tendons[0].anchor_radius = anchor_radius;
  return scene;
}

// Full equilibria at the rest lengths LENGTHS (3N each).
std::vector<Eigen::VectorXd> equilibria(const FemScene& scene, const std::vector<double>& lengths) {
  EquilibriumSolver solver(scene);
  std::vector<Eigen::VectorXd> out;
  for (double l : lengths) {
    const SolveSummary r = solver.solve(Eigen::VectorXd::Constant(1, l));
    EXPECT_TRUE(r.converged()) << r.report();
    out.push_back(flat(solver.positions()));
  }
  return out;
}

ElementSample every_element(const ElementEnergy& term) {
  ElementSample s;
  s.elements.resize(static_cast<std::size_t>(term.num_elements()));
  std::iota(s.elements.begin(), s.elements.end(), 0);
  s.weights.assign(s.elements.size(), 1.0);
  s.num_elements = term.num_elements();
  return s;
}

SolveSummary reduced_solve(const NewtonProblem& problem, Eigen::VectorXd& q) {
  NewtonOptions options;
  options.tolerance = 1e-11;
  NewtonLoop loop(problem, options, [] { return std::make_unique<DenseCholeskySolver>(); });
  const SolveSummary s = loop.solve(Eigen::VectorXd::Zero(problem.num_dofs()));
  q = loop.positions();
  return s;
}

TEST(HyperReducedProblem, EveryModeAndElementIsTheFullModel) {
  for (const double anchor_radius : {0.0, 0.012}) {
    SCOPED_TRACE(anchor_radius);
    const FemScene scene = beam(anchor_radius);
    const double length = 0.097;
    const Eigen::VectorXd y_full = equilibria(scene, {length}).front();
    FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
    model.set_rest_lengths(Eigen::VectorXd::Constant(1, length));
    const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(model.num_dofs(), model.num_dofs());
    const HyperReducedProblem problem(model, identity, every_element(model.elastic_energy()));
    // Energy and forces equal the full model's at a bent state (gravity's constant aside).
    const Eigen::VectorXd q = y_full - model.rest_positions();
    Eigen::VectorXd g_reduced, g_full;
    problem.gradient(q, g_reduced);
    model.gradient(y_full, g_full);
    // (The anchor's stiff spring adds its round-off, k times that of the positions.)
    const double anchor_roundoff =
        model.anchor_energy()
            ? 1e-15 * model.anchor_energy()->stiffness() * y_full.lpNorm<Eigen::Infinity>()
            : 0.0;
    EXPECT_LT((g_reduced - g_full).norm(), 1e-12 * g_full.lpNorm<Eigen::Infinity>() * 10 +
                                               1e-14 * model.reference_force() + anchor_roundoff);
    Eigen::VectorXd q_solved;
    const SolveSummary s = reduced_solve(problem, q_solved);
    ASSERT_TRUE(s.converged()) << s.report();
    const Eigen::VectorXd y = problem.reconstruct(q_solved);
    const double deflection = (y_full - model.rest_positions()).norm();
    EXPECT_LT((y - y_full).norm(), 1e-8 * deflection);
    EXPECT_LT(certify(model, y).residual, 1e-9);
  }
}

TEST(HyperReducedProblem, DerivativesMatchFiniteDifferences) {
  const FemScene scene = beam(0.012);  // with a tendon anchor, which the reduced model keeps exact
  const std::vector<Eigen::VectorXd> y = equilibria(scene, {0.099, 0.097, 0.095});
  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  const Eigen::VectorXd rest = model.rest_positions();
  Eigen::MatrixXd s(rest.size(), 3);
  for (int k = 0; k < 3; ++k) s.col(k) = y[static_cast<std::size_t>(k)] - rest;
  const PodBasis basis = pod_basis(s, 0.0);
  const ElementSample sample = ecsw_sample(model.elastic_energy(), basis.modes, y, 1e-3);
  ASSERT_LT(sample.elements.size(), static_cast<std::size_t>(sample.num_elements));
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, 0.096));
  const HyperReducedProblem problem(model, basis.modes, sample);
  const ScalarFunction f = test::as_scalar_function(problem);
  DerivativeCheckOptions o;
  o.step = 1e-7;
  o.tolerance = 1e-5;
  const DerivativeCheckResult r = check_derivatives(f, problem.project(y[1]) * 0.9, o);
  EXPECT_TRUE(r.ok) << r.report();
  EXPECT_THROW(HyperReducedProblem(model, basis.modes.topRows(6), sample), InputError);
}

TEST(HyperReducedProblem, SampledAnswerBetweenSnapshotsIsAsGoodAsTheGalerkinOne) {
  const FemScene scene = beam();
  const std::vector<double> lengths{0.0995, 0.099, 0.098, 0.097, 0.096, 0.095};
  const std::vector<Eigen::VectorXd> y = equilibria(scene, lengths);
  const double target = 0.0965;
  const Eigen::VectorXd y_full = equilibria(scene, {target}).front();
  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  const Eigen::VectorXd rest = model.rest_positions();
  Eigen::MatrixXd s(rest.size(), static_cast<Eigen::Index>(y.size()));
  for (std::size_t k = 0; k < y.size(); ++k) s.col(static_cast<Eigen::Index>(k)) = y[k] - rest;
  const PodBasis basis = pod_basis(s, 0.0, 0, 6);
  const ElementSample sample = ecsw_sample(model.elastic_energy(), basis.modes, y, 1e-4);
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, target));
  const HyperReducedProblem hyper(model, basis.modes, sample);
  const ReducedProblem galerkin(model, rest, basis.modes);
  Eigen::VectorXd q_hyper, q_galerkin;
  ASSERT_TRUE(reduced_solve(hyper, q_hyper).converged());
  ASSERT_TRUE(reduced_solve(galerkin, q_galerkin).converged());
  const double deflection = (y_full - rest).norm();
  const double hyper_error = (hyper.reconstruct(q_hyper) - y_full).norm() / deflection;
  const double galerkin_error = (galerkin.reconstruct(q_galerkin) - y_full).norm() / deflection;
  EXPECT_LT(hyper_error, 2.0 * galerkin_error + 1e-3);
  EXPECT_LT(hyper.evaluated_nodes().size(), static_cast<std::size_t>(model.num_nodes()));
}

}  // namespace
}  // namespace softdrone
