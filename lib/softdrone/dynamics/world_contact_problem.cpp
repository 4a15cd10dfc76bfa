#include "softdrone/dynamics/world_contact_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "softdrone/fem/dual2.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kAdvancementIterations = 50;

// Two unit tangents completing the unit normal N.
Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Matrix<double, 3, 2> t;
  t.col(0) = (a - n * n.dot(a)).normalized();
  t.col(1) = n.cross(t.col(0));
  return t;
}

// The body-frame point A^T (x - p) the object's gap is measured at.
Eigen::Vector3d body_frame_point(const Eigen::Vector3d& x, const Vector12d& q) {
  const Eigen::Vector3d d = x - q.head<3>();
  return {q.segment<3>(3).dot(d), q.segment<3>(6).dot(d), q.segment<3>(9).dot(d)};
}

}  // namespace

WorldContactProblem::WorldContactProblem(const NewtonProblem& soft, const ContactNodeMap& nodes,
                                         RigidObjectProblem& object,
                                         const BarrierContactOptions& object_contact,
                                         const BarrierContactOptions& ground_contact,
                                         double ground_height)
    : m_soft(soft),
      m_nodes(nodes),
      m_object(object),
      m_object_contact(object_contact),
      m_ground_contact(ground_contact),
      m_ground(ground_height) {
  std::string error;
  if (!object_contact.is_valid(&error)) throw InputError("contact with the object: " + error);
  if (!ground_contact.is_valid(&error)) throw InputError("contact with the ground: " + error);
  m_is_candidate.assign(static_cast<std::size_t>(nodes.num_nodes()), 0);
  m_candidate_column.assign(static_cast<std::size_t>(soft.num_dofs()), 0);
}

double WorldContactProblem::object_gap(const Eigen::Vector3d& x, const Vector12d& q,
                                       Eigen::Matrix<double, 15, 1>* g,
                                       Eigen::Matrix<double, 15, 15>* h) const {
  if (!g && !h) return shape_signed_distance(m_object.body().shape, body_frame_point(x, q));
  // Variables: x (0-2), p (3-5), a_0, a_1, a_2 (6-14); X_j = a_j . (x - p).
  DualPoint<15> xd, pd;
  for (std::size_t k = 0; k < 3; ++k) {
    xd[k] = Dual2<15>::variable(x[static_cast<Eigen::Index>(k)], static_cast<int>(k));
    pd[k] = Dual2<15>::variable(q[static_cast<Eigen::Index>(k)], static_cast<int>(3 + k));
  }
  const DualPoint<15> r = sub(xd, pd);
  DualPoint<15> body;
  for (int j = 0; j < 3; ++j) {
    DualPoint<15> a;
    for (int k = 0; k < 3; ++k)
      a[static_cast<std::size_t>(k)] = Dual2<15>::variable(q[3 + 3 * j + k], 6 + 3 * j + k);
    body[static_cast<std::size_t>(j)] = dot(a, r);
  }
  const Dual2<15> d = shape_signed_distance<15>(m_object.body().shape, body);
  if (g) *g = d.g;
  if (h) *h = 0.5 * (d.h + d.h.transpose());
  return d.v;
}

bool WorldContactProblem::near_object(const Eigen::Vector3d& x, const Vector12d& q,
                                      double margin) const {
  const double reach = 1.01 * m_object.body().shape.circumradius() + m_object_contact.distance;
  return (x - q.head<3>()).norm() <= reach + margin;
}

std::vector<int> WorldContactProblem::coupled_unknowns(int i) const {
  std::vector<int> u = m_nodes.unknowns(i);
  for (int k = 0; k < 12; ++k) u.push_back(m_soft.num_dofs() + k);
  return u;
}

