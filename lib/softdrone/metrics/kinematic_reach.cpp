#include "softdrone/metrics/kinematic_reach.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// Cumulative joint rates: segment k is turned by theta_k = c_k s (c_0 = 0, the first segment is
// fixed to the palm; c_k = range_1 + ... + range_k), the 1-DOF model of footnote 1.
std::array<double, 4> cumulative_rates(const KinematicFinger& f) {
  const auto& r = f.joint_ranges;
  return {0.0, r[0], r[0] + r[1], r[0] + r[1] + r[2]};
}

// d(something)/d c_m summed into d/d range_i: range_i enters c_m for every m >= i.
void add_rate_gradient(const std::array<double, 4>& d_dc, KinematicVector& g) {
  g[kJoint3Range] += d_dc[3];
  g[kJoint2Range] += d_dc[2] + d_dc[3];
  g[kJoint1Range] += d_dc[1] + d_dc[2] + d_dc[3];
}

struct Trig {
  std::array<double, 4> c;  // cos theta_k
  std::array<double, 4> s;  // sin theta_k
};

Trig trig_at(const std::array<double, 4>& rates, double s) {
  Trig t;
  for (std::size_t k = 0; k < 4; ++k) {
    t.c[k] = std::cos(rates[k] * s);
    t.s[k] = std::sin(rates[k] * s);
  }
  return t;
}

// Reach r = |T|, T = sum_k L_k e_k with e_k = (cos theta_k, sin theta_k).
double reach_from_trig(const KinematicFinger& f, const std::array<double, 4>& rates, double s,
                       const Trig& t, KinematicVector* gradient, double* d_ds) {
  const auto& L = f.segment_lengths;
  double tu = 0.0, tv = 0.0;
  for (std::size_t k = 0; k < 4; ++k) {
    tu += L[k] * t.c[k];
    tv += L[k] * t.s[k];
  }
  const double r = std::hypot(tu, tv);
  if (gradient == nullptr && d_ds == nullptr) return r;
  const double inv = r > 0.0 ? 1.0 / r : 0.0;
  std::array<double, 4> d_dc{};
  double ds = 0.0;
  if (gradient != nullptr) gradient->setZero();
  for (std::size_t k = 0; k < 4; ++k) {
    const double along = (tu * t.c[k] + tv * t.s[k]) * inv;    // T . e_k / r
    const double across = (-tu * t.s[k] + tv * t.c[k]) * inv;  // T . e_k_perp / r
    if (gradient != nullptr) (*gradient)[static_cast<int>(k)] = along;
    d_dc[k] = s * L[k] * across;
    ds += rates[k] * L[k] * across;
  }
  if (gradient != nullptr) add_rate_gradient(d_dc, *gradient);
  if (d_ds != nullptr) *d_ds = ds;
  return r;
}

// S(D, s) = int_0^s cos(D t) dt = sin(D s) / D, and dS/dD; series near D s = 0.
void sinc_integral(double delta, double s, double& value, double& d_delta) {
  const double x = delta * s;
  if (std::abs(x) < 1e-3) {
    const double x2 = x * x;
    value = s * (1.0 - x2 / 6.0 + x2 * x2 / 120.0);
    d_delta = s * s * (-x / 3.0 + x * x2 / 30.0);
  } else {
    value = std::sin(x) / delta;
    d_delta = (x * std::cos(x) - std::sin(x)) / (delta * delta);
  }
}

// Gripper-plane x of chain vertex K (1..4) minus the clearance: g_k(s) = palm/2 +
// sum_{m<k} L_m cos(mount + theta_m) - clearance. Contact is its first zero.
double contact_gap(const KinematicFinger& f, const std::array<double, 4>& rates, double s, int k,
                   double clearance) {
  double x = 0.5 * f.palm_width - clearance;
  for (int m = 0; m < k; ++m) {
    const auto mi = static_cast<std::size_t>(m);
    x += f.segment_lengths[mi] * std::cos(f.mount_angle + rates[mi] * s);
  }
  return x;
}

double contact_gap_d_ds(const KinematicFinger& f, const std::array<double, 4>& rates, double s,
                        int k) {
  double d = 0.0;
  for (int m = 0; m < k; ++m) {
    const auto mi = static_cast<std::size_t>(m);
    d -= f.segment_lengths[mi] * rates[mi] * std::sin(f.mount_angle + rates[mi] * s);
  }
  return d;
}

