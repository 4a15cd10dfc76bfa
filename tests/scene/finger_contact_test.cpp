// Two facing Design 2 fingers (0 and 2, across x; linear tets) closed hard with the flexors:
// solved alone they would pass through each other at the gripper's axis; with the contact
// between fingers they stop at each other, and the answer is a coupled equilibrium.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/design_scene.hpp"

namespace softdrone {
namespace {

// The flexors (groups 2 and 3) at FLEXORS, the extensors slack.
FemScene facing_fingers(const std::string& flexors = "0.153") {
  const test::TempDir dir("softdrone_finger_contact");
  return load_fem_scene(test::write_design2_scene(
      dir, R"("fingers": [0, 2], "edge_length_m": 0.016, "facet_distance_m": 0.002)", 1,
      "0.255, 0.255, " + flexors + ", " + flexors));
}

// SCENE solved from rest (the physics, not the wall-clock guard of 120 s: under the sanitizers
// these solves take minutes), checked to end converged and in contact: active pairs closer
// than the margin, no node inside the other finger.
std::unique_ptr<EquilibriumSolver> solved_in_contact(FemScene scene) {
  scene.solver.time_limit_s = std::numeric_limits<double>::infinity();
  auto solver = std::make_unique<EquilibriumSolver>(scene);
  EXPECT_TRUE(solver->has_body_contact());
  const SolveSummary s = solver->solve(scene.rest_lengths);
  EXPECT_TRUE(s.converged()) << s.report();
  EXPECT_TRUE(solver->solved_in_contact());
  const BodyContactState c = solver->contact_state();
  EXPECT_GT(c.active_pairs, 0);
  EXPECT_EQ(c.penetrating_nodes, 0);
  EXPECT_GT(c.min_distance, 0.0);
  EXPECT_LT(c.min_distance, c.margin);
  return solver;
}

TEST(FingerContact, FacingFingertipsStopAtEachOther) {
  const std::unique_ptr<EquilibriumSolver> solver = solved_in_contact(facing_fingers());
  ASSERT_FALSE(HasFailure());
  ASSERT_EQ(solver->num_bodies(), 2);
  // The tips meet near the axis without crossing it: finger 0's stays at +x, finger 2's at -x.
  const Eigen::MatrixXd tips = solver->fingertip_positions();
  EXPECT_GT(tips(0, 0), 0.0) << tips;
  EXPECT_LT(tips(1, 0), 0.0) << tips;
  EXPECT_LT(tips(0, 0) - tips(1, 0), 0.02) << tips;
  // Both fingers pulled equally, and both taut flexors carry load.
  const Eigen::VectorXd t = solver->tendon_tensions();
  EXPECT_GT(t.minCoeff(), -1e-12);
  EXPECT_GT(t.maxCoeff(), 1.0);
}

// At the winch minimum the frictionless tips, pressed head-on, slide past each other (one above
// the other) into contact along their distal segments: an equilibrium the solve reaches from
// rest only with the candidates gathered again where the sliding has taken the fingers.
TEST(FingerContact, AtFullClosureTheTipsSlideAlongEachOtherToAnEquilibrium) {
  const std::unique_ptr<EquilibriumSolver> solver = solved_in_contact(facing_fingers("0.150"));
  ASSERT_FALSE(HasFailure());
  // Slid: the tips at different heights, both still within 1 cm of the gripper's axis.
  const Eigen::MatrixXd tips = solver->fingertip_positions();
  EXPECT_GT(std::abs(tips(0, 2) - tips(1, 2)), 0.002) << tips;
  EXPECT_LT(tips.col(0).cwiseAbs().maxCoeff(), 0.01) << tips;
}

}  // namespace
}  // namespace softdrone
