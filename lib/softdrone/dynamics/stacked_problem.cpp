#include "softdrone/dynamics/stacked_problem.hpp"

#include <algorithm>
#include <cmath>

#include "softdrone/fem/parallel_bodies.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// The block-diagonal lower matrix of BLOCKS placed at OFFSETS.
Eigen::SparseMatrix<double> block_diagonal(
    const std::vector<const Eigen::SparseMatrix<double>*>& blocks,
    const std::vector<int>& offsets) {
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t k = 0; k < blocks.size(); ++k)
    for (Eigen::Index c = 0; c < blocks[k]->outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(*blocks[k], c); it; ++it)
        entries.emplace_back(offsets[k] + it.row(), offsets[k] + it.col(), it.value());
  Eigen::SparseMatrix<double> m(offsets.back(), offsets.back());
  m.setFromTriplets(entries.begin(), entries.end());
  m.makeCompressed();
  return m;
}

}  // namespace

StackedProblem::StackedProblem(std::vector<const NewtonProblem*> parts)
    : m_parts(std::move(parts)) {
  if (m_parts.empty()) throw InputError("stacked problem: no parts");
  m_offsets.push_back(0);
  for (const NewtonProblem* p : m_parts) m_offsets.push_back(m_offsets.back() + p->num_dofs());
}

// The parts are independent objects: each is evaluated on a worker of its own (for_each_body,
// as many as OpenMP would use; one inside a study's parallel region), the results combined in
// part order, so they do not depend on the thread count.
double StackedProblem::energy(const Eigen::VectorXd& y) const {
  std::vector<double> e(m_parts.size());
  for_each_body(num_parts(), [&](int k, int) {
    e[static_cast<std::size_t>(k)] =
        m_parts[static_cast<std::size_t>(k)]->energy(part(y, static_cast<std::size_t>(k)));
  });
  double total = 0.0;
  for (const double ek : e) total += ek;
  return total;
}

double StackedProblem::gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const {
  g.resize(num_dofs());
  std::vector<double> e(m_parts.size());
  for_each_body(num_parts(), [&](int k, int) {
    const auto b = static_cast<std::size_t>(k);
    Eigen::VectorXd gk;
    e[b] = m_parts[b]->gradient(part(y, b), gk);
    g.segment(m_offsets[b], gk.size()) = gk;
  });
  double total = 0.0;
  for (const double ek : e) total += ek;
  return total;
}

double StackedProblem::last_energy_magnitude() const {
  double m = 0.0;
  for (const NewtonProblem* p : m_parts) m += p->last_energy_magnitude();
  return m;
}

double StackedProblem::energy_noise() const {
  double n = 0.0;
  for (const NewtonProblem* p : m_parts) n += p->energy_noise();
  return n;
}

bool StackedProblem::admissible(const Eigen::VectorXd& y) const {
  for (std::size_t k = 0; k < m_parts.size(); ++k)
    if (!m_parts[k]->admissible(part(y, k))) return false;
  return true;
}

const Eigen::SparseMatrix<double>& StackedProblem::hessian_pattern(bool low_rank) const {
  Pattern& p = m_patterns[low_rank ? 1 : 0];
  if (p.version == pattern_version()) return p.matrix;
  std::vector<const Eigen::SparseMatrix<double>*> blocks;
  for (const NewtonProblem* part : m_parts) blocks.push_back(&part->hessian_pattern(low_rank));
  p.matrix = block_diagonal(blocks, m_offsets);
  p.version = pattern_version();
  return p.matrix;
}

void StackedProblem::hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
                             LowRankHessian& h) const {
  std::vector<LowRankHessian> parts(m_parts.size());
  std::vector<const Eigen::SparseMatrix<double>*> blocks;
  Eigen::Index columns = 0;
  for_each_body(num_parts(), [&](int k, int) {
    const auto b = static_cast<std::size_t>(k);
    m_parts[b]->hessian(part(y, b), project_psd, low_rank, parts[b]);
  });
  for (std::size_t k = 0; k < m_parts.size(); ++k) {
    blocks.push_back(&parts[k].k);
    columns += parts[k].u.cols();
  }
  h.k = block_diagonal(blocks, m_offsets);
  if (h.k.nonZeros() != hessian_pattern(low_rank).nonZeros())
    throw ComputationError("stacked problem: a part's Hessian is off its pattern");
  h.u = Eigen::MatrixXd::Zero(num_dofs(), columns);
  h.d.resize(columns);
  Eigen::Index c = 0;
  for (std::size_t k = 0; k < m_parts.size(); ++k) {
    const Eigen::Index n = parts[k].u.cols();
    h.u.block(m_offsets[k], c, parts[k].u.rows(), n) = parts[k].u;
    h.d.segment(c, n) = parts[k].d;
    c += n;
  }
}

bool StackedProblem::has_low_rank_terms() const {
  return std::any_of(m_parts.begin(), m_parts.end(),
                     [](const NewtonProblem* p) { return p->has_low_rank_terms(); });
}

double StackedProblem::load_scale(const Eigen::VectorXd& y) const {
  double s = 0.0;
  for (std::size_t k = 0; k < m_parts.size(); ++k)
    s = std::max(s, m_parts[k]->load_scale(part(y, k)));
  return s;
}

double StackedProblem::reference_force() const {
  double f = 0.0;
  for (const NewtonProblem* p : m_parts) f = std::max(f, p->reference_force());
  return f;
}

void StackedProblem::prepare(const Eigen::VectorXd& initial) const {
  for (std::size_t k = 0; k < m_parts.size(); ++k) m_parts[k]->prepare(part(initial, k));
}

int StackedProblem::pattern_version() const {
  int v = 0;
  for (const NewtonProblem* p : m_parts) v += p->pattern_version();  // each only grows
  return v;
}

double StackedProblem::max_step_fraction(const Eigen::VectorXd& y,
                                         const Eigen::VectorXd& step) const {
  double t = 1.0;
  for (std::size_t k = 0; k < m_parts.size(); ++k)
    t = std::min(t, m_parts[k]->max_step_fraction(part(y, k), part(step, k)));
  return t;
}

}  // namespace softdrone