double WorldContactProblem::contact_terms(const Eigen::VectorXd& y, Eigen::VectorXd* g,
                                          const HessianSink* add, bool project_psd) const {
  const int n = m_soft.num_dofs();
  const Vector12d q = y.tail<12>();
  double e = 0.0, magnitude = 0.0;
  Eigen::Matrix<double, 15, 1> g15;
  Eigen::Matrix<double, 15, 15> h15;
  // The chain from (x, q) to (the node's unknowns, q).
  auto chain15 = [&](const Eigen::MatrixXd& j) {
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(15, j.cols() + 12);
    c.topLeftCorner(3, j.cols()) = j;
    c.bottomRightCorner<12, 12>().setIdentity();
    return c;
  };
  auto scatter_gradient = [&](const std::vector<int>& unknowns, const Eigen::VectorXd& local) {
    for (std::size_t a = 0; a < unknowns.size(); ++a)
      (*g)[unknowns[a]] += local[static_cast<Eigen::Index>(a)];
  };
  for (const int i : nodes_in_reach(y)) {
    const Eigen::Vector3d x = m_nodes.position(i, y);
    const std::vector<int>& cols = m_nodes.unknowns(i);
    const Eigen::MatrixXd& j = m_nodes.jacobian(i);
    // The ground: the gap x_z - height.
    const BarrierTerms bg = contact_barrier(x.z() - m_ground, m_ground_contact);
    if (!std::isfinite(bg.value)) {
      m_magnitude = magnitude;
      return kInfinity;
    }
    if (bg.first != 0.0) {
      e += bg.value;
      magnitude += std::abs(bg.value);
      if (g) scatter_gradient(cols, bg.first * j.row(2).transpose());
      if (add) (*add)(cols, bg.second * j.row(2).transpose() * j.row(2));
    }
    // The object.
    if (!near_object(x, q, 0.0)) continue;
    const double d = object_gap(x, q, g || add ? &g15 : nullptr, add ? &h15 : nullptr);
    if (!(d > 0.0)) {
      m_magnitude = magnitude;
      return kInfinity;
    }
    if (d >= m_object_contact.distance) continue;
    const BarrierTerms b = contact_barrier(d, m_object_contact);
    e += b.value;
    magnitude += std::abs(b.value);
    if (!g && !add) continue;
    const Eigen::MatrixXd c = chain15(j);
    const std::vector<int> unknowns = coupled_unknowns(i);
    if (g) scatter_gradient(unknowns, c.transpose() * (b.first * g15));
    if (add) {
      Eigen::Matrix<double, 15, 15> local = b.second * g15 * g15.transpose() + b.first * h15;
      if (project_psd) local = psd_projected<15>(local);
      (*add)(unknowns, c.transpose() * local * c);
    }
  }
  // Lagged friction: the tangential displacement over the step of the node relative to the
  // object's contact point (or to the ground).
  for (const Friction& f : m_friction) {
    const Eigen::Vector3d x = m_nodes.position(f.node, y);
    const Eigen::MatrixXd& j = m_nodes.jacobian(f.node);
    Eigen::Vector3d relative = x - f.node_start;
    if (f.against_object) relative -= affine_point(q, f.body_point) - f.object_start;
    const Eigen::Vector2d u = f.tangents.transpose() * relative;
    Eigen::Vector2d gu;
    Eigen::Matrix2d hu;
    const double fe =
        friction_potential(u, f.mu_lambda, f.eps, g ? &gu : nullptr, add ? &hu : nullptr);
    e += fe;
    magnitude += std::abs(fe);
    if (!g && !add) continue;
    if (f.against_object) {
      Eigen::Matrix<double, 2, 15> map;
      map.leftCols<3>() = f.tangents.transpose();
      map.rightCols<12>() = -f.tangents.transpose() * affine_point_jacobian(f.body_point);
      const Eigen::MatrixXd c = map * chain15(j);
      const std::vector<int> unknowns = coupled_unknowns(f.node);
      if (g) scatter_gradient(unknowns, c.transpose() * gu);
      if (add) (*add)(unknowns, c.transpose() * hu * c);
    } else {
      const Eigen::MatrixXd c = f.tangents.transpose() * j;
      if (g) scatter_gradient(m_nodes.unknowns(f.node), c.transpose() * gu);
      if (add) (*add)(m_nodes.unknowns(f.node), c.transpose() * hu * c);
    }
  }
  (void)n;
  m_magnitude = magnitude;
  return e;
}

double WorldContactProblem::energy(const Eigen::VectorXd& y) const {
  const int n = m_soft.num_dofs();
  const double es = m_soft.energy(y.head(n));
  const double ms = m_soft.last_energy_magnitude();
  if (!std::isfinite(es)) return es;
  const double eo = m_object.energy(y.tail<12>());
  const double mo = m_object.last_energy_magnitude();
  if (!std::isfinite(eo)) return eo;
  const double ec = contact_terms(y, nullptr, nullptr, false);
  m_magnitude += ms + mo;
  return es + eo + ec;
}