KinematicVector contact_gap_gradient(const KinematicFinger& f, const std::array<double, 4>& rates,
                                     double s, int k) {
  KinematicVector g = KinematicVector::Zero();
  g[kPalmWidth] = 0.5;
  std::array<double, 4> d_dc{};
  for (int m = 0; m < k; ++m) {
    const auto mi = static_cast<std::size_t>(m);
    const double angle = f.mount_angle + rates[mi] * s;
    g[m] = std::cos(angle);
    g[kMountAngle] -= f.segment_lengths[mi] * std::sin(angle);
    d_dc[mi] = -f.segment_lengths[mi] * s * std::sin(angle);
  }
  add_rate_gradient(d_dc, g);
  return g;
}

// Root of g_k on [a, b] with g_k(a) > 0 >= g_k(b): safeguarded Newton (falls back to bisection).
double refine_contact(const KinematicFinger& f, const std::array<double, 4>& rates, double a,
                      double b, int k, double clearance) {
  double s = 0.5 * (a + b);
  for (int it = 0; it < 60 && b - a > 1e-15; ++it) {
    const double g = contact_gap(f, rates, s, k, clearance);
    if (g > 0.0) {
      a = s;
    } else {
      b = s;
    }
    if (std::abs(g) < 1e-16) break;
    const double dg = contact_gap_d_ds(f, rates, s, k);
    double next = dg != 0.0 ? s - g / dg : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    s = next;
  }
  return s;
}

std::string deg(double rad) {
  std::ostringstream out;
  out << rad * 180.0 / std::numbers::pi << " deg";
  return out.str();
}

// Where the motion stops, s*, and its derivative ds*/dp by the finger's parameters.
struct MotionEnd {
  double s = 1.0;
  KinematicVector d_s = KinematicVector::Zero();
};

// Step 1 of kinematic_reach: the end before contact, the joint limits (s = 1) or joint-1 cap.
MotionEnd end_before_contact(const KinematicFinger& f, const KinematicReachOptions& options,
                             KinematicReachResult& out) {
  MotionEnd end;
  out.stop_reason = ReachStop::joint_limit;
  if (options.joint1_max < f.joint_ranges[0]) {
    end.s = options.joint1_max / f.joint_ranges[0];
    out.stop_reason = ReachStop::joint1_max;
    end.d_s[kJoint1Range] = -options.joint1_max / (f.joint_ranges[0] * f.joint_ranges[0]);
  }
  return end;
}

// Step 2a of kinematic_reach: whether a vertex touches when straight (the motion is empty).
bool stop_if_touching_when_straight(const KinematicFinger& f, const std::array<double, 4>& rates,
                                    const KinematicReachOptions& options, KinematicReachResult& out,
                                    MotionEnd& end) {
  for (int k = 2; k <= 4; ++k) {
    if (contact_gap(f, rates, 0.0, k, options.contact_clearance) <= 0.0) {
      // Already touching when straight (an extreme design): the motion is empty.
      out.stop_reason = ReachStop::contact;
      out.contact_vertex = k;
      end.s = 0.0;
      end.d_s.setZero();
      return true;
    }
  }
  return false;
}

