#include "ik/fem_fingertip_model.hpp"

#include <algorithm>
#include <chrono>
#include <exception>

#include "fem/equilibrium_output.hpp"
#include "io/input_error.hpp"

namespace softdrone::ik {
namespace {

TranslatedCopies copies_of(const FemScene& scene, bool find) {
  if (find) return find_translated_copies(scene.bodies);
  TranslatedCopies none;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    none.representative.push_back(static_cast<int>(b));
    none.offset.push_back(Eigen::Vector3d::Zero());
  }
  return none;
}

// SCENE with only the representatives' bodies.
FemScene solved_scene(const FemScene& scene, const TranslatedCopies& copies) {
  FemScene solved = scene;
  solved.bodies.clear();
  for (int r : copies.representatives())
    solved.bodies.push_back(scene.bodies[static_cast<std::size_t>(r)]);
  return solved;
}

// Per scene body: the index of its representative among the solved bodies.
std::vector<int> solved_index(const TranslatedCopies& copies) {
  const std::vector<int> reps = copies.representatives();
  std::vector<int> index;
  for (int r : copies.representative)
    index.push_back(static_cast<int>(std::find(reps.begin(), reps.end(), r) - reps.begin()));
  return index;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

FemFingertipModel::FemFingertipModel(const FemScene& scene, const FemFingertipOptions& options)
    : m_copies(copies_of(scene, options.solve_translated_copies_once)),
      m_solved_index(solved_index(m_copies)),
      m_solver(solved_scene(scene, m_copies)),
      m_scene_rest_lengths(scene.rest_lengths),
      m_options(options) {
  const auto& offsets = m_solver.body_offsets();
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    m_num_nodes += static_cast<int>(scene.bodies[b].mesh.nodes.rows());
    const auto& tips = scene.bodies[b].fingertips;
    if (tips.empty()) {
      throw InputError("scene body " + std::to_string(b) + " has no fingertip node for the IK");
    }
    if (scene.bodies.size() == 1) {
      // One body (a plain mesh scene): each fingertip node is a fingertip of its own.
      for (int t : tips) {
        m_tip_nodes.push_back({t});
        m_tip_body.push_back(0);
      }
      continue;
    }
    const int first = offsets[static_cast<std::size_t>(m_solved_index[b])];
    std::vector<int> assembled;
    for (int t : tips) assembled.push_back(first + t);
    m_tip_nodes.push_back(assembled);
    m_tip_body.push_back(static_cast<int>(b));
  }
}

Eigen::Vector3d FemFingertipModel::world_offset(int body) const {
  return m_previous_pose.linear() * m_copies.offset[static_cast<std::size_t>(body)];
}

bool FemFingertipModel::solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) {
  m_error.clear();
  if (m_has_previous && rest_lengths.size() == m_previous_lengths.size() &&
      rest_lengths == m_previous_lengths && base.pose.matrix() == m_previous_pose.matrix() &&
      base.acceleration == m_previous_acceleration)
    return true;  // the optimizers ask again for points they have just evaluated
  const auto start = std::chrono::steady_clock::now();
  m_solver.set_body_acceleration(base.acceleration);
  Eigen::MatrixXd warm;
  bool have_warm = false;
  if (m_has_previous) {
    try {
      warm = m_previous_positions;
      if (m_options.linearized_warm_start) {
        // Y + dY/dl dl (thesis Sec. 2.2.2, footnote 3), at the previous equilibrium.
        const Eigen::VectorXd dy =
            m_solver.actuator_jacobian() * (rest_lengths - m_previous_lengths);
        warm += Eigen::Map<const Eigen::MatrixXd>(dy.data(), 3, warm.rows()).transpose();
      }
      if (!base.pose.isApprox(m_previous_pose)) {
        const Eigen::Isometry3d move = base.pose * m_previous_pose.inverse();
        warm = ((move.linear() * warm.transpose()).colwise() + move.translation()).transpose();
      }
      have_warm = warm.allFinite();
    } catch (const std::exception&) {
      have_warm = false;  // no Jacobian at the previous point: start from rest instead
    }
  }
  SolveSummary summary;
  try {
    summary = m_solver.solve(rest_lengths, base.pose, have_warm ? &warm : nullptr);
    ++m_solves;
    m_newton_iterations += summary.iterations;
    if (!summary.converged() && have_warm) {
      summary = m_solver.solve(rest_lengths, base.pose, nullptr);
      ++m_solves;
      m_newton_iterations += summary.iterations;
    }
  } catch (const std::exception& e) {
    m_error = e.what();
    m_has_previous = false;
    m_solve_seconds += seconds_since(start);
    return false;
  }
  m_solve_seconds += seconds_since(start);
  if (!summary.converged()) {
    m_error = "equilibrium: " + summary.report();
    m_has_previous = false;
    return false;
  }
  m_has_previous = true;
  m_previous_lengths = rest_lengths;
  m_previous_pose = base.pose;
  m_previous_acceleration = base.acceleration;
  m_previous_positions = m_solver.positions();
  return true;
}

