#include "softdrone/fem/fem_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <utility>

#include "softdrone/fem/active_set_assembly.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {
// Tendon anchor stiffness over E times the anchor radius.
constexpr double kAnchorStiffnessScale = 1000.0;
}  // namespace

FemModel::FemModel(FemBody body, const Material& material, double pin_stiffness, int num_groups,
                   const ContactOptions& contact)
    : m_body(std::move(body)), m_num_groups(num_groups) {
  std::string error;
  if (!material.is_valid(&error)) throw InputError("material: " + error);
  const int n = num_nodes();
  auto check_node = [&](int node, const std::string& what) {
    if (node < 0 || node >= n)
      throw InputError(what + ": node index " + std::to_string(node) + " outside [0, " +
                       std::to_string(n) + ")");
  };
  if (m_body.pins.empty())
    throw InputError(
        "pins: no pinned nodes; the body has rigid-body modes and its equilibrium "
        "is undetermined");
  for (int p : m_body.pins) check_node(p, "pins");
  for (int f : m_body.fingertips) check_node(f, "fingertips");
  for (std::size_t t = 0; t < m_body.tendons.size(); ++t) {
    for (int v : m_body.tendons[t].nodes) check_node(v, "tendons[" + std::to_string(t) + "]");
    const int g = m_body.tendons[t].group;
    if (g < 0 || g >= num_groups)
      throw InputError("tendons[" + std::to_string(t) + "].group: " + std::to_string(g) +
                       " outside [0, " + std::to_string(num_groups) + ")");
  }
  // Linear tets with lumped masses (6.19), or 10-node tets with their consistent load.
  if (m_body.quadratic_tets.size() > 0)
    m_mesh_p2 =
        std::make_unique<NeoHookeanP2Energy>(m_body.mesh.nodes, m_body.quadratic_tets, material);
  else
    m_mesh = std::make_unique<NeoHookeanEnergy>(m_body.mesh, material);
  m_tendons = std::make_unique<TendonEnergy>(m_body.tendons);
  m_pins = std::make_unique<PinEnergy>(m_body.pins, pin_stiffness);
  m_gravity = std::make_unique<GravityEnergy>(
      m_mesh_p2 ? m_mesh_p2->consistent_load_weights(n, material.density)
                : m_mesh->lumped_masses(n, material.density));
  std::vector<const ElementEnergy*> assembled{&elastic_energy(), m_pins.get(), m_gravity.get()};
  std::vector<TendonAnchor> anchors;
  double anchor_radius = 0.0;
  for (const Tendon& t : m_body.tendons)
    if (t.anchor_radius > 0.0) {
      anchors.push_back(
          anchor_around(m_body.mesh.nodes,
                        m_body.quadratic_tets.size() > 0 ? m_body.quadratic_tets : m_body.mesh.tets,
                        t.nodes.front(), t.anchor_radius));
      anchor_radius = std::max(anchor_radius, t.anchor_radius);
    }
  if (!anchors.empty()) {
    // Stiff against the material around it (E r per node), so the nodes carry the tension.
    m_anchors = std::make_unique<TendonAnchorEnergy>(
        std::move(anchors), kAnchorStiffnessScale * material.youngs_modulus * anchor_radius);
    assembled.push_back(m_anchors.get());
  }
  m_assembler = std::make_unique<SparseAssembler>(n, assembled);
  if (contact.enabled && !m_body.contact_surfaces.empty())
    m_contact = std::make_unique<SelfContactEnergy>(m_body.mesh.nodes, m_body.contact_surfaces,
                                                    material.youngs_modulus, contact);
  for (int t = 0; t < m_tendons->num_elements(); ++t) m_all_tendons.push_back(t);
  m_reference_force = material.mu() * std::pow(std::abs(mesh_volume(m_body.mesh)), 2.0 / 3.0);
  m_group_rest_lengths = Eigen::VectorXd::Zero(num_groups);
  set_base(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.0, 0.0, -9.81));
  // Default rest lengths: the routed rest lengths (every tendon just taut) of group's first.
  const Eigen::VectorXd rest = rest_positions();
  for (int g = 0; g < num_groups; ++g)
    for (int t = 0; t < m_tendons->num_elements(); ++t)
      if (m_body.tendons[static_cast<std::size_t>(t)].group == g) {
        m_group_rest_lengths[g] = m_tendons->routed_length(t, local(*m_tendons, t, rest).data());
        break;
      }
  set_rest_lengths(m_group_rest_lengths);
}

