// The kinematic design problem: objective and constraints over the variables, with analytic
// gradients through the ratio Jacobian of lib/softdrone/metrics and the registry's ratio
// derivatives.
#include <cmath>
#include <limits>
#include <numbers>

#include "softdrone/geometry/design_parameter_registry.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/units.hpp"
#include "softdrone/study/design_optimizer.hpp"

namespace softdrone {
namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();

KinematicVector unit(int k) {
  KinematicVector e = KinematicVector::Zero();
  e[k] = 1.0;
  return e;
}

// Constraint values g <= 0 and their gradients in kinematic coordinates.
struct ConstraintList {
  std::vector<double> g;
  std::vector<KinematicVector> dg;
  void add(double value, const KinematicVector& gradient) {
    g.push_back(value);
    dg.push_back(gradient);
  }
};

// The cutout inequalities of validate_finger_design (shared list) with the margin, at the
// segment lengths S of the ratio parameterization; the half-openings follow the joint ranges.
void add_cutout_constraints(const DesignOptimizationSpec& spec, const RatioFingerParameters& p,
                            const std::array<double, 4>& s, ConstraintList& out) {
  const FingerDesign& d = spec.base.finger;
  std::array<double, 3> h{}, dh{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double half = 0.5 * p.joint_ranges[i], c = std::cos(half);
    h[i] = d.joints[i].depth * std::tan(half);
    dh[i] = d.joints[i].depth * 0.5 / (c * c);
  }
  for (const auto& c : cutout_inequalities()) {
    KinematicVector grad = KinematicVector::Zero();
    for (int k = 0; k < 4; ++k) grad[kFirstLength + k] = c.segment[static_cast<std::size_t>(k)];
    for (int i = 0; i < 3; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      grad[kJoint1Range + i] = c.half_width[ui] * dh[ui];
    }
    out.add(c.value(s, h, d.tendons.tip_inset) + spec.cutout_margin, grad);
  }
}

// require_contact and the reach angle of reach_at: both bound the contact stop angle.
void add_stop_constraints(const DesignOptimizationSpec& spec, const RatioFingerParameters& p,
                          bool gradients, ConstraintList& out) {
  double stop = kNaN;
  KinematicVector d_stop = KinematicVector::Zero();
  try {
    KinematicReachOptions options;
    options.samples = 2;  // the stop does not depend on the curve samples
    options.gradients = gradients;
    const KinematicReachResult r = kinematic_reach(kinematic_finger(p), options);
    stop = r.stop_joint1;
    d_stop = r.d_stop_joint1;
  } catch (const InputError&) {
  }
  const bool ok = std::isfinite(stop);
  if (spec.require_contact) {
    // stop / range_1 <= 1 - 1e-3: the fingertips touch before joint 1 reaches its limit.
    const double range1 = p.joint_ranges[0];
    out.add(ok ? stop / range1 - (1.0 - 1e-3) : 1.0,
            ok ? KinematicVector(d_stop / range1 - stop / (range1 * range1) * unit(kJoint1Range))
               : KinematicVector::Zero());
  }
  if (spec.objective == DesignObjective::reach_at) {
    out.add(ok ? spec.reach_joint1_deg * kDeg - stop : 1.0,
            ok ? KinematicVector(-d_stop) : KinematicVector::Zero());
  }
}
}  // namespace

KinematicDesignProblem::KinematicDesignProblem(const DesignOptimizationSpec& spec) : m_spec(spec) {
  m_ratio_derivative.setZero(kRatioParameterCount, dimension());
  for (int k = 0; k < dimension(); ++k) {
    const std::string& name = spec.variables[static_cast<std::size_t>(k)].name;
    const DesignParameter* p = find_design_parameter(name);
    if (p == nullptr || !p->ratio_derivative) {
      throw std::invalid_argument("not a kinematic design variable: " + name);
    }
    m_parameters.push_back(p);
    m_ratio_derivative.col(k) = p->ratio_derivative(spec.base.finger);
  }
  if (std::isfinite(spec.longest_rigid_segment_max)) {
    for (const char* n : {"proximal", "medial", "distal"}) {
      m_constraint_names.push_back(std::string(n) + "_length <= longest_rigid_segment_max");
    }
  }
  for (const auto& c : cutout_inequalities()) m_constraint_names.push_back(c.name);
  if (spec.metacarpal_min > 0.0)
    m_constraint_names.push_back("metacarpal_length >= metacarpal_min");
  if (spec.require_contact)
    m_constraint_names.push_back("fingertips touch before the joint limits");
  if (spec.objective == DesignObjective::reach_at) {
    m_constraint_names.push_back("the reach angle comes before the stop");
  }
  const double m0 = metric(base_point());
  m_scale = std::isfinite(m0) && std::abs(m0) > 0.0 ? std::abs(m0) : 1.0;
}

Eigen::VectorXd KinematicDesignProblem::base_point() const {
  Eigen::VectorXd x(dimension());
  for (int k = 0; k < dimension(); ++k) {
    x[k] = m_parameters[static_cast<std::size_t>(k)]->get(m_spec.base);
  }
  return x;
}