// Step 2b of kinematic_reach: the scan of (0, end.s] for the first crossing of a contact gap.
void scan_for_contact(const KinematicFinger& f, const std::array<double, 4>& rates,
                      const KinematicReachOptions& options, KinematicReachResult& out,
                      MotionEnd& end) {
  // Coarse scan with the angles mount + c_m s advanced by angle addition (cheap), then the
  // crossing vertices are refined with the exact gap function.
  const auto& L = f.segment_lengths;
  const int steps = options.contact_search_steps;
  const double h_scan = end.s / steps;
  std::array<double, 4> ca{}, sa{}, dc{}, dsn{};
  for (std::size_t m = 0; m < 4; ++m) {
    ca[m] = std::cos(f.mount_angle);
    sa[m] = std::sin(f.mount_angle);
    dc[m] = std::cos(rates[m] * h_scan);
    dsn[m] = std::sin(rates[m] * h_scan);
  }
  const double x0 = 0.5 * f.palm_width - options.contact_clearance;
  double prev = 0.0;
  for (int step = 1; step <= steps; ++step) {
    const double s = end.s * step / steps;
    for (std::size_t m = 0; m < 4; ++m) {
      const double c = ca[m] * dc[m] - sa[m] * dsn[m];
      sa[m] = sa[m] * dc[m] + ca[m] * dsn[m];
      ca[m] = c;
    }
    double best = s;
    int best_k = -1;
    double x = x0 + L[0] * ca[0];
    for (int k = 2; k <= 4; ++k) {
      x += L[static_cast<std::size_t>(k - 1)] * ca[static_cast<std::size_t>(k - 1)];
      // A small margin so that rounding in the recurrence cannot skip a crossing the exact
      // function sees; refine_contact then needs g(prev) > 0 >= g(s) exactly.
      if (x > 1e-9) continue;
      if (contact_gap(f, rates, s, k, options.contact_clearance) > 0.0) continue;
      const double root = refine_contact(f, rates, prev, s, k, options.contact_clearance);
      if (best_k < 0 || root < best) {
        best = root;
        best_k = k;
      }
    }
    if (best_k >= 0) {
      end.s = best;
      out.stop_reason = ReachStop::contact;
      out.contact_vertex = best_k;
      // Implicit function theorem on g_k(s*, p) = 0: ds*/dp = -g_p / g_s.
      const double g_s = contact_gap_d_ds(f, rates, end.s, best_k);
      end.d_s = g_s != 0.0 ? KinematicVector(-contact_gap_gradient(f, rates, end.s, best_k) / g_s)
                           : KinematicVector::Zero();
      return;
    }
    prev = s;
  }
}

// Step 2 of kinematic_reach: contact with the mirror finger moves the end forward.
void stop_at_first_contact(const KinematicFinger& f, const std::array<double, 4>& rates,
                           const KinematicReachOptions& options, KinematicReachResult& out,
                           MotionEnd& end) {
  // The first zero of min_k g_k(s), k = 2..4 (joint 1 is fixed).
  if (stop_if_touching_when_straight(f, rates, options, out, end)) return;
  scan_for_contact(f, rates, options, out, end);
}

// Step 3 of kinematic_reach: the curves (s, joint 1, reach, tip path, d reach) on [0, end.s].
void sample_curves(const KinematicFinger& f, const std::array<double, 4>& rates,
                   const KinematicReachOptions& options, const MotionEnd& end,
                   KinematicReachResult& out) {
  // Rotations advanced by a fixed increment per sample (angle addition), so a sample costs a few
  // multiply-adds instead of four sin/cos pairs.
  const auto& L = f.segment_lengths;
  const bool grad = options.gradients;
  const double s_end = end.s;
  const int n = options.samples;
  const double h = s_end / (n - 1);
  const double cm = std::cos(f.mount_angle), sm = std::sin(f.mount_angle);
  const Eigen::Vector2d base(0.5 * f.palm_width, 0.0);
  std::array<double, 4> step_c{}, step_s{};
  Trig t;
  for (std::size_t k = 0; k < 4; ++k) {
    step_c[k] = std::cos(rates[k] * h);
    step_s[k] = std::sin(rates[k] * h);
    t.c[k] = 1.0;
    t.s[k] = 0.0;
  }
  out.s.resize(static_cast<std::size_t>(n));
  out.joint1.resize(static_cast<std::size_t>(n));
  out.reach.resize(static_cast<std::size_t>(n));
  out.tip_path.resize(static_cast<std::size_t>(n));
  if (grad) out.d_reach.resize(n, kKinematicParameterCount);
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    const double s = i == n - 1 ? s_end : h * i;
    if (i == n - 1) t = trig_at(rates, s_end);  // land exactly on the stop
    double tu = 0.0, tv = 0.0, du = 0.0, dv = 0.0;
    for (std::size_t k = 0; k < 4; ++k) {
      tu += L[k] * t.c[k];
      tv += L[k] * t.s[k];
      du -= rates[k] * L[k] * t.s[k];
      dv += rates[k] * L[k] * t.c[k];
    }
    out.s[ii] = s;
    out.joint1[ii] = s * f.joint_ranges[0];
    out.reach[ii] = std::hypot(tu, tv);
    out.tip_path[ii] = base + Eigen::Vector2d(tu * cm - tv * sm, -tu * sm - tv * cm);
    if (tu * dv - tv * du < -1e-12 * (tu * tu + tv * tv)) out.polar_monotone = false;
    if (grad) {
      KinematicVector g;
      double d_ds = 0.0;
      reach_from_trig(f, rates, s, t, &g, &d_ds);
      const double frac = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
      out.d_reach.row(i) = (g + d_ds * frac * end.d_s).transpose();
    }
    for (std::size_t k = 0; k < 4; ++k) {
      const double c = t.c[k] * step_c[k] - t.s[k] * step_s[k];
      t.s[k] = t.s[k] * step_c[k] + t.c[k] * step_s[k];
      t.c[k] = c;
    }
  }
}