void FemModel::build_patterns() const {
  if (m_patterns_ready) return;
  m_patterns_ready = true;
  // The full pattern couples all via points of a tendon (6.15); the low-rank one only
  // consecutive via points (6.16)-(6.17).
  std::vector<std::span<const int>> full_sets, segment_sets;
  for (const Tendon& t : m_body.tendons) {
    full_sets.emplace_back(t.nodes);
    for (std::size_t k = 0; k + 1 < t.nodes.size(); ++k)
      segment_sets.push_back(std::span<const int>(t.nodes).subspan(k, 2));
  }
  if (has_contact())
    for (const std::span<const int> pair : element_node_sets(*m_contact)) {
      full_sets.push_back(pair);
      segment_sets.push_back(pair);
    }
  if (!full_sets.empty())
    m_full.pattern =
        pattern_with_couplings(m_assembler->pattern(), full_sets, m_full.base_to_union);
  if (!segment_sets.empty())
    m_low_rank.pattern =
        pattern_with_couplings(m_assembler->pattern(), segment_sets, m_low_rank.base_to_union);
}

double FemModel::contact_terms(const Eigen::VectorXd& y, Eigen::VectorXd* g,
                               Eigen::SparseMatrix<double>* h, bool project_psd) const {
  m_contact->active_elements(y, m_active);
  return add_elements(*m_contact, m_active, y, g, h, project_psd, &m_contact_magnitude);
}

double FemModel::tendon_terms(const Eigen::VectorXd& y, Eigen::VectorXd* g,
                              Eigen::SparseMatrix<double>* h) const {
  return add_elements(*m_tendons, m_all_tendons, y, g, h, false, &m_tendon_magnitude);
}

double FemModel::split_tendon_terms(const Eigen::VectorXd& y, Eigen::VectorXd* g,
                                    LowRankHessian& split) const {
  // The same arithmetic as tendon_terms for energy and gradient (the same bits).
  double total = 0.0, magnitude = 0.0;
  std::vector<Eigen::VectorXd> columns;
  std::vector<double> slopes;
  std::vector<Eigen::Matrix3d> segments;
  Eigen::Matrix<double, 6, 6> block;
  for (int t = 0; t < m_tendons->num_elements(); ++t) {
    const auto nodes = m_tendons->element_nodes(t);
    const Eigen::VectorXd x = local(*m_tendons, t, y);
    Eigen::VectorXd dgamma(x.size());
    segments.resize(nodes.size() - 1);
    const TendonLaw w = m_tendons->hessian_parts(t, x.data(), dgamma.data(), segments.data());
    total += w.energy;
    magnitude += std::abs(w.energy);
    if (g) add_element_gradient(nodes, Eigen::VectorXd(w.tension * dgamma).data(), *g);
    if (w.tension != 0.0)
      for (std::size_t k = 0; k < segments.size(); ++k) {  // (6.16)-(6.17) into K
        const Eigen::Matrix3d& b = segments[k];
        block << b, -b, -b, b;
        add_element_hessian(nodes.subspan(k, 2), block.data(), split.k);
      }
    if (w.tension_derivative > 0.0) {  // (6.15): sigma' dgamma dgamma^T as a column of U
      Eigen::VectorXd column = Eigen::VectorXd::Zero(num_dofs());
      for (std::size_t a = 0; a < nodes.size(); ++a)
        column.segment<3>(3 * nodes[a]) += dgamma.segment<3>(3 * static_cast<Eigen::Index>(a));
      columns.push_back(std::move(column));
      slopes.push_back(w.tension_derivative);
    }
  }
  const auto taut = static_cast<Eigen::Index>(columns.size());
  split.u.resize(num_dofs(), taut);
  split.d.resize(taut);
  for (Eigen::Index c = 0; c < taut; ++c) {
    split.u.col(c) = columns[static_cast<std::size_t>(c)];
    split.d[c] = slopes[static_cast<std::size_t>(c)];
  }
  m_tendon_magnitude = magnitude;
  return total;
}

