// Translated copies of a body (translated_twins.hpp): found only where the copy is exact, and
// the gripper solve that starts them at their twin's moved answer gives what solving each body
// on its own gives: positions, dY/dl (6.20) and the adjoint gradient.
#include <gtest/gtest.h>

#include "fem_test_util.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/translated_twins.hpp"

namespace softdrone {
namespace {

// A tendon box (bottom row, group 0) under gravity.
FemScene tendon_box() {
  FemScene scene = test::box_scene({0.1, 0.01, 0.012}, {10, 1, 2}, true, 0);
  scene.solver.tolerance = 1e-11;
  scene.finger_contact.enabled = false;
  return scene;
}

// BODY moved by SHIFT (its pins' targets with it).
FemBody moved(FemBody body, const Eigen::Vector3d& shift) {
  body.mesh.nodes.rowwise() += shift.transpose();
  body.frame.pretranslate(shift);
  return body;
}

// Three bodies: the box, the box moved sideways (a copy), the box moved on with its tendon in
// another group (no copy: other loads).
FemScene three_boxes() {
  FemScene scene = tendon_box();
  const FemBody box = scene.bodies[0];
  scene.bodies.push_back(moved(box, {0.0, 0.05, 0.0}));
  FemBody other = moved(box, {0.0, 0.10, 0.0});
  other.tendons[0].group = 1;
  scene.bodies.push_back(other);
  scene.num_groups = 2;
  return scene;
}

TEST(TranslatedTwins, OnlyExactTranslatedCopiesAreTwins) {
  const FemScene scene = three_boxes();
  EXPECT_EQ(translated_twins(scene.bodies), (std::vector<int>{-1, 0, -1}));
  std::vector<FemBody> bodies = {scene.bodies[0], scene.bodies[1]};
  bodies[1].mesh.nodes(5, 2) += 1e-6;  // one node off the translation
  EXPECT_EQ(translated_twins(bodies), (std::vector<int>{-1, -1}));
  bodies[1] = scene.bodies[1];
  bodies[1].frame.rotate(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));  // turned frame
  EXPECT_EQ(translated_twins(bodies), (std::vector<int>{-1, -1}));
  bodies[1] = scene.bodies[1];
  bodies[1].pins.pop_back();
  EXPECT_EQ(translated_twins(bodies), (std::vector<int>{-1, -1}));
  bodies[1] = scene.bodies[1];
  bodies[1].tendons[0].anchor_radius = 0.002;
  EXPECT_EQ(translated_twins(bodies), (std::vector<int>{-1, -1}));
}

TEST(TranslatedTwins, ACopyGetsTheAnswerOfItsOwnSolve) {
  const FemScene scene = three_boxes();
  const Eigen::Vector2d l(0.096, 0.097);
  const Eigen::Isometry3d pose = Eigen::Translation3d(0.05, -0.02, 0.1) *
                                 Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized());
  EquilibriumSolver gripper(scene);
  gripper.set_options([&] {
    NewtonOptions o = scene.solver;
    o.tolerance = 1e-10;  // the round-off floor rises with the distance from the origin
    return o;
  }());
  ASSERT_TRUE(gripper.solve(l, pose).converged()) << gripper.summary().report();
  // The copy was confirmed at its twin's moved answer without a Newton iteration of its own.
  EXPECT_EQ(gripper.body_summaries()[1].iterations, 0);
  EXPECT_GT(gripper.body_summaries()[0].iterations, 0);
  EXPECT_GT(gripper.body_summaries()[2].iterations, 0);
  ASSERT_GT(gripper.tendon_tensions().minCoeff(), 0.0);

  // Body 1 solved as a scene of its own.
  FemScene alone = scene;
  alone.bodies = {scene.bodies[1]};
  EquilibriumSolver single(alone);
  single.set_options(gripper.options());
  ASSERT_TRUE(single.solve(l, pose).converged());
  const int first = gripper.body_offsets()[1], n = single.num_nodes();
  const Eigen::MatrixXd y = gripper.positions().middleRows(first, n);
  const double moved_by = (single.positions() - single.rest_positions()).cwiseAbs().maxCoeff();
  ASSERT_GT(moved_by, 1e-3);
  EXPECT_LT((y - single.positions()).cwiseAbs().maxCoeff(), 1e-7 * moved_by);

