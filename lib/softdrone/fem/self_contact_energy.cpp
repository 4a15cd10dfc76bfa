#include "softdrone/fem/self_contact_energy.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>

#include "softdrone/fem/dual2.hpp"
#include "softdrone/fem/node_triangle_invariants.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// Signed distance of the node from the triangle's plane and the barycentric coordinates of its
// projection, in plain doubles (the cheap test of whether a pair is active).
struct PairGeometry {
  double distance = std::numeric_limits<double>::infinity();
  std::array<double, 3> lambda{-1.0, -1.0, -1.0};
};

PairGeometry pair_geometry(const double* x) {
  const Eigen::Map<const Eigen::Vector3d> p(x), a(x + 3), b(x + 6), c(x + 9);
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  PairGeometry g;
  if (!(nn > 0.0)) return g;  // a degenerate triangle has no plane: inactive
  g.distance = (p - a).dot(n) / std::sqrt(nn);
  // lambda_a = n . ((b - p) x (c - p)) / |n|^2: the component of p - q along n (q the
  // projection) drops out of the triple product, so no explicit projection is needed.
  g.lambda[0] = n.dot((b - p).cross(c - p)) / nn;
  g.lambda[1] = n.dot((c - p).cross(a - p)) / nn;
  g.lambda[2] = 1.0 - g.lambda[0] - g.lambda[1];
  return g;
}

// Whether the node of pair X lies at least MARGIN on the outward side of the triangle's plane
// (an inactive pair), without a square root: (p - a) . n >= margin |n|.
bool beyond_margin(const double* x, double margin) {
  const Eigen::Map<const Eigen::Vector3d> p(x), a(x + 3), b(x + 6), c(x + 9);
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double s = (p - a).dot(n);
  return s > 0.0 && s * s >= margin * margin * n.squaredNorm();
}

// C2 smoothstep of the barycentric blend: 0 for l <= -beta, 1 for l >= beta.
template <class D>
D blend(const D& l, double beta) {
  const double w = 2.0 * beta;
  const double t = (l.v + beta) / w;
  if (t <= 0.0) return D::constant(0.0);
  if (t >= 1.0) return D::constant(1.0);
  const double s = t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
  const double s1 = 30.0 * t * t * (1.0 - t) * (1.0 - t) / w;
  const double s2 = 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t) / (w * w);
  return chain(l, s, s1, s2);
}

double blend_value(double l, double beta) {
  const double t = std::clamp((l + beta) / (2.0 * beta), 0.0, 1.0);
  return t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
}

// The pair's energy k/3 (margin - d)^3 w(l0) w(l1) w(l2) as a function of its six invariants S
// (node_triangle_invariants.hpp), on dual numbers D of the six. With nn = |n|^2 = s0 s1 - s2^2:
// d = s5 / |n|, and the weights of b and c are (s3 s1 - s4 s2) / nn and (s4 s0 - s3 s2) / nn.
template <class D>
D pair_energy(const NodeTriangleInvariants& si, double margin, double stiffness, double beta) {
  std::array<D, 6> s;
  for (int k = 0; k < 6; ++k)
    s[static_cast<std::size_t>(k)] = D::variable(si[static_cast<std::size_t>(k)], k);
  const D nn = s[0] * s[1] - s[2] * s[2];
  const D inv_nn = chain(nn, 1.0 / nn.v, -1.0 / (nn.v * nn.v), 2.0 / (nn.v * nn.v * nn.v));
  const double r = 1.0 / std::sqrt(nn.v);
  const D inv_norm = chain(nn, r, -0.5 * r * r * r, 0.75 * r * r * r * r * r);
  const D distance = s[5] * inv_norm;
  const D l1 = (s[3] * s[1] - s[4] * s[2]) * inv_nn;
  const D l2 = (s[4] * s[0] - s[3] * s[2]) * inv_nn;
  const D l0 = D::constant(1.0) - l1 - l2;
  // P(d) = k/3 (margin - d)^3: dP/dd = -k (margin - d)^2, d2P/dd2 = 2 k (margin - d).
  const double u = margin - distance.v;
  const D penalty =
      chain(distance, stiffness / 3.0 * u * u * u, -stiffness * u * u, 2.0 * stiffness * u);
  return penalty * (blend(l0, beta) * blend(l1, beta) * blend(l2, beta));
}

}  // namespace

SelfContactEnergy::SelfContactEnergy(const Eigen::MatrixXd& rest_nodes,
                                     const std::vector<FacingSurfaces>& surfaces,
                                     double youngs_modulus, const ContactOptions& options) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("self_contact: " + error);
  if (!(youngs_modulus > 0.0)) throw InputError("self_contact: Young's modulus must be > 0 Pa");
  const auto n = static_cast<int>(rest_nodes.rows());
  double edge_sum = 0.0;
  int edges = 0;
  for (const FacingSurfaces& s : surfaces)
    for (const Eigen::MatrixXi* t : {&s.first, &s.second})
      for (Eigen::Index f = 0; f < t->rows(); ++f)
        for (int k = 0; k < 3; ++k) {
          const int u = (*t)(f, k), v = (*t)(f, (k + 1) % 3);
          if (u < 0 || u >= n || v < 0 || v >= n)
            throw InputError("self_contact: " + s.name + " has a node index outside [0, " +
                             std::to_string(n) + ")");
          edge_sum += (rest_nodes.row(u) - rest_nodes.row(v)).norm();
          ++edges;
        }
  if (edges == 0) return;  // nothing can touch
  m_edge_length = edge_sum / edges;
  m_margin = options.margin_scale * m_edge_length;
  m_stiffness = options.stiffness_scale * youngs_modulus / options.margin_scale;

  for (const FacingSurfaces& s : surfaces) {
    for (const auto& [from, to] :
         {std::pair{&s.first, &s.second}, std::pair{&s.second, &s.first}}) {
      std::set<int> nodes;
      for (Eigen::Index f = 0; f < from->rows(); ++f)
        for (int k = 0; k < 3; ++k) nodes.insert((*from)(f, k));
      for (int node : nodes)
        for (Eigen::Index f = 0; f < to->rows(); ++f) {
          const std::array<int, 4> pair = {node, (*to)(f, 0), (*to)(f, 1), (*to)(f, 2)};
          if (node == pair[1] || node == pair[2] || node == pair[3]) continue;
          double x[12];
          for (int a = 0; a < 4; ++a)
            for (int c = 0; c < 3; ++c)
              x[3 * a + c] = rest_nodes(pair[static_cast<std::size_t>(a)], c);
          // Near an apex the faces are closer than the margin at rest and meet inside the
          // material: those pairs are the elastic body's business, not contact's.
          if (!(pair_geometry(x).distance >= 2.0 * m_margin)) continue;
          m_pairs.insert(m_pairs.end(), pair.begin(), pair.end());
        }
    }
  }
}