double FemModel::energy(const Eigen::VectorXd& y) const {
  m_contact_magnitude = 0.0;
  const double e = m_assembler->energy(y) + tendon_terms(y, nullptr, nullptr);
  return has_contact() ? e + contact_terms(y, nullptr, nullptr, false) : e;
}

double FemModel::gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const {
  m_contact_magnitude = 0.0;
  const double e = m_assembler->gradient(y, g) + tendon_terms(y, &g, nullptr);
  return has_contact() ? e + contact_terms(y, &g, nullptr, false) : e;
}

double FemModel::hessian(const Eigen::VectorXd& y, bool project_psd, Eigen::SparseMatrix<double>& h,
                         Eigen::VectorXd* g) const {
  return assemble_hessian(y, project_psd, m_full, h, nullptr, g);
}

double FemModel::hessian(const Eigen::VectorXd& y, bool project_psd, LowRankHessian& h,
                         Eigen::VectorXd* g) const {
  return assemble_hessian(y, project_psd, m_low_rank, h.k, &h, g);
}

double FemModel::assemble_hessian(const Eigen::VectorXd& y, bool project_psd,
                                  const ExtendedPattern& pattern, Eigen::SparseMatrix<double>& h,
                                  LowRankHessian* split, Eigen::VectorXd* g) const {
  build_patterns();
  m_contact_magnitude = 0.0;
  double e = 0.0;
  if (pattern.base_to_union.empty()) {
    e = m_assembler->hessian(y, project_psd, h, g);
  } else {
    e = m_assembler->hessian(y, project_psd, m_base_hessian, g);
    if (h.nonZeros() != pattern.pattern.nonZeros() || h.rows() != pattern.pattern.rows())
      h = pattern.pattern;
    double* values = h.valuePtr();
    std::fill(values, values + h.nonZeros(), 0.0);
    const double* base = m_base_hessian.valuePtr();
    for (std::size_t k = 0; k < pattern.base_to_union.size(); ++k)
      values[pattern.base_to_union[k]] = base[k];
  }
  e += split ? split_tendon_terms(y, g, *split) : tendon_terms(y, g, &h);
  return has_contact() ? e + contact_terms(y, g, &h, project_psd) : e;
}

Eigen::VectorXd FemModel::local(const ElementEnergy& term, int e, const Eigen::VectorXd& y) const {
  const auto nodes = term.element_nodes(e);
  Eigen::VectorXd x(3 * static_cast<Eigen::Index>(nodes.size()));
  for (std::size_t a = 0; a < nodes.size(); ++a)
    x.segment<3>(3 * static_cast<Eigen::Index>(a)) = y.segment<3>(3 * nodes[a]);
  return x;
}

void FemModel::set_base(const Eigen::Isometry3d& base_pose,
                        const Eigen::Vector3d& effective_gravity) {
  m_base_pose = base_pose;
  const Eigen::MatrixXd world = (m_body.mesh.nodes * base_pose.linear().transpose()).rowwise() +
                                base_pose.translation().transpose();
  Eigen::MatrixXd targets(static_cast<Eigen::Index>(m_body.pins.size()), 3);
  for (std::size_t i = 0; i < m_body.pins.size(); ++i)
    targets.row(static_cast<Eigen::Index>(i)) = world.row(m_body.pins[i]);
  m_pins->set_targets(targets);
  m_gravity->set_gravity(effective_gravity, world);
}