  // dY/dl and the adjoint gradient of a fingertip objective on the copy's rows.
  const Eigen::MatrixXd j = gripper.actuator_jacobian().middleRows(3 * first, 3 * n);
  const Eigen::MatrixXd js = single.actuator_jacobian();
  ASSERT_GT(js.norm(), 0.1);
  EXPECT_LT((j - js).norm(), 1e-6 * js.norm());
  Eigen::VectorXd dc = Eigen::VectorXd::Zero(3 * gripper.num_nodes());
  const int tip = gripper.fingertips()[1];
  dc.segment<3>(3 * tip) = Eigen::Vector3d(1.0, -2.0, 0.5);
  Eigen::VectorXd dcs = Eigen::VectorXd::Zero(3 * n);
  dcs.segment<3>(3 * single.fingertips()[0]) = Eigen::Vector3d(1.0, -2.0, 0.5);
  const Eigen::VectorXd adjoint = gripper.adjoint_gradient(dc),
                        expected = single.adjoint_gradient(dcs);
  ASSERT_GT(expected.norm(), 0.0);
  EXPECT_LT((adjoint - expected).norm(), 1e-6 * expected.norm());
  // The copy's Hessian solve is its twin's.
  const Eigen::MatrixXd rhs = Eigen::MatrixXd::Ones(3 * n, 1);
  EXPECT_LT((gripper.solve_hessian(1, rhs) - single.solve_hessian(0, rhs)).norm(),
            1e-6 * single.solve_hessian(0, rhs).norm());
}

TEST(TranslatedTwins, ACopyWithItsOwnWarmStartIsSolvedOnItsOwn) {
  const FemScene scene = three_boxes();
  const Eigen::Vector2d l(0.096, 0.097);
  EquilibriumSolver gripper(scene);
  ASSERT_TRUE(gripper.solve(l).converged());
  Eigen::MatrixXd warm = gripper.positions();
  warm.middleRows(gripper.body_offsets()[1], 4).array() += 1e-5;  // the copy's start differs
  ASSERT_TRUE(gripper.solve(Eigen::Vector2d(0.097, 0.097), Eigen::Isometry3d::Identity(), &warm)
                  .converged());
  EXPECT_GT(gripper.body_summaries()[1].iterations, 0);
  // Started alike, it is a copy again.
  warm = gripper.positions();
  ASSERT_TRUE(gripper.solve(l, Eigen::Isometry3d::Identity(), &warm).converged());
  EXPECT_EQ(gripper.body_summaries()[1].iterations, 0);
  EXPECT_GT(gripper.body_summaries()[0].iterations, 0);
}

TEST(TranslatedTwins, APairInContactThatCopiesAnotherTakesItsMovedAnswer) {
  // Two facing cantilever pairs bent into each other, the second pair the first moved sideways.
  FemScene scene = test::facing_beams(0.004);
  for (int b = 0; b < 2; ++b)
    scene.bodies.push_back(moved(scene.bodies[static_cast<std::size_t>(b)], {0.0, 0.05, 0.0}));
  ASSERT_EQ(translated_twins(scene.bodies), (std::vector<int>{-1, -1, 0, 1}));
  const Eigen::VectorXd lengths = Eigen::VectorXd::Constant(1, 0.094);
  EquilibriumSolver both(scene);
  ASSERT_TRUE(both.solve(lengths).converged()) << both.summary().report();
  ASSERT_TRUE(both.solved_in_contact());
  EXPECT_GT(both.body_summaries()[0].iterations, 0);
  EXPECT_EQ(both.body_summaries()[2].iterations, 0);  // the copied pair: confirmed at once
  EXPECT_EQ(both.contact_state().penetrating_nodes, 0);

  FemScene alone = scene;
  alone.bodies = {scene.bodies[2], scene.bodies[3]};
  EquilibriumSolver pair(alone);
  ASSERT_TRUE(pair.solve(lengths).converged());
  ASSERT_TRUE(pair.solved_in_contact());
  const Eigen::MatrixXd y = both.positions().bottomRows(pair.num_nodes());
  const double moved_by = (pair.positions() - pair.rest_positions()).cwiseAbs().maxCoeff();
  ASSERT_GT(moved_by, 1e-3);
  EXPECT_LT((y - pair.positions()).cwiseAbs().maxCoeff(), 1e-7 * moved_by);
  const Eigen::MatrixXd j = both.actuator_jacobian().bottomRows(3 * pair.num_nodes());
  const Eigen::MatrixXd js = pair.actuator_jacobian();
  EXPECT_LT((j - js).norm(), 1e-6 * js.norm());
}

}  // namespace
}  // namespace softdrone
