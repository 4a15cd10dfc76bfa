// Scene files: a valid scene loads and solves; bad input is an InputError naming the key.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/cgal_finger_mesher.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

const std::filesystem::path kData = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "tests/data/fem";

std::filesystem::path write_scene(const std::string& name, const std::string& text) {
  static const test::TempDir dir("softdrone_fem_scene");  // one per test process
  const auto path = dir / ("fem_scene_" + name + ".json");
  std::ofstream(path) << text;
  return path;
}

// The valid scene with one substitution FROM -> TO, loaded; returns the error message.
std::string error_of(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(kData / "beam_tendon.json");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    load_fem_scene(write_scene(name, text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FemScene, ValidSceneLoadsAndSolves) {
  const FemScene scene = load_fem_scene(kData / "beam_tendon.json");
  ASSERT_EQ(scene.bodies.size(), 1u);
  EXPECT_EQ(scene.bodies[0].mesh.nodes.rows(), 11 * 2 * 2);
  EXPECT_EQ(scene.bodies[0].pins.size(), 4u);  // the x = 0 face
  EXPECT_EQ(scene.num_groups, 1);
  EXPECT_DOUBLE_EQ(scene.rest_lengths[0], 0.095);
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(scene.rest_lengths);
  EXPECT_TRUE(s.converged()) << s.report();
}

TEST(FemScene, BadInputNamesTheKey) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"\"youngs_modulus\": 1.0e6", "\"youngs_modulus\": 0", "material.youngs_modulus"},
      {"\"poisson_ratio\": 0.25", "\"poisson_ratio\": 0.5", "material.poisson_ratio"},
      {"\"poisson_ratio\": 0.25", "\"poisson_ratio\": -1.2", "material.poisson_ratio"},
      {"\"stiffness\": 1.0e4", "\"stiffness\": -1", "tendons[0].stiffness"},
      {"\"pin_stiffness\": 1.0e6", "\"pin_stiffness\": -5", "pin_stiffness"},
      {"[10, 9, 8", "[44, 9, 8", "tendons[0].nodes[0]"},
      {"\"fingertips\": [43]", "\"fingertips\": [44]", "fingertips[0]"},
      {"\"pins\": \"mount\"", "\"pins\": {\"box\": [[1, 1, 1], [2, 2, 2]]}", "pins"},
      {"\"pins\": \"mount\"", "\"pins\": {\"nodes\": []}", "pins"},
      {"\"pins\": \"mount\"", "\"pins\": {\"nodes\": [0, 50]}", "pins.nodes[1]"},
      {"\"gravity\"", "\"gravty\"", "gravty"},
      {"\"max_iterations\": 100", "\"max_iterations\": 100, \"tolerence\": 1", "solver.tolerence"},
      {"{\"box\": [0.1, 0.01, 0.01], \"cells\": [10, 1, 1]}", "\"missing.msh\"", "mesh"},
      // A box has no cutout faces; a design scene's self-contact options are range-checked.
      {"\"gravity\"", "\"self_contact\": true, \"gravity\"", "self_contact"},
      {"\"gravity\"", "\"self_contact\": 1, \"gravity\"", "self_contact"},
      {"\"gravity\"", "\"self_contact\": {\"margin_scale\": 1.5}, \"gravity\"",
       "self_contact.margin_scale"},
      {"\"gravity\"", "\"self_contact\": {\"enabled\": false, \"stiffnes\": 1}, \"gravity\"",
       "self_contact.stiffnes"},
      // Contact between bodies takes the same form, in any scene.
      {"\"gravity\"", "\"finger_contact\": \"yes\", \"gravity\"", "finger_contact"},
      {"\"gravity\"", "\"finger_contact\": {\"stiffness_scale\": -1}, \"gravity\"",
       "finger_contact.stiffness_scale"},
  };
  for (const Case& c : cases) {
    const std::string message = error_of("bad", c.from, c.to);
    EXPECT_NE(message.find(c.expect), std::string::npos) << c.to << " gave: \"" << message << "\"";
    EXPECT_NE(message.find("fem_scene_bad.json"), std::string::npos) << message;
  }
  // No pins at all is refused by the model too (rigid-body modes).
  FemScene scene = load_fem_scene(kData / "beam_tendon.json");
  scene.bodies[0].pins.clear();
  EXPECT_THROW(EquilibriumSolver{scene}, InputError);
}