// Step 4 of kinematic_reach: the scalar metrics at the stop and, with GRAD, their gradients.
void summarise_at_stop(const KinematicFinger& f, const MotionEnd& end, bool grad,
                       KinematicReachResult& out) {
  const auto& L = f.segment_lengths;
  const double s_end = end.s;
  const KinematicVector& d_stop_s = end.d_s;
  out.longest_rigid_segment = std::max({L[1], L[2], L[3]});
  out.metacarpal_length = 0.5 * f.palm_width + L[0];
  if (grad) {
    KinematicVector g_r, g_a;
    double r_s = 0.0, a_s = 0.0;
    out.reach_at_stop = reach_at(f, s_end, &g_r, &r_s);
    out.workspace = swept_area(f, s_end, &g_a, &a_s);
    out.d_reach_at_stop = g_r + r_s * d_stop_s;
    out.d_workspace = g_a + a_s * d_stop_s;
    out.d_stop_joint1 = f.joint_ranges[0] * d_stop_s;
    out.d_stop_joint1[kJoint1Range] += s_end;
    const int longest = L[1] >= L[2] && L[1] >= L[3] ? 1 : (L[2] >= L[3] ? 2 : 3);
    out.d_longest_rigid_segment.setZero();
    out.d_longest_rigid_segment[longest] = 1.0;
    out.d_metacarpal_length.setZero();
    out.d_metacarpal_length[kFirstLength] = 1.0;
    out.d_metacarpal_length[kPalmWidth] = 0.5;
  } else {
    out.reach_at_stop = out.reach.back();
    out.workspace = swept_area(f, s_end);
  }
}

}  // namespace

double KinematicFinger::length() const {
  return segment_lengths[0] + segment_lengths[1] + segment_lengths[2] + segment_lengths[3];
}

KinematicVector KinematicFinger::parameters() const {
  KinematicVector p;
  p << segment_lengths[0], segment_lengths[1], segment_lengths[2], segment_lengths[3], palm_width,
      mount_angle, joint_ranges[0], joint_ranges[1], joint_ranges[2];
  return p;
}

void KinematicFinger::set_parameters(const KinematicVector& p) {
  for (int k = 0; k < 4; ++k) segment_lengths[static_cast<std::size_t>(k)] = p[k];
  palm_width = p[kPalmWidth];
  mount_angle = p[kMountAngle];
  for (int i = 0; i < 3; ++i) joint_ranges[static_cast<std::size_t>(i)] = p[kJoint1Range + i];
}

void KinematicFinger::validate(const std::string& context) const {
  static const char* segment_names[4] = {"first", "proximal", "medial", "distal"};
  const std::string who = name.empty() ? "finger" : name;
  for (std::size_t k = 0; k < 4; ++k) {
    if (!(segment_lengths[k] > 0.0) || !std::isfinite(segment_lengths[k])) {
      std::ostringstream msg;
      msg << who << ": segment length " << segment_lengths[k] << " m must lie in (0, inf)";
      throw InputError(context, std::string("segment_lengths.") + segment_names[k], msg.str());
    }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(joint_ranges[i] > 0.0 && joint_ranges[i] < std::numbers::pi)) {
      throw InputError(context, "joints[" + std::to_string(i) + "].range",
                       who + ": joint range of motion " + deg(joint_ranges[i]) +
                           " must lie in (0, 180) deg; a joint that does not move is not a joint "
                           "of the 1-DOF model");
    }
  }
  if (!(palm_width > 0.0) || !std::isfinite(palm_width)) {
    throw InputError(context, "palm_width", who + ": palm width must lie in (0, inf) m");
  }
  if (!(mount_angle > 0.0 && mount_angle < 0.5 * std::numbers::pi)) {
    throw InputError(context, "mount_angle",
                     who + ": mount angle " + deg(mount_angle) + " must lie in (0, 90) deg");
  }
  if (!(thickness >= 0.0)) throw InputError(context, "thickness", who + ": must be >= 0 m");
}

