#include "softdrone/fem/equilibrium_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "softdrone/fem/parallel_bodies.hpp"
#include "softdrone/fem/translated_twins.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"

namespace softdrone {

EquilibriumSolver::EquilibriumSolver(const FemScene& scene)
    : m_num_groups(scene.num_groups),
      m_gravity(scene.gravity),
      m_acceleration(scene.body_acceleration) {
  if (scene.bodies.empty()) throw InputError("scene has no bodies");
  m_offsets.push_back(0);
  for (const FemBody& body : scene.bodies) {
    m_models.push_back(std::make_unique<FemModel>(body, scene.material, scene.pin_stiffness,
                                                  scene.num_groups, scene.self_contact));
    m_solvers.push_back(std::make_unique<NewtonSolver>(*m_models.back(), scene.solver));
    m_loads.push_back(std::make_unique<ModelLoads>(*m_models.back()));
    m_paths.push_back(std::make_unique<EquilibriumContinuation>(
        *m_loads.back(), m_solvers.back()->loop(), "body " + std::to_string(m_models.size() - 1)));
    m_offsets.push_back(m_offsets.back() + m_models.back()->num_nodes());
  }
  m_body_summaries.resize(m_models.size());
  m_twin_of = translated_twins(scene.bodies);
  m_copy_of.assign(m_models.size(), -1);
  if (scene.finger_contact.enabled && m_models.size() > 1) {
    std::vector<const FemModel*> models;
    for (const auto& model : m_models) models.push_back(model.get());
    m_contact_options = scene.finger_contact;
    m_youngs_modulus = scene.material.youngs_modulus;
    m_contact_test = contact_between(models, m_youngs_modulus, m_contact_options);
    // Bodies that overlap or touch at rest (copies of one mesh side by side in a test scene)
    // cannot be told apart from contact: no contact between them.
    Eigen::VectorXd rest(3 * num_nodes());
    for (int b = 0; b < num_bodies(); ++b)
      rest.segment(3 * m_offsets[static_cast<std::size_t>(b)], model(b).num_dofs()) =
          ModelLoads(*m_models[static_cast<std::size_t>(b)]).base_rest_positions();
    if (m_contact_test->touching(rest)) {
      log_info("finger contact off: the bodies touch or overlap at rest");
      m_contact_test.reset();
    }
  }
}

void EquilibriumSolver::set_options(const NewtonOptions& options) {
  // NewtonLoop::set_options checks them: invalid options throw at the first body, unchanged.
  for (auto& solver : m_solvers) solver->set_options(options);
}

void EquilibriumSolver::set_body_acceleration(const Eigen::Vector3d& acceleration) {
  m_acceleration = acceleration;
}

SolveSummary EquilibriumSolver::solve(const Eigen::VectorXd& rest_lengths,
                                      const Eigen::Isometry3d& base_pose,
                                      const Eigen::MatrixXd* warm_start) {
  const auto start = std::chrono::steady_clock::now();
  if (warm_start && (warm_start->rows() != num_nodes() || warm_start->cols() != 3))
    throw InputError("warm start: expected " + std::to_string(num_nodes()) + " by 3 positions");
  const double limit = options().time_limit_s;
  const auto deadline =
      std::isfinite(limit)
          ? start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(limit))
          : std::chrono::steady_clock::time_point::max();
  const BodyLoads loads{rest_lengths, base_pose, m_gravity - m_acceleration};
  Eigen::VectorXd warm;  // the warm start, assembled and node-major (empty: none)
  if (warm_start) {
    warm.resize(3 * num_nodes());
    for (Eigen::Index i = 0; i < warm_start->rows(); ++i)
      warm.segment<3>(3 * i) = warm_start->row(i).transpose();
  }
  // Groups that touched in the last solve and whose warm start (their coupled equilibrium, in
  // an IK or a sweep) is clear of penetration are solved together at once: solved alone, their
  // bodies would only pass into each other again.
  std::vector<std::vector<int>> kept;
  std::vector<char> in_kept(m_models.size(), 0);
  if (m_contact_test && warm_start && m_in_contact) {
    for (const ContactGroup* g : solved_groups()) {
      if (!g->problem->admissible(gather(g->bodies, warm))) continue;
      kept.push_back(g->bodies);
      for (int k : g->bodies) in_kept[static_cast<std::size_t>(k)] = 1;
    }
  }
  m_in_contact = false;
  m_group_of.assign(m_models.size(), nullptr);
  for (auto& model : m_models) model->set_base(base_pose, m_gravity - m_acceleration);
  const std::vector<char> copy = copies(in_kept, warm);
  std::vector<SolveSummary> kept_summaries(kept.size());
  const int alone = num_bodies();
  for_each_body(alone + static_cast<int>(kept.size()), [&](int unit, int) {
    if (unit >= alone) {
      const auto g = static_cast<std::size_t>(unit - alone);
      kept_summaries[g] = solve_group(kept[g], loads, Eigen::VectorXd(), warm, deadline);
      return;
    }
    const auto b = static_cast<std::size_t>(unit);
    if (in_kept[b] || copy[b]) return;
    const Eigen::VectorXd initial =
        warm_start ? Eigen::VectorXd(warm.segment(3 * m_offsets[b], m_models[b]->num_dofs()))
                   : m_models[b]->rest_positions();
    m_body_summaries[b] = m_paths[b]->solve(loads, initial, deadline);
  });
  // The copies start at their twin's answer moved by their rest offset, where their own Newton
  // check (one gradient) confirms it or goes on from it.
  std::vector<int> copied;
  for (int b = 0; b < num_bodies(); ++b)
    if (copy[static_cast<std::size_t>(b)]) copied.push_back(b);
  m_copy_of.assign(m_models.size(), -1);
  for_each_body(static_cast<int>(copied.size()), [&](int k, int) {
    const auto b = static_cast<std::size_t>(copied[static_cast<std::size_t>(k)]);
    const auto a = static_cast<std::size_t>(m_twin_of[b]);
    const Eigen::VectorXd initial =
        m_solvers[a]->positions() - m_models[a]->rest_positions() + m_models[b]->rest_positions();
    m_body_summaries[b] = m_paths[b]->solve(loads, initial, deadline);
    if (m_body_summaries[b].converged() && m_body_summaries[b].iterations == 0 &&
        m_body_summaries[a].converged())
      m_copy_of[b] = static_cast<int>(a);
  });
  for (std::size_t g = 0; g < kept.size(); ++g)
    for (int b : kept[g]) {
      m_group_of[static_cast<std::size_t>(b)] = &m_groups.at(kept[g]);
      m_body_summaries[static_cast<std::size_t>(b)] = kept_summaries[g];
    }
  if (m_contact_test) {
    // Bodies that touch (and are not a kept group already) are solved again together, each
    // group on a worker of its own, from the results so far.
    std::vector<std::vector<int>> groups = touching_groups();
    std::erase_if(groups, [&](const std::vector<int>& g) {
      return std::find(kept.begin(), kept.end(), g) != kept.end();
    });
    const Eigen::VectorXd so_far = assembled_positions();
    std::vector<SolveSummary> summaries(groups.size());
    for (const std::vector<int>& bodies : groups) m_groups[bodies];  // made before the threads
    // A group of copies of an earlier group's bodies, all moved by one offset, starts at that
    // group's moved answer after it (the facing pairs of a gripper: one coupled solve).
    const std::vector<int> twin = twin_groups(groups);
    std::vector<int> first, second;
    for (std::size_t g = 0; g < groups.size(); ++g)
      (twin[g] < 0 ? first : second).push_back(static_cast<int>(g));
    for_each_body(static_cast<int>(first.size()), [&](int k, int) {
      const auto g = static_cast<std::size_t>(first[static_cast<std::size_t>(k)]);
      summaries[g] = solve_group(groups[g], loads, so_far, warm, deadline);
    });
    for_each_body(static_cast<int>(second.size()), [&](int k, int) {
      const auto g = static_cast<std::size_t>(second[static_cast<std::size_t>(k)]);
      const std::vector<int>& from = groups[static_cast<std::size_t>(twin[g])];
      const ContactGroup& solved = m_groups.at(from);
      Eigen::VectorXd moved = so_far;
      for (std::size_t i = 0; i < from.size(); ++i) {
        const auto b = static_cast<std::size_t>(groups[g][i]);
        const auto a = static_cast<std::size_t>(from[i]);
        moved.segment(3 * m_offsets[b], m_models[b]->num_dofs()) =
            solved.loop->positions().segment(solved.first_dof(from[i]), m_models[a]->num_dofs()) -
            m_models[a]->rest_positions() + m_models[b]->rest_positions();
      }
      summaries[g] = solve_group(groups[g], loads, moved, warm, deadline);
    });
    for (std::size_t g = 0; g < groups.size(); ++g)
      for (int b : groups[g]) {
        m_group_of[static_cast<std::size_t>(b)] = &m_groups.at(groups[g]);
        m_body_summaries[static_cast<std::size_t>(b)] = summaries[g];
      }
    m_in_contact = !groups.empty() || !kept.empty();
  }
  SolveSummary total = combine_body_summaries(m_body_summaries);
  total.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m_summary = total;
  return total;
}