double SelfContactEnergy::element_eval(int /*e*/, const double* x, double* gradient,
                                       double* hessian, bool project_psd) const {
  const PairGeometry geometry = pair_geometry(x);
  const double beta = kBlend;
  const bool active =
      geometry
          .distance<m_margin&& * std::min_element(geometry.lambda.begin(), geometry.lambda.end())> -
      beta;
  if (!active) {
    if (gradient) std::fill(gradient, gradient + 12, 0.0);
    if (hessian) std::fill(hessian, hessian + 144, 0.0);
    return 0.0;
  }
  const double overlap = m_margin - geometry.distance;
  if (!gradient && !hessian) {
    double w = 1.0;
    for (double l : geometry.lambda) w *= blend_value(l, beta);
    return m_stiffness / 3.0 * overlap * overlap * overlap * w;
  }
  // The energy differentiated forward in the pair's six invariants (first order only when no
  // Hessian is asked for), then chained to the 12 coordinates.
  const NodeTriangleInvariants si = node_triangle_invariants(x);
  if (!hessian) {
    const auto energy = pair_energy<Dual1<6>>(si, m_margin, m_stiffness, beta);
    node_triangle_chain(x, energy.g, Eigen::Matrix<double, 6, 6>::Zero(), gradient, nullptr);
    return energy.v;
  }
  const auto energy = pair_energy<Dual2<6>>(si, m_margin, m_stiffness, beta);
  node_triangle_chain(x, energy.g, 0.5 * (energy.h + energy.h.transpose()), gradient, hessian);
  if (project_psd) {
    Eigen::Map<Eigen::Matrix<double, 12, 12>> h(hessian);
    h = psd_projected<12>(h);
  }
  return energy.v;
}

namespace {

// Pair E's node and triangle (12 coordinates) at Y.
void gather_pair(const std::vector<int>& pairs, int e, const Eigen::VectorXd& y, double* x) {
  const int* nodes = pairs.data() + 4 * static_cast<std::size_t>(e);
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 3; ++c) x[3 * a + c] = y[3 * nodes[a] + c];
}

}  // namespace

bool SelfContactEnergy::pair_active(int e, const Eigen::VectorXd& y) const {
  double x[12];
  gather_pair(m_pairs, e, y, x);
  if (beyond_margin(x, m_margin)) return false;  // most pairs: no barycentrics needed
  const PairGeometry g = pair_geometry(x);
  return g.distance<m_margin&& * std::min_element(g.lambda.begin(), g.lambda.end())> - kBlend;
}

void SelfContactEnergy::active_elements(const Eigen::VectorXd& y, std::vector<int>& active) const {
  active.clear();
  for (int e = 0; e < num_elements(); ++e)
    if (pair_active(e, y)) active.push_back(e);
}

void SelfContactEnergy::active_elements(const Eigen::VectorXd& y, std::span<const int> candidates,
                                        std::vector<int>& active) const {
  active.clear();
  for (const int e : candidates)
    if (pair_active(e, y)) active.push_back(e);
}

void SelfContactEnergy::near_pairs(const Eigen::VectorXd& y, double distance,
                                   std::vector<int>& near) const {
  near.clear();
  double x[12];
  for (int e = 0; e < num_elements(); ++e) {
    gather_pair(m_pairs, e, y, x);
    const Eigen::Map<const Eigen::Vector3d> p(x), a(x + 3), b(x + 6), c(x + 9);
    const Eigen::Vector3d centre = (a + b + c) / 3.0;
    const double radius = std::sqrt(std::max(
        {(a - centre).squaredNorm(), (b - centre).squaredNorm(), (c - centre).squaredNorm()}));
    // A node behind the triangle's plane (interpenetrated, active however far) is kept too.
    const double side = (p - a).dot((b - a).cross(c - a));
    if (side <= 0.0 || (p - centre).norm() - radius <= distance) near.push_back(e);
  }
}

SelfContactState SelfContactEnergy::state(const Eigen::VectorXd& y) const {
  SelfContactState s;
  s.min_distance = m_margin;
  double x[12];
  for (int e = 0; e < num_elements(); ++e) {
    const auto nodes = element_nodes(e);
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c < 3; ++c) x[3 * a + c] = y[3 * nodes[static_cast<std::size_t>(a)] + c];
    const double energy = element_eval(e, x, nullptr, nullptr, false);
    if (energy > 0.0) {
      ++s.active_pairs;
      s.energy += energy;
      s.min_distance = std::min(s.min_distance, pair_geometry(x).distance);
    }
  }
  return s;
}

}  // namespace softdrone
