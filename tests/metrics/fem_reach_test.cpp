#include "softdrone/metrics/fem_reach.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "softdrone/io/input_error.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {
const std::filesystem::path kGeometry = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry";
constexpr double kDeg = std::numbers::pi / 180.0;

const FingerDesign& design2() {
  static const FingerDesign d = load_finger_design(kGeometry / "design2.json");
  return d;
}

// The sweep tests run linear tets at 4 mm (the resolution they were measured at, about 6 x
// cheaper per Newton iteration than the default 10-node tets at 8 mm); the default resolution
// has its own test below.
const FingerMesh& design2_mesh() {
  static const FingerMesh m = [] {
    MeshingOptions o;
    o.edge_length = 0.004;
    return mesh_finger(design2(), o);
  }();
  return m;
}

FemReachOptions linear_options() {
  FemReachOptions o;
  o.element_order = 1;
  return o;
}

// A short Design 2 sweep, linear tets at 4 mm (6 continuation steps of 1.5 mm, flexor
// from slack to 0.186 m, about 12 degrees of joint 1), computed once: the 30-step sweep is the
// benchmark's job (bench_reach), a unit test must stay fast. Short steps are the cheap way
// there: Newton needs ~6 iterations for a 1.5 mm step with the tangent predictor, but a 4.5 mm
// step costs more than three 1.5 mm steps (and a 9 mm step from slack far more, with halvings).
const FemReachResult& design2_sweep() {
  static const FemReachResult r = [] {
    FemReachOptions o = linear_options();
    o.steps = 6;
    o.flexor_rest_length_end = 0.186;
    return fem_reach(design2(), design2_mesh(), o);
  }();
  return r;
}

