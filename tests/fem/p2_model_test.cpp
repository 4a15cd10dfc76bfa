// Element order 2 through the whole FEM: the body upgrade (pins gain their edge nodes), the
// assembled model's derivatives, zero force at rest, the gravity load, the clamped cantilever
// against beam theory on a coarse mesh, the scene key, and the HDF5 / VTU output.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include "fem_test_util.hpp"
#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/equilibrium_output.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/quadratic_body.hpp"
#include "softdrone/io/hdf5_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

const std::filesystem::path kData = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "tests/data/fem";

FemScene quadratic(FemScene scene) {
  for (FemBody& b : scene.bodies) b = quadratic_body(b);
  return scene;
}

TEST(QuadraticBody, PinsGainTheirFaceEdgeNodesAndVertexMarkersStay) {
  const FemScene linear = test::box_scene({0.04, 0.01, 0.02}, {4, 1, 2}, true);
  const FemBody& a = linear.bodies[0];
  const FemBody b = quadratic_body(a);
  const Eigen::Index n = a.mesh.nodes.rows();
  EXPECT_EQ(b.mesh.nodes.topRows(n), a.mesh.nodes);
  EXPECT_EQ(b.mesh.tets, a.mesh.tets);
  EXPECT_EQ(b.quadratic_tets.leftCols(4), a.mesh.tets);
  EXPECT_EQ(b.fingertips, a.fingertips);
  ASSERT_EQ(b.tendons.size(), 1u);
  EXPECT_EQ(b.tendons[0].nodes, a.tendons[0].nodes);
  // The pins are exactly the nodes on the clamped face x = 0, vertices and edge nodes.
  std::vector<int> face;
  for (Eigen::Index i = 0; i < b.mesh.nodes.rows(); ++i)
    if (b.mesh.nodes(i, 0) == 0.0) face.push_back(static_cast<int>(i));
  EXPECT_EQ(b.pins, face);
  EXPECT_GT(b.pins.size(), a.pins.size());
  EXPECT_THROW(quadratic_body(b), InputError);  // already quadratic
}

TEST(QuadraticBody, AssembledModelDerivativesMatchFiniteDifferences) {
  // Mesh + taut tendon + pins + consistent gravity on a small beam, moved base.
  const FemScene scene = quadratic(test::box_scene({0.04, 0.01, 0.01}, {3, 1, 1}, true));
  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  model.set_base(Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.2, 0.3)), {0.0, 0.0, -9.81});
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, 0.039));
  const Eigen::VectorXd y = test::perturbed(model.rest_positions(), 4e-4, 11);
  const ScalarFunction f = test::model_energy_function(model);
  DerivativeCheckOptions options;
  options.step = 1e-7;
  const DerivativeCheckResult r = check_derivatives(f, y, options);
  EXPECT_TRUE(r.ok) << r.report();
  EXPECT_GT(model.min_volume_ratio(y), 0.0);
}

TEST(QuadraticBody, ZeroForceAtRestAndGravityWeighsTheBody) {
  const Eigen::Vector3d size(0.05, 0.02, 0.01);
  const FemScene scene = quadratic(test::box_scene(size, {5, 2, 2}, true));
  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  model.set_base(Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, 0.06));  // slack
  Eigen::VectorXd g;
  EXPECT_NEAR(model.gradient(model.rest_positions(), g), 0.0, 1e-12);
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-8);
  // Under gravity the gradient at rest is minus the load: it sums to -m g (consistent load).
  const Eigen::Vector3d gravity(0.3, -1.0, -9.81);
  model.set_base(Eigen::Isometry3d::Identity(), gravity);
  model.gradient(model.rest_positions(), g);
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.num_nodes(); ++i) total += g.segment<3>(3 * i);
  const double mass = scene.material.density * size.prod();
  EXPECT_LT((total + mass * gravity).norm(), 1e-9 * mass * gravity.norm());
  // The load scale is the 2-norm of the nodal gravity forces (signed weights included).
  EXPECT_GT(model.force_scales(model.rest_positions()).external, 0.0);
}

// Euler-Bernoulli w L^4 / (8 E I) plus Timoshenko shear w L^2 / (2 k G A), k = 5/6.
double beam_tip_deflection(double length, double width, double height, double g) {
  const double e = 1e6, g_mod = 4e5, area = width * height,
               inertia = width * std::pow(height, 3) / 12;
  const double w = 1000.0 * g * area;  // N/m
  return w * std::pow(length, 4) / (8 * e * inertia) +
         w * length * length / (2 * 5.0 / 6.0 * g_mod * area);
}