double WorldContactProblem::gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const {
  const int n = m_soft.num_dofs();
  g.resize(num_dofs());
  Eigen::VectorXd gs, go;
  const double es = m_soft.gradient(y.head(n), gs);
  const double ms = m_soft.last_energy_magnitude();
  const double eo = m_object.gradient(y.tail<12>(), go);
  const double mo = m_object.last_energy_magnitude();
  g.head(n) = gs;
  g.tail<12>() = go;
  if (!std::isfinite(es) || !std::isfinite(eo)) return kInfinity;
  const double ec = contact_terms(y, &g, nullptr, false);
  m_magnitude += ms + mo;
  return es + eo + ec;
}

bool WorldContactProblem::admissible(const Eigen::VectorXd& y) const {
  if (!m_soft.admissible(y.head(m_soft.num_dofs())) || !m_object.admissible(y.tail<12>()))
    return false;
  return std::isfinite(contact_terms(y, nullptr, nullptr, false));
}

void WorldContactProblem::widen_candidates(const Eigen::VectorXd& y, double margin) const {
  const Vector12d q = y.tail<12>();
  bool widened = false;
  for (int i = 0; i < m_nodes.num_nodes(); ++i) {
    if (m_is_candidate[static_cast<std::size_t>(i)] ||
        !near_object(m_nodes.position(i, y), q, margin))
      continue;
    m_is_candidate[static_cast<std::size_t>(i)] = 1;
    for (const int c : m_nodes.unknowns(i)) m_candidate_column[static_cast<std::size_t>(c)] = 1;
    widened = true;
  }
  if (widened) ++m_version;
}

void WorldContactProblem::prepare(const Eigen::VectorXd& initial) const {
  m_soft.prepare(initial.head(m_soft.num_dofs()));
  widen_candidates(initial, m_margin);
}

void WorldContactProblem::begin_step(const Eigen::VectorXd& y_n, const Eigen::VectorXd& v_n,
                                     double h) {
  const Vector12d q = y_n.tail<12>(), qdot = v_n.tail<12>();
  m_object.lag_friction(q, h);
  // Candidates: within the distance the fastest node and the object may close in two steps.
  double fastest = 0.0;
  for (int i = 0; i < m_nodes.num_nodes(); ++i) {
    const Eigen::Vector3d v =
        m_nodes.position(i, v_n) - m_nodes.position(i, Eigen::VectorXd::Zero(v_n.size()));
    fastest = std::max(fastest, v.norm());
  }
  fastest += qdot.head<3>().norm() + qdot.tail<9>().norm() * m_object.body().shape.circumradius();
  m_margin = 0.01 + 2.0 * h * fastest;
  widen_candidates(y_n, m_margin);

  m_friction.clear();
  for (int i = 0; i < m_nodes.num_nodes(); ++i) {
    const Eigen::Vector3d x = m_nodes.position(i, y_n);
    const double dg = x.z() - m_ground;
    if (m_ground_contact.friction > 0.0 && dg < m_ground_contact.distance) {
      Friction f;
      f.node = i;
      f.node_start = x;
      f.tangents.col(0) = Eigen::Vector3d::UnitX();
      f.tangents.col(1) = Eigen::Vector3d::UnitY();
      f.mu_lambda = m_ground_contact.friction * -contact_barrier(dg, m_ground_contact).first;
      f.eps = m_ground_contact.slip_velocity * h;
      m_friction.push_back(f);
    }
    if (m_object_contact.friction <= 0.0 || !near_object(x, q, 0.0)) continue;
    const double d = object_gap(x, q, nullptr, nullptr);
    if (!(d > 0.0) || d >= m_object_contact.distance) continue;
    // The closest surface point X - d grad(sdf) in the body frame; its normal in the world.
    const Eigen::Vector3d body = body_frame_point(x, q);
    DualPoint<3> bd;
    for (int k = 0; k < 3; ++k) bd[static_cast<std::size_t>(k)] = Dual2<3>::variable(body[k], k);
    const Eigen::Vector3d normal_body = shape_signed_distance<3>(m_object.body().shape, bd).g;
    Friction f;
    f.node = i;
    f.against_object = true;
    f.body_point = body - d * normal_body;
    f.node_start = x;
    f.object_start = affine_point(q, f.body_point);
    const Eigen::Vector3d normal =
        (q.segment<3>(3) * normal_body.x() + q.segment<3>(6) * normal_body.y() +
         q.segment<3>(9) * normal_body.z())
            .normalized();
    f.tangents = tangent_basis(normal);
    f.mu_lambda = m_object_contact.friction * -contact_barrier(d, m_object_contact).first;
    f.eps = m_object_contact.slip_velocity * h;
    m_friction.push_back(f);
  }
}

