// Tendon anchors on the shipped Design 2 finger at the default resolution (10-node tets, 8 mm):
// with both of a finger's tendons at the winch minimum (150 mm) the point load on the attachment
// node pulls the tendon's first segment to zero length, crushes the tets around it and the solve
// stalls (87 s; not run here); anchored to the nodes within 3 mm the attachment spreads the
// tension, and the corner converges with every tet uncrushed.
#include <gtest/gtest.h>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/design_scene.hpp"

namespace softdrone {
namespace {

TEST(TendonAnchor, BothTendonsAtTheWinchMinimumConvergeWithAnAnchoredAttachment) {
  const test::TempDir dir("softdrone_tendon_anchor");
  const FemScene scene = load_fem_scene(test::write_design2_scene(
      dir, R"("fingers": [0])", 2, "0.15, 0.19, 0.15, 0.208", R"("anchor_radius_m": 0.003)"));
  ASSERT_EQ(scene.bodies.size(), 1u);
  for (const Tendon& t : scene.bodies[0].tendons) EXPECT_EQ(t.anchor_radius, 0.003);
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(scene.rest_lengths);
  ASSERT_TRUE(s.converged()) << s.report();
  const Eigen::VectorXd tension = solver.tendon_tensions();
  for (Eigen::Index k = 0; k < tension.size(); ++k) EXPECT_GT(tension[k], 10.0) << k;
  const FemBody& body = scene.bodies[0];
  const Eigen::MatrixXd y = solver.positions();
  const Eigen::MatrixXd yt = y.transpose();  // node-major, as the model takes it
  EXPECT_GT(
      solver.model(0).min_volume_ratio(Eigen::Map<const Eigen::VectorXd>(yt.data(), yt.size())),
      0.05);
  for (const Tendon& t : body.tendons) {
    const double rest = (body.mesh.nodes.row(t.nodes[1]) - body.mesh.nodes.row(t.nodes[0])).norm();
    const double now = (y.row(t.nodes[1]) - y.row(t.nodes[0])).norm();
    EXPECT_GT(now, 0.5 * rest) << "the first segment keeps its length";
  }
}

TEST(TendonAnchor, ANegativeRadiusIsRefusedWithItsField) {
  const test::TempDir dir("softdrone_tendon_anchor_bad");
  try {
    load_fem_scene(test::write_design2_scene(dir, R"("fingers": [0], "edge_length_m": 0.016)", 1,
                                             "0.19, 0.19, 0.208, 0.208",
                                             R"("anchor_radius_m": -0.001)"));
    FAIL() << "accepted a negative anchor radius";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("anchor_radius_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace softdrone
