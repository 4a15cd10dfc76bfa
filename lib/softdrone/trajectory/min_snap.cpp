#include "softdrone/trajectory/min_snap.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

constexpr int kCostOrder = 4;  // snap

// k! / (k - d)!: the factor of tau^(k-d) in the d-th derivative of tau^k.
double falling(int k, int d) {
  double f = 1.0;
  for (int i = 0; i < d; ++i) f *= static_cast<double>(k - i);
  return f;
}

// The constant matrices of one normalised segment of degree n.
struct SegmentBasis {
  Eigen::MatrixXd m;      // endpoint derivatives (0..r-1 at tau=0, then at tau=1) = m * c
  Eigen::MatrixXd m_inv;  // c = m_inv * endpoint derivatives
  Eigen::MatrixXd q;      // integral_0^1 (d^4/dtau^4 p)^2 = c^T q c
  Eigen::MatrixXd h;      // the same cost in endpoint derivatives: m_inv^T q m_inv
};

SegmentBasis make_basis(int n) {
  const int r = (n + 1) / 2;
  SegmentBasis b;
  b.m = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (int d = 0; d < r; ++d) {
    b.m(d, d) = falling(d, d);
    for (int k = d; k <= n; ++k) b.m(r + d, k) = falling(k, d);
  }
  b.m_inv = b.m.inverse();
  b.q = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (int i = kCostOrder; i <= n; ++i) {
    for (int j = kCostOrder; j <= n; ++j) {
      b.q(i, j) = falling(i, kCostOrder) * falling(j, kCostOrder) /
                  static_cast<double>(i + j - 2 * kCostOrder + 1);
    }
  }
  b.h = b.m_inv.transpose() * b.q * b.m_inv;
  b.h = 0.5 * (b.h + b.h.transpose());
  return b;
}

const SegmentBasis& basis(int n) {
  // Built once for every supported degree (thread-safe static initialisation).
  static const std::map<int, SegmentBasis> bases = [] {
    std::map<int, SegmentBasis> out;
    for (int degree = 7; degree <= 15; degree += 2) out.emplace(degree, make_basis(degree));
    return out;
  }();
  return bases.at(n);
}

// diag(T^d) for the two ends of a segment of duration T: tau-derivatives = s * t-derivatives.
Eigen::VectorXd end_scaling(int r, double duration) {
  Eigen::VectorXd s(2 * r);
  double p = 1.0;
  for (int d = 0; d < r; ++d) {
    s(d) = p;
    s(r + d) = p;
    p *= duration;
  }
  return s;
}

double cost_scale(double duration) {
  return std::pow(duration, 1 - 2 * kCostOrder);  // dt = T dtau, d/dt = T^-1 d/dtau
}

}  // namespace

void validate_min_snap_problem(const MinSnapProblem& problem) {
  if (problem.degree < 7 || problem.degree > 15 || problem.degree % 2 == 0) {
    throw InputError("", "degree",
                     "must be odd and in [7, 15], got " + std::to_string(problem.degree));
  }
  if (problem.waypoints.size() < 2) {
    throw InputError("", "waypoints",
                     "needs at least 2 waypoints, got " + std::to_string(problem.waypoints.size()));
  }
  const int r = problem.shared_derivatives();
  for (std::size_t i = 0; i < problem.waypoints.size(); ++i) {
    const Waypoint& w = problem.waypoints[i];
    const std::string field = "waypoints[" + std::to_string(i) + "]";
    if (!std::isfinite(w.t)) throw InputError("", field + ".t", "must be finite");
    if (i > 0 && !(w.t > problem.waypoints[i - 1].t)) {
      throw InputError("", field + ".t",
                       "times must increase strictly: " + std::to_string(w.t) +
                           " is not greater than the previous " +
                           std::to_string(problem.waypoints[i - 1].t) +
                           " (repeated points need time between them)");
    }
    if (static_cast<int>(w.fixed.size()) > r) {
      for (std::size_t d = static_cast<std::size_t>(r); d < w.fixed.size(); ++d) {
        for (const auto& value : w.fixed[d]) {
          if (value) {
            throw InputError("", field,
                             "fixes derivative " + std::to_string(d) + ", but degree " +
                                 std::to_string(problem.degree) + " shares only derivatives 0.." +
                                 std::to_string(r - 1));
          }
        }
      }
    }
    for (const auto& row : w.fixed) {
      for (const auto& value : row) {
        if (value && !std::isfinite(*value)) throw InputError("", field, "values must be finite");
      }
    }
  }
}