TEST(FemScene, DesignSceneMeshesOneBodyPerFingerWithTheCoupledGroups) {
  // One finger (index 2, on the -x edge) of Design 2 at a coarse 8 mm edge, linear tets (the
  // default resolution's 10-node tets cost ~6 x per solve; see the end), routed tendons.
  const std::string text =
      R"({
    "mesh": {"design": ")" +
      (std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry/design2.json").string() +
      R"(", "edge_length_m": 0.008, "fingers": [2]},
    "element_order": 1,
    "pins": "mount",
    "tendons": {"routing": "design", "stiffness": 1.0e4, "rest_lengths": [0.19, 0.19, 0.208, 0.208]}
  })";
  const FemScene scene = load_fem_scene(write_scene("design", text));
  ASSERT_EQ(scene.bodies.size(), 1u);
  const FemBody& body = scene.bodies[0];
  ASSERT_EQ(body.tendons.size(), 4u);
  // Finger 2 (trailing pair): extensors in group 1, flexors in group 3 (the thesis' numbering,
  // Sec. 4.2); tendons 0, 1 are the flexors.
  EXPECT_EQ(body.tendons[0].group, 3);
  EXPECT_EQ(body.tendons[1].group, 3);
  EXPECT_EQ(body.tendons[2].group, 1);
  EXPECT_EQ(body.tendons[3].group, 1);
  EXPECT_FALSE(body.pins.empty());
  EXPECT_FALSE(body.fingertips.empty());
  EXPECT_EQ(scene.num_groups, 4);
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(scene.rest_lengths);
  EXPECT_TRUE(s.converged()) << s.report();
  // The taut extensors (190 mm < the 195 mm routed length) carry tension, the slack flexors
  // (208 mm) none.
  const Eigen::VectorXd t = solver.tendon_tensions();
  EXPECT_GT(t[2], 0.0);
  EXPECT_EQ(t[0], 0.0);
  // Self-contact is on by default for a design scene: the three cutouts' faces, with pairs.
  ASSERT_EQ(body.contact_surfaces.size(), 3u);
  ASSERT_NE(solver.model(0).self_contact(), nullptr);
  EXPECT_GT(solver.model(0).self_contact()->num_elements(), 0);
  EXPECT_EQ(scene.self_contact.stiffness_scale, ContactOptions{}.stiffness_scale);
  // ... and the scene key sets or disables it. (WITH_KEY: the scene with KEY_VALUE added.)
  auto with_key = [&](const std::string& key_value) {
    std::string scene_text = text;
    scene_text.replace(scene_text.find("\"pins\""), 6, key_value + ", \"pins\"");
    return scene_text;
  };
  const FemScene tuned_scene = load_fem_scene(
      write_scene("design_tuned",
                  with_key("\"self_contact\": {\"stiffness_scale\": 20, \"margin_scale\": 0.2}")));
  EXPECT_TRUE(tuned_scene.self_contact.enabled);
  EXPECT_EQ(tuned_scene.self_contact.stiffness_scale, 20.0);
  EXPECT_EQ(tuned_scene.self_contact.margin_scale, 0.2);
  const FemScene off_scene =
      load_fem_scene(write_scene("design_off", with_key("\"self_contact\": false")));
  EXPECT_FALSE(off_scene.self_contact.enabled);
  EXPECT_EQ(EquilibriumSolver(off_scene).model(0).self_contact(), nullptr);
  // Contact between fingers is on by default and the scene key tunes or disables it.
  EXPECT_TRUE(scene.finger_contact.enabled);
  const FemScene apart_scene = load_fem_scene(write_scene(
      "design_apart", with_key("\"finger_contact\": {\"enabled\": false, \"margin_scale\": 0.3}")));
  EXPECT_FALSE(apart_scene.finger_contact.enabled);
  EXPECT_EQ(apart_scene.finger_contact.margin_scale, 0.3);
  // A design scene refuses per-node pins (node indices are per finger).
  std::string bad = text;
  bad.replace(bad.find("\"mount\""), 7, "{\"nodes\": [0]}");
  EXPECT_THROW(load_fem_scene(write_scene("design_bad", bad)), InputError);
  // Without element_order a design scene has the default resolution: 10-node tets on the
  // 8 mm mesh (kDefaultElementOrder, kDefaultEdgeLength), vertices first.
  std::string fallback = text;
  fallback.replace(fallback.find("\"element_order\": 1,"), 19, "");
  fallback.replace(fallback.find("\"edge_length_m\": 0.008, "), 24, "");
  const FemScene quadratic = load_fem_scene(write_scene("design_default", fallback));
  ASSERT_EQ(kDefaultElementOrder, 2);
  ASSERT_EQ(quadratic.bodies.size(), 1u);
  EXPECT_EQ(quadratic.bodies[0].quadratic_tets.rows(), body.mesh.tets.rows());
  EXPECT_EQ(quadratic.bodies[0].quadratic_tets.cols(), 10);
  EXPECT_TRUE(quadratic.bodies[0]
                  .mesh.nodes.topRows(body.mesh.nodes.rows())
                  .isApprox(body.mesh.nodes, 1e-15));
  EXPECT_EQ(quadratic.bodies[0].tendons[0].nodes, body.tendons[0].nodes);
}

