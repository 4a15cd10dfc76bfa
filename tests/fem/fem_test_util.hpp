#pragma once
// Shared fixtures for the FEM tests: small structured boxes, beams, seeded perturbations and
// the rigid-motion invariance check of an energy.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "softdrone/fem/derivative_checker.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/fem/sparse_assembler.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"

namespace softdrone::test {

// A box scene clamped ("mount") at x = 0, Dragon Skin 30, optionally with a tendon along the
// bottom edge row at y = 0, z = z_row (node indices of the structured mesh, tip to base).
inline FemScene box_scene(const Eigen::Vector3d& size, const Eigen::Vector3i& cells,
                          bool with_tendon = false, int tendon_row_k = 0) {
  FemScene scene;
  FemBody body;
  body.mesh = structured_box_mesh(size, cells);
  const int nx = cells.x(), ny = cells.y();
  auto index = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  for (int k = 0; k <= cells.z(); ++k)
    for (int j = 0; j <= ny; ++j) body.pins.push_back(index(0, j, k));
  body.fingertips = {index(nx, ny / 2, cells.z() / 2)};
  if (with_tendon) {
    Tendon t;
    for (int i = nx; i >= 0; --i) t.nodes.push_back(index(i, ny / 2, tendon_row_k));
    t.stiffness = 1.0e3;
    t.group = 0;
    body.tendons.push_back(t);
    scene.num_groups = 1;
    scene.rest_lengths = Eigen::VectorXd::Constant(1, size.x());
  }
  scene.pin_stiffness = 1.0e6;
  scene.bodies.push_back(body);
  return scene;
}

// Two cantilevers of 100 x 20 x 20 mm clamped at x = 0, one GAP above the other, each with a
// tendon along its inner face (the lower's top row, the upper's bottom row), both in group 0:
// pulling bends them into each other.
inline FemScene facing_beams(double gap) {
  const Eigen::Vector3d size{0.1, 0.02, 0.02};
  const Eigen::Vector3i cells{10, 2, 2};
  FemScene lower = box_scene(size, cells, true, cells.z());
  FemScene upper = box_scene(size, cells, true, 0);
  upper.bodies[0].mesh.nodes.col(2).array() += size.z() + gap;
  FemScene scene = lower;
  scene.bodies.push_back(upper.bodies[0]);
  scene.gravity.setZero();
  for (FemBody& b : scene.bodies) b.tendons[0].stiffness = 2e3;
  return scene;
}

// X plus uniform noise of AMPLITUDE (seeded).
// MODEL's total energy as the derivative checker's function (the Hessian from the assembled
// lower triangle).
inline ScalarFunction model_energy_function(const FemModel& model) {
  return [&model](const Eigen::VectorXd& x, Eigen::VectorXd* g, Eigen::MatrixXd* h) {
    if (h) {
      Eigen::SparseMatrix<double> lower;
      const double e = model.hessian(x, false, lower, g);
      *h = Eigen::MatrixXd(lower).selfadjointView<Eigen::Lower>();
      return e;
    }
    if (g) return model.gradient(x, *g);
    return model.energy(x);
  };
}

inline Eigen::VectorXd perturbed(const Eigen::VectorXd& x, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Eigen::VectorXd y = x;
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] += u(rng);
  return y;
}

inline Eigen::Matrix3d random_rotation(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

// NODES (rows) mapped by x -> A x + T, as one node-major vector x0 y0 z0 x1 ...
inline Eigen::VectorXd affine(const Eigen::MatrixXd& nodes, const Eigen::Matrix3d& a,
                              const Eigen::Vector3d& t) {
  Eigen::VectorXd y(3 * nodes.rows());
  for (Eigen::Index i = 0; i < nodes.rows(); ++i)
    y.segment<3>(3 * i) = a * nodes.row(i).transpose() + t;
  return y;
}

// Frame indifference: ASSEMBLER's energy at DEFORMED (> 0) is unchanged by three seeded rigid
// motions, and its gradient turns with the rotation.
inline void expect_invariant_to_rigid_motions(const SparseAssembler& assembler,
                                              const Eigen::VectorXd& deformed) {
  Eigen::VectorXd g0, g1;
  const double e0 = assembler.gradient(deformed, g0);
  ASSERT_GT(e0, 0.0);
  ASSERT_TRUE(std::isfinite(e0));
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Eigen::Matrix3d r = test::random_rotation(seed);
    Eigen::VectorXd moved(deformed.size());
    for (Eigen::Index i = 0; i < deformed.size() / 3; ++i)
      moved.segment<3>(3 * i) = r * deformed.segment<3>(3 * i) + Eigen::Vector3d(1.0, -2.0, 0.5);
    const double e1 = assembler.gradient(moved, g1);
    EXPECT_NEAR(e1, e0, 1e-9 * e0);
    double worst = 0.0;
    for (Eigen::Index i = 0; i < deformed.size() / 3; ++i)
      worst = std::max(worst, (g1.segment<3>(3 * i) - r * g0.segment<3>(3 * i)).norm());
    EXPECT_LT(worst, 1e-8 * g0.cwiseAbs().maxCoeff());
  }
}

// The lower triangle of a box Hessian (20 x 2 x 3 cells, 1 % stretched: positive definite).
inline Eigen::SparseMatrix<double> stretched_box_hessian() {
  const FemScene scene = box_scene({0.2, 0.02, 0.025}, {20, 2, 3});
  const FemModel model(scene.bodies[0], scene.material, scene.pin_stiffness, 0);
  Eigen::VectorXd y = model.rest_positions();
  for (int i = 0; i < model.num_nodes(); ++i) y[3 * i] *= 1.01;
  Eigen::SparseMatrix<double> h;
  model.hessian(y, false, h);
  return h;
}

// The symmetric matrix whose lower triangle is LOWER, dense.
inline Eigen::MatrixXd dense_symmetric(const Eigen::SparseMatrix<double>& lower) {
  return Eigen::MatrixXd(lower).selfadjointView<Eigen::Lower>();
}

// NODES (rows) as one node-major vector x0 y0 z0 x1 ...
inline Eigen::VectorXd flat(const Eigen::MatrixXd& nodes) {
  Eigen::VectorXd x(3 * nodes.rows());
  for (Eigen::Index i = 0; i < nodes.rows(); ++i) x.segment<3>(3 * i) = nodes.row(i).transpose();
  return x;
}

// |grad E| / load scale of body BODY at the solver's answer, recomputed independently of the
// solver.
inline double residual_of(const EquilibriumSolver& solver, int body) {
  const FemModel& model = solver.model(body);
  const int offset = solver.body_offsets()[static_cast<std::size_t>(body)];
  const Eigen::VectorXd v = flat(solver.positions().middleRows(offset, model.num_nodes()));
  Eigen::VectorXd g;
  model.gradient(v, g);
  const ForceScales f = model.force_scales(v);
  return g.norm() / std::max({f.external, f.tendon, f.pin});
}

}  // namespace softdrone::test