PiecewisePolynomial::PiecewisePolynomial(std::vector<double> times,
                                         std::vector<Eigen::MatrixXd> coeffs)
    : m_times(std::move(times)), m_coeffs(std::move(coeffs)) {}

Eigen::Vector4d PiecewisePolynomial::evaluate_segment(int segment, double tau, int order) const {
  const Eigen::MatrixXd& c = m_coeffs[static_cast<std::size_t>(segment)];
  const double duration =
      m_times[static_cast<std::size_t>(segment) + 1] - m_times[static_cast<std::size_t>(segment)];
  const int n = static_cast<int>(c.rows()) - 1;
  Eigen::Vector4d out = Eigen::Vector4d::Zero();
  // Horner on the derivative polynomial.
  for (int k = n; k >= order; --k) out = out * tau + falling(k, order) * c.row(k).transpose();
  return out / std::pow(duration, order);
}

Eigen::Vector4d PiecewisePolynomial::evaluate(double t, int order) const {
  if (t < m_times.front() || t > m_times.back()) {
    if (order > 0) return Eigen::Vector4d::Zero();
    t = std::clamp(t, m_times.front(), m_times.back());
  }
  auto it = std::upper_bound(m_times.begin(), m_times.end(), t);
  int segment = static_cast<int>(it - m_times.begin()) - 1;
  segment = std::clamp(segment, 0, segments() - 1);
  const double t0 = m_times[static_cast<std::size_t>(segment)];
  const double t1 = m_times[static_cast<std::size_t>(segment) + 1];
  return evaluate_segment(segment, (t - t0) / (t1 - t0), order);
}

Eigen::Vector4d PiecewisePolynomial::snap_cost_per_output() const {
  const SegmentBasis& b = basis(degree());
  Eigen::Vector4d cost = Eigen::Vector4d::Zero();
  for (int i = 0; i < segments(); ++i) {
    const Eigen::MatrixXd& c = m_coeffs[static_cast<std::size_t>(i)];
    const double scale =
        cost_scale(m_times[static_cast<std::size_t>(i) + 1] - m_times[static_cast<std::size_t>(i)]);
    cost += scale * (c.transpose() * b.q * c).diagonal();
  }
  return cost;
}

Eigen::MatrixXd snap_cost_matrix(const MinSnapProblem& problem) {
  const int n1 = problem.degree + 1;
  const SegmentBasis& b = basis(problem.degree);
  const int s = problem.segments();
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(s * n1, s * n1);
  for (int i = 0; i < s; ++i) {
    const double duration = problem.waypoints[static_cast<std::size_t>(i) + 1].t -
                            problem.waypoints[static_cast<std::size_t>(i)].t;
    q.block(i * n1, i * n1, n1, n1) = cost_scale(duration) * b.q;
  }
  return q;
}

void constraint_system(const MinSnapProblem& problem, int output, Eigen::MatrixXd& a,
                       Eigen::VectorXd& b) {
  const int n1 = problem.degree + 1;
  const int r = problem.shared_derivatives();
  const int s = problem.segments();
  const SegmentBasis& sb = basis(problem.degree);
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> values;
  auto duration = [&](int i) {
    return problem.waypoints[static_cast<std::size_t>(i) + 1].t -
           problem.waypoints[static_cast<std::size_t>(i)].t;
  };
  // Row of derivative D of segment I at its start (END = false) or end, in coefficient space.
  auto derivative_row = [&](int i, int d, bool end) {
    Eigen::VectorXd row = Eigen::VectorXd::Zero(s * n1);
    row.segment(i * n1, n1) = sb.m.row(end ? r + d : d).transpose() / std::pow(duration(i), d);
    return row;
  };
  for (int w = 0; w <= s; ++w) {
    const Waypoint& wp = problem.waypoints[static_cast<std::size_t>(w)];
    for (int d = 0; d < r; ++d) {
      std::optional<double> fixed;
      if (d < static_cast<int>(wp.fixed.size())) {
        fixed = wp.fixed[static_cast<std::size_t>(d)][static_cast<std::size_t>(output)];
      }
      if (fixed) {
        if (w > 0) {
          rows.push_back(derivative_row(w - 1, d, true));
          values.push_back(*fixed);
        }
        if (w < s) {
          rows.push_back(derivative_row(w, d, false));
          values.push_back(*fixed);
        }
      } else if (w > 0 && w < s) {
        rows.push_back(derivative_row(w - 1, d, true) - derivative_row(w, d, false));
        values.push_back(0.0);
      }
    }
  }
  a.resize(static_cast<Eigen::Index>(rows.size()), s * n1);
  b.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    a.row(static_cast<Eigen::Index>(k)) = rows[k].transpose();
    b(static_cast<Eigen::Index>(k)) = values[k];
  }
}

