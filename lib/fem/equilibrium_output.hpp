#pragma once
// Result files of an equilibrium (DESIGN.md "HDF5 result layout"):
//   mesh/nodes (N x 3 rest positions, base frame), mesh/tets (M x 4, zero-based, positively
//   oriented), mesh/pins, mesh/fingertips, mesh/body_offsets (first node of each body, and N),
//   tendons/<k>/nodes (assembled indices, tip to base), tendons/<k>/group,
//   solution/positions (N x 3), solution/tendon_tension (one per tendon, N),
//   solution/rest_lengths (one per group, m); attributes status, iterations, residual,
//   solve_s on "/". All indices are zero-based into the assembled node list.
#include <filesystem>

#include "fem/equilibrium_solver.hpp"
#include "io/vtu_writer.hpp"

namespace softdrone {

// Writes the last solve of SOLVER to PATH atomically.
void write_equilibrium_hdf5(const std::filesystem::path& path, const EquilibriumSolver& solver,
                            const Eigen::VectorXd& rest_lengths);
// The deformed mesh with point data "displacement" and "rest_position" (m) and cell data
// "volume_ratio" (det F) for ParaView.
VtuGrid equilibrium_vtu(const EquilibriumSolver& solver);

}  // namespace softdrone
