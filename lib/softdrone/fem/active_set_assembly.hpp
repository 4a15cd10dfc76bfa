#pragma once
// Assembly of an energy term over a changing subset of its elements (self-contact: of some 13k
// candidate node-triangle pairs of a Design 2 finger, a few hundred touch). SparseAssembler
// evaluates and gathers every element of every term at every call, which for contact would
// cost more than the whole elastic mesh; here only the elements the caller found active are
// evaluated and scattered, into a Hessian pattern that already holds every coupling any
// element of the term can make (pattern_with_couplings).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <span>
#include <vector>

#include "softdrone/fem/element_energy.hpp"

namespace softdrone {

// The lower-triangle pattern of BASE (square, 3N) extended by the couplings of NODE_SETS: every
// dof of a set's nodes with every other dof of that set. BASE_TO_UNION[k] is the position of
// BASE's k-th nonzero in the result.
Eigen::SparseMatrix<double> pattern_with_couplings(const Eigen::SparseMatrix<double>& base,
                                                   std::span<const std::span<const int>> node_sets,
                                                   std::vector<int>& base_to_union);
// The node sets of TERM's elements (element_nodes), for pattern_with_couplings.
std::vector<std::span<const int>> element_node_sets(const ElementEnergy& term);

// Adds LOCAL (3n), the gradient of a term on the n NODES, to GRADIENT (3N).
void add_element_gradient(std::span<const int> nodes, const double* local,
                          Eigen::VectorXd& gradient);
// Adds LOCAL (3n by 3n, column-major), the Hessian of a term on the n NODES, to the lower
// triangle of HESSIAN, whose pattern must hold those couplings (ComputationError otherwise).
void add_element_hessian(std::span<const int> nodes, const double* local,
                         Eigen::SparseMatrix<double>& hessian);

// Adds the ELEMENTS of TERM at POSITIONS (3N): returns their energy sum; adds their gradients
// to GRADIENT and their Hessians (PSD-projected with PROJECT_PSD) to the lower triangle of
// HESSIAN when those are non-null (HESSIAN must hold the couplings, e.g. from
// pattern_with_couplings). MAGNITUDE, if non-null, gets the sum of |element energy|. Elements
// are added one after the other in the given order (deterministic).
double add_elements(const ElementEnergy& term, std::span<const int> elements,
                    const Eigen::VectorXd& positions, Eigen::VectorXd* gradient,
                    Eigen::SparseMatrix<double>* hessian, bool project_psd,
                    double* magnitude = nullptr);

}  // namespace softdrone
