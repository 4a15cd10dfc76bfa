#pragma once
// Fixtures of the dynamics tests: the clamped benchmark beam of the FEM tests (0.2 x 0.02 x
// 0.025 m, Dragon Skin 30, clamped at x = 0) in 10-node tets, as a model with its mass matrix.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "fem/fem_test_util.hpp"
#include "softdrone/dynamics/mass_matrix.hpp"
#include "softdrone/fem/fem_newton_problem.hpp"
#include "softdrone/fem/quadratic_body.hpp"

namespace softdrone::test {

struct BeamModel {
  FemScene scene;
  std::unique_ptr<FemModel> model;
  std::unique_ptr<FemNewtonProblem> problem;
  Eigen::SparseMatrix<double> mass;  // lower triangle
};

inline constexpr double kBeamLength = 0.2, kBeamWidth = 0.02, kBeamHeight = 0.025;

// CELLS of the box; QUADRATIC: 10-node tets; GRAVITY as set on the model.
inline BeamModel beam_model(const Eigen::Vector3i& cells, bool quadratic = true,
                            const Eigen::Vector3d& gravity = Eigen::Vector3d::Zero(),
                            bool with_tendon = false) {
  BeamModel b;
  b.scene = box_scene({kBeamLength, kBeamWidth, kBeamHeight}, cells, with_tendon);
  if (quadratic) b.scene.bodies[0] = quadratic_body(b.scene.bodies[0]);
  b.model = std::make_unique<FemModel>(b.scene.bodies[0], b.scene.material, b.scene.pin_stiffness,
                                       b.scene.num_groups);
  b.model->set_base(Eigen::Isometry3d::Identity(), gravity);
  if (with_tendon) b.model->set_rest_lengths(b.scene.rest_lengths);
  b.problem = std::make_unique<FemNewtonProblem>(*b.model);
  b.mass = consistent_mass_matrix(b.scene.bodies[0], b.scene.material.density);
  return b;
}

// Mean frequency (Hz) of the sign changes of X sampled every DT (s), by linear interpolation;
// 0 with fewer than three.
inline double measured_frequency(const std::vector<double>& x, double dt) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < x.size(); ++i)
    if ((x[i - 1] < 0.0) != (x[i] < 0.0))
      crossings.push_back(dt * (static_cast<double>(i - 1) + x[i - 1] / (x[i - 1] - x[i])));
  if (crossings.size() < 3) return 0.0;
  const double half_periods = static_cast<double>(crossings.size() - 1);
  return half_periods / (2.0 * (crossings.back() - crossings.front()));
}

}  // namespace softdrone::test
