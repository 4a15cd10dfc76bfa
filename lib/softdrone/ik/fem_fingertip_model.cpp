#include "softdrone/ik/fem_fingertip_model.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <limits>
#include <stdexcept>

#include "softdrone/fem/equilibrium_output.hpp"
#include "softdrone/io/input_error.hpp"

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
      m_scene_newton(scene.solver),
      m_scene_rest_lengths(scene.rest_lengths),
      m_options(options) {
  if (options.warm_max_newton_iterations < 0 || options.warm_check_newton_iterations < 0)
    throw InputError("FemFingertipOptions: Newton iteration limits must be >= 0");
  if (options.remembered_equilibria < 1)
    throw InputError("FemFingertipOptions: remembered_equilibria must be >= 1");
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

Eigen::Vector3d FemFingertipModel::world_offset(int body, const Eigen::Isometry3d& pose) const {
  return pose.linear() * m_copies.offset[static_cast<std::size_t>(body)];
}

const FemFingertipModel::Equilibrium& FemFingertipModel::current() const {
  if (m_current < 0)
    throw std::logic_error("FemFingertipModel: no current equilibrium (the last solve failed)");
  return m_remembered[static_cast<std::size_t>(m_current)];
}

SolveSummary FemFingertipModel::newton(const Eigen::VectorXd& l, const BaseState& base,
                                       const Eigen::MatrixXd* warm, int max_iterations) {
  NewtonOptions o = m_scene_newton;
  // A capped (trial) solve is to fail fast where there is no nearby equilibrium: no
  // continuation; uncapped solves continue like any other equilibrium solve.
  if (max_iterations > 0) {
    o.max_iterations = std::min(o.max_iterations, max_iterations);
    o.continuation = false;
  }
  if (o.max_iterations != m_solver.options().max_iterations ||
      o.continuation != m_solver.options().continuation)
    m_solver.set_options(o);
  m_solver.set_body_acceleration(base.acceleration);
  m_solver_at = -1;
  const SolveSummary s = m_solver.solve(l, base.pose, warm);
  m_newton_iterations += s.iterations;
  return s;
}

SolveSummary FemFingertipModel::warm_newton(const Eigen::VectorXd& l, const BaseState& base,
                                            const Eigen::MatrixXd& warm) {
  if (!m_trial_mode) return newton(l, base, &warm, 0);
  const int cap = m_options.warm_max_newton_iterations;
  const int check = m_options.warm_check_newton_iterations;
  if (check <= 0 || (cap > 0 && check >= cap)) return newton(l, base, &warm, cap);
  SolveSummary s = newton(l, base, &warm, check);
  // Fail fast where Newton makes no headway; otherwise finish from where it got to.
  if (s.converged() || s.status != SolveStatus::max_iterations ||
      !(s.residual <= m_options.warm_check_residual))
    return s;
  const Eigen::MatrixXd reached = m_solver.positions();
  const int first = s.iterations;
  const int rest = cap > 0 ? cap - check : std::max(1, m_scene_newton.max_iterations - check);
  s = newton(l, base, &reached, rest);
  s.iterations += first;
  return s;
}

void FemFingertipModel::restore_solver(const Equilibrium& e) {
  const int index = static_cast<int>(&e - m_remembered.data());
  if (m_solver_at == index) return;
  m_solver.set_body_acceleration(e.acceleration);
  const SolveSummary s = m_solver.solve(e.lengths, e.pose, &e.positions);
  m_newton_iterations += s.iterations;
  if (!s.converged())
    throw ComputationError("FemFingertipModel: a remembered equilibrium did not re-converge: " +
                           s.report());
  m_solver_at = index;
}

const Eigen::MatrixXd& FemFingertipModel::jacobian_of(Equilibrium& e) {
  if (e.jacobian.size() == 0) {
    restore_solver(e);
    const auto start = std::chrono::steady_clock::now();
    e.jacobian = m_solver.actuator_jacobian();  // (2.16), 4 columns, one factor per body
    m_adjoint_seconds += seconds_since(start);
  }
  return e.jacobian;
}

bool FemFingertipModel::solve(const Eigen::VectorXd& rest_lengths, const BaseState& base) {
  m_error.clear();
  for (std::size_t i = 0; i < m_remembered.size(); ++i) {
    const Equilibrium& e = m_remembered[i];
    if (e.lengths.size() == rest_lengths.size() && e.lengths == rest_lengths &&
        e.pose.matrix() == base.pose.matrix() && e.acceleration == base.acceleration) {
      m_current = static_cast<int>(i);  // asked again: no solve
      return true;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  m_current = -1;
  try {
    // The remembered equilibrium nearest in l (one under the same load first) starts Newton.
    int near = -1;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < m_remembered.size(); ++i) {
      const Equilibrium& e = m_remembered[i];
      const double d = (rest_lengths - e.lengths).lpNorm<Eigen::Infinity>() +
                       (e.acceleration == base.acceleration ? 0.0 : 1.0);
      if (d < best) {
        best = d;
        near = static_cast<int>(i);
      }
    }
    SolveSummary summary;
    if (near < 0) {
      summary = newton(rest_lengths, base, nullptr, 0);  // from rest, the scene's iterations
    } else {
      Equilibrium& e = m_remembered[static_cast<std::size_t>(near)];
      const Eigen::Isometry3d move = base.pose * e.pose.inverse();
      auto moved = [&](const Eigen::MatrixXd& y) -> Eigen::MatrixXd {
        if (base.pose.isApprox(e.pose)) return y;
        return ((move.linear() * y.transpose()).colwise() + move.translation()).transpose();
      };
      bool linearized = false;
      Eigen::MatrixXd warm = e.positions;
      if (m_options.linearized_warm_start) {
        try {
          // Y + dY/dl dl (thesis Sec. 2.2.2, footnote 3), at the nearest equilibrium.
          const Eigen::VectorXd dy = jacobian_of(e) * (rest_lengths - e.lengths);
          warm += Eigen::Map<const Eigen::MatrixXd>(dy.data(), 3, warm.rows()).transpose();
          linearized = warm.allFinite();
          if (!linearized) warm = e.positions;
        } catch (const ComputationError&) {
          warm = e.positions;  // dY/dl undefined there (not a strict minimum): plain warm start
        }
      }
      summary = warm_newton(rest_lengths, base, moved(warm));
      if (summary.status == SolveStatus::inverted_input && linearized) {
        // The linearisation overshot into inverted elements: start from Y_near itself.
        summary = warm_newton(rest_lengths, base, moved(e.positions));
      }
      if (!summary.converged() && !m_trial_mode) {
        summary = newton(rest_lengths, base, nullptr, 0);  // full effort: from rest
      }
    }
    m_solve_seconds += seconds_since(start);
    ++m_solves;
    if (!summary.converged()) {
      ++m_failed_solves;
      m_error = "equilibrium: " + summary.report();
      return false;
    }
  } catch (const std::exception& e) {
    m_solve_seconds += seconds_since(start);
    ++m_solves;
    ++m_failed_solves;
    m_error = e.what();
    return false;
  }
  if (static_cast<int>(m_remembered.size()) >= m_options.remembered_equilibria) {
    m_remembered.erase(m_remembered.begin());  // the oldest
  }
  Equilibrium e;
  e.lengths = rest_lengths;
  e.pose = base.pose;
  e.acceleration = base.acceleration;
  e.positions = m_solver.positions();
  m_remembered.push_back(std::move(e));
  m_current = m_solver_at = static_cast<int>(m_remembered.size()) - 1;
  return true;
}

Eigen::VectorXd FemFingertipModel::taut_lengths() const {
  const Equilibrium& e = current();
  Eigen::VectorXd taut =
      Eigen::VectorXd::Constant(num_rest_lengths(), std::numeric_limits<double>::infinity());
  for (int b = 0; b < m_solver.num_bodies(); ++b) {
    const int offset = m_solver.body_offsets()[static_cast<std::size_t>(b)];
    for (const Tendon& t : m_solver.model(b).body().tendons)
      taut[t.group] = std::min(taut[t.group], slack_length(t, e.positions, offset));
  }
  return taut;
}

Eigen::MatrixXd FemFingertipModel::fingertips() const {
  const Equilibrium& e = current();
  Eigen::MatrixXd tips = Eigen::MatrixXd::Zero(num_fingertips(), 3);
  for (std::size_t i = 0; i < m_tip_nodes.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    for (int n : m_tip_nodes[i]) tips.row(row) += e.positions.row(n);
    tips.row(row) /= static_cast<double>(m_tip_nodes[i].size());
    tips.row(row) += world_offset(m_tip_body[i], e.pose).transpose();
  }
  return tips;
}

Eigen::MatrixXd FemFingertipModel::fingertip_jacobian() {
  current();
  const Eigen::MatrixXd& j = jacobian_of(m_remembered[static_cast<std::size_t>(m_current)]);
  // A copy's nodes are its representative's shifted by a constant: the same rows of dY/dl.
  Eigen::MatrixXd tips = Eigen::MatrixXd::Zero(3 * num_fingertips(), j.cols());
  for (std::size_t i = 0; i < m_tip_nodes.size(); ++i) {
    const auto row = 3 * static_cast<Eigen::Index>(i);
    for (int n : m_tip_nodes[i]) tips.middleRows(row, 3) += j.middleRows(3 * n, 3);
    tips.middleRows(row, 3) /= static_cast<double>(m_tip_nodes[i].size());
  }
  return tips;
}

Eigen::VectorXd FemFingertipModel::adjoint_gradient(const Eigen::MatrixXd& dc_dfingertips) {
  current();
  const Eigen::MatrixXd& j = jacobian_of(m_remembered[static_cast<std::size_t>(m_current)]);
  // A copy's dC/dY adds onto its representative's nodes (same dY/dl).
  Eigen::VectorXd dc_dy = Eigen::VectorXd::Zero(j.rows());
  for (std::size_t i = 0; i < m_tip_nodes.size(); ++i) {
    const double share = 1.0 / static_cast<double>(m_tip_nodes[i].size());
    for (int n : m_tip_nodes[i]) {
      dc_dy.segment<3>(3 * n) +=
          share * dc_dfingertips.row(static_cast<Eigen::Index>(i)).transpose();
    }
  }
  return j.transpose() * dc_dy;  // dC/dl = (dY/dl)^T dC/dY
}

VtuGrid FemFingertipModel::grid() {
  restore_solver(current());
  const Eigen::Isometry3d pose = current().pose;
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
    const Eigen::RowVector3d shift = world_offset(static_cast<int>(b), pose).transpose();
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
