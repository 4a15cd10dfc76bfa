#include "softdrone/fem/body_contact_energy.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <set>
#include <string>

#include "softdrone/fem/aabb_grid.hpp"
#include "softdrone/fem/point_triangle_penalty.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/surface_topology.hpp"

namespace softdrone {
namespace {

Eigen::Vector3d node(const Eigen::VectorXd& y, int i) {
  return y.segment<3>(3 * static_cast<Eigen::Index>(i));
}

// P, A, B, C of a pair into X (12).
void gather(const Eigen::VectorXd& y, int p, const std::array<int, 3>& t, double* x) {
  const int nodes[4] = {p, t[0], t[1], t[2]};
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 3; ++c) x[3 * a + c] = y[3 * nodes[a] + c];
}

// Whether P lies in the closed tet A, B, C, D (positively oriented or not): a point on a face
// shared by two tets is inside the body, and one exactly on its boundary has reached it.
bool inside_tet(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  Eigen::Matrix3d m;
  m << b - a, c - a, d - a;
  if (!(std::abs(m.determinant()) > 0.0)) return false;
  const Eigen::Vector3d l = m.partialPivLu().solve(p - a);
  constexpr double kRoundOff = 1e-12;
  return l.minCoeff() >= -kRoundOff && l.sum() <= 1.0 + kRoundOff;
}

}  // namespace

BodyContactEnergy::BodyContactEnergy(std::vector<TetMesh> meshes, std::vector<int> offsets,
                                     double youngs_modulus, const ContactOptions& options)
    : m_meshes(std::move(meshes)), m_offsets(std::move(offsets)) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("finger_contact: " + error);
  if (!(youngs_modulus > 0.0)) throw InputError("finger_contact: Young's modulus must be > 0 Pa");
  if (m_offsets.size() != m_meshes.size() + 1)
    throw InputError("finger_contact: expected one offset per body and the total");
  double edge_sum = 0.0;
  int edges = 0;
  for (std::size_t b = 0; b < m_meshes.size(); ++b) {
    if (m_offsets[b + 1] - m_offsets[b] != m_meshes[b].nodes.rows())
      throw InputError("finger_contact: offsets do not match body " + std::to_string(b));
    const TriMesh surface = boundary_surface(m_meshes[b]);
    std::set<int> nodes;
    for (Eigen::Index f = 0; f < surface.faces.rows(); ++f) {
      Triangle t{static_cast<int>(b), {}};
      for (int k = 0; k < 3; ++k) {
        const int u = surface.faces(f, k), v = surface.faces(f, (k + 1) % 3);
        t.nodes[static_cast<std::size_t>(k)] = m_offsets[b] + u;
        nodes.insert(u);
        edge_sum += (surface.vertices.row(u) - surface.vertices.row(v)).norm();
        ++edges;
      }
      m_triangles.push_back(t);
    }
    for (int n : nodes) {
      m_nodes.push_back(m_offsets[b] + n);
      m_node_body.push_back(static_cast<int>(b));
    }
  }
  m_paired.resize(m_nodes.size());
  if (edges == 0) return;
  const double edge = edge_sum / edges;
  m_margin = options.margin_scale * edge;
  m_stiffness = options.stiffness_scale * youngs_modulus / options.margin_scale;
  m_radius = std::max(4.0 * m_margin, 0.5 * edge);
}

void BodyContactEnergy::pair_coordinates(const Eigen::VectorXd& y, int e, double* x) const {
  const int* n = m_pairs.data() + 4 * static_cast<std::size_t>(e);
  gather(y, n[0], {n[1], n[2], n[3]}, x);
}

double BodyContactEnergy::element_eval(int /*e*/, const double* x, double* gradient,
                                       double* hessian, bool project_psd) const {
  return point_triangle_penalty(x, m_margin, m_stiffness, gradient, hessian, project_psd);
}

std::vector<std::vector<int>> BodyContactEnergy::near_pairs(const Eigen::VectorXd& y,
                                                            double radius) const {
  std::vector<std::vector<int>> near(m_nodes.size());
  if (m_meshes.size() < 2 || m_triangles.empty()) return near;
  AabbGrid grid(std::max(radius, m_margin));
  for (std::size_t t = 0; t < m_triangles.size(); ++t) {
    const auto& v = m_triangles[t].nodes;
    const Eigen::Vector3d a = node(y, v[0]), b = node(y, v[1]), c = node(y, v[2]);
    grid.insert(static_cast<int>(t), a.cwiseMin(b).cwiseMin(c).array() - radius,
                a.cwiseMax(b).cwiseMax(c).array() + radius);
  }
  double x[12];
  for (std::size_t i = 0; i < m_nodes.size(); ++i)
    for (int t : grid.candidates(node(y, m_nodes[i]))) {
      const Triangle& tri = m_triangles[static_cast<std::size_t>(t)];
      if (tri.body == m_node_body[i]) continue;
      gather(y, m_nodes[i], tri.nodes, x);
      if (point_triangle_distance(x) < radius) near[i].push_back(t);
    }
  return near;
}