TEST(FemScene, BoxCopiesAreOneBodyEachRotatedPlacedAndPinnedByRegion) {
  // The thesis' SOFA gripper (Sec. 4.1.1): four 0.025 x 0.025 x 0.18 m fingers hanging from the
  // frame, copy k turned by 90k degrees about the vertical so mesh asymmetries cancel.
  const FemScene scene = load_fem_scene(std::filesystem::path(SOFTDRONE_SOURCE_DIR) /
                                        "geometry/sofa_gripper_scene.json");
  ASSERT_EQ(scene.bodies.size(), 4u);
  const Eigen::Vector3d centers[4] = {
      {0.1, 0.0, -0.09}, {0.0, 0.1, -0.09}, {-0.1, 0.0, -0.09}, {0.0, -0.1, -0.09}};
  for (std::size_t k = 0; k < 4; ++k) {
    const FemBody& b = scene.bodies[k];
    const Eigen::Vector3d lo = b.mesh.nodes.colwise().minCoeff().transpose();
    const Eigen::Vector3d hi = b.mesh.nodes.colwise().maxCoeff().transpose();
    EXPECT_LT((0.5 * (lo + hi) - centers[k]).norm(), 1e-12) << k;
    EXPECT_LT((hi - lo - Eigen::Vector3d(0.025, 0.025, 0.18)).norm(), 1e-12) << k;
    EXPECT_EQ(b.pins.size(), 4u) << k;  // the top face of a 1 x 1 x 6 box
    for (int p : b.pins) EXPECT_NEAR(b.mesh.nodes(p, 2), 0.0, 1e-12);
  }
  // Copy 1 is copy 0 turned by 90 degrees about z (then moved): node by node.
  const Eigen::Matrix3d quarter =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::MatrixXd turned =
      ((scene.bodies[0].mesh.nodes.rowwise() - centers[0].transpose()) * quarter.transpose())
          .rowwise() +
      centers[1].transpose();
  EXPECT_LT((turned - scene.bodies[1].mesh.nodes).cwiseAbs().maxCoeff(), 1e-12);
  // Under gravity the four sag alike: every finger's tip displacement is the first one's turned.
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(scene.rest_lengths);
  ASSERT_TRUE(s.converged()) << s.report();
  const std::vector<int> tip_nodes = solver.fingertips();
  ASSERT_EQ(tip_nodes.size(), 4u);
  Eigen::MatrixXd tips = solver.fingertip_positions();
  const Eigen::MatrixXd rest = solver.rest_positions();
  for (int k = 0; k < 4; ++k) tips.row(k) -= rest.row(tip_nodes[static_cast<std::size_t>(k)]);
  const double sag = tips.row(0).norm();
  EXPECT_GT(sag, 1e-3);
  for (int k = 1; k < 4; ++k) {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(k * std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT((r * tips.row(0).transpose() - tips.row(k).transpose()).norm(), 1e-6 * sag) << k;
  }
}

TEST(FemScene, BadBoxCopiesNameTheField) {
  auto error_of_text = [](const std::string& text) {
    try {
      load_fem_scene(write_scene("copies_bad", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string head = R"({"mesh": {"box": [0.02, 0.02, 0.1], "cells": [1, 1, 2], "copies": )";
  const std::string pins = R"(}, "pins": {"box": [[-1, -1, -1e-9], [1, 1, 1]]}})";
  EXPECT_NE(
      error_of_text(head + R"([{"centre": [0, 0, -0.05]}])" + pins).find("mesh.copies[0].center"),
      std::string::npos);
  EXPECT_NE(error_of_text(head + "[]" + pins).find("copies"), std::string::npos);
  // The second copy hangs lower: the pin region misses it, and the error says which body.
  const std::string missed =
      error_of_text(head + R"([{"center": [0, 0, -0.05]}, {"center": [0.1, 0, -0.2]}])" + pins);
  EXPECT_NE(missed.find("body 1"), std::string::npos) << missed;
  EXPECT_NE(missed.find("pins"), std::string::npos) << missed;
}

}  // namespace
}  // namespace softdrone
