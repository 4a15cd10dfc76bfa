#include "softdrone/fem/equilibrium_output.hpp"

#include <string>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/hdf5_file.hpp"

namespace softdrone {
namespace {

// True when every body has 10-node tets (FemBody::quadratic_tets).
bool all_quadratic(const EquilibriumSolver& solver) {
  for (int b = 0; b < solver.num_bodies(); ++b)
    if (solver.model(b).body().quadratic_tets.size() == 0) return false;
  return solver.num_bodies() > 0;
}

// The bodies' tets in assembled numbering: corner tets (M x 4) or, with QUADRATIC, the 10-node
// tets (M x 10, VTK_QUADRATIC_TETRA order).
Eigen::MatrixXi assembled_tets(const EquilibriumSolver& solver, bool quadratic = false) {
  auto tets_of = [&](int b) -> const Eigen::MatrixXi& {
    const FemBody& body = solver.model(b).body();
    return quadratic ? body.quadratic_tets : body.mesh.tets;
  };
  Eigen::Index count = 0;
  for (int b = 0; b < solver.num_bodies(); ++b) count += tets_of(b).rows();
  Eigen::MatrixXi tets(count, quadratic ? 10 : 4);
  Eigen::Index row = 0;
  for (int b = 0; b < solver.num_bodies(); ++b) {
    const Eigen::MatrixXi& t = tets_of(b);
    tets.middleRows(row, t.rows()) = t.array() + solver.body_offsets()[static_cast<std::size_t>(b)];
    row += t.rows();
  }
  return tets;
}

}  // namespace

void write_equilibrium_hdf5(const std::filesystem::path& path, const EquilibriumSolver& solver,
                            const Eigen::VectorXd& rest_lengths) {
  write_equilibrium_hdf5(path, solver, rest_lengths,
                         {solver.positions(), solver.tendon_tensions(), solver.summary(), true});
}

void write_equilibrium_hdf5(const std::filesystem::path& path, const EquilibriumSolver& solver,
                            const Eigen::VectorXd& rest_lengths, const EquilibriumAnswer& answer) {
  write_atomically(path, [&](const std::filesystem::path& temporary) {
    Hdf5File file(temporary, Hdf5File::Mode::create);
    file.write("mesh/nodes", solver.rest_positions());
    file.write("mesh/tets", assembled_tets(solver));
    if (all_quadratic(solver)) file.write("mesh/quadratic_tets", assembled_tets(solver, true));
    std::vector<int> pins;
    std::vector<int> offsets(solver.body_offsets().begin(), solver.body_offsets().end());
    int k = 0;
    for (int b = 0; b < solver.num_bodies(); ++b) {
      const FemBody& body = solver.model(b).body();
      const int offset = offsets[static_cast<std::size_t>(b)];
      for (int p : body.pins) pins.push_back(offset + p);
      for (const Tendon& t : body.tendons) {
        std::vector<int> nodes;
        for (int v : t.nodes) nodes.push_back(offset + v);
        file.write("tendons/" + std::to_string(k) + "/nodes", nodes);
        file.write("tendons/" + std::to_string(k) + "/group", std::vector<int>{t.group});
        ++k;
      }
    }
    file.write("mesh/pins", pins);
    file.write("mesh/fingertips", solver.fingertips());
    file.write("mesh/body_offsets", offsets);
    file.write("solution/positions", answer.positions);
    const Eigen::VectorXd& tension = answer.tendon_tensions;
    file.write("solution/tendon_tension",
               std::vector<double>(tension.data(), tension.data() + tension.size()));
    file.write("solution/rest_lengths",
               std::vector<double>(rest_lengths.data(), rest_lengths.data() + rest_lengths.size()));
    if (answer.contact_gaps && solver.has_body_contact()) {
      const Eigen::VectorXd gaps = solver.contact_gaps();
      file.write("solution/finger_contact_gap",
                 std::vector<double>(gaps.data(), gaps.data() + gaps.size()));
    }
    const SolveSummary& s = answer.summary;
    file.write_attribute("/", "status", std::string(to_string(s.status)));
    file.write_attribute("/", "iterations", static_cast<long long>(s.iterations));
    file.write_attribute("/", "residual", s.residual);
    file.write_attribute("/", "solve_s", s.solve_seconds);
  });
}

VtuGrid equilibrium_vtu(const EquilibriumSolver& solver) {
  return equilibrium_vtu(solver, solver.positions());
}

VtuGrid equilibrium_vtu(const EquilibriumSolver& solver, const Eigen::MatrixXd& positions) {
  VtuGrid grid;
  const Eigen::MatrixXd rest = solver.rest_positions();
  grid.points = positions;
  grid.cells = assembled_tets(solver, all_quadratic(solver));
  grid.point_data["rest_position"] = rest;
  grid.point_data["displacement"] = grid.points - rest;  // base frame rest vs world: as given
  Eigen::MatrixXd ratio(grid.cells.rows(), 1);
  Eigen::Index row = 0;
  for (int b = 0; b < solver.num_bodies(); ++b) {
    const FemModel& model = solver.model(b);
    const int offset = solver.body_offsets()[static_cast<std::size_t>(b)];
    const Eigen::MatrixXd y = grid.points.middleRows(offset, model.num_nodes()).transpose();
    const Eigen::Map<const Eigen::VectorXd> v(y.data(), y.size());
    for (int t = 0; t < model.elastic_energy().num_elements(); ++t)
      ratio(row++, 0) = model.element_volume_ratio(t, v);
  }
  grid.cell_data["volume_ratio"] = ratio;
  if (solver.has_body_contact()) grid.point_data["finger_contact_gap"] = solver.contact_gaps();
  return grid;
}

}  // namespace softdrone
