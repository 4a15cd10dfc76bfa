#include "softdrone/rom/hyper_reduced_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <string>

#include "softdrone/fem/fem_newton_problem.hpp"
#include "softdrone/fem/neo_hookean_energy.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/dense_lower.hpp"

namespace softdrone {
namespace {

// The coordinates of NODES at positions Y (3N) into X (3 per node).
void gather(std::span<const int> nodes, const Eigen::VectorXd& y, Eigen::VectorXd& x) {
  x.resize(static_cast<Eigen::Index>(3 * nodes.size()));
  for (std::size_t a = 0; a < nodes.size(); ++a)
    x.segment<3>(3 * static_cast<Eigen::Index>(a)) = y.segment<3>(3 * nodes[a]);
}

// Adds ELEMENTS of TERM (weights W, one per element; empty: all 1) at positions Y (3N, current on
// the elements' nodes): returns the weighted energy (+inf if an element is undefined there),
// adds w_e Phi_e^T grad E_e to G and w_e Phi_e^T H_e Phi_e to H's lower triangle where non-null,
// and the weighted |E_e| to MAGNITUDE.
double add_reduced_elements(const ElementEnergy& term, std::span<const int> elements,
                            std::span<const double> w, const Eigen::VectorXd& y,
                            const RowMatrixXd& basis, Eigen::VectorXd* g, Eigen::MatrixXd* h,
                            bool project_psd, double& magnitude) {
  const Eigen::Index r = basis.cols();
  Eigen::VectorXd x, ge;
  Eigen::MatrixXd he, phi, hp;
  double total = 0.0;
  for (std::size_t k = 0; k < elements.size(); ++k) {
    const int e = elements[k];
    const auto nodes = term.element_nodes(e);
    const auto n3 = static_cast<Eigen::Index>(3 * nodes.size());
    gather(nodes, y, x);
    if (g) ge.resize(n3);
    if (h) he.resize(n3, n3);
    const double v = term.element_eval(e, x.data(), g ? ge.data() : nullptr,
                                       h ? he.data() : nullptr, project_psd);
    if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
    const double weight = w.empty() ? 1.0 : w[k];
    total += weight * v;
    magnitude += weight * std::abs(v);
    if (!g && !h) continue;
    phi.resize(n3, r);
    for (std::size_t a = 0; a < nodes.size(); ++a)
      phi.middleRows<3>(3 * static_cast<Eigen::Index>(a)) = basis.middleRows<3>(3 * nodes[a]);
    if (g) g->noalias() += weight * (phi.transpose() * ge);
    if (h) {  // small blocks on the calling thread; the lower triangle only (evaluate mirrors it)
      hp.noalias() = (weight * he) * phi;
      h->triangularView<Eigen::Lower>() += phi.transpose() * hp;
    }
  }
  return total;
}

// Per segment k of each tendon between via points a and b, Phi_b - Phi_a: the rows D_t (3K by r)
// the tendon's Hessian is reduced with (constant: the basis rows of fixed via points).
std::vector<Eigen::MatrixXd> tendon_segment_differences(const TendonEnergy& tendons,
                                                        const RowMatrixXd& basis) {
  std::vector<Eigen::MatrixXd> differences;
  for (int t = 0; t < tendons.num_elements(); ++t) {
    const auto nodes = tendons.element_nodes(t);
    const auto segments = static_cast<Eigen::Index>(nodes.size()) - 1;
    Eigen::MatrixXd d(3 * std::max<Eigen::Index>(segments, 0), basis.cols());
    for (Eigen::Index k = 0; k < segments; ++k)
      d.middleRows<3>(3 * k) = basis.middleRows<3>(3 * nodes[static_cast<std::size_t>(k + 1)]) -
                               basis.middleRows<3>(3 * nodes[static_cast<std::size_t>(k)]);
    differences.push_back(std::move(d));
  }
  return differences;
}

// The tendons' Hessian (6.15)-(6.17) reduced by its structure: the rank-one term
// sigma' (Phi_t^T dgamma)(Phi_t^T dgamma)^T and D_t^T blockdiag(B_k) D_t over the segments
// (DIFFERENCES: tendon_segment_differences; one product per tendon, no dense 3n by 3n block).
void add_reduced_tendon_hessians(const TendonEnergy& tendons, const Eigen::VectorXd& y,
                                 const RowMatrixXd& basis,
                                 const std::vector<Eigen::MatrixXd>& differences,
                                 Eigen::MatrixXd& h) {
  const Eigen::Index r = basis.cols();
  std::vector<Eigen::Matrix3d> segments;
  Eigen::VectorXd x, dgamma;
  Eigen::MatrixXd bd;
  for (int t = 0; t < tendons.num_elements(); ++t) {
    const auto nodes = tendons.element_nodes(t);
    gather(nodes, y, x);
    dgamma.resize(x.size());
    segments.resize(nodes.size() - 1);
    const TendonLaw law = tendons.hessian_parts(t, x.data(), dgamma.data(), segments.data());
    if (law.tension_derivative > 0.0) {
      Eigen::VectorXd v = Eigen::VectorXd::Zero(r);
      for (std::size_t a = 0; a < nodes.size(); ++a)
        v.noalias() += basis.middleRows<3>(3 * nodes[a]).transpose() *
                       dgamma.segment<3>(3 * static_cast<Eigen::Index>(a));
      h.noalias() += law.tension_derivative * v * v.transpose();
    }
    if (law.tension == 0.0) continue;
    const Eigen::MatrixXd& d = differences[static_cast<std::size_t>(t)];
    bd.resize(d.rows(), r);
    for (Eigen::Index k = 0; k < d.rows() / 3; ++k)
      bd.middleRows<3>(3 * k).noalias() =
          segments[static_cast<std::size_t>(k)] * d.middleRows<3>(3 * k);
    h.noalias() += d.transpose() * bd;
  }
}

// NODES sorted, each once.
void sort_unique(std::vector<int>& nodes) {
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
}

void add_nodes(const ElementEnergy& term, std::span<const int> elements, std::vector<int>& nodes) {
  for (int e : elements)
    for (int n : term.element_nodes(e)) nodes.push_back(n);
}

std::vector<int> all_elements(const ElementEnergy& term) {
  std::vector<int> all(static_cast<std::size_t>(term.num_elements()));
  std::iota(all.begin(), all.end(), 0);
  return all;
}

}  // namespace

HyperReducedProblem::HyperReducedProblem(const FemModel& model, const Eigen::MatrixXd& basis,
                                         ElementSample sample)
    : m_model(model),
      m_rest(model.rest_positions()),
      m_basis(basis),
      m_sample(std::move(sample)),
      m_all_tendons(all_elements(model.tendon_energy())),
      m_tendon_differences(tendon_segment_differences(model.tendon_energy(), m_basis)),
      m_energy_noise(FemNewtonProblem(model).energy_noise()),
      m_pattern(dense_lower_pattern(basis.cols())),
      m_y(m_rest) {
  if (basis.rows() != model.num_dofs() || basis.cols() < 1)
    throw InputError("hyper-reduced problem: the basis has " + std::to_string(basis.rows()) +
                     " rows and " + std::to_string(basis.cols()) + " columns, the model " +
                     std::to_string(model.num_dofs()) + " dofs");
  const ElementEnergy& elastic = model.elastic_energy();
  if (m_sample.elements.size() != m_sample.weights.size())
    throw InputError("hyper-reduced problem: as many sample weights as elements expected");
  for (int e : m_sample.elements)
    if (e < 0 || e >= elastic.num_elements())
      throw InputError("hyper-reduced problem: sampled element " + std::to_string(e) +
                       " outside the mesh's " + std::to_string(elastic.num_elements()));
  if (const auto* tets = dynamic_cast<const NeoHookeanEnergy*>(&elastic)) {
    m_linear_tets = std::make_unique<ReducedLinearTets>(*tets, m_rest, basis, m_sample);
    add_nodes(elastic, m_sample.elements, m_elastic_nodes);
    sort_unique(m_elastic_nodes);
  } else {
    add_nodes(elastic, m_sample.elements, m_nodes);
  }
  add_nodes(model.tendon_energy(), m_all_tendons, m_nodes);
  m_nodes.insert(m_nodes.end(), model.body().pins.begin(), model.body().pins.end());
  if (const SelfContactEnergy* contact = model.self_contact()) {
    const std::vector<int> pairs = all_elements(*contact);
    add_nodes(*contact, pairs, m_contact_nodes);
    sort_unique(m_contact_nodes);
    for (int n : m_contact_nodes)
      m_contact_rho = std::max(m_contact_rho, m_basis.middleRows<3>(3 * n).norm());
    m_contact_slack = std::max(contact->margin(), 0.25 * contact->edge_length());
    m_nodes.insert(m_nodes.end(), m_contact_nodes.begin(), m_contact_nodes.end());
  }
  sort_unique(m_nodes);
  m_pin_gram = Eigen::MatrixXd::Zero(basis.cols(), basis.cols());
  for (int n : model.body().pins)
    m_pin_gram.noalias() += m_basis.middleRows<3>(3 * n).transpose() * m_basis.middleRows<3>(3 * n);
  if (const TendonAnchorEnergy* anchors = model.anchor_energy()) {
    const auto count = static_cast<Eigen::Index>(anchors->anchors().size());
    m_anchor_rest = Eigen::VectorXd::Zero(3 * count);
    m_anchor_map = Eigen::MatrixXd::Zero(3 * count, basis.cols());
    for (Eigen::Index a = 0; a < count; ++a) {
      const TendonAnchor& anchor = anchors->anchors()[static_cast<std::size_t>(a)];
      m_anchor_rest.segment<3>(3 * a) = m_rest.segment<3>(3 * anchor.attachment);
      m_anchor_map.middleRows<3>(3 * a) = m_basis.middleRows<3>(3 * anchor.attachment);
      for (std::size_t i = 0; i < anchor.nodes.size(); ++i) {
        m_anchor_rest.segment<3>(3 * a) -=
            anchor.weights[i] * m_rest.segment<3>(3 * anchor.nodes[i]);
        m_anchor_map.middleRows<3>(3 * a) -=
            anchor.weights[i] * m_basis.middleRows<3>(3 * anchor.nodes[i]);
      }
    }
    m_anchor_gram = m_anchor_map.transpose() * m_anchor_map;
  }
  const Eigen::VectorXd& masses = model.gravity_energy().masses();
  m_gravity_map = Eigen::MatrixXd::Zero(3, basis.cols());
  for (int i = 0; i < model.num_nodes(); ++i)
    m_gravity_map += masses[i] * m_basis.middleRows<3>(3 * i);
}

HyperReducedProblem::~HyperReducedProblem() = default;

Eigen::VectorXd HyperReducedProblem::reconstruct(const Eigen::VectorXd& q) const {
  return m_rest + m_basis * q;
}

Eigen::VectorXd HyperReducedProblem::project(const Eigen::VectorXd& y) const {
  return m_basis.transpose() * (y - m_rest);
}

void HyperReducedProblem::update_positions(const std::vector<int>& nodes,
                                           const Eigen::VectorXd& q) const {
  for (int n : nodes)
    m_y.segment<3>(3 * n) = m_rest.segment<3>(3 * n) + m_basis.middleRows<3>(3 * n) * q;
}

double HyperReducedProblem::evaluate(const Eigen::VectorXd& q, Eigen::VectorXd* g,
                                     Eigen::MatrixXd* h, bool project_psd) const {
  update_positions(m_nodes, q);
  const Eigen::Index r = num_dofs();
  if (g) *g = Eigen::VectorXd::Zero(r);
  if (h) *h = Eigen::MatrixXd::Zero(r, r);
  m_magnitude = 0.0;
  double e = 0.0;
  if (m_linear_tets && !(h && project_psd)) {
    e = m_linear_tets->evaluate(q, g, h, m_magnitude);
  } else {
    update_positions(m_elastic_nodes, q);
    e = add_reduced_elements(m_model.elastic_energy(), m_sample.elements, m_sample.weights, m_y,
                             m_basis, g, h, project_psd, m_magnitude);
  }
  if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
  e += add_reduced_elements(m_model.tendon_energy(), m_all_tendons, {}, m_y, m_basis, g, nullptr,
                            false, m_magnitude);
  if (h)
    add_reduced_tendon_hessians(m_model.tendon_energy(), m_y, m_basis, m_tendon_differences, *h);
  e += pin_terms(q, g, h);
  if (m_anchor_map.rows() > 0) e += anchor_terms(q, g, h);
  if (const SelfContactEnergy* contact = m_model.self_contact()) {
    update_contact_candidates(q);
    contact->active_elements(m_y, m_candidates, m_active);
    e += add_reduced_elements(*contact, m_active, {}, m_y, m_basis, g, h, project_psd, m_magnitude);
  }
  // The element terms filled the lower triangle, the others both (symmetric): mirror it.
  if (h)
    for (Eigen::Index j = 1; j < r; ++j)
      for (Eigen::Index i = 0; i < j; ++i) (*h)(i, j) = (*h)(j, i);
  // Gravity (6.19) with its reference at the rest positions x: -g^T sum_i m_i Phi_i q.
  const Eigen::VectorXd force = m_gravity_map.transpose() * m_model.gravity_energy().gravity();
  const double work = force.dot(q);
  m_magnitude += std::abs(work);
  if (g) *g -= force;
  return e - work;
}

bool HyperReducedProblem::contact_nodes_within_slack() const {
  const double slack2 = m_contact_slack * m_contact_slack;
  for (std::size_t a = 0; a < m_contact_nodes.size(); ++a)
    if ((m_y.segment<3>(3 * m_contact_nodes[a]) -
         m_candidate_positions.segment<3>(3 * static_cast<Eigen::Index>(a)))
            .squaredNorm() > slack2)
      return false;
  return true;
}

void HyperReducedProblem::update_contact_candidates(const Eigen::VectorXd& q) const {
  // m_y is current at the contact nodes (update_positions).
  if (m_candidates_at.size() == q.size() &&
      (m_contact_rho * (q - m_candidates_at).norm() <= m_contact_slack ||
       contact_nodes_within_slack()))
    return;
  const SelfContactEnergy& contact = *m_model.self_contact();
  contact.near_pairs(m_y, contact.margin() + 2.0 * m_contact_slack, m_candidates);
  m_candidates_at = q;
  gather(m_contact_nodes, m_y, m_candidate_positions);
}

double HyperReducedProblem::anchor_terms(const Eigen::VectorXd& q, Eigen::VectorXd* g,
                                         Eigen::MatrixXd* h) const {
  const double k = m_model.anchor_energy()->stiffness();
  const Eigen::VectorXd r = m_anchor_rest + m_anchor_map * q;
  const double e = 0.5 * k * r.squaredNorm();
  m_magnitude += e;
  if (g) g->noalias() += k * (m_anchor_map.transpose() * r);
  if (h) *h += k * m_anchor_gram;
  return e;
}

double HyperReducedProblem::pin_terms(const Eigen::VectorXd& q, Eigen::VectorXd* g,
                                      Eigen::MatrixXd* h) const {
  // kappa/2 sum_p |x_p + Phi_p q - t_p|^2 = kappa/2 (q^T P q + 2 c^T q + e0), P = sum Phi_p^T
  // Phi_p.
  const PinEnergy& pins = m_model.pin_energy();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(q.size());
  double e0 = 0.0;
  for (int p = 0; p < pins.num_elements(); ++p) {
    const int n = pins.element_nodes(p)[0];
    const Eigen::Vector3d d = m_rest.segment<3>(3 * n) - pins.targets().row(p).transpose();
    c.noalias() += m_basis.middleRows<3>(3 * n).transpose() * d;
    e0 += d.squaredNorm();
  }
  const double k = pins.stiffness();
  const Eigen::VectorXd pq = m_pin_gram * q;
  const double e = 0.5 * k * (q.dot(pq) + 2.0 * c.dot(q) + e0);
  m_magnitude += std::abs(e);
  if (g) *g += k * (pq + c);
  if (h) *h += k * m_pin_gram;
  return e;
}

Eigen::VectorXd HyperReducedProblem::current_loads() const {
  const Eigen::VectorXd& l = m_model.rest_lengths();
  Eigen::VectorXd loads(l.size() + 3);
  loads << l, m_model.gravity_energy().gravity();
  return loads;
}

double HyperReducedProblem::energy(const Eigen::VectorXd& q) const {
  if (cached_at(q)) {
    m_magnitude = m_cached.magnitude;
    return m_cached.energy;
  }
  m_cached.q = q;
  m_cached.loads = current_loads();
  m_cached.energy = evaluate(q, &m_cached.g, nullptr, false);
  m_cached.magnitude = m_magnitude;
  return m_cached.energy;
}

bool HyperReducedProblem::cached_point(const Eigen::VectorXd& q) const {
  return q.size() == m_cached.q.size() && q == m_cached.q;
}

bool HyperReducedProblem::cached_at(const Eigen::VectorXd& q) const {
  return cached_point(q) && current_loads() == m_cached.loads;
}

double HyperReducedProblem::gradient(const Eigen::VectorXd& q, Eigen::VectorXd& g) const {
  if (!cached_at(q)) energy(q);
  g = m_cached.g;
  m_magnitude = m_cached.magnitude;
  return m_cached.energy;
}

Eigen::MatrixXd HyperReducedProblem::rest_length_mixed_derivative(const Eigen::VectorXd& q) const {
  update_positions(m_nodes, q);
  const TendonEnergy& tendons = m_model.tendon_energy();
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(num_dofs(), m_model.num_groups());
  Eigen::VectorXd x, dgamma;
  for (int t = 0; t < tendons.num_elements(); ++t) {
    const auto nodes = tendons.element_nodes(t);
    gather(nodes, m_y, x);
    dgamma.resize(x.size());
    tendons.length_gradient(t, x.data(), dgamma.data());
    // dE/dY = sigma dgamma/dY and dgamma/dl = -1, so d2E/dY dl = -dsigma/dgamma dgamma/dY.
    const double slope = tendons.law(t, x.data()).tension_derivative;
    const int g = m_model.body().tendons[static_cast<std::size_t>(t)].group;
    for (std::size_t a = 0; a < nodes.size(); ++a)
      b.col(g).noalias() -= slope * (m_basis.middleRows<3>(3 * nodes[a]).transpose() *
                                     dgamma.segment<3>(3 * static_cast<Eigen::Index>(a)));
  }
  return b;
}

void HyperReducedProblem::hessian(const Eigen::VectorXd& q, bool project_psd, bool /*low_rank*/,
                                  LowRankHessian& h) const {
  Eigen::MatrixXd dense;
  evaluate(q, nullptr, &dense, project_psd);
  fill_dense_lower(dense, m_pattern, h.k);
  h.u.resize(num_dofs(), 0);
  h.d.resize(0);
}

bool HyperReducedProblem::admissible(const Eigen::VectorXd& q) const {
  // The solve asks at points it has just evaluated (the step's start, the frames' jump): the
  // cache answers, whatever the loads since (rest lengths and gravity enter finite terms only:
  // finiteness depends on Q alone). Elsewhere energy() fills the cache: a new start is asked
  // for its gradient next.
  if (cached_point(q)) return std::isfinite(m_cached.energy);
  const double magnitude = m_magnitude;
  const bool finite = std::isfinite(energy(q));
  m_magnitude = magnitude;
  return finite;
}

double HyperReducedProblem::load_scale(const Eigen::VectorXd& q) const {
  update_positions(m_nodes, q);
  const ForceScales f = m_model.force_scales(m_y);
  return std::max({f.external, f.tendon, f.pin});
}

}  // namespace softdrone