std::vector<int> EquilibriumSolver::twin_groups(const std::vector<std::vector<int>>& groups) const {
  // Body B's rest offset from its twin (base frame).
  const auto offset = [&](int b) {
    return rest_translation(model(b).body(), model(m_twin_of[static_cast<std::size_t>(b)]).body());
  };
  std::vector<int> twin(groups.size(), -1);
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (std::size_t h = 0; h < g && twin[g] < 0; ++h) {
      const std::vector<int>&copy = groups[g], &of = groups[h];
      if (twin[h] >= 0 || copy.size() != of.size()) continue;
      bool same = true;
      for (std::size_t i = 0; i < copy.size() && same; ++i)
        same = m_twin_of[static_cast<std::size_t>(copy[i])] == of[i] &&
               (offset(copy[i]) - offset(copy[0])).norm() <= 1e-12;
      if (same) twin[g] = static_cast<int>(h);
    }
  return twin;
}

std::vector<char> EquilibriumSolver::copies(const std::vector<char>& in_kept,
                                            const Eigen::VectorXd& warm) const {
  std::vector<char> copy(m_models.size(), 0);
  for (std::size_t b = 0; b < m_models.size(); ++b) {
    const int a = m_twin_of[b];
    if (a < 0 || in_kept[b] || in_kept[static_cast<std::size_t>(a)]) continue;
    if (warm.size() > 0) {
      const auto span = [&](std::size_t k) -> Eigen::VectorXd {
        return warm.segment(3 * m_offsets[k], m_models[k]->num_dofs()) -
               m_models[k]->rest_positions();
      };
      if ((span(b) - span(static_cast<std::size_t>(a))).cwiseAbs().maxCoeff() > 1e-9) continue;
    }
    copy[b] = 1;
  }
  return copy;
}

