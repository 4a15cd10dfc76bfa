// Property tests of the FEM energy (Drake habit): zero energy and force at rest without loads,
// invariance to rigid motions, the homogeneous-stretch patch test against its closed form, and
// bitwise-identical assembly with 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>

#include "fem_test_util.hpp"
#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/neo_hookean_energy.hpp"
#include "softdrone/fem/sparse_assembler.hpp"

namespace softdrone {
namespace {

TEST(EnergyProperties, ZeroEnergyAndForceAtRestWithoutLoads) {
  const TetMesh mesh = structured_box_mesh({0.05, 0.02, 0.01}, {5, 2, 2});
  const NeoHookeanEnergy energy(mesh, Material{});
  const SparseAssembler assembler(static_cast<int>(mesh.nodes.rows()), {&energy});
  // At rest, and at the rest shape moved rigidly.
  for (unsigned seed : {0u, 7u}) {
    const Eigen::Matrix3d r = seed ? test::random_rotation(seed) : Eigen::Matrix3d::Identity();
    const Eigen::VectorXd y = test::affine(mesh.nodes, r, Eigen::Vector3d(seed * 0.1, 0.5, -0.2));
    Eigen::VectorXd g;
    const double e = assembler.gradient(y, g);
    // Round-off scale: mu V for the energy, mu * (cross-section) for forces.
    EXPECT_LT(std::abs(e), 1e-12 * 4e5 * mesh_volume(mesh));
    EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-10 * 4e5 * 1e-4);
  }
  // The full model without gravity, tendons slack and pins at their points: same.
  FemScene scene = test::box_scene({0.05, 0.02, 0.01}, {5, 2, 2}, true);
  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  model.set_base(Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, 0.06));
  Eigen::VectorXd g;
  EXPECT_NEAR(model.gradient(model.rest_positions(), g), 0.0, 1e-12);
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-8);
}

// The Hessian's maps are built at its first use only (gradients never need them), and the
// Hessian assembled after gradients equals one from an assembler whose pattern came first.
TEST(EnergyProperties, HessianMapsAreBuiltAtTheFirstHessianOnly) {
  const TetMesh mesh = structured_box_mesh({0.05, 0.02, 0.01}, {5, 2, 2});
  const NeoHookeanEnergy energy(mesh, Material{});
  const int n = static_cast<int>(mesh.nodes.rows());
  const SparseAssembler lazy(n, {&energy}), eager(n, {&energy});
  const Eigen::VectorXd y = test::perturbed(test::flat(mesh.nodes), 4e-4, 5);
  EXPECT_GT(eager.pattern().nonZeros(), 0);
  EXPECT_TRUE(eager.hessian_maps_built());
  Eigen::VectorXd g;
  lazy.gradient(y, g);
  lazy.energy(y);
  EXPECT_FALSE(lazy.hessian_maps_built());
  Eigen::SparseMatrix<double> a, b;
  lazy.hessian(y, false, a);
  EXPECT_TRUE(lazy.hessian_maps_built());
  eager.hessian(y, false, b);
  ASSERT_EQ(a.nonZeros(), b.nonZeros());
  EXPECT_EQ((a - b).norm(), 0.0);
  EXPECT_GT(a.norm(), 0.0);
}

TEST(EnergyProperties, InvariantToRigidMotions) {
  const TetMesh mesh = structured_box_mesh({0.05, 0.02, 0.01}, {5, 2, 2});
  const NeoHookeanEnergy energy(mesh, Material{});
  const SparseAssembler assembler(static_cast<int>(mesh.nodes.rows()), {&energy});
  const Eigen::VectorXd deformed = test::perturbed(test::flat(mesh.nodes), 4e-4, 3);
  test::expect_invariant_to_rigid_motions(assembler, deformed);
}