Eigen::Matrix2d rotation(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

TEST(FemReach, EquivalentJointAnglesOfRigidMotions) {
  const FingerDesign& d = design2();
  const Eigen::MatrixXd rest = design2_mesh().mesh.nodes;
  // A rigid motion of the whole finger bends no joint.
  Eigen::MatrixXd moved = rest;
  const Eigen::Matrix2d r = rotation(0.3);
  for (Eigen::Index n = 0; n < rest.rows(); ++n) {
    const Eigen::Vector2d xz =
        r * Eigen::Vector2d(rest(n, 0), rest(n, 2)) + Eigen::Vector2d(0.01, -0.02);
    moved(n, 0) = xz.x();
    moved(n, 2) = xz.y();
  }
  EXPECT_LT(equivalent_joint_angles(d, rest, moved).cwiseAbs().maxCoeff(), 1e-12);
  // Turning everything beyond joint 3 about its centre towards the palm side
  // (-z) by 20 deg.
  moved = rest;
  const Eigen::Vector2d pivot(d.joints[2].position, 0.5 * d.thickness);
  const Eigen::Matrix2d close = rotation(-20 * kDeg);  // +x towards -z
  for (Eigen::Index n = 0; n < rest.rows(); ++n) {
    if (rest(n, 0) <= d.joints[2].position) continue;
    const Eigen::Vector2d xz = pivot + close * (Eigen::Vector2d(rest(n, 0), rest(n, 2)) - pivot);
    moved(n, 0) = xz.x();
    moved(n, 2) = xz.y();
  }
  const Eigen::Vector3d a = equivalent_joint_angles(d, rest, moved);
  EXPECT_NEAR(a[0], 0.0, 1e-12);
  EXPECT_NEAR(a[1], 0.0, 1e-12);
  EXPECT_NEAR(a[2], 20 * kDeg, 1e-12);
}

TEST(FemReach, DistanceToPath) {
  const std::vector<Eigen::Vector2d> path{{0, 0}, {1, 0}, {1, 1}};
  EXPECT_NEAR(distance_to_path({0.5, 0.2}, path), 0.2, 1e-15);
  EXPECT_NEAR(distance_to_path({1.3, 0.5}, path), 0.3, 1e-15);
  EXPECT_NEAR(distance_to_path({-1, 0}, path), 1.0, 1e-15);
}

TEST(FemReach, Design2SweepConvergesAndCloses) {
  const FemReachResult& r = design2_sweep();
  ASSERT_EQ(r.status, FemReachStatus::ok) << to_string(r.stop_reason);
  ASSERT_EQ(r.steps.size(), 7u);
  for (const auto& s : r.steps) {
    EXPECT_TRUE(s.summary.converged()) << s.summary.report();
    EXPECT_LE(s.summary.residual, FemReachOptions{}.intermediate_tolerance * 1.0001);
  }
  // The straight finger and the last equilibrium to the full tolerance.
  EXPECT_LE(r.steps.front().summary.residual, 1e-9 * 1.0001);
  EXPECT_LE(r.steps.back().summary.residual, 1e-9 * 1.0001);
  // Straight at slack: the fingertip is where the design puts it and no tendon
  // pulls.
  const auto& first = r.steps.front();
  EXPECT_NEAR(first.reach, design2().length, 2e-3);
  EXPECT_NEAR(first.flexor_tension, 0.0, 1e-9);
  EXPECT_LT(first.joint_angles.cwiseAbs().maxCoeff(), 1 * kDeg);
  // Shortening the flexor closes every joint monotonically and brings the tip
  // in.
  for (std::size_t i = 1; i < r.steps.size(); ++i) {
    EXPECT_LT(r.steps[i].flexor_rest_length, r.steps[i - 1].flexor_rest_length);
    EXPECT_GT(r.steps[i].joint_angles[0], r.steps[i - 1].joint_angles[0]) << i;
    EXPECT_GT(r.steps[i].flexor_tension, 0.0) << i;
  }
  EXPECT_EQ(r.stop_reason, FemReachStop::rest_length_limit);
  EXPECT_GT(r.final_joint1, 8 * kDeg);
  EXPECT_GT(r.workspace, 0.0);
}

TEST(FemReach, Design2PathAgreesWithTheKinematicModel) {
  // Tolerance (docs/reach.md). Two modelling differences separate the paths: the chain pivots
  // on the centre line while the FEM finger bends in the bridge behind each cutout apex
  // (depth/2 = 6.25 mm behind it), and the FEM closes the joints about 1 : 1 : 0.74 (equal
  // bridges, equal tendon moment arm) instead of the 1-DOF rule's 3 : 3 : 1 of the ranges. A pivot
  // offset e moves the tip by about e * theta per joint: 6.25 mm * 3 * 0.2 rad ~ 4 mm at
  // 12 degrees, ~8 mm at 24 degrees; measured (4-step sweep to 24 degrees): 6.1 mm max,
  // 3.9 mm rms. The tip must stay within 10 mm (5% of the finger length) of the 1-DOF path,
  // 6 mm rms.
  const FemReachResult& r = design2_sweep();
  EXPECT_LT(r.max_path_distance, 0.010);
  EXPECT_LT(r.rms_path_distance, 0.006);
  EXPECT_LT(r.max_tip_offplane,
            1e-3);  // symmetric tendons keep the finger planar
}

TEST(FemReach, LooseIntermediateEquilibriaMoveTheTipByHundredthsOfAMillimetre) {
  // The default sweep solves the intermediate steps to 1e-3 and the last to 1e-9. Against
  // every step to 1e-9 the fingertips move by 25 um at most (measured on this sweep): 0.4 % of
  // the FEM-to-kinematic path distance the sweep exists to measure. Bound: 0.1 mm.
  FemReachOptions tight = linear_options();
  tight.steps = 6;
  tight.flexor_rest_length_end = 0.186;
  tight.intermediate_tolerance = 0.0;
  const FemReachResult t = fem_reach(design2(), design2_mesh(), tight);
  const FemReachResult& r = design2_sweep();
  ASSERT_EQ(t.steps.size(), r.steps.size());
  double largest = 0.0;
  for (std::size_t i = 0; i < t.steps.size(); ++i)
    largest = std::max(largest, (t.steps[i].tip - r.steps[i].tip).norm());
  EXPECT_LT(largest, 1e-4) << largest;
  EXPECT_LT(std::abs(r.max_path_distance - t.max_path_distance), 1e-4);
  EXPECT_LT(r.newton_iterations, t.newton_iterations);
}

// Self-contact lets the finger close past the point where the FEM without it failed (flexor
// 0.174 m, joint 1 25.5 degrees, a cutout's faces passing through each other and tets
// inverting): 14 steps of 2 mm to 0.167 m.
TEST(FemReach, SelfContactClosesPastTheOldFailurePointWithoutInvertedElements) {
  FemReachOptions o = linear_options();
  o.steps = 14;
  o.flexor_rest_length_end = 0.167;
  const FemReachResult r = fem_reach(design2(), design2_mesh(), o);
  ASSERT_EQ(r.status, FemReachStatus::ok) << to_string(r.stop_reason);
  EXPECT_EQ(r.stop_reason, FemReachStop::rest_length_limit);
  ASSERT_EQ(r.steps.size(), 15u);
  EXPECT_GT(r.contact_candidates, 0);
  for (const auto& s : r.steps) {
    EXPECT_TRUE(s.summary.converged()) << s.summary.report();
    EXPECT_GT(s.min_volume_ratio, 0.5) << s.flexor_rest_length;  // no tet near inversion
    // Contact holds the faces apart: no node reaches the facing triangle's plane.
    EXPECT_GT(s.contact_min_distance, 0.0) << s.flexor_rest_length;
  }
  const FemReachStep& last = r.steps.back();
  EXPECT_GT(last.contact_pairs, 0);
  EXPECT_GT(r.final_joint1, 35 * kDeg);  // measured 40 degrees at 0.167 m
  // Joint 3 (30-degree wedge) is held at its faces; the path still follows the 1-DOF model.
  EXPECT_LT(last.joint_angles[2], design2().joints[2].wedge_angle + 2 * kDeg);
  EXPECT_LT(r.max_path_distance, 0.010);
}

TEST(FemReach, StraightFingerStiffnessDoesNotDependOnTheSlackTendons) {
  // At the start of the sweep the flexors are slack, so the tendon stiffness cannot enter the
  // fingertip stiffness; a flexor left at exactly its routed length was taut by round-off on
  // Design 2 (12.7 instead of 5.5 N/m).
  auto stiffness = [](double tendon_stiffness) {
    FemReachOptions o = linear_options();
    o.steps = 1;
    o.flexor_rest_length_end = 0.1935;
    o.fingertip_stiffness = true;
    o.tendon_stiffness = tendon_stiffness;
    return fem_reach(design2(), design2_mesh(), o).fingertip_stiffness;
  };
  const double k = stiffness(1e4);
  EXPECT_GT(k, 1.0);
  EXPECT_NEAR(stiffness(1e2), k, 1e-9 * k);
}

TEST(FemReach, BadOptionsAreRejected) {
  FemReachOptions o;
  o.steps = 0;
  EXPECT_THROW(fem_reach(design2(), design2_mesh(), o), InputError);
  o = FemReachOptions{};
  o.flexor_rest_length_end = 0.5;  // longer than the slack tendon
  EXPECT_THROW(fem_reach(design2(), design2_mesh(), o), InputError);
  o = FemReachOptions{};
  o.element_order = 3;
  EXPECT_THROW(fem_reach(design2(), design2_mesh(), o), InputError);
}

// The default resolution (10-node tets on the 8 mm mesh, kDefaultElementOrder and
// kDefaultEdgeLength): the sweep runs on the quadratic body (edge nodes appended after the
// vertices), measures the joints on the vertices, and closes the finger like the linear 4 mm
// model. One step of 2 mm to 0.1915 m.
TEST(FemReach, DefaultQuadraticTetsCloseTheFingerLikeTheLinearModel) {
  FemReachOptions o;
  ASSERT_EQ(o.element_order, 2);
  o.steps = 1;
  o.flexor_rest_length_end = 0.1915;
  o.fingertip_stiffness = true;
  const FingerMesh coarse = mesh_finger(design2());  // the default 8 mm
  const FemReachResult q = fem_reach(design2(), coarse, o);
  ASSERT_EQ(q.status, FemReachStatus::ok) << to_string(q.stop_reason);
  ASSERT_EQ(q.steps.size(), 2u);
  EXPECT_GT(q.nodes, 4 * coarse.mesh.nodes.rows());  // edge nodes: about 6 x the vertices
  for (const auto& s : q.steps) EXPECT_TRUE(s.summary.converged()) << s.summary.report();
  EXPECT_LE(q.steps.back().summary.residual, 1e-9 * 1.0001);
  FemReachOptions l = linear_options();
  l.steps = 1;
  l.flexor_rest_length_end = 0.1915;
  l.fingertip_stiffness = true;
  const FemReachResult r = fem_reach(design2(), design2_mesh(), l);
  ASSERT_EQ(r.steps.size(), 2u);
  // The joints close by the tendon's travel, which the stiffness hardly changes: measured
  // joint 1 4.506 vs 4.571 degrees, fingertips 0.24 mm apart; bounds 0.5 degree and 1 mm.
  for (std::size_t i = 1; i < 2; ++i) {
    EXPECT_NEAR(q.steps[i].joint_angles[0], r.steps[i].joint_angles[0], 0.5 * kDeg) << i;
    EXPECT_LT((q.steps[i].tip - r.steps[i].tip).norm(), 1e-3) << i;
  }
  // Linear tets lock in bending: the quadratic finger is softer at its tip (measured 4.72 vs
  // 5.51 N/m; README mesh table).
  EXPECT_GT(q.fingertip_stiffness, 0.0);
  EXPECT_LT(q.fingertip_stiffness, r.fingertip_stiffness);
}

// The sweep on the finger's reduced model (FemReachOptions::rom = "auto"): trained once over the
// sweep's own loads into the cache folder (here a temporary XDG_CACHE_HOME), it follows the
// full sweep within 1 mm at every step, is certified and not extrapolated, and the second sweep
// reads the cached file instead of training again. The fingertip stiffness needs the full FEM.
TEST(FemReach, ReducedModelSweepFollowsTheFullSweep) {
  const test::TempDir dir("softdrone_reach_rom");
  const std::filesystem::path cache = dir / "cache";
  ASSERT_EQ(::setenv("XDG_CACHE_HOME", cache.c_str(), 1), 0);
  MeshingOptions m;
  m.edge_length = 0.012;
  const FingerMesh mesh = mesh_finger(design2(), m);
  FemReachOptions o = linear_options();
  o.steps = 8;
  o.flexor_rest_length_end = 0.172;
  const FemReachResult full = fem_reach(design2(), mesh, o);
  ASSERT_EQ(full.status, FemReachStatus::ok);
  EXPECT_TRUE(full.rom.is_null());
  o.rom = "auto";
  const FemReachResult reduced = fem_reach(design2(), mesh, o);
  ASSERT_EQ(reduced.status, FemReachStatus::ok);
  ASSERT_EQ(reduced.steps.size(), full.steps.size());
  for (std::size_t i = 0; i < full.steps.size(); ++i) {
    EXPECT_EQ(reduced.steps[i].flexor_rest_length, full.steps[i].flexor_rest_length);
    EXPECT_LT((reduced.steps[i].tip - full.steps[i].tip).norm(), 1e-3) << "step " << i;
  }
  EXPECT_GT(full.steps.back().joint_angles[0], 20 * kDeg);  // the comparison is not trivial
  ASSERT_FALSE(reduced.rom.is_null());
  EXPECT_FALSE(reduced.rom["extrapolated"].get<bool>());
  EXPECT_GT(reduced.rom["certificate_min_volume_ratio"].get<double>(), 0.0);
  const std::filesystem::path file = reduced.rom["file"].get<std::string>();
  ASSERT_TRUE(std::filesystem::exists(file));
  EXPECT_EQ(file.parent_path(), cache / "softdrone" / "rom");
  const auto written = std::filesystem::last_write_time(file);
  const FemReachResult again = fem_reach(design2(), mesh, o);
  EXPECT_EQ(std::filesystem::last_write_time(file), written);
  EXPECT_EQ(again.steps.back().tip, reduced.steps.back().tip);
  o.fingertip_stiffness = true;
  EXPECT_THROW(fem_reach(design2(), mesh, o), InputError);
  ::unsetenv("XDG_CACHE_HOME");
}

}  // namespace
}  // namespace softdrone