std::vector<std::vector<int>> EquilibriumSolver::touching_groups() const {
  // Connected components of the touching pairs (union-find over the bodies).
  std::vector<int> root(m_models.size());
  for (std::size_t b = 0; b < root.size(); ++b) root[b] = static_cast<int>(b);
  auto find = [&](int b) {
    while (root[static_cast<std::size_t>(b)] != b) b = root[static_cast<std::size_t>(b)];
    return b;
  };
  for (const auto& [a, b] : m_contact_test->touching_bodies(assembled_positions()))
    root[static_cast<std::size_t>(std::max(find(a), find(b)))] = std::min(find(a), find(b));
  std::map<int, std::vector<int>> components;
  for (int b = 0; b < num_bodies(); ++b) components[find(b)].push_back(b);
  std::vector<std::vector<int>> groups;
  for (auto& [r, bodies] : components)
    if (bodies.size() > 1) groups.push_back(std::move(bodies));
  return groups;
}

Eigen::VectorXd EquilibriumSolver::gather(const std::vector<int>& bodies,
                                          const Eigen::VectorXd& y) const {
  Eigen::Index size = 0;
  for (int b : bodies) size += model(b).num_dofs();
  Eigen::VectorXd out(size);
  Eigen::Index at = 0;
  for (int b : bodies) {
    out.segment(at, model(b).num_dofs()) =
        y.segment(3 * m_offsets[static_cast<std::size_t>(b)], model(b).num_dofs());
    at += model(b).num_dofs();
  }
  return out;
}