double constraint_residual(const MinSnapProblem& problem, const PiecewisePolynomial& traj) {
  const int r = problem.shared_derivatives();
  const int s = problem.segments();
  double residual = 0.0;
  for (int w = 0; w <= s; ++w) {
    const Waypoint& wp = problem.waypoints[static_cast<std::size_t>(w)];
    for (int d = 0; d < r; ++d) {
      const Eigen::Vector4d left = w > 0 ? traj.evaluate_segment(w - 1, 1.0, d) : Eigen::Vector4d();
      const Eigen::Vector4d right = w < s ? traj.evaluate_segment(w, 0.0, d) : Eigen::Vector4d();
      for (int o = 0; o < kFlatOutputs; ++o) {
        std::optional<double> fixed;
        if (d < static_cast<int>(wp.fixed.size())) {
          fixed = wp.fixed[static_cast<std::size_t>(d)][static_cast<std::size_t>(o)];
        }
        if (fixed) {
          if (w > 0) residual = std::max(residual, std::abs(left(o) - *fixed));
          if (w < s) residual = std::max(residual, std::abs(right(o) - *fixed));
        } else if (w > 0 && w < s) {
          residual = std::max(residual, std::abs(left(o) - right(o)));
        }
      }
    }
  }
  return residual;
}

namespace {

// Euler-Lagrange natural conditions of integral (p'''')^2: the junction terms are
// sum_k (-1)^k [p^(4+k)] dp^(3-k), so a free derivative d < 4 at an interior waypoint makes the
// derivative 7-d continuous there at the optimum.
// Only for degree 7, whose segments contain the Euler-Lagrange solutions (p^(8) = 0).
double free_jump(const MinSnapProblem& problem, const PiecewisePolynomial& traj) {
  if (problem.degree != 7) return std::numeric_limits<double>::quiet_NaN();
  const int r = problem.shared_derivatives();
  double jump = 0.0;
  for (int w = 1; w < problem.segments(); ++w) {
    const Waypoint& wp = problem.waypoints[static_cast<std::size_t>(w)];
    for (int d = 0; d < std::min(r, kCostOrder); ++d) {
      const int dual = 2 * kCostOrder - 1 - d;
      const Eigen::Vector4d diff =
          traj.evaluate_segment(w - 1, 1.0, dual) - traj.evaluate_segment(w, 0.0, dual);
      for (int o = 0; o < kFlatOutputs; ++o) {
        const bool fixed = d < static_cast<int>(wp.fixed.size()) &&
                           wp.fixed[static_cast<std::size_t>(d)][static_cast<std::size_t>(o)];
        if (!fixed) jump = std::max(jump, std::abs(diff(o)));
      }
    }
  }
  return jump;
}

[[noreturn]] void not_unique(int output) {
  static const char* names[] = {"x", "y", "z", "yaw"};
  throw InputError("", "waypoints",
                   std::string("the constraints on ") + names[output] +
                       " do not determine a unique minimum-snap trajectory (fix more "
                       "derivatives at the ends, or remove conflicting ones)");
}

std::vector<Eigen::MatrixXd> solve_unconstrained(const MinSnapProblem& problem) {
  const int n1 = problem.degree + 1;
  const int r = problem.shared_derivatives();
  const int s = problem.segments();
  const int nv = (s + 1) * r;
  const SegmentBasis& b = basis(problem.degree);
  std::vector<double> durations(static_cast<std::size_t>(s));
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(nv, nv);
  std::vector<Eigen::VectorXd> scalings(static_cast<std::size_t>(s));
  for (int i = 0; i < s; ++i) {
    const double duration = problem.waypoints[static_cast<std::size_t>(i) + 1].t -
                            problem.waypoints[static_cast<std::size_t>(i)].t;
    durations[static_cast<std::size_t>(i)] = duration;
    const Eigen::VectorXd sc = end_scaling(r, duration);
    scalings[static_cast<std::size_t>(i)] = sc;
    // cost = T^-7 x^T S H S x, with the segment's 2r endpoint variables contiguous in k.
    k.block(i * r, i * r, 2 * r, 2 * r) +=
        cost_scale(duration) * (sc.asDiagonal() * b.h * sc.asDiagonal());
  }
  Eigen::MatrixXd x(nv, kFlatOutputs);
  for (int o = 0; o < kFlatOutputs; ++o) {
    std::vector<int> free_idx, fixed_idx;
    Eigen::VectorXd fixed_val(nv);
    for (int w = 0; w <= s; ++w) {
      const Waypoint& wp = problem.waypoints[static_cast<std::size_t>(w)];
      for (int d = 0; d < r; ++d) {
        std::optional<double> fixed;
        if (d < static_cast<int>(wp.fixed.size())) {
          fixed = wp.fixed[static_cast<std::size_t>(d)][static_cast<std::size_t>(o)];
        }
        if (fixed) {
          fixed_val(static_cast<Eigen::Index>(fixed_idx.size())) = *fixed;
          fixed_idx.push_back(w * r + d);
        } else {
          free_idx.push_back(w * r + d);
        }
      }
    }
    for (std::size_t i = 0; i < fixed_idx.size(); ++i) {
      x(fixed_idx[i], o) = fixed_val(static_cast<Eigen::Index>(i));
    }
    if (free_idx.empty()) continue;
    const auto nf = static_cast<Eigen::Index>(free_idx.size());
    const auto np = static_cast<Eigen::Index>(fixed_idx.size());
    Eigen::MatrixXd kff(nf, nf);
    Eigen::MatrixXd kfp(nf, np);
    for (Eigen::Index i = 0; i < nf; ++i) {
      for (Eigen::Index j = 0; j < nf; ++j) kff(i, j) = k(free_idx[i], free_idx[j]);
      for (Eigen::Index j = 0; j < np; ++j) kfp(i, j) = k(free_idx[i], fixed_idx[j]);
    }
    // Jacobi scaling so that the conditioning test does not depend on units or durations.
    Eigen::VectorXd dscale(nf);
    for (Eigen::Index i = 0; i < nf; ++i) {
      if (!(kff(i, i) > 0.0)) not_unique(o);
      dscale(i) = 1.0 / std::sqrt(kff(i, i));
    }
    const Eigen::MatrixXd ks = dscale.asDiagonal() * kff * dscale.asDiagonal();
    Eigen::LLT<Eigen::MatrixXd> llt(ks);
    if (llt.info() != Eigen::Success || llt.rcond() < 1e-13) not_unique(o);
    const Eigen::VectorXd rhs = -(kfp * fixed_val.head(np));
    const Eigen::VectorXd xf = dscale.asDiagonal() * llt.solve(dscale.asDiagonal() * rhs);
    for (Eigen::Index i = 0; i < nf; ++i) x(free_idx[i], o) = xf(i);
  }
  std::vector<Eigen::MatrixXd> coeffs(static_cast<std::size_t>(s));
  for (int i = 0; i < s; ++i) {
    coeffs[static_cast<std::size_t>(i)] =
        b.m_inv * (scalings[static_cast<std::size_t>(i)].asDiagonal() * x.middleRows(i * r, 2 * r));
  }
  (void)n1;
  return coeffs;
}

std::vector<Eigen::MatrixXd> solve_kkt(const MinSnapProblem& problem) {
  const int n1 = problem.degree + 1;
  const int s = problem.segments();
  const Eigen::MatrixXd q = snap_cost_matrix(problem);
  std::vector<Eigen::MatrixXd> coeffs(static_cast<std::size_t>(s), Eigen::MatrixXd(n1, 4));
  for (int o = 0; o < kFlatOutputs; ++o) {
    Eigen::MatrixXd a;
    Eigen::VectorXd b;
    constraint_system(problem, o, a, b);
    const Eigen::Index nc = a.rows();
    const Eigen::Index nx = q.rows();
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nx + nc, nx + nc);
    kkt.topLeftCorner(nx, nx) = 2.0 * q;
    kkt.topRightCorner(nx, nc) = a.transpose();
    kkt.bottomLeftCorner(nc, nx) = a;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nx + nc);
    rhs.tail(nc) = b;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    lu.setThreshold(1e-12);
    if (!lu.isInvertible()) not_unique(o);
    const Eigen::VectorXd sol = lu.solve(rhs);
    for (int i = 0; i < s; ++i) {
      coeffs[static_cast<std::size_t>(i)].col(o) = sol.segment(i * n1, n1);
    }
  }
  return coeffs;
}

}  // namespace

