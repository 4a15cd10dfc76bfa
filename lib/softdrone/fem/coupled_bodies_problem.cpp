#include "softdrone/fem/coupled_bodies_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "softdrone/fem/active_set_assembly.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {

std::unique_ptr<BodyContactEnergy> contact_between(const std::vector<const FemModel*>& models,
                                                   double youngs_modulus,
                                                   const ContactOptions& options) {
  std::vector<TetMesh> meshes;
  std::vector<int> offsets{0};
  for (const FemModel* model : models) {
    meshes.push_back(model->body().mesh);
    offsets.push_back(offsets.back() + model->num_nodes());
  }
  return std::make_unique<BodyContactEnergy>(std::move(meshes), std::move(offsets), youngs_modulus,
                                             options);
}

CoupledBodiesProblem::CoupledBodiesProblem(std::vector<FemModel*> models, double youngs_modulus,
                                           const ContactOptions& contact)
    : m_models(std::move(models)) {
  if (m_models.empty()) throw InputError("coupled bodies: no bodies");
  m_dof_offsets.push_back(0);
  for (FemModel* model : m_models) {
    m_problems.push_back(std::make_unique<FemNewtonProblem>(*model));
    m_dof_offsets.push_back(m_dof_offsets.back() + model->num_dofs());
  }
  m_contact = contact_between({m_models.begin(), m_models.end()}, youngs_modulus, contact);
  m_body_h.resize(m_models.size());
  build_pattern(false, m_full);
  build_pattern(true, m_low_rank);
}

void CoupledBodiesProblem::build_pattern(bool low_rank, Assembled& out) const {
  // Block diagonal: column c of body b is column offset_b + c with its rows shifted, in order.
  const int n = num_dofs();
  std::vector<int> outer{0}, inner;
  for (std::size_t b = 0; b < m_models.size(); ++b) {
    const Eigen::SparseMatrix<double>& p = m_problems[b]->hessian_pattern(low_rank);
    const int shift = m_dof_offsets[b];
    for (Eigen::Index c = 0; c < p.cols(); ++c) {
      for (auto k = p.outerIndexPtr()[c]; k < p.outerIndexPtr()[c + 1]; ++k)
        inner.push_back(p.innerIndexPtr()[k] + shift);
      outer.push_back(static_cast<int>(inner.size()));
    }
  }
  Eigen::SparseMatrix<double> diagonal(n, n);
  diagonal.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), diagonal.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), diagonal.innerIndexPtr());
  std::fill(diagonal.valuePtr(), diagonal.valuePtr() + inner.size(), 0.0);
  std::vector<int> base_to_union;
  out.pattern = pattern_with_couplings(diagonal, element_node_sets(*m_contact), base_to_union);
  out.body_to_union.assign(m_models.size(), {});
  int k = 0;
  for (std::size_t b = 0; b < m_models.size(); ++b) {
    const auto nonzeros = m_problems[b]->hessian_pattern(low_rank).nonZeros();
    out.body_to_union[b].assign(base_to_union.begin() + k, base_to_union.begin() + k + nonzeros);
    k += static_cast<int>(nonzeros);
  }
}

void CoupledBodiesProblem::prepare(const Eigen::VectorXd& initial) const {
  if (!m_contact->add_candidates(initial, m_contact->candidate_radius())) return;
  build_pattern(false, m_full);
  build_pattern(true, m_low_rank);
  ++m_version;
}

double CoupledBodiesProblem::energy(const Eigen::VectorXd& y) const {
  if (m_contact->penetrating_nodes(y) > 0) return std::numeric_limits<double>::infinity();
  double e = 0.0;
  for (int b = 0; b < num_bodies(); ++b) {
    e += m_problems[static_cast<std::size_t>(b)]->energy(body_part(y, b));
    if (!std::isfinite(e)) return e;
  }
  m_contact->active_elements(y, m_active);
  m_contact_magnitude = 0.0;
  return e + add_elements(*m_contact, m_active, y, nullptr, nullptr, false, &m_contact_magnitude);
}

double CoupledBodiesProblem::gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const {
  g.resize(num_dofs());
  double e = 0.0;
  Eigen::VectorXd gb;
  for (int b = 0; b < num_bodies(); ++b) {
    e += m_problems[static_cast<std::size_t>(b)]->gradient(body_part(y, b), gb);
    g.segment(m_dof_offsets[static_cast<std::size_t>(b)], gb.size()) = gb;
  }
  m_contact->active_elements(y, m_active);
  m_contact_magnitude = 0.0;
  return e + add_elements(*m_contact, m_active, y, &g, nullptr, false, &m_contact_magnitude);
}