SolveSummary EquilibriumSolver::solve_group(const std::vector<int>& bodies, const BodyLoads& loads,
                                            const Eigen::VectorXd& start,
                                            const Eigen::VectorXd& warm,
                                            std::chrono::steady_clock::time_point deadline) {
  ContactGroup& group = m_groups.at(bodies);
  std::string name = "bodies";
  for (int b : bodies) name += " " + std::to_string(b);
  if (!group.problem) {
    std::vector<FemModel*> models;
    for (int b : bodies) models.push_back(m_models[static_cast<std::size_t>(b)].get());
    group.bodies = bodies;
    group.problem = std::make_unique<CoupledBodiesProblem>(std::move(models), m_youngs_modulus,
                                                           m_contact_options);
    group.loop = std::make_unique<NewtonLoop>(*group.problem, options());
    group.path = std::make_unique<EquilibriumContinuation>(*group.problem, *group.loop,
                                                           name + " in contact");
  }
  group.loop->set_options(options());
  log_info(name + " touch: solving them together with the contact between them");
  // From the results so far if they only touch; from the warm start if that is clear of
  // penetration; otherwise the start is inadmissible and the path starts from a solved state.
  Eigen::VectorXd initial = start.size() > 0 ? gather(bodies, start) : Eigen::VectorXd();
  if (warm.size() > 0 && (initial.size() == 0 || !group.problem->admissible(initial))) {
    Eigen::VectorXd w = gather(bodies, warm);
    if (initial.size() == 0 || group.problem->admissible(w)) initial = std::move(w);
  }
  SolveSummary s = group.path->solve(loads, initial, deadline);
  // The candidates were gathered near each start: gathered again at the answer, a new pair
  // means the answer may have missed a contact; solve once more from it. A solve that did not
  // converge may have been stopped by such a missed pair (the fingers slid along each other
  // into parts the candidates did not cover, and the line search met only inadmissible
  // states): with new pairs it goes on from where it stopped, too.
  for (int round = 0; round < 4; ++round) {
    const bool ended = s.status == SolveStatus::time_limit || s.status == SolveStatus::cancelled ||
                       s.status == SolveStatus::inverted_input;
    if (s.converged() ? round >= 2 : ended) break;
    const int version = group.problem->pattern_version();
    group.problem->prepare(group.loop->positions());
    if (group.problem->pattern_version() == version) break;
    const SolveSummary again = group.path->solve(loads, group.loop->positions(), deadline);
    s.status = again.status;
    s.residual = again.residual;
    s.iterations += again.iterations;
    s.factorizations += again.factorizations;
    s.pcg_iterations += again.pcg_iterations;
    s.continuation_steps += again.continuation_steps;
    s.rejected_steps += again.rejected_steps;
  }
  return s;
}

EquilibriumSolver::ContactGroup* EquilibriumSolver::group_of(int b) const {
  return m_group_of.empty() ? nullptr : m_group_of[static_cast<std::size_t>(b)];
}

std::vector<const EquilibriumSolver::ContactGroup*> EquilibriumSolver::solved_groups() const {
  std::vector<const ContactGroup*> groups;
  for (int b = 0; b < num_bodies(); ++b)
    if (const ContactGroup* g = group_of(b); g && g->bodies.front() == b) groups.push_back(g);
  return groups;
}

Eigen::Index EquilibriumSolver::ContactGroup::first_dof(int body) const {
  const auto at = std::find(bodies.begin(), bodies.end(), body) - bodies.begin();
  return problem->dof_offsets()[static_cast<std::size_t>(at)];
}

