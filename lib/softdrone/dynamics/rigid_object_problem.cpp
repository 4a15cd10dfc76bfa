#include "softdrone/dynamics/rigid_object_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

Eigen::SparseMatrix<double> dense_lower_pattern(int n) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) entries.emplace_back(i, j, 0.0);
  Eigen::SparseMatrix<double> p(n, n);
  p.setFromTriplets(entries.begin(), entries.end());
  p.makeCompressed();
  return p;
}

Eigen::SparseMatrix<double> lower_of(const Matrix12d& h,
                                     const Eigen::SparseMatrix<double>& pattern) {
  Eigen::SparseMatrix<double> k = pattern;
  for (int j = 0; j < 12; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(k, j); it; ++it)
      it.valueRef() = h(it.row(), j);
  return k;
}

}  // namespace

RigidObjectProblem::RigidObjectProblem(AffineBody body, const BarrierContactOptions& contact,
                                       double ground_height)
    : m_body(std::move(body)), m_contact(contact), m_ground(ground_height) {
  std::string error;
  if (!m_body.is_valid(&error)) throw InputError("object: " + error);
  if (!m_contact.is_valid(&error)) throw InputError("contact: " + error);
  m_supports = m_body.shape.support_samples();
  m_pattern = dense_lower_pattern(12);
  m_noise = 1e-15 * m_body.mass * 9.81 * m_body.shape.circumradius();
}

Eigen::SparseMatrix<double> RigidObjectProblem::mass_lower() const {
  return lower_of(m_body.mass_matrix(), m_pattern);
}

int RigidObjectProblem::num_supports() const {
  return m_body.shape.kind == ShapeKind::sphere ? 1 : static_cast<int>(m_supports.size());
}

double RigidObjectProblem::gap(int k, const Vector12d& q, Vector12d* g, Matrix12d* h) const {
  if (g) g->setZero();
  if (h) h->setZero();
  if (m_body.shape.kind != ShapeKind::sphere) {
    // e_z . (p + A X): linear in q.
    const Eigen::Vector3d& x = m_supports[static_cast<std::size_t>(k)];
    if (g) *g = affine_point_jacobian(x).row(2).transpose();
    return affine_point(q, x).z() - m_ground;
  }
  // The lowest point of the ellipsoid p + A (r S^2): p_z - r |w|, w = A^T e_z = (a_0z, a_1z, a_2z).
  const double r = m_body.shape.dimensions.x();
  const Eigen::Vector3d w(q[5], q[8], q[11]);
  const double wn = w.norm();
  const int at[3] = {5, 8, 11};
  if (g) {
    (*g)[2] = 1.0;
    for (int i = 0; i < 3; ++i) (*g)[at[i]] = -r * w[i] / wn;
  }
  if (h)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        (*h)(at[i], at[j]) = -r * ((i == j ? 1.0 : 0.0) / wn - w[i] * w[j] / (wn * wn * wn));
  return q[2] - m_ground - r * wn;
}

std::vector<double> RigidObjectProblem::ground_gaps(const Vector12d& q) const {
  std::vector<double> gaps;
  for (int k = 0; k < num_supports(); ++k) gaps.push_back(gap(k, q, nullptr, nullptr));
  return gaps;
}

double RigidObjectProblem::ground_force(const Vector12d& q) const {
  double force = 0.0;
  for (const double d : ground_gaps(q)) force += -contact_barrier(d, m_contact).first;
  return force;
}

bool RigidObjectProblem::admissible(const Eigen::VectorXd& q) const {
  for (const double d : ground_gaps(q))
    if (!(d > 0.0)) return false;
  return true;
}

void RigidObjectProblem::lag_friction(const Vector12d& q_n, double h) {
  m_friction.clear();
  m_friction_eps = m_contact.slip_velocity * h;
  if (m_contact.friction <= 0.0) return;
  for (int k = 0; k < num_supports(); ++k) {
    const double d = gap(k, q_n, nullptr, nullptr);
    if (d >= m_contact.distance) continue;
    FrictionContact c;
    if (m_body.shape.kind == ShapeKind::sphere) {
      // The material point at the bottom of the sphere now: X = -r A^T e_z / |A^T e_z|.
      const double r = m_body.shape.dimensions.x();
      const Eigen::Vector3d w(q_n[5], q_n[8], q_n[11]);
      c.body_point = -r * w / w.norm();
    } else {
      c.body_point = m_supports[static_cast<std::size_t>(k)];
    }
    c.start = affine_point(q_n, c.body_point);
    c.mu_lambda = m_contact.friction * -contact_barrier(d, m_contact).first;
    m_friction.push_back(c);
  }
}