void FemModel::set_rest_lengths(const Eigen::VectorXd& group_rest_lengths) {
  if (group_rest_lengths.size() != m_num_groups)
    throw InputError("expected " + std::to_string(m_num_groups) + " rest lengths, got " +
                     std::to_string(group_rest_lengths.size()));
  m_group_rest_lengths = group_rest_lengths;
  Eigen::VectorXd per_tendon(static_cast<Eigen::Index>(m_body.tendons.size()));
  for (std::size_t t = 0; t < m_body.tendons.size(); ++t)
    per_tendon[static_cast<Eigen::Index>(t)] = group_rest_lengths[m_body.tendons[t].group];
  m_tendons->set_rest_lengths(per_tendon);
}

Eigen::VectorXd FemModel::rest_positions() const {
  Eigen::VectorXd y(num_dofs());
  for (int i = 0; i < num_nodes(); ++i)
    y.segment<3>(3 * i) = m_base_pose * Eigen::Vector3d(m_body.mesh.nodes.row(i).transpose());
  return y;
}

const ElementEnergy& FemModel::elastic_energy() const {
  if (m_mesh_p2) return *m_mesh_p2;
  return *m_mesh;
}

double FemModel::element_volume_ratio(int e, const Eigen::VectorXd& y) const {
  const Eigen::VectorXd x = local(elastic_energy(), e, y);
  if (m_mesh_p2) return m_mesh_p2->min_volume_ratio(e, x.data());
  return m_mesh->deformation_gradient(e, x.data()).determinant();
}

double FemModel::min_volume_ratio(const Eigen::VectorXd& y) const {
  double lowest = std::numeric_limits<double>::infinity();
  for (int t = 0; t < elastic_energy().num_elements(); ++t)
    lowest = std::min(lowest, element_volume_ratio(t, y));
  return lowest;
}

Eigen::VectorXd FemModel::tendon_tensions(const Eigen::VectorXd& y) const {
  Eigen::VectorXd tension(m_tendons->num_elements());
  for (int t = 0; t < m_tendons->num_elements(); ++t)
    tension[t] = m_tendons->law(t, local(*m_tendons, t, y).data()).tension;
  return tension;
}

Eigen::MatrixXd FemModel::rest_length_mixed_derivative(const Eigen::VectorXd& y) const {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(num_dofs(), m_num_groups);
  for (int t = 0; t < m_tendons->num_elements(); ++t) {
    const Eigen::VectorXd x = local(*m_tendons, t, y);
    Eigen::VectorXd dgamma(x.size());
    m_tendons->length_gradient(t, x.data(), dgamma.data());
    // dE/dY = sigma dgamma/dY and dgamma/dl = -1, so d2E/dY dl = -dsigma/dgamma dgamma/dY.
    const double slope = m_tendons->law(t, x.data()).tension_derivative;
    const auto nodes = m_tendons->element_nodes(t);
    const int g = m_body.tendons[static_cast<std::size_t>(t)].group;
    for (std::size_t a = 0; a < nodes.size(); ++a)
      b.col(g).segment<3>(3 * nodes[a]) -=
          slope * dgamma.segment<3>(3 * static_cast<Eigen::Index>(a));
  }
  return b;
}

ForceScales FemModel::force_scales(const Eigen::VectorXd& y) const {
  ForceScales s;
  const Eigen::VectorXd& m = m_gravity->masses();
  s.external = m_gravity->gravity().norm() * m.norm();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_dofs());
  for (int t = 0; t < m_tendons->num_elements(); ++t) {
    const Eigen::VectorXd x = local(*m_tendons, t, y);
    Eigen::VectorXd g(x.size());
    m_tendons->element_eval(t, x.data(), g.data(), nullptr, false);
    const auto nodes = m_tendons->element_nodes(t);
    for (std::size_t a = 0; a < nodes.size(); ++a)
      f.segment<3>(3 * nodes[a]) += g.segment<3>(3 * static_cast<Eigen::Index>(a));
  }
  s.tendon = f.norm();
  double pin2 = 0.0;
  for (std::size_t i = 0; i < m_body.pins.size(); ++i)
    pin2 += (y.segment<3>(3 * m_body.pins[i]) -
             m_pins->targets().row(static_cast<Eigen::Index>(i)).transpose())
                .squaredNorm();
  s.pin = m_pins->stiffness() * std::sqrt(pin2);
  return s;
}

}  // namespace softdrone