Eigen::MatrixXd FemFingertipModel::fingertips() const {
  const Eigen::MatrixXd y = m_solver.positions();
  Eigen::MatrixXd tips = Eigen::MatrixXd::Zero(num_fingertips(), 3);
  for (std::size_t i = 0; i < m_tip_nodes.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    for (int n : m_tip_nodes[i]) tips.row(row) += y.row(n);
    tips.row(row) /= static_cast<double>(m_tip_nodes[i].size());
    tips.row(row) += world_offset(m_tip_body[i]).transpose();
  }
  return tips;
}

Eigen::VectorXd FemFingertipModel::adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) {
  const auto start = std::chrono::steady_clock::now();
  // A copy's nodes are its representative's shifted by a constant, so dY/dl is the same and
  // its dC/dY adds onto the representative's nodes: one adjoint solve serves both.
  Eigen::VectorXd dc_dy = Eigen::VectorXd::Zero(3 * m_solver.num_nodes());
  for (std::size_t i = 0; i < m_tip_nodes.size(); ++i) {
    const double share = 1.0 / static_cast<double>(m_tip_nodes[i].size());
    for (int n : m_tip_nodes[i]) {
      dc_dy.segment<3>(3 * n) +=
          share * dc_dfingertips.row(static_cast<Eigen::Index>(i)).transpose();
    }
  }
  Eigen::VectorXd g = m_solver.adjoint_gradient(dc_dy);  // dC/dl = (dY/dl)^T dC/dY
  m_adjoint_seconds += seconds_since(start);
  return g;
}

VtuGrid FemFingertipModel::grid() const {
  const VtuGrid solved = equilibrium_vtu(m_solver);
  const std::size_t bodies = m_copies.representative.size();
  if (static_cast<int>(bodies) == m_solver.num_bodies()) return solved;
  // Node and cell blocks of the solved bodies, then one block per scene body.
  std::vector<Eigen::Index> cell_first{0};
  for (int k = 0; k < m_solver.num_bodies(); ++k)
    cell_first.push_back(cell_first.back() + m_solver.model(k).body().mesh.tets.rows());
  Eigen::Index cells = 0;
  for (std::size_t b = 0; b < bodies; ++b) {
    const auto k = static_cast<std::size_t>(m_solved_index[b]);
    cells += cell_first[k + 1] - cell_first[k];
  }
  VtuGrid grid;
  grid.points.resize(m_num_nodes, 3);
  grid.cells.resize(cells, solved.cells.cols());
  for (const auto& [name, data] : solved.point_data)
    grid.point_data[name].resize(m_num_nodes, data.cols());
  for (const auto& [name, data] : solved.cell_data) grid.cell_data[name].resize(cells, data.cols());
  Eigen::Index point = 0, cell = 0;
  for (std::size_t b = 0; b < bodies; ++b) {
    const auto k = static_cast<std::size_t>(m_solved_index[b]);
    const Eigen::Index first = m_solver.body_offsets()[k];
    const Eigen::Index n = m_solver.model(static_cast<int>(k)).num_nodes();
    const Eigen::Index m = cell_first[k + 1] - cell_first[k];
    const Eigen::RowVector3d shift = world_offset(static_cast<int>(b)).transpose();
    const Eigen::RowVector3d rest_shift = m_copies.offset[b].transpose();
    grid.points.middleRows(point, n) = solved.points.middleRows(first, n).rowwise() + shift;
    for (const auto& [name, data] : solved.point_data) {
      Eigen::MatrixXd block = data.middleRows(first, n);
      if (name == "rest_position") block.rowwise() += rest_shift;
      if (name == "displacement") block.rowwise() += shift - rest_shift;
      grid.point_data[name].middleRows(point, n) = block;
    }
    grid.cells.middleRows(cell, m) =
        solved.cells.middleRows(cell_first[k], m).array() + static_cast<int>(point - first);
    for (const auto& [name, data] : solved.cell_data)
      grid.cell_data[name].middleRows(cell, m) = data.middleRows(cell_first[k], m);
    point += n;
    cell += m;
  }
  return grid;
}

}  // namespace softdrone::ik