const WorldContactProblem::Pattern& WorldContactProblem::pattern(bool low_rank) const {
  Pattern& p = m_patterns[low_rank ? 1 : 0];
  if (p.version == pattern_version()) return p;
  const Eigen::SparseMatrix<double>& s = m_soft.hessian_pattern(low_rank);
  const int n = m_soft.num_dofs(), total = n + 12;
  std::vector<int> outer(static_cast<std::size_t>(total) + 1, 0), inner;
  inner.reserve(static_cast<std::size_t>(s.nonZeros()) + 12 * static_cast<std::size_t>(n) / 8 + 78);
  p.soft_positions.assign(static_cast<std::size_t>(s.nonZeros()), 0);
  for (int c = 0; c < n; ++c) {
    for (int k = s.outerIndexPtr()[c]; k < s.outerIndexPtr()[c + 1]; ++k) {
      p.soft_positions[static_cast<std::size_t>(k)] = static_cast<int>(inner.size());
      inner.push_back(s.innerIndexPtr()[k]);
    }
    if (m_candidate_column[static_cast<std::size_t>(c)])
      for (int r = 0; r < 12; ++r) inner.push_back(n + r);
    outer[static_cast<std::size_t>(c) + 1] = static_cast<int>(inner.size());
  }
  for (int c = n; c < total; ++c) {
    for (int r = c; r < total; ++r) inner.push_back(r);
    outer[static_cast<std::size_t>(c) + 1] = static_cast<int>(inner.size());
  }
  const std::vector<double> values(inner.size(), 0.0);
  p.matrix = Eigen::Map<const Eigen::SparseMatrix<double>>(
      total, total, static_cast<Eigen::Index>(inner.size()), outer.data(), inner.data(),
      values.data());
  p.matrix.makeCompressed();
  p.version = pattern_version();
  return p;
}

const Eigen::SparseMatrix<double>& WorldContactProblem::hessian_pattern(bool low_rank) const {
  return pattern(low_rank).matrix;
}

