#pragma once
// Energy-conserving sampling and weighting (Farhat, Avery, Chapman and Cortial, IJNME 2014):
// the hyper-reduction of an element term of the full model. On training positions y_s and a
// basis Phi, each element e contributes the reduced force Phi_e^T g_e(y_s) (its own gradient
// projected on its nodes' rows of the basis); a few elements with non-negative weights w_e are
// chosen (NNLS, nnls.hpp) so that sum_e w_e Phi_e^T g_e(y_s) matches the full reduced force
// Phi^T g(y_s) over every snapshot within a relative tolerance. The reduced model then
// evaluates only those elements.
#include <Eigen/Core>
#include <vector>

#include "softdrone/fem/element_energy.hpp"

namespace softdrone {

struct ElementSample {
  std::vector<int> elements;    // sampled elements, ascending
  std::vector<double> weights;  // > 0, one per sampled element
  double training_error = 0.0;  // relative error of the weighted reduced forces on the snapshots
  int num_elements = 0;         // of the term
};

// TERM over positions SNAPSHOTS (each 3N, node-major) and BASIS (3N by r); TOLERANCE in (0, 1).
// PER_SNAPSHOT: each snapshot's forces divided by their own norm first, so that the tolerance
// speaks of every snapshot alike (else the snapshots of the largest forces take most of it).
// InputError for empty or mismatched input.
ElementSample ecsw_sample(const ElementEnergy& term, const Eigen::MatrixXd& basis,
                          const std::vector<Eigen::VectorXd>& snapshots, double tolerance,
                          bool per_snapshot = false);

// sum_e w_e Phi_e^T g_e(Y) over SAMPLE (r), and the full Phi^T g(Y) over every element, for
// checks.
Eigen::VectorXd sampled_reduced_force(const ElementEnergy& term, const ElementSample& sample,
                                      const Eigen::MatrixXd& basis, const Eigen::VectorXd& y);
Eigen::VectorXd full_reduced_force(const ElementEnergy& term, const Eigen::MatrixXd& basis,
                                   const Eigen::VectorXd& y);

}  // namespace softdrone