BodyContactState EquilibriumSolver::contact_state() const {
  BodyContactState total;
  if (m_contact_test) total.min_distance = total.margin = m_contact_test->margin();
  for (const ContactGroup* g : solved_groups()) {
    const BodyContactState s = g->problem->contact().state(g->loop->positions());
    total.active_pairs += s.active_pairs;
    total.energy += s.energy;
    total.penetrating_nodes += s.penetrating_nodes;
    total.min_distance = std::min(total.min_distance, s.min_distance);
  }
  return total;
}

Eigen::VectorXd EquilibriumSolver::contact_gaps() const {
  if (!m_contact_test) return {};
  Eigen::VectorXd gaps = Eigen::VectorXd::Constant(num_nodes(), m_contact_test->margin());
  for (const ContactGroup* g : solved_groups()) {
    const Eigen::VectorXd local = g->problem->contact().contact_gaps(g->loop->positions());
    for (int k : g->bodies)
      gaps.segment(m_offsets[static_cast<std::size_t>(k)], model(k).num_nodes()) =
          local.segment(g->first_dof(k) / 3, model(k).num_nodes());
  }
  return gaps;
}

Eigen::VectorXd EquilibriumSolver::body_positions(int b) const {
  if (const ContactGroup* g = group_of(b))
    return g->loop->positions().segment(g->first_dof(b), model(b).num_dofs());
  return m_solvers[static_cast<std::size_t>(b)]->positions();
}

Eigen::VectorXd EquilibriumSolver::assembled_positions() const {
  Eigen::VectorXd y(3 * num_nodes());
  for (int b = 0; b < num_bodies(); ++b)
    y.segment(3 * m_offsets[static_cast<std::size_t>(b)], model(b).num_dofs()) = body_positions(b);
  return y;
}

Eigen::MatrixXd EquilibriumSolver::mixed_derivative(const std::vector<int>& bodies) const {
  Eigen::Index rows = 0;
  for (int b : bodies) rows += model(b).num_dofs();
  Eigen::MatrixXd d(rows, m_num_groups);
  Eigen::Index at = 0;
  for (int b : bodies) {
    d.middleRows(at, model(b).num_dofs()) =
        model(b).rest_length_mixed_derivative(body_positions(b));
    at += model(b).num_dofs();
  }
  return d;
}

Eigen::MatrixXd EquilibriumSolver::positions() const {
  const Eigen::VectorXd p = assembled_positions();
  Eigen::MatrixXd y(num_nodes(), 3);
  for (Eigen::Index i = 0; i < y.rows(); ++i) y.row(i) = p.segment<3>(3 * i).transpose();
  return y;
}

Eigen::MatrixXd EquilibriumSolver::rest_positions() const {
  Eigen::MatrixXd y(num_nodes(), 3);
  for (int b = 0; b < num_bodies(); ++b)
    y.middleRows(m_offsets[static_cast<std::size_t>(b)], model(b).num_nodes()) =
        model(b).body().mesh.nodes;
  return y;
}

Eigen::VectorXd EquilibriumSolver::tendon_tensions() const {
  std::vector<double> all;
  for (int b = 0; b < num_bodies(); ++b) {
    const Eigen::VectorXd t = model(b).tendon_tensions(body_positions(b));
    all.insert(all.end(), t.data(), t.data() + t.size());
  }
  return Eigen::Map<const Eigen::VectorXd>(all.data(), static_cast<Eigen::Index>(all.size()));
}

std::vector<int> EquilibriumSolver::fingertips() const {
  std::vector<int> tips;
  for (int b = 0; b < num_bodies(); ++b)
    for (int f : model(b).body().fingertips)
      tips.push_back(m_offsets[static_cast<std::size_t>(b)] + f);
  return tips;
}

Eigen::MatrixXd EquilibriumSolver::fingertip_positions() const {
  return fingertip_positions(positions());
}

Eigen::MatrixXd EquilibriumSolver::fingertip_positions(const Eigen::MatrixXd& positions) const {
  const std::vector<int> tips = fingertips();
  Eigen::MatrixXd p(static_cast<Eigen::Index>(tips.size()), 3);
  for (std::size_t i = 0; i < tips.size(); ++i)
    p.row(static_cast<Eigen::Index>(i)) = positions.row(tips[i]);
  return p;
}