void WorldContactProblem::hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
                                  LowRankHessian& h) const {
  const int n = m_soft.num_dofs();
  const Pattern& p = pattern(low_rank);
  LowRankHessian hs, ho;
  m_soft.hessian(y.head(n), project_psd, low_rank, hs);
  m_object.hessian(y.tail<12>(), project_psd, false, ho);
  if (hs.k.nonZeros() != static_cast<Eigen::Index>(p.soft_positions.size()))
    throw ComputationError("world contact: the soft model's Hessian is off its pattern");
  h.k = p.matrix;
  double* values = h.k.valuePtr();
  for (std::size_t k = 0; k < p.soft_positions.size(); ++k)
    values[p.soft_positions[k]] = hs.k.valuePtr()[k];
  const int* outer = h.k.outerIndexPtr();
  const int* inner = h.k.innerIndexPtr();
  // Position of (row, col), row >= col, in the values; -1 if the pattern lacks it.
  auto at = [&](int row, int col) {
    const int* begin = inner + outer[col];
    const int* end = inner + outer[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    return it != end && *it == row ? static_cast<int>(it - inner) : -1;
  };
  for (int c = 0; c < 12; ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(ho.k, c); it; ++it)
      values[at(n + static_cast<int>(it.row()), n + c)] += it.value();
  const HessianSink add = [&](const std::vector<int>& unknowns, const Eigen::MatrixXd& local) {
    for (std::size_t a = 0; a < unknowns.size(); ++a)
      for (std::size_t b = 0; b < unknowns.size(); ++b) {
        const int row = unknowns[a], col = unknowns[b];
        if (row < col) continue;
        const int k = at(row, col);
        if (k >= 0) values[k] += local(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
      }
  };
  contact_terms(y, nullptr, &add, project_psd);
  h.u = Eigen::MatrixXd::Zero(num_dofs(), hs.u.cols());
  h.u.topRows(n) = hs.u;
  h.d = hs.d;
}

double WorldContactProblem::load_scale(const Eigen::VectorXd& y) const {
  WorldContactReport r;  // the largest contact force: the nodes in reach suffice
  for (const int i : nodes_in_reach(y)) add_node_report(i, y, r);
  return std::max({m_soft.load_scale(y.head(m_soft.num_dofs())), m_object.load_scale(y.tail<12>()),
                   r.max_contact_force});
}

bool WorldContactProblem::within_reach_reference(const Eigen::VectorXd& y) const {
  const Eigen::VectorXd& ref = m_reach.reference;
  if (ref.size() != y.size() || m_reach.frame_version != m_nodes.frame_version()) return false;
  const double object = (y.tail<12>().head<3>() - ref.tail<12>().head<3>()).norm();
  return object + m_nodes.motion_bound(y, ref) <= kReachSlack;
}

const std::vector<int>& WorldContactProblem::nodes_in_reach(const Eigen::VectorXd& y) const {
  if (within_reach_reference(y)) return m_reach.nodes;
  // A node left out is more than the slack beyond the object's reach (near_object) and the
  // ground's barrier: after a relative motion below the slack it is still beyond both.
  const Vector12d q = y.tail<12>();
  m_reach.nodes.clear();
  for (int i = 0; i < m_nodes.num_nodes(); ++i) {
    const Eigen::Vector3d x = m_nodes.position(i, y);
    if (x.z() - m_ground < m_ground_contact.distance + kReachSlack ||
        near_object(x, q, kReachSlack))
      m_reach.nodes.push_back(i);
  }
  m_reach.reference = y;
  m_reach.frame_version = m_nodes.frame_version();
  return m_reach.nodes;
}

Eigen::VectorXd WorldContactProblem::with_object_moved(const Eigen::VectorXd& y,
                                                       const Eigen::Isometry3d& motion) const {
  Eigen::VectorXd moved = y;
  moved.tail<12>() = affine_moved(object_coordinates(y), motion);
  return moved;
}

WorldContactReport WorldContactProblem::report(const Eigen::VectorXd& y) const {
  WorldContactReport r;
  r.min_object_gap = kInfinity;
  r.min_ground_gap = kInfinity;
  const Vector12d q = y.tail<12>();
  for (const double d : m_object.ground_gaps(q)) r.min_ground_gap = std::min(r.min_ground_gap, d);
  for (int i = 0; i < m_nodes.num_nodes(); ++i) add_node_report(i, y, r);
  return r;
}

void WorldContactProblem::add_node_report(int i, const Eigen::VectorXd& y,
                                          WorldContactReport& r) const {
  const Vector12d q = y.tail<12>();
  const Eigen::Vector3d x = m_nodes.position(i, y);
  const double dg = x.z() - m_ground;
  r.min_ground_gap = std::min(r.min_ground_gap, dg);
  const double fg = -contact_barrier(dg, m_ground_contact).first;
  if (fg > 0.0) {
    ++r.ground_contacts;
    r.max_contact_force = std::max(r.max_contact_force, fg);
  }
  if (!near_object(x, q, 0.0)) return;
  Eigen::Matrix<double, 15, 1> g15;
  const double d = object_gap(x, q, &g15, nullptr);
  r.min_object_gap = std::min(r.min_object_gap, d);
  const double f = -contact_barrier(d, m_object_contact).first;
  if (f > 0.0) {
    ++r.object_contacts;
    r.max_contact_force = std::max(r.max_contact_force, f);
    // The barrier's force on the object: -dB/dp = f dd/dp.
    r.force_on_object += f * g15.segment<3>(3);
  }
}

Eigen::MatrixXd WorldContactProblem::node_contact_forces(const Eigen::VectorXd& y) const {
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(m_nodes.num_nodes(), 3);
  const Vector12d q = y.tail<12>();
  Eigen::Matrix<double, 15, 1> g15;
  for (int i = 0; i < m_nodes.num_nodes(); ++i) {
    const Eigen::Vector3d x = m_nodes.position(i, y);
    f(i, 2) -= contact_barrier(x.z() - m_ground, m_ground_contact).first;
    if (!near_object(x, q, 0.0)) continue;
    const double d = object_gap(x, q, &g15, nullptr);
    f.row(i) -= contact_barrier(d, m_object_contact).first * g15.head<3>().transpose();
  }
  for (const Friction& c : m_friction) {
    const Eigen::Vector3d x = m_nodes.position(c.node, y);
    Eigen::Vector3d relative = x - c.node_start;
    if (c.against_object) relative -= affine_point(q, c.body_point) - c.object_start;
    Eigen::Vector2d gu;
    friction_potential(c.tangents.transpose() * relative, c.mu_lambda, c.eps, &gu, nullptr);
    f.row(c.node) -= (c.tangents * gu).transpose();
  }
  return f;
}

double WorldContactProblem::object_step_fraction(int i, const Eigen::VectorXd& y,
                                                 const Eigen::VectorXd& step) const {
  const Eigen::Vector3d x0 = m_nodes.position(i, y);
  const Eigen::Vector3d dx = m_nodes.position(i, y + step) - x0;
  const Vector12d q0 = y.tail<12>(), dq = step.tail<12>();
  const double d0 = object_gap(x0, q0, nullptr, nullptr);
  if (!(d0 > 0.0)) return 1.0;  // not admissible anyway
  // |d'(t)| <= |dA|_F |x - p| + |A|_F |dx - dp| along the path (the gap is 1-Lipschitz in
  // the body-frame point A^T (x - p)).
  const Eigen::Vector3d relative = dx - dq.head<3>();
  const double da = dq.tail<9>().norm(), a = q0.tail<9>().norm();
  const double bound =
      da * ((x0 - q0.head<3>()).norm() + relative.norm()) + (a + da) * relative.norm();
  if (!(bound > 0.0)) return 1.0;
  const double target = 0.1 * d0;
  double t = 0.0, d = d0;
  for (int k = 0; k < kAdvancementIterations; ++k) {
    t += (d - target) / bound;
    if (t >= 1.0) return 1.0;
    d = object_gap(x0 + t * dx, q0 + t * dq, nullptr, nullptr);
    if (d <= target * 1.0001) return t;
  }
  return t;
}

double WorldContactProblem::max_step_fraction(const Eigen::VectorXd& y,
                                              const Eigen::VectorXd& step) const {
  const int n = m_soft.num_dofs();
  double t = std::min(m_soft.max_step_fraction(y.head(n), step.head(n)),
                      m_object.max_step_fraction(y.tail<12>(), step.tail<12>()));
  const Vector12d q0 = y.tail<12>(), dq = step.tail<12>();
  const double object_motion =
      dq.head<3>().norm() + dq.tail<9>().norm() * m_object.body().shape.circumradius();
  const Eigen::VectorXd end = y + step;
  auto limit = [&](int i) {
    const Eigen::Vector3d x0 = m_nodes.position(i, y), x1 = m_nodes.position(i, end);
    t = std::min(t, gap_step_fraction(x0.z() - m_ground, x1.z() - m_ground));
    if (near_object(x0, q0, (x1 - x0).norm() + object_motion))
      t = std::min(t, object_step_fraction(i, y, step));
  };
  // The nodes out of reach at both ends stay out along the straight path (positions are affine
  // in the unknowns, so the motion bound is convex): they can meet neither the object nor the
  // ground's barrier.
  const std::vector<int>& near = nodes_in_reach(y);
  if (within_reach_reference(end))
    for (const int i : near) limit(i);
  else
    for (int i = 0; i < m_nodes.num_nodes(); ++i) limit(i);
  return t;
}

Eigen::SparseMatrix<double> WorldContactProblem::mass_lower(
    const Eigen::SparseMatrix<double>& soft_mass) const {
  const int n = m_soft.num_dofs();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(soft_mass.nonZeros()) + 78);
  for (Eigen::Index c = 0; c < soft_mass.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(soft_mass, c); it; ++it)
      entries.emplace_back(it.row(), it.col(), it.value());
  const Eigen::SparseMatrix<double> object_mass = m_object.mass_lower();
  for (Eigen::Index c = 0; c < 12; ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(object_mass, c); it; ++it)
      entries.emplace_back(n + it.row(), n + it.col(), it.value());
  Eigen::SparseMatrix<double> m(num_dofs(), num_dofs());
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

}  // namespace softdrone
