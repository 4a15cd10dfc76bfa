#include "softdrone/dynamics/incremental_potential.hpp"

#include <algorithm>
#include <cmath>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

const char* to_string(TimeScheme scheme) {
  switch (scheme) {
    case TimeScheme::backward_euler:
      return "backward_euler";
    case TimeScheme::bdf2:
      return "bdf2";
  }
  return "unknown";
}

TimeScheme time_scheme_from_string(const std::string& name, const std::string& field) {
  if (name == "backward_euler") return TimeScheme::backward_euler;
  if (name == "bdf2") return TimeScheme::bdf2;
  throw InputError(field + ": unknown time scheme \"" + name +
                   "\" (allowed: \"backward_euler\", \"bdf2\")");
}

bool TimeIntegrationOptions::is_valid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(rayleigh_mass >= 0.0) || !std::isfinite(rayleigh_mass))
    return fail("rayleigh_mass must be >= 0 and finite (1/s)");
  if (!(rayleigh_stiffness >= 0.0) || !std::isfinite(rayleigh_stiffness))
    return fail("rayleigh_stiffness must be >= 0 and finite (s)");
  return true;
}

IncrementalPotential::IncrementalPotential(const NewtonProblem& inner,
                                           Eigen::SparseMatrix<double> mass_lower,
                                           const TimeIntegrationOptions& options)
    : m_inner(inner), m_mass(std::move(mass_lower)), m_options(options) {
  std::string error;
  if (!options.is_valid(&error)) throw InputError("time integration: " + error);
  const Eigen::Index n = inner.num_dofs();
  if (m_mass.rows() != n || m_mass.cols() != n)
    throw InputError("incremental potential: the mass matrix is " + std::to_string(m_mass.rows()) +
                     " by " + std::to_string(m_mass.cols()) + " for a model of " +
                     std::to_string(n) + " unknowns");
  m_mass.makeCompressed();
}

void IncrementalPotential::begin_step(double h, const MotionState& current,
                                      const MotionState* previous, const Eigen::VectorXd& external,
                                      const Eigen::VectorXd& frame_velocity) {
  const Eigen::Index n = num_dofs();
  if (!(h > 0.0) || !std::isfinite(h))
    throw InputError("time step must be positive and finite (s), got " + std::to_string(h));
  if (current.y.size() != n || current.v.size() != n ||
      (previous && (previous->y.size() != n || previous->v.size() != n)) ||
      (external.size() != 0 && external.size() != n) ||
      (frame_velocity.size() != 0 && frame_velocity.size() != n))
    throw InputError("incremental potential: a state or force of the wrong size");
  m_step_scheme = previous && m_options.scheme == TimeScheme::bdf2 ? TimeScheme::bdf2
                                                                   : TimeScheme::backward_euler;
  m_y_n = current.y;
  if (m_step_scheme == TimeScheme::bdf2) {
    const double h_e = 2.0 * h / 3.0;
    m_inertia_weight = 1.0 / (h_e * h_e);
    m_c = 1.5 / h;
    m_y_p = (4.0 * current.y - previous->y) / 3.0;
    m_y_hat = m_y_p + (2.0 * h / 9.0) * (4.0 * current.v - previous->v);
  } else {
    m_inertia_weight = 1.0 / (h * h);
    m_c = 1.0 / h;
    m_y_p = current.y;
    m_y_hat = current.y + h * current.v;
  }
  m_external = external.size() ? external : Eigen::VectorXd::Zero(n);
  m_y_damped = frame_velocity.size() ? Eigen::VectorXd(m_y_p + frame_velocity / m_c) : m_y_p;

  // C = alpha M + beta K_n on the pattern of K (without the tendons' rank-one terms).
  m_damping.resize(0, 0);
  const double alpha = m_options.rayleigh_mass, beta = m_options.rayleigh_stiffness;
  const Eigen::SparseMatrix<double>& damping_mass = m_damping_mass.size() ? m_damping_mass : m_mass;
  if (beta > 0.0) {
    LowRankHessian k;
    m_inner.hessian(current.y, true, true, k);
    m_damping = beta * k.k;
    m_damping.makeCompressed();
    if (alpha > 0.0) {
      PatternMap maps[2];
      // M lies on K's pattern: add it through the map into that pattern.
      const std::vector<int>& at = map_into(damping_mass, true, maps);
      for (std::size_t i = 0; i < at.size(); ++i)
        m_damping.valuePtr()[at[i]] += alpha * damping_mass.valuePtr()[i];
    }
    for (PatternMap& map : m_damping_maps) map.version = -1;
  } else if (alpha > 0.0) {
    m_damping = alpha * damping_mass;
    m_damping.makeCompressed();
    for (PatternMap& map : m_damping_maps) map.version = -1;
  }
}

void IncrementalPotential::set_damping_mass(Eigen::SparseMatrix<double> lower) {
  if (lower.rows() != m_mass.rows() || lower.cols() != m_mass.cols())
    throw InputError("incremental potential: the damping mass matrix is of the wrong size");
  m_damping_mass = std::move(lower);
  m_damping_mass.makeCompressed();
}