TEST(QuadraticBody, ClampedCantileverUnderSmallGravityMatchesBeamTheoryOnACoarseMesh) {
  // The benchmark beam 0.2 x 0.02 x 0.025 m, Dragon Skin 30, clamped at x = 0, gravity / 100.
  const double length = 0.2, width = 0.02, height = 0.025;
  const double expected = beam_tip_deflection(length, width, height, 0.0981);
  // Linear tets reach 86 % at 40 x 4 x 5 cells (1230 nodes, newton_solver_test.cpp); 10-node
  // tets: 97.9 % at 10 x 1 x 1 cells (189 nodes), 99.0 % at 20 x 2 x 2 (1025 nodes), 99.3 % at
  // 40 x 4 x 5 (8019 nodes; the 3D clamped beam itself is a little stiffer than the formula).
  double previous = 0.0;
  for (const auto& [cells, tolerance] :
       {std::pair{Eigen::Vector3i(10, 1, 1), 0.03}, std::pair{Eigen::Vector3i(20, 2, 2), 0.015}}) {
    FemScene scene = quadratic(test::box_scene({length, width, height}, cells));
    scene.gravity = Eigen::Vector3d(0.0, 0.0, -0.0981);
    scene.solver.tolerance = 1e-7;  // the round-off floor of this small load, as for linear tets
    EquilibriumSolver solver(scene);
    const SolveSummary s = solver.solve(Eigen::VectorXd());
    ASSERT_TRUE(s.converged()) << s.report();
    const Eigen::MatrixXd y = solver.positions(), rest = solver.rest_positions();
    // Tip: the mean deflection of the nodes on the face x = L.
    double deflection = 0.0;
    int count = 0;
    for (Eigen::Index i = 0; i < rest.rows(); ++i)
      if (std::abs(rest(i, 0) - length) < 1e-12) deflection += rest(i, 2) - y(i, 2), ++count;
    deflection /= count;
    EXPECT_NEAR(deflection / expected, 1.0, tolerance)
        << cells.transpose() << ": " << deflection << " vs " << expected;
    EXPECT_GT(deflection, previous);  // converges from the stiff side
    previous = deflection;
  }
}

std::filesystem::path write_scene(const std::string& name, const std::string& text) {
  static const test::TempDir dir("softdrone_p2_scene");  // one per test process
  const auto path = dir / ("p2_scene_" + name + ".json");
  std::ofstream(path) << text;
  return path;
}

// The shipped test scene with "element_order": VALUE added (VALUE empty: unchanged).
std::filesystem::path beam_scene(const std::string& name, const std::string& value) {
  std::ifstream in(kData / "beam_tendon.json");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (!value.empty()) text.insert(text.find('{') + 1, "\"element_order\": " + value + ", ");
  return write_scene(name, text);
}

TEST(QuadraticScene, ElementOrderKeySelectsTheElementAndIsCheckedStrictly) {
  const FemScene linear = load_fem_scene(beam_scene("default", ""));
  EXPECT_EQ(linear.bodies[0].quadratic_tets.size(), 0);
  EXPECT_EQ(load_fem_scene(beam_scene("one", "1")).bodies[0].mesh.nodes,
            linear.bodies[0].mesh.nodes);
  const FemScene scene = load_fem_scene(beam_scene("two", "2"));
  const FemBody& b = scene.bodies[0];
  ASSERT_EQ(b.quadratic_tets.rows(), linear.bodies[0].mesh.tets.rows());
  EXPECT_GT(b.mesh.nodes.rows(), linear.bodies[0].mesh.nodes.rows());
  // Node indices of the file (tendon, fingertip) are the vertices, unchanged.
  EXPECT_EQ(b.fingertips, linear.bodies[0].fingertips);
  EXPECT_EQ(b.tendons[0].nodes, linear.bodies[0].tendons[0].nodes);
  EXPECT_EQ(b.pins.size(), 4u + 5u);  // the x = 0 face: 4 vertices, 4 edges and a diagonal
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(scene.rest_lengths);
  EXPECT_TRUE(s.converged()) << s.report();
  for (const std::string bad : {"3", "0", "1.5", "\"2\""}) {
    try {
      load_fem_scene(beam_scene("bad", bad));
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("element_order"), std::string::npos) << message;
      EXPECT_NE(message.find("p2_scene_bad.json"), std::string::npos) << message;
    }
  }
}

TEST(QuadraticScene, ResultFilesCarryTheTenNodeTets) {
  const FemScene scene = load_fem_scene(beam_scene("out", "2"));
  EquilibriumSolver solver(scene);
  ASSERT_TRUE(solver.solve(scene.rest_lengths).converged());
  const test::TempDir dir("softdrone_p2_output");
  write_equilibrium_hdf5(dir / "beam.h5", solver, scene.rest_lengths);
  Hdf5File file(dir / "beam.h5", Hdf5File::Mode::read);
  const Eigen::MatrixXi corners = file.read_int_matrix("mesh/tets");
  const Eigen::MatrixXi tets = file.read_int_matrix("mesh/quadratic_tets");
  EXPECT_EQ(corners.cols(), 4);
  ASSERT_EQ(tets.cols(), 10);
  EXPECT_EQ(tets.leftCols(4), corners);
  EXPECT_EQ(file.read_matrix("mesh/nodes").rows(), solver.num_nodes());
  EXPECT_EQ(file.read_matrix("solution/positions").rows(), solver.num_nodes());
  // VTU: VTK_QUADRATIC_TETRA cells (type 24), 10 nodes each, and a positive volume ratio.
  const VtuGrid grid = equilibrium_vtu(solver);
  EXPECT_EQ(grid.cells, tets);
  EXPECT_GT(grid.cell_data.at("volume_ratio").minCoeff(), 0.0);
  write_vtu(dir / "beam.vtu", grid);
  std::ifstream in(dir / "beam.vtu");
  std::stringstream text;
  text << in.rdbuf();
  const std::string vtu = text.str();
  const auto types = vtu.find("Name=\"types\"");
  ASSERT_NE(types, std::string::npos);
  EXPECT_NE(vtu.find(" 24", types), std::string::npos);
  EXPECT_EQ(vtu.find(" 10 ", types), std::string::npos);
}

}  // namespace
}  // namespace softdrone