Eigen::MatrixXd EquilibriumSolver::actuator_jacobian() {
  Eigen::MatrixXd j(3 * num_nodes(), m_num_groups);
  // A body alone, or a group of touching bodies for its first body (the coupled Hessian).
  for_each_body(num_bodies(), [&](int b, int) {
    const ContactGroup* g = group_of(b);
    if (!g) {
      if (m_copy_of[static_cast<std::size_t>(b)] >= 0) return;  // its twin's, below
      j.middleRows(3 * m_offsets[static_cast<std::size_t>(b)], model(b).num_dofs()) =
          m_solvers[static_cast<std::size_t>(b)]->actuator_jacobian();
      return;
    }
    if (g->bodies.front() != b) return;
    const Eigen::MatrixXd jg = -g->loop->solve_at_solution(mixed_derivative(g->bodies));  // (6.20)
    for (int k : g->bodies)
      j.middleRows(3 * m_offsets[static_cast<std::size_t>(k)], model(k).num_dofs()) =
          jg.middleRows(g->first_dof(k), model(k).num_dofs());
  });
  for (int b = 0; b < num_bodies(); ++b)
    if (const int a = m_copy_of[static_cast<std::size_t>(b)]; a >= 0 && !group_of(b))
      j.middleRows(3 * m_offsets[static_cast<std::size_t>(b)], model(b).num_dofs()) =
          j.middleRows(3 * m_offsets[static_cast<std::size_t>(a)], model(a).num_dofs());
  return j;
}

Eigen::MatrixXd EquilibriumSolver::solve_hessian(int body, const Eigen::MatrixXd& rhs) {
  if (body < 0 || body >= num_bodies())
    throw InputError("body " + std::to_string(body) + " out of range");
  if (rhs.rows() != model(body).num_dofs())
    throw InputError("Hessian solve: expected " + std::to_string(model(body).num_dofs()) +
                     " rows, got " + std::to_string(rhs.rows()));
  if (const ContactGroup* g = group_of(body)) {
    const Eigen::Index first = g->first_dof(body);
    Eigen::MatrixXd padded = Eigen::MatrixXd::Zero(g->problem->num_dofs(), rhs.cols());
    padded.middleRows(first, rhs.rows()) = rhs;
    return g->loop->solve_at_solution(padded).middleRows(first, rhs.rows());
  }
  const int twin = m_copy_of[static_cast<std::size_t>(body)];
  return m_solvers[static_cast<std::size_t>(twin >= 0 ? twin : body)]->solve_at_solution(rhs);
}

Eigen::VectorXd EquilibriumSolver::adjoint_gradient(const Eigen::VectorXd& dc_dy) {
  if (dc_dy.size() != 3 * num_nodes())
    throw InputError("dC/dY: expected " + std::to_string(3 * num_nodes()) + " entries, got " +
                     std::to_string(dc_dy.size()));
  std::vector<Eigen::VectorXd> per_body(m_models.size(), Eigen::VectorXd::Zero(m_num_groups));
  for_each_body(num_bodies(), [&](int b, int) {
    const ContactGroup* g = group_of(b);
    if (!g) {
      if (m_copy_of[static_cast<std::size_t>(b)] >= 0) return;  // with its twin's solver
      NewtonSolver& solver = *m_solvers[static_cast<std::size_t>(b)];
      for (int c = 0; c < num_bodies(); ++c)
        if (c == b || (m_copy_of[static_cast<std::size_t>(c)] == b && !group_of(c)))
          per_body[static_cast<std::size_t>(c)] = solver.adjoint_gradient(
              dc_dy.segment(3 * m_offsets[static_cast<std::size_t>(c)], model(c).num_dofs()));
    } else if (g->bodies.front() == b) {
      const Eigen::VectorXd adjoint = g->loop->solve_at_solution(gather(g->bodies, dc_dy));
      per_body[static_cast<std::size_t>(b)] = -mixed_derivative(g->bodies).transpose() * adjoint;
    }
  });
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m_num_groups);
  for (const Eigen::VectorXd& gb : per_body) g += gb;  // fixed order
  return g;
}

}  // namespace softdrone
