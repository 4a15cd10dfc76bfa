#include "softdrone/fem/equilibrium_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <optional>
#include <string>
#include <thread>

#include "softdrone/fem/serial_openmp_scope.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// Runs TASK(b) for every body b and rethrows the first body's exception. Bodies are independent
// problems: with several bodies and no enclosing parallel region they run on worker threads of
// their own (as many as OpenMP would use), each running its OpenMP regions serially, so the
// cores go to whole bodies and no thread waits at a nested barrier. Inside an enclosing region
// (a study evaluating designs in parallel) they run one after the other on the caller. The
// arithmetic of a body is the same either way: results do not depend on the thread count.
template <typename Task>
void for_each_body(int bodies, const Task& task) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(bodies));
  auto run = [&](int b) {
    try {
      task(b);
    } catch (...) {
      errors[static_cast<std::size_t>(b)] = std::current_exception();
    }
  };
  const int workers = omp_in_parallel() ? 1 : std::min(bodies, omp_get_max_threads());
  if (workers <= 1) {
    // Nested in any region (a study's designs in parallel, or its num_threads(1) region), the
    // solve's own regions would be nested teams, which libgomp starts afresh every time: run
    // them on this thread instead. At the top level a single body keeps its parallel assembly.
    std::optional<SerialOpenMpScope> serial;
    if (omp_get_level() > 0) serial.emplace();
    for (int b = 0; b < bodies; ++b) run(b);
  } else {
    std::atomic<int> next{0};
    auto work = [&] {
      const SerialOpenMpScope serial;
      for (int b = next++; b < bodies; b = next++) run(b);
    };
    std::vector<std::thread> threads;
    for (int w = 1; w < workers; ++w) threads.emplace_back(work);
    work();
    for (std::thread& t : threads) t.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace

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
    m_paths.push_back(std::make_unique<EquilibriumContinuation>(
        *m_models.back(), *m_solvers.back(), "body " + std::to_string(m_models.size() - 1)));
    m_offsets.push_back(m_offsets.back() + m_models.back()->num_nodes());
  }
  m_body_summaries.resize(m_models.size());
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
  for_each_body(num_bodies(), [&](int b) {
    FemModel& model = *m_models[static_cast<std::size_t>(b)];
    model.set_base(base_pose, m_gravity - m_acceleration);
    Eigen::VectorXd initial;
    if (warm_start) {
      const int n = model.num_nodes();
      initial.resize(3 * n);
      for (int i = 0; i < n; ++i)
        initial.segment<3>(3 * i) =
            warm_start->row(m_offsets[static_cast<std::size_t>(b)] + i).transpose();
    } else {
      initial = model.rest_positions();
    }
    m_body_summaries[static_cast<std::size_t>(b)] =
        m_paths[static_cast<std::size_t>(b)]->solve(loads, initial, deadline);
  });
  SolveSummary total;
  total.status = SolveStatus::converged;
  for (const SolveSummary& s : m_body_summaries) {
    if (!s.converged() && total.converged()) total.status = s.status;
    total.residual = std::max(total.residual, s.residual);
    total.load_scale = std::max(total.load_scale, s.load_scale);
    total.iterations = std::max(total.iterations, s.iterations);
    total.projected_iterations = std::max(total.projected_iterations, s.projected_iterations);
    total.factorizations += s.factorizations;  // the cost: summed over bodies
    total.pcg_iterations += s.pcg_iterations;
    total.continuation_steps += s.continuation_steps;
    total.rejected_steps += s.rejected_steps;
  }
  total.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m_summary = total;
  return total;
}

Eigen::MatrixXd EquilibriumSolver::positions() const {
  Eigen::MatrixXd y(num_nodes(), 3);
  for (int b = 0; b < num_bodies(); ++b) {
    const Eigen::VectorXd& p = m_solvers[static_cast<std::size_t>(b)]->positions();
    for (Eigen::Index i = 0; i < p.size() / 3; ++i)
      y.row(m_offsets[static_cast<std::size_t>(b)] + i) = p.segment<3>(3 * i).transpose();
  }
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
    const Eigen::VectorXd t =
        model(b).tendon_tensions(m_solvers[static_cast<std::size_t>(b)]->positions());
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
  const std::vector<int> tips = fingertips();
  const Eigen::MatrixXd y = positions();
  Eigen::MatrixXd p(static_cast<Eigen::Index>(tips.size()), 3);
  for (std::size_t i = 0; i < tips.size(); ++i)
    p.row(static_cast<Eigen::Index>(i)) = y.row(tips[i]);
  return p;
}

Eigen::MatrixXd EquilibriumSolver::actuator_jacobian() {
  Eigen::MatrixXd j(3 * num_nodes(), m_num_groups);
  for_each_body(num_bodies(), [&](int b) {
    j.middleRows(3 * m_offsets[static_cast<std::size_t>(b)], model(b).num_dofs()) =
        m_solvers[static_cast<std::size_t>(b)]->actuator_jacobian();
  });
  return j;
}

Eigen::MatrixXd EquilibriumSolver::solve_hessian(int body, const Eigen::MatrixXd& rhs) {
  if (body < 0 || body >= num_bodies())
    throw InputError("body " + std::to_string(body) + " out of range");
  if (rhs.rows() != model(body).num_dofs())
    throw InputError("Hessian solve: expected " + std::to_string(model(body).num_dofs()) +
                     " rows, got " + std::to_string(rhs.rows()));
  return m_solvers[static_cast<std::size_t>(body)]->solve_at_solution(rhs);
}

Eigen::VectorXd EquilibriumSolver::adjoint_gradient(const Eigen::VectorXd& dc_dy) {
  if (dc_dy.size() != 3 * num_nodes())
    throw InputError("dC/dY: expected " + std::to_string(3 * num_nodes()) + " entries, got " +
                     std::to_string(dc_dy.size()));
  std::vector<Eigen::VectorXd> per_body(m_models.size());
  for_each_body(num_bodies(), [&](int b) {
    per_body[static_cast<std::size_t>(b)] =
        m_solvers[static_cast<std::size_t>(b)]->adjoint_gradient(
            dc_dy.segment(3 * m_offsets[static_cast<std::size_t>(b)], model(b).num_dofs()));
  });
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m_num_groups);
  for (const Eigen::VectorXd& gb : per_body) g += gb;  // fixed order
  return g;
}

}  // namespace softdrone