const std::vector<int>& IncrementalPotential::map_into(const Eigen::SparseMatrix<double>& from,
                                                       bool low_rank, PatternMap (&maps)[2]) const {
  PatternMap& map = maps[low_rank ? 1 : 0];
  if (map.version == m_inner.pattern_version()) return map.positions;
  const Eigen::SparseMatrix<double>& into = m_inner.hessian_pattern(low_rank);
  if (!into.isCompressed() || into.rows() != from.rows())
    throw ComputationError("incremental potential: the model's Hessian pattern is not usable");
  map.positions.assign(static_cast<std::size_t>(from.nonZeros()), -1);
  std::size_t k = 0;
  for (Eigen::Index j = 0; j < from.outerSize(); ++j) {
    const int* begin = into.innerIndexPtr() + into.outerIndexPtr()[j];
    const int* end = into.innerIndexPtr() + into.outerIndexPtr()[j + 1];
    for (Eigen::SparseMatrix<double>::InnerIterator it(from, j); it; ++it, ++k) {
      const int* at = std::lower_bound(begin, end, static_cast<int>(it.row()));
      if (at == end || *at != it.row())
        throw ComputationError(
            "incremental potential: the mass or damping matrix couples unknowns that the "
            "model's Hessian pattern does not");
      map.positions[k] = static_cast<int>(at - into.innerIndexPtr());
    }
  }
  map.version = m_inner.pattern_version();
  return map.positions;
}

double IncrementalPotential::step_terms(const Eigen::VectorXd& y, Eigen::VectorXd* g) const {
  if (m_y_hat.size() != y.size())
    throw ComputationError("incremental potential: evaluated before begin_step()");
  const Eigen::VectorXd d = y - m_y_hat;
  const Eigen::VectorXd md = m_mass.selfadjointView<Eigen::Lower>() * d;
  double e = 0.5 * m_inertia_weight * d.dot(md);
  if (g) *g += m_inertia_weight * md;
  if (m_damping.nonZeros() > 0) {
    const Eigen::VectorXd dp = y - m_y_damped;
    const Eigen::VectorXd cd = m_damping.selfadjointView<Eigen::Lower>() * dp;
    e += 0.5 * m_c * dp.dot(cd);
    if (g) *g += m_c * cd;
  }
  const double work = m_external.dot(y - m_y_n);
  if (g) *g -= m_external;
  m_magnitude = m_inner.last_energy_magnitude() + std::abs(e) + std::abs(work);
  return e - work;
}

double IncrementalPotential::energy(const Eigen::VectorXd& y) const {
  const double e = m_inner.energy(y);
  if (!std::isfinite(e)) {
    m_magnitude = m_inner.last_energy_magnitude();
    return e;
  }
  return e + step_terms(y, nullptr);
}

double IncrementalPotential::gradient(const Eigen::VectorXd& y, Eigen::VectorXd& g) const {
  const double e = m_inner.gradient(y, g);
  if (!std::isfinite(e)) {
    m_magnitude = m_inner.last_energy_magnitude();
    return e;
  }
  return e + step_terms(y, &g);
}

void IncrementalPotential::hessian(const Eigen::VectorXd& y, bool project_psd, bool low_rank,
                                   LowRankHessian& h) const {
  m_inner.hessian(y, project_psd, low_rank, h);
  if (h.k.nonZeros() != m_inner.hessian_pattern(low_rank).nonZeros())
    throw ComputationError("incremental potential: the model's Hessian is off its pattern");
  const std::vector<int>& mass_at = map_into(m_mass, low_rank, m_mass_maps);
  double* values = h.k.valuePtr();
  for (std::size_t i = 0; i < mass_at.size(); ++i)
    values[mass_at[i]] += m_inertia_weight * m_mass.valuePtr()[i];
  if (m_damping.nonZeros() > 0) {
    const std::vector<int>& damping_at = map_into(m_damping, low_rank, m_damping_maps);
    for (std::size_t i = 0; i < damping_at.size(); ++i)
      values[damping_at[i]] += m_c * m_damping.valuePtr()[i];
  }
}

double IncrementalPotential::load_scale(const Eigen::VectorXd& y) const {
  const Eigen::VectorXd d = y - m_y_hat;
  const Eigen::VectorXd inertia = m_mass.selfadjointView<Eigen::Lower>() * d;
  return std::max({m_inner.load_scale(y), m_inertia_weight * inertia.norm(), m_external.norm()});
}

double IncrementalPotential::kinetic_energy(const Eigen::VectorXd& v) const {
  return 0.5 * v.dot(m_mass.selfadjointView<Eigen::Lower>() * v);
}

Eigen::MatrixXd IncrementalPotential::mass_times(const Eigen::MatrixXd& x) const {
  return m_mass.selfadjointView<Eigen::Lower>() * x;
}

}  // namespace softdrone