MinSnapResult solve_min_snap(const MinSnapProblem& problem, MinSnapMethod method) {
  validate_min_snap_problem(problem);
  std::vector<double> times;
  times.reserve(problem.waypoints.size());
  for (const auto& w : problem.waypoints) times.push_back(w.t);
  MinSnapResult result;
  result.trajectory = PiecewisePolynomial(std::move(times), method == MinSnapMethod::kkt
                                                                ? solve_kkt(problem)
                                                                : solve_unconstrained(problem));
  result.snap_cost = result.trajectory.snap_cost_per_output().sum();
  result.constraint_residual = constraint_residual(problem, result.trajectory);
  result.free_derivative_jump = free_jump(problem, result.trajectory);
  return result;
}

MinSnapProblem allocate_times(const MinSnapProblem& problem, int iterations) {
  validate_min_snap_problem(problem);
  const int s = problem.segments();
  MinSnapProblem current = problem;
  if (s < 2) return current;
  std::vector<double> durations(static_cast<std::size_t>(s));
  for (int i = 0; i < s; ++i) {
    durations[static_cast<std::size_t>(i)] = problem.waypoints[static_cast<std::size_t>(i) + 1].t -
                                             problem.waypoints[static_cast<std::size_t>(i)].t;
  }
  const double total = problem.waypoints.back().t - problem.waypoints.front().t;
  const double min_duration = 0.02 * total / s;
  auto cost_of = [&](const std::vector<double>& dur) {
    MinSnapProblem p = problem;
    double t = problem.waypoints.front().t;
    for (int i = 0; i < s; ++i) {
      t += dur[static_cast<std::size_t>(i)];
      p.waypoints[static_cast<std::size_t>(i) + 1].t = t;
    }
    return solve_min_snap(p).snap_cost;
  };
  double cost = cost_of(durations);
  for (int it = 0; it < iterations; ++it) {
    Eigen::VectorXd g(s);
    for (int i = 0; i < s; ++i) {
      const double h = 1e-5 * durations[static_cast<std::size_t>(i)];
      auto plus = durations, minus = durations;
      plus[static_cast<std::size_t>(i)] += h;
      minus[static_cast<std::size_t>(i)] -= h;
      g(i) = (cost_of(plus) - cost_of(minus)) / (2.0 * h);
    }
    g.array() -= g.mean();  // keep the total duration
    if (g.norm() == 0.0) break;
    double step = 0.1 * total / s / g.cwiseAbs().maxCoeff();
    bool improved = false;
    for (int ls = 0; ls < 20 && !improved; ++ls, step *= 0.5) {
      auto trial = durations;
      bool ok = true;
      for (int i = 0; i < s; ++i) {
        trial[static_cast<std::size_t>(i)] -= step * g(i);
        ok = ok && trial[static_cast<std::size_t>(i)] > min_duration;
      }
      if (!ok) continue;
      const double c = cost_of(trial);
      if (c < cost) {
        cost = c;
        durations = trial;
        improved = true;
      }
    }
    if (!improved) break;
  }
  double t = problem.waypoints.front().t;
  for (int i = 0; i < s; ++i) {
    t += durations[static_cast<std::size_t>(i)];
    current.waypoints[static_cast<std::size_t>(i) + 1].t = t;
  }
  current.waypoints.back().t = problem.waypoints.back().t;
  return current;
}

}  // namespace softdrone
