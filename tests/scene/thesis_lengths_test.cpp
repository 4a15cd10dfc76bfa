// The thesis' Sec. 4.2 rest lengths on a Design 2 scene (linear tets, one finger of each pair)
// mean what the thesis says in the default coupling (groups 0/1 extensors, 2/3 flexors):
// calibrated = taut extensors; grasp = every finger closes; approach = only the leading pair
// (fingers 0, 1 on the +x palm edge) opens. Each state is solved from rest (continued as needed).
#include <gtest/gtest.h>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/design_scene.hpp"

namespace softdrone {
namespace {

FemScene leading_and_trailing_finger() {
  const test::TempDir dir("softdrone_thesis_lengths");
  return load_fem_scene(
      test::write_design2_scene(dir, R"("fingers": [0, 2])", 1, "0.19, 0.19, 0.208, 0.208"));
}

// Fingertips (2 by 3, m) at REST_LENGTHS (mm), solved from rest.
Eigen::MatrixXd tips_at(EquilibriumSolver& solver, const Eigen::Vector4d& rest_lengths_mm) {
  const SolveSummary s = solver.solve(1e-3 * rest_lengths_mm);
  EXPECT_TRUE(s.converged()) << rest_lengths_mm.transpose() << ": " << s.report();
  return solver.fingertip_positions();
}

double axis_distance(const Eigen::MatrixXd& tips, int i) {
  return tips.row(i).head<2>().norm();
}

TEST(ThesisLengths, CalibratedGraspAndApproachDoWhatTheThesisSays) {
  const FemScene scene = leading_and_trailing_finger();
  ASSERT_EQ(scene.bodies.size(), 2u);
  EquilibriumSolver solver(scene);
  const Eigen::MatrixXd calibrated = tips_at(solver, {190, 190, 208, 208});
  const Eigen::VectorXd tension = solver.tendon_tensions();  // flexor, flexor, ext., ext. each
  for (int f = 0; f < 2; ++f) {
    EXPECT_EQ(tension[4 * f], 0.0) << "calibrated flexors are slack";
    EXPECT_GT(tension[4 * f + 2], 0.0) << "calibrated extensors are taut";
  }
  const Eigen::MatrixXd grasp = tips_at(solver, {225, 225, 190, 190});
  for (int f = 0; f < 2; ++f)
    EXPECT_LT(axis_distance(grasp, f), axis_distance(calibrated, f) - 0.01) << "finger " << f;
  const Eigen::MatrixXd approach = tips_at(solver, {162, 190, 233, 208});
  // The leading finger opens (its tip rises), the trailing one stays where it was.
  EXPECT_GT(approach(0, 2), calibrated(0, 2) + 0.01);
  EXPECT_LT((approach.row(1) - calibrated.row(1)).norm(), 1e-3);
}

}  // namespace
}  // namespace softdrone