KinematicFinger kinematic_finger(const FingerDesign& design) {
  KinematicFinger f;
  f.name = design.name;
  f.segment_lengths = design.segment_lengths();
  for (std::size_t i = 0; i < 3; ++i) f.joint_ranges[i] = design.joints[i].wedge_angle;
  f.palm_width = design.palm_width;
  f.mount_angle = design.mount_angle;
  f.thickness = design.thickness;
  f.validate(design.source.string());
  return f;
}

std::array<double, 4> ratio_segment_lengths(const RatioFingerParameters& p,
                                            RatioJacobian* jacobian) {
  double sum = 0.0;
  for (double r : p.ratios) sum += r;
  const double unit = (p.length + 0.5 * p.palm_width) / sum;  // as in the lengths (Fig. 3-2)
  const std::array<double, 4> lengths =
      segment_lengths_from_ratios(p.length, p.palm_width, p.ratios);
  if (jacobian != nullptr) {
    RatioJacobian& J = *jacobian;
    J.setZero();
    for (int i = 0; i < 4; ++i) {
      const double ri = p.ratios[static_cast<std::size_t>(i)];
      J(i, kRatioLength) = ri / sum;
      J(i, kRatioPalmWidth) = 0.5 * ri / sum - (i == 0 ? 0.5 : 0.0);
      for (int j = 0; j < 4; ++j)
        J(i, kRatioMetacarpal + j) = (i == j ? unit : 0.0) - unit * ri / sum;
    }
    J(kPalmWidth, kRatioPalmWidth) = 1.0;
    J(kMountAngle, kRatioMountAngle) = 1.0;
    for (int i = 0; i < 3; ++i) J(kJoint1Range + i, kRatioJoint1Range + i) = 1.0;
  }
  return lengths;
}

KinematicFinger kinematic_finger(const RatioFingerParameters& p, RatioJacobian* jacobian) {
  for (double r : p.ratios) {
    if (!(r > 0.0)) throw InputError("", "segment_ratios", "every segment ratio must be > 0");
  }
  KinematicFinger f;
  f.segment_lengths = ratio_segment_lengths(p, jacobian);
  f.joint_ranges = p.joint_ranges;
  f.palm_width = p.palm_width;
  f.mount_angle = p.mount_angle;
  return f;
}

bool KinematicReachOptions::is_valid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (samples < 2) return fail("samples must be >= 2, got " + std::to_string(samples));
  if (!(joint1_max > 0.0)) return fail("joint1_max must be > 0 rad");
  if (!(contact_clearance >= 0.0)) return fail("contact_clearance must be >= 0 m");
  if (contact_search_steps < 8) return fail("contact_search_steps must be >= 8");
  return true;
}

const char* to_string(ReachStop stop) {
  switch (stop) {
    case ReachStop::contact:
      return "contact";
    case ReachStop::joint_limit:
      return "joint_limit";
    case ReachStop::joint1_max:
      return "joint1_max";
  }
  return "unknown";
}

Eigen::Vector2d fingertip_offset(const KinematicFinger& f, double s) {
  const auto rates = cumulative_rates(f);
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < 4; ++k) {
    t += f.segment_lengths[k] * Eigen::Vector2d(std::cos(rates[k] * s), std::sin(rates[k] * s));
  }
  return t;
}

double reach_at(const KinematicFinger& f, double s, KinematicVector* gradient, double* d_ds) {
  const auto rates = cumulative_rates(f);
  return reach_from_trig(f, rates, s, trig_at(rates, s), gradient, d_ds);
}

double reach_at_joint1(const KinematicFinger& f, double joint1_angle, KinematicVector* gradient) {
  const double r1 = f.joint_ranges[0];
  const double s = joint1_angle / r1;
  double d_ds = 0.0;
  const double r = reach_at(f, s, gradient, gradient != nullptr ? &d_ds : nullptr);
  if (gradient != nullptr) (*gradient)[kJoint1Range] += d_ds * (-joint1_angle / (r1 * r1));
  return r;
}

