#pragma once
// Result files of an equilibrium (docs/architecture.md "HDF5 layouts"):
//   mesh/nodes (N x 3 rest positions, base frame), mesh/tets (M x 4, zero-based, positively
//   oriented; the corner tets of 10-node tets), mesh/quadratic_tets (M x 10, VTK_QUADRATIC_TETRA
//   order, only when every body has element order 2), mesh/pins, mesh/fingertips, mesh/body_offsets
//   (first node of each body, and N), tendons/<k>/nodes (assembled indices, tip to base),
//   tendons/<k>/group, solution/positions (N x 3), solution/tendon_tension (one per tendon, N),
//   solution/rest_lengths (one per group, m); attributes status, iterations, residual,
//   solve_s on "/". All indices are zero-based into the assembled node list.
#include <filesystem>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/io/vtu_writer.hpp"

namespace softdrone {

// An equilibrium of SOLVER's bodies found by other means (a reduced model): assembled positions
// (num_nodes() by 3, m), tendon tensions (N, solver order) and how it was solved.
struct EquilibriumAnswer {
  Eigen::MatrixXd positions;
  Eigen::VectorXd tendon_tensions;
  SolveSummary summary;
  bool contact_gaps = false;  // also write SOLVER's finger_contact_gap (its own last solve)
};

// Writes the last solve of SOLVER to PATH atomically.
void write_equilibrium_hdf5(const std::filesystem::path& path, const EquilibriumSolver& solver,
                            const Eigen::VectorXd& rest_lengths);
// The same layout for ANSWER on SOLVER's bodies.
void write_equilibrium_hdf5(const std::filesystem::path& path, const EquilibriumSolver& solver,
                            const Eigen::VectorXd& rest_lengths, const EquilibriumAnswer& answer);
// The deformed mesh with point data "displacement" and "rest_position" (m) and cell data
// "volume_ratio" (det F; the smallest over the quadrature points of 10-node tets) for
// ParaView. Cells are VTK_QUADRATIC_TETRA (type 24) when every body has element order 2.
VtuGrid equilibrium_vtu(const EquilibriumSolver& solver);
// The same with SOLVER's bodies at POSITIONS (assembled, num_nodes() by 3).
VtuGrid equilibrium_vtu(const EquilibriumSolver& solver, const Eigen::MatrixXd& positions);

}  // namespace softdrone