double RigidObjectProblem::evaluate(const Eigen::VectorXd& qx, Eigen::VectorXd* g, Matrix12d* h,
                                    bool project_psd) const {
  const Vector12d q = qx;
  Vector12d grad = Vector12d::Zero(), gk;
  Matrix12d hess = Matrix12d::Zero(), hk;
  double e = m_body.orthogonality_energy(q, g ? grad.data() : nullptr, h ? hess.data() : nullptr,
                                         project_psd);
  double magnitude = std::abs(e);
  // Gravity, relative to the ground plane's height (a constant shift, small for round-off).
  const double weight_energy = -m_body.mass * m_gravity.dot(q.head<3>());
  e += weight_energy;
  magnitude += std::abs(weight_energy);
  if (g) grad.head<3>() -= m_body.mass * m_gravity;
  for (int k = 0; k < num_supports(); ++k) {
    const double d = gap(k, q, g || h ? &gk : nullptr, h ? &hk : nullptr);
    const BarrierTerms b = contact_barrier(d, m_contact);
    if (!std::isfinite(b.value)) {
      m_magnitude = magnitude;
      return std::numeric_limits<double>::infinity();
    }
    if (b.value == 0.0 && b.first == 0.0) continue;
    e += b.value;
    magnitude += std::abs(b.value);
    if (g) grad += b.first * gk;
    // b'' >= 0 and b' <= 0 with a concave gap (the sphere's) or a linear one: PSD as it is.
    if (h) hess += b.second * gk * gk.transpose() + b.first * hk;
  }
  // Friction in the ground's tangent plane (x, y).
  for (const FrictionContact& c : m_friction) {
    const Eigen::Matrix<double, 3, 12> j = affine_point_jacobian(c.body_point);
    const Eigen::Vector2d u = (affine_point(q, c.body_point) - c.start).head<2>();
    Eigen::Vector2d gu;
    Eigen::Matrix2d hu;
    const double f =
        friction_potential(u, c.mu_lambda, m_friction_eps, g ? &gu : nullptr, h ? &hu : nullptr);
    e += f;
    magnitude += std::abs(f);
    if (g) grad += j.topRows<2>().transpose() * gu;
    if (h) hess += j.topRows<2>().transpose() * hu * j.topRows<2>();
  }
  if (g) *g = grad;
  if (h) *h = hess;
  m_magnitude = magnitude;
  return e;
}

double RigidObjectProblem::gradient(const Eigen::VectorXd& q, Eigen::VectorXd& g) const {
  g.resize(12);
  return evaluate(q, &g, nullptr, false);
}

void RigidObjectProblem::hessian(const Eigen::VectorXd& q, bool project_psd, bool,
                                 LowRankHessian& h) const {
  Matrix12d full;
  evaluate(q, nullptr, &full, project_psd);
  h.k = lower_of(full, m_pattern);
  h.u.resize(12, 0);
  h.d.resize(0);
}

double RigidObjectProblem::load_scale(const Eigen::VectorXd& q) const {
  double largest = m_body.mass * m_gravity.norm();
  for (const double d : ground_gaps(q))
    largest = std::max(largest, -contact_barrier(d, m_contact).first);
  return largest;
}

double RigidObjectProblem::max_step_fraction(const Eigen::VectorXd& q,
                                             const Eigen::VectorXd& step) const {
  // Linear gaps move linearly; the sphere's is concave along the step, so the chord through
  // its end values bounds it from below: the same filter is conservative for both.
  double t = 1.0;
  const std::vector<double> d0 = ground_gaps(q), d1 = ground_gaps(q + step);
  for (std::size_t k = 0; k < d0.size(); ++k) t = std::min(t, gap_step_fraction(d0[k], d1[k]));
  return t;
}

}  // namespace softdrone