// Workspace (Sec. 3.2.1: the area swept by the line from finger base to fingertip).
// With T(s) = sum_k L_k e(c_k s) the base-to-tip vector, the swept area is the polar integral
// A = 1/2 int r^2 dphi = 1/2 int_0^s (T x T') ds (exact when phi is monotone), and
// T x T' = sum_{j,k} c_j L_j L_k cos((c_j - c_k) s), so
// A = 1/2 sum_{j,k} c_j L_j L_k sin((c_j - c_k) s) / (c_j - c_k): no quadrature error.
double swept_area(const KinematicFinger& f, double s_end, KinematicVector* gradient, double* d_ds) {
  const auto rates = cumulative_rates(f);
  const auto& L = f.segment_lengths;
  double area = 0.0, ds = 0.0;
  std::array<double, 4> d_dL{}, d_dc{};
  for (std::size_t j = 0; j < 4; ++j) {
    for (std::size_t k = 0; k < 4; ++k) {
      const double delta = rates[j] - rates[k];
      double S = 0.0, dS = 0.0;
      sinc_integral(delta, s_end, S, dS);
      const double w = rates[j] * L[j] * L[k];
      area += w * S;
      d_dL[j] += rates[j] * L[k] * S;
      d_dL[k] += rates[j] * L[j] * S;
      d_dc[j] += L[j] * L[k] * S + w * dS;
      d_dc[k] -= w * dS;
      ds += w * std::cos(delta * s_end);
    }
  }
  if (gradient != nullptr) {
    gradient->setZero();
    for (std::size_t k = 0; k < 4; ++k) {
      (*gradient)[static_cast<int>(k)] = 0.5 * d_dL[k];
      d_dc[k] *= 0.5;
    }
    add_rate_gradient(d_dc, *gradient);
  }
  if (d_ds != nullptr) *d_ds = 0.5 * ds;
  return 0.5 * area;
}

std::array<Eigen::Vector2d, 5> chain_in_gripper_plane(const KinematicFinger& f, double s) {
  const auto rates = cumulative_rates(f);
  const double cm = std::cos(f.mount_angle), sm = std::sin(f.mount_angle);
  const Eigen::Vector2d along(cm, -sm), palm_side(-sm, -cm);
  std::array<Eigen::Vector2d, 5> points;
  points[0] = Eigen::Vector2d(0.5 * f.palm_width, 0.0);
  for (std::size_t k = 0; k < 4; ++k) {
    const double th = rates[k] * s;
    points[k + 1] =
        points[k] + f.segment_lengths[k] * (std::cos(th) * along + std::sin(th) * palm_side);
  }
  return points;
}

std::vector<std::vector<Eigen::Vector2d>> finger_outline(const KinematicFinger& f, double s) {
  const auto chain = chain_in_gripper_plane(f, s);
  std::vector<std::vector<Eigen::Vector2d>> outlines;
  if (f.thickness <= 0.0) {
    outlines.emplace_back(chain.begin(), chain.end());
    return outlines;
  }
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector2d d = (chain[k + 1] - chain[k]).normalized();
    const Eigen::Vector2d n = 0.5 * f.thickness * Eigen::Vector2d(-d.y(), d.x());
    outlines.push_back(
        {chain[k] + n, chain[k + 1] + n, chain[k + 1] - n, chain[k] - n, chain[k] + n});
  }
  return outlines;
}

KinematicReachResult kinematic_reach(const KinematicFinger& f,
                                     const KinematicReachOptions& options) {
  f.validate(f.name);
  std::string error;
  if (!options.is_valid(&error)) throw InputError("", "reach options", error);
  const auto rates = cumulative_rates(f);

  KinematicReachResult out;
  MotionEnd end = end_before_contact(f, options, out);
  if (options.stop_at_contact) stop_at_first_contact(f, rates, options, out, end);
  out.stop_s = end.s;
  out.stop_joint1 = end.s * f.joint_ranges[0];
  sample_curves(f, rates, options, end, out);
  summarise_at_stop(f, end, options.gradients, out);
  return out;
}

}  // namespace softdrone
