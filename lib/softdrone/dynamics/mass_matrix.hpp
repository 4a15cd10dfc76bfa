#pragma once
// The consistent mass matrix of a body, M_ab = integral over the rest mesh of rho N_a N_b dV
// (times the 3 by 3 identity per node pair), the inertia of the incremental potential
// (incremental_potential.hpp). Linear tets: rho V / 20 (1 + delta_ab); 10-node tets: the
// products of the quadratic shape functions (degree 4) integrated exactly by the degree-5 rule.
// Positive definite for either order (a row-sum lumping of 10-node tets is not: its corner
// masses are negative), on the pattern of the elastic Hessian.
#include <Eigen/SparseCore>

#include "softdrone/fem/fem_model.hpp"

namespace softdrone {

// The lower triangle of M (3N by 3N, node-major like the positions) of BODY's rest mesh with
// DENSITY (kg/m^3, > 0; InputError otherwise).
Eigen::SparseMatrix<double> consistent_mass_matrix(const FemBody& body, double density);

// The node-by-node matrix m_ab (N by N, full symmetric) that M repeats on each coordinate.
Eigen::SparseMatrix<double> scalar_mass_matrix(const FemBody& body, double density);

}  // namespace softdrone