bool BodyContactEnergy::add_candidates(const Eigen::VectorXd& y, double radius) {
  const std::vector<std::vector<int>> near = near_pairs(y, radius);
  bool added = false;
  for (std::size_t i = 0; i < near.size(); ++i)
    for (int t : near[i]) {
      std::vector<int>& paired = m_paired[i];
      const auto at = std::lower_bound(paired.begin(), paired.end(), t);
      if (at != paired.end() && *at == t) continue;
      paired.insert(at, t);
      const auto& v = m_triangles[static_cast<std::size_t>(t)].nodes;
      m_pairs.insert(m_pairs.end(), {m_nodes[i], v[0], v[1], v[2]});
      added = true;
    }
  return added;
}

void BodyContactEnergy::clear_candidates() {
  m_pairs.clear();
  for (auto& p : m_paired) p.clear();
}

void BodyContactEnergy::active_elements(const Eigen::VectorXd& y, std::vector<int>& active) const {
  active.clear();
  double x[12];
  for (int e = 0; e < num_elements(); ++e) {
    pair_coordinates(y, e, x);
    if (point_triangle_distance(x) < m_margin) active.push_back(e);
  }
}

std::vector<std::pair<int, int>> BodyContactEnergy::touching_bodies(
    const Eigen::VectorXd& y) const {
  std::set<std::pair<int, int>> pairs;
  auto add = [&](int a, int b) { pairs.insert({std::min(a, b), std::max(a, b)}); };
  const std::vector<std::vector<int>> near = near_pairs(y, m_margin);
  for (std::size_t i = 0; i < near.size(); ++i)
    for (int t : near[i]) add(m_node_body[i], m_triangles[static_cast<std::size_t>(t)].body);
  const std::vector<int> inside = penetrated_bodies(y);
  for (std::size_t i = 0; i < inside.size(); ++i)
    if (inside[i] >= 0) add(m_node_body[i], inside[i]);
  return {pairs.begin(), pairs.end()};
}

int BodyContactEnergy::penetrating_nodes(const Eigen::VectorXd& y) const {
  const std::vector<int> inside = penetrated_bodies(y);
  return static_cast<int>(
      std::count_if(inside.begin(), inside.end(), [](int b) { return b >= 0; }));
}

std::vector<int> BodyContactEnergy::penetrated_bodies(const Eigen::VectorXd& y) const {
  std::vector<int> inside(m_nodes.size(), -1);
  if (m_meshes.size() < 2) return inside;
  // Tets of every body in a grid of about their size; each boundary node is tested against the
  // tets of the other bodies in its cell.
  struct TetRef {
    int body, tet;
  };
  std::vector<TetRef> tets;
  double size = 0.0;
  for (std::size_t b = 0; b < m_meshes.size(); ++b)
    for (Eigen::Index t = 0; t < m_meshes[b].tets.rows(); ++t)
      tets.push_back({static_cast<int>(b), static_cast<int>(t)});
  if (tets.empty()) return inside;
  auto corner = [&](const TetRef& r, int k) {
    return node(y, m_offsets[static_cast<std::size_t>(r.body)] +
                       m_meshes[static_cast<std::size_t>(r.body)].tets(r.tet, k));
  };
  std::vector<Eigen::Vector3d> low(tets.size()), high(tets.size());
  for (std::size_t i = 0; i < tets.size(); ++i) {
    low[i] = high[i] = corner(tets[i], 0);
    for (int k = 1; k < 4; ++k) {
      low[i] = low[i].cwiseMin(corner(tets[i], k));
      high[i] = high[i].cwiseMax(corner(tets[i], k));
    }
    size += (high[i] - low[i]).maxCoeff();
  }
  AabbGrid grid(size / static_cast<double>(tets.size()));
  for (std::size_t i = 0; i < tets.size(); ++i) grid.insert(static_cast<int>(i), low[i], high[i]);
  for (std::size_t i = 0; i < m_nodes.size(); ++i) {
    const Eigen::Vector3d p = node(y, m_nodes[i]);
    for (int t : grid.candidates(p)) {
      const TetRef& r = tets[static_cast<std::size_t>(t)];
      if (r.body == m_node_body[i]) continue;
      const auto ti = static_cast<std::size_t>(t);
      if ((p.array() < low[ti].array()).any() || (p.array() > high[ti].array()).any()) continue;
      if (inside_tet(p, corner(r, 0), corner(r, 1), corner(r, 2), corner(r, 3))) {
        inside[i] = r.body;
        break;
      }
    }
  }
  return inside;
}

Eigen::VectorXd BodyContactEnergy::contact_gaps(const Eigen::VectorXd& y) const {
  Eigen::VectorXd gaps = Eigen::VectorXd::Constant(y.size() / 3, m_margin);
  std::vector<int> active;
  active_elements(y, active);
  double x[12];
  for (int e : active) {
    pair_coordinates(y, e, x);
    const int node = element_nodes(e)[0];
    gaps[node] = std::min(gaps[node], point_triangle_distance(x));
  }
  return gaps;
}

BodyContactState BodyContactEnergy::state(const Eigen::VectorXd& y) const {
  BodyContactState s;
  s.min_distance = m_margin;
  std::vector<int> active;
  active_elements(y, active);
  double x[12];
  for (int e : active) {
    pair_coordinates(y, e, x);
    ++s.active_pairs;
    s.energy += element_eval(e, x, nullptr, nullptr, false);
    s.min_distance = std::min(s.min_distance, point_triangle_distance(x));
  }
  s.penetrating_nodes = penetrating_nodes(y);
  s.margin = m_margin;
  return s;
}

}  // namespace softdrone