double CoupledBodiesProblem::last_energy_magnitude() const {
  double m = m_contact_magnitude;
  for (const auto& p : m_problems) m += p->last_energy_magnitude();
  return m;
}

double CoupledBodiesProblem::energy_noise() const {
  double noise = 0.0;
  for (const auto& p : m_problems) noise += p->energy_noise();
  return noise;
}

bool CoupledBodiesProblem::admissible(const Eigen::VectorXd& y) const {
  for (int b = 0; b < num_bodies(); ++b)
    if (!m_problems[static_cast<std::size_t>(b)]->admissible(body_part(y, b))) return false;
  return m_contact->penetrating_nodes(y) == 0;
}

void CoupledBodiesProblem::hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
                                   LowRankHessian& h) const {
  const Assembled& a = low_rank ? m_low_rank : m_full;
  if (h.k.nonZeros() != a.pattern.nonZeros() || h.k.rows() != a.pattern.rows()) h.k = a.pattern;
  std::fill(h.k.valuePtr(), h.k.valuePtr() + h.k.nonZeros(), 0.0);
  Eigen::Index columns = 0;
  for (int b = 0; b < num_bodies(); ++b) {
    const auto bi = static_cast<std::size_t>(b);
    LowRankHessian& hb = m_body_h[bi];
    m_problems[bi]->hessian(body_part(y, b), project_psd, low_rank, hb);
    const std::vector<int>& map = a.body_to_union[bi];
    for (std::size_t k = 0; k < map.size(); ++k) h.k.valuePtr()[map[k]] = hb.k.valuePtr()[k];
    columns += hb.u.cols();
  }
  // The bodies' low-rank terms side by side: U block-diagonal by rows, D concatenated.
  h.u.setZero(num_dofs(), columns);
  h.d.resize(columns);
  Eigen::Index column = 0;
  for (int b = 0; b < num_bodies(); ++b) {
    const LowRankHessian& hb = m_body_h[static_cast<std::size_t>(b)];
    h.u.block(m_dof_offsets[static_cast<std::size_t>(b)], column, hb.u.rows(), hb.u.cols()) = hb.u;
    h.d.segment(column, hb.d.size()) = hb.d;
    column += hb.u.cols();
  }
  m_contact->active_elements(y, m_active);
  add_elements(*m_contact, m_active, y, nullptr, &h.k, project_psd);
}

bool CoupledBodiesProblem::has_low_rank_terms() const {
  return std::any_of(m_problems.begin(), m_problems.end(),
                     [](const auto& p) { return p->has_low_rank_terms(); });
}

double CoupledBodiesProblem::load_scale(const Eigen::VectorXd& y) const {
  double scale = 0.0;
  for (int b = 0; b < num_bodies(); ++b)
    scale = std::max(scale, m_problems[static_cast<std::size_t>(b)]->load_scale(body_part(y, b)));
  return scale;
}

double CoupledBodiesProblem::reference_force() const {
  double f = 0.0;
  for (const auto& p : m_problems) f = std::max(f, p->reference_force());
  return f;
}

Eigen::VectorXd CoupledBodiesProblem::slack_lengths() const {
  Eigen::VectorXd slack = Eigen::VectorXd::Zero(num_groups());
  for (FemModel* model : m_models) slack = slack.cwiseMax(ModelLoads(*model).slack_lengths());
  return slack;
}

Eigen::VectorXd CoupledBodiesProblem::base_rest_positions() const {
  Eigen::VectorXd y(num_dofs());
  for (int b = 0; b < num_bodies(); ++b) {
    const Eigen::VectorXd part =
        ModelLoads(*m_models[static_cast<std::size_t>(b)]).base_rest_positions();
    y.segment(m_dof_offsets[static_cast<std::size_t>(b)], part.size()) = part;
  }
  return y;
}

void CoupledBodiesProblem::set_loads(const Eigen::Isometry3d& base_pose,
                                     const Eigen::Vector3d& effective_gravity,
                                     const Eigen::VectorXd& rest_lengths) {
  for (FemModel* model : m_models) {
    model->set_base(base_pose, effective_gravity);
    model->set_rest_lengths(rest_lengths);
  }
}

}  // namespace softdrone