Eigen::VectorXd KinematicDesignProblem::lower() const {
  Eigen::VectorXd v(dimension());
  for (int k = 0; k < dimension(); ++k) v[k] = m_spec.variables[static_cast<std::size_t>(k)].min;
  return v;
}

Eigen::VectorXd KinematicDesignProblem::upper() const {
  Eigen::VectorXd v(dimension());
  for (int k = 0; k < dimension(); ++k) v[k] = m_spec.variables[static_cast<std::size_t>(k)].max;
  return v;
}

RatioFingerParameters KinematicDesignProblem::ratio_parameters(const Eigen::VectorXd& x) const {
  StudyDesign d = m_spec.base;
  (void)write_parameters(d, m_parameters, std::vector<double>(x.data(), x.data() + x.size()));
  RatioFingerParameters p;
  p.length = d.finger.length;
  p.palm_width = d.finger.palm_width;
  p.mount_angle = d.finger.mount_angle;
  p.ratios = d.finger.segment_ratios;
  for (std::size_t i = 0; i < 3; ++i) p.joint_ranges[i] = d.finger.joints[i].wedge_angle;
  return p;
}

double KinematicDesignProblem::metric(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const {
  const RatioFingerParameters p = ratio_parameters(x);
  try {
    RatioJacobian J;
    const KinematicFinger finger = kinematic_finger(p, &J);
    KinematicVector g;
    double value = 0.0;
    if (m_spec.objective == DesignObjective::workspace) {
      KinematicReachOptions options;
      options.samples = m_spec.reach_samples;
      options.gradients = gradient != nullptr;
      const KinematicReachResult r = kinematic_reach(finger, options);
      value = r.workspace;
      g = r.d_workspace;
    } else {
      finger.validate("optimizer");
      value = reach_at_joint1(finger, m_spec.reach_joint1_deg * kDeg, gradient ? &g : nullptr);
    }
    if (gradient != nullptr) *gradient = m_ratio_derivative.transpose() * (J.transpose() * g);
    return value;
  } catch (const InputError&) {
    if (gradient != nullptr) gradient->setZero(dimension());
    return kNaN;  // a segment ratio or length <= 0: no finger here
  }
}

double KinematicDesignProblem::objective(const Eigen::VectorXd& x,
                                         Eigen::VectorXd* gradient) const {
  const double m = metric(x, gradient);
  if (gradient != nullptr) *gradient *= -1.0 / m_scale;
  return -m / m_scale;
}

void KinematicDesignProblem::constraints(const Eigen::VectorXd& x, Eigen::VectorXd& values,
                                         Eigen::MatrixXd* jacobian) const {
  const RatioFingerParameters p = ratio_parameters(x);
  RatioJacobian J;
  const std::array<double, 4> s = ratio_segment_lengths(p, &J);
  ConstraintList list;
  if (std::isfinite(m_spec.longest_rigid_segment_max)) {
    for (int k = 1; k < 4; ++k) {
      list.add(s[static_cast<std::size_t>(k)] - m_spec.longest_rigid_segment_max, unit(k));
    }
  }
  add_cutout_constraints(m_spec, p, s, list);
  if (m_spec.metacarpal_min > 0.0) {
    list.add(m_spec.metacarpal_min - (0.5 * p.palm_width + s[0]),
             -0.5 * unit(kPalmWidth) - unit(kFirstLength));
  }
  if (m_spec.require_contact || m_spec.objective == DesignObjective::reach_at) {
    add_stop_constraints(m_spec, p, jacobian != nullptr, list);
  }
  const auto n = static_cast<Eigen::Index>(list.g.size());
  values = Eigen::Map<const Eigen::VectorXd>(list.g.data(), n);
  if (jacobian != nullptr) {
    jacobian->resize(n, dimension());
    for (Eigen::Index i = 0; i < n; ++i) {
      jacobian->row(i) =
          (m_ratio_derivative.transpose() * (J.transpose() * list.dg[static_cast<std::size_t>(i)]))
              .transpose();
    }
  }
}

optim::Problem KinematicDesignProblem::problem(const Eigen::VectorXd& x0) const {
  optim::Problem p;
  p.x0 = x0;
  p.lower = lower();
  p.upper = upper();
  p.objective = [this](const Eigen::VectorXd& x, Eigen::VectorXd* g) { return objective(x, g); };
  p.num_inequality = constraint_count();
  p.inequality = [this](const Eigen::VectorXd& x, Eigen::VectorXd& v, Eigen::MatrixXd* J) {
    constraints(x, v, J);
  };
  return p;
}

StudyDesign KinematicDesignProblem::design(const Eigen::VectorXd& x) const {
  std::vector<std::string> names;
  for (const auto& v : m_spec.variables) names.push_back(v.name);
  return apply_parameters(m_spec.base, names, std::vector<double>(x.data(), x.data() + x.size()));
}

}  // namespace softdrone