TEST(EnergyProperties, HomogeneousStretchPatchTestMatchesClosedForm) {
  const Eigen::Vector3d size(0.04, 0.02, 0.03);
  const TetMesh mesh = structured_box_mesh(size, {4, 2, 3});
  const Material material;
  const NeoHookeanEnergy energy(mesh, material);
  const SparseAssembler assembler(static_cast<int>(mesh.nodes.rows()), {&energy});
  Eigen::Matrix3d f;
  f << 1.10, 0.04, 0.00, 0.02, 0.95, 0.03, -0.01, 0.00, 1.05;
  const Eigen::VectorXd y = test::affine(mesh.nodes, f, {0.01, 0.02, 0.03});
  Eigen::VectorXd g;
  const double e = assembler.gradient(y, g);
  const double volume = size.prod();
  // Closed form: E = V psi(F) (6.5); psi by hand, not through the library.
  const double mu = 4e5, lambda = 4e5, j = f.determinant();
  const double psi = 0.5 * mu * ((f.transpose() * f).trace() - 3) - mu * std::log(j) +
                     0.5 * lambda * std::log(j) * std::log(j);
  EXPECT_NEAR(e, volume * psi, 1e-10 * volume * psi);
  // Constant stress: no force on interior nodes, and on the face x = L the nodal forces sum to
  // the traction P N A with N = e_x, A = width * height (P from (6.6), by hand).
  const Eigen::Matrix3d fit = f.inverse().transpose();
  const Eigen::Matrix3d p = mu * (f - fit) + lambda * std::log(j) * fit;
  Eigen::Vector3d face_force = Eigen::Vector3d::Zero();
  double interior = 0.0;
  for (Eigen::Index i = 0; i < mesh.nodes.rows(); ++i) {
    const Eigen::Vector3d x = mesh.nodes.row(i).transpose();
    const bool on_boundary = (x.array() < 1e-12).any() || ((size - x).array() < 1e-12).any();
    if (!on_boundary) interior = std::max(interior, g.segment<3>(3 * i).norm());
    if (std::abs(x.x() - size.x()) < 1e-12) face_force += g.segment<3>(3 * i);
  }
  const Eigen::Vector3d traction = p.col(0) * size.y() * size.z();
  EXPECT_LT(interior, 1e-9 * traction.norm());
  EXPECT_LT((face_force - traction).norm(), 1e-9 * traction.norm());
}

TEST(Assembly, BitwiseIdenticalWithOneAndTwoThreads) {
  FemScene scene = test::box_scene({0.1, 0.02, 0.02}, {10, 2, 2}, true);
  FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 1);
  model.set_rest_lengths(Eigen::VectorXd::Constant(1, 0.098));
  const Eigen::VectorXd y = test::perturbed(model.rest_positions(), 1e-3, 9);
  auto run = [&](int threads, Eigen::VectorXd& g, Eigen::SparseMatrix<double>& h) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    const double e = model.hessian(y, false, h, &g);
    omp_set_num_threads(saved);
    return e;
  };
  Eigen::VectorXd g1, g2;
  Eigen::SparseMatrix<double> h1, h2;
  const double e1 = run(1, g1, h1), e2 = run(2, g2, h2);
  EXPECT_EQ(std::memcmp(&e1, &e2, sizeof(double)), 0);
  ASSERT_EQ(g1.size(), g2.size());
  EXPECT_EQ(std::memcmp(g1.data(), g2.data(), sizeof(double) * static_cast<std::size_t>(g1.size())),
            0);
  ASSERT_EQ(h1.nonZeros(), h2.nonZeros());
  EXPECT_EQ(std::memcmp(h1.valuePtr(), h2.valuePtr(),
                        sizeof(double) * static_cast<std::size_t>(h1.nonZeros())),
            0);
  // The pattern is the lower triangle, fixed: it does not change with the values.
  Eigen::SparseMatrix<double> h3;
  model.hessian(model.rest_positions(), true, h3);
  EXPECT_EQ(h3.nonZeros(), h1.nonZeros());
  for (Eigen::Index c = 0; c < h1.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(h1, c); it; ++it)
      ASSERT_GE(it.row(), it.col());
}

}  // namespace
}  // namespace softdrone
