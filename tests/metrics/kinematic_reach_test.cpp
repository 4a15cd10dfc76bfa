#include "softdrone/metrics/kinematic_reach.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <numbers>

#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {
const std::filesystem::path kGeometry = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry";
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

KinematicFinger design(const std::string& name) {
  return kinematic_finger(load_finger_design(kGeometry / (name + ".json")));
}

KinematicFinger chain(std::array<double, 4> lengths, std::array<double, 3> ranges) {
  KinematicFinger f;
  f.name = "test chain";
  f.segment_lengths = lengths;
  f.joint_ranges = ranges;
  f.palm_width = 0.14;
  f.mount_angle = 45 * kDeg;
  return f;
}

// Independent forward kinematics with complex numbers: tip - base = sum L_k exp(i theta_k).
double reference_reach(const KinematicFinger& f, double s) {
  std::complex<double> tip = 0.0;
  double theta = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (k > 0) theta += s * f.joint_ranges[static_cast<std::size_t>(k - 1)];
    tip += f.segment_lengths[static_cast<std::size_t>(k)] * std::polar(1.0, theta);
  }
  return std::abs(tip);
}

// Central finite differences of VALUE(finger) over the nine parameters, compared with GRADIENT.
// Returns the largest error relative to max(|gradient|_inf, 1e-3 * scale).
double gradient_error(const KinematicFinger& f, const KinematicVector& gradient,
                      const std::function<double(const KinematicFinger&)>& value) {
  KinematicVector fd;
  const KinematicVector p = f.parameters();
  for (int i = 0; i < kKinematicParameterCount; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(p[i]));
    KinematicFinger plus = f, minus = f;
    KinematicVector pp = p, pm = p;
    pp[i] += h;
    pm[i] -= h;
    plus.set_parameters(pp);
    minus.set_parameters(pm);
    fd[i] = (value(plus) - value(minus)) / (2 * h);
  }
  const double scale = std::max(gradient.cwiseAbs().maxCoeff(), 1e-12);
  return (fd - gradient).cwiseAbs().maxCoeff() / scale;
}

TEST(KinematicReach, StraightFingerReachEqualsItsLength) {
  for (const char* name : {"design1", "design2", "even60"}) {
    const KinematicFinger f = design(name);
    EXPECT_NEAR(reach_at(f, 0.0), f.length(), 1e-15) << name;
    const auto r = kinematic_reach(f);
    EXPECT_NEAR(r.reach.front(), f.length(), 1e-15) << name;
    EXPECT_DOUBLE_EQ(r.s.front(), 0.0);
  }
  EXPECT_NEAR(design("design2").length(), 0.2, 1e-15);
  EXPECT_NEAR(design("design1").length(), 0.18, 1e-15);
}

TEST(KinematicReach, TwoSegmentChainMatchesTheLawOfCosines) {
  // Medial and distal shrunk to nothing: base segment a fixed, segment b turned by theta.
  const double a = 0.06, b = 0.11, eps = 1e-12;
  const KinematicFinger f = chain({a, b, eps, eps}, {80 * kDeg, 40 * kDeg, 20 * kDeg});
  for (double s : {0.0, 0.2, 0.5, 0.9, 1.0}) {
    const double theta = s * 80 * kDeg;
    const double closed = std::sqrt(a * a + b * b + 2 * a * b * std::cos(theta));
    EXPECT_NEAR(reach_at(f, s), closed, 1e-11) << s;
  }
  // And the full four-segment chain against independent complex-number kinematics.
  const KinematicFinger d2 = design("design2");
  KinematicReachOptions o;
  o.stop_at_contact = false;
  o.samples = 37;
  const auto r = kinematic_reach(d2, o);
  for (std::size_t i = 0; i < r.s.size(); ++i) {
    EXPECT_NEAR(r.reach[i], reference_reach(d2, r.s[i]), 1e-13) << i;
    EXPECT_NEAR(reach_at(d2, r.s[i]), reference_reach(d2, r.s[i]), 1e-15) << i;
  }
}

TEST(KinematicReach, OneRigidSegmentSweepsHalfLSquaredDtheta) {
  // Everything but the proximal segment shrunk: a rod of length L about (nearly) the base.
  const double L = 0.15, eps = 1e-10;
  const KinematicFinger f = chain({eps, L, eps, eps}, {70 * kDeg, 10 * kDeg, 10 * kDeg});
  for (double s : {0.1, 0.5, 1.0}) {
    const double dtheta = s * 70 * kDeg;
    EXPECT_NEAR(swept_area(f, s), 0.5 * L * L * dtheta, 1e-10) << s;
  }
}

TEST(KinematicReach, SweptAreaMatchesTheShoelaceOfAFineTipPath) {
  for (const char* name : {"design2", "even60", "design1"}) {
    const KinematicFinger f = design(name);
    // Polygon base, tip path..., base: the shoelace formula. Its chords cut off O(h^2) of the
    // curved path, so Richardson extrapolation of two resolutions must hit the closed form.
    auto shoelace = [&](int samples, KinematicReachResult& r) {
      KinematicReachOptions o;
      o.samples = samples;
      r = kinematic_reach(f, o);
      const Eigen::Vector2d base(0.5 * f.palm_width, 0.0);
      double twice = 0.0;
      for (std::size_t i = 0; i + 1 < r.tip_path.size(); ++i) {
        const Eigen::Vector2d p = r.tip_path[i] - base, q = r.tip_path[i + 1] - base;
        twice += p.x() * q.y() - p.y() * q.x();
      }
      return std::abs(0.5 * twice);
    };
    KinematicReachResult r;
    const double coarse = shoelace(2001, r);
    const double fine = shoelace(4001, r);
    EXPECT_TRUE(r.polar_monotone) << name;
    EXPECT_LT(fine, r.workspace) << name;  // chords of a convex path cut area off
    EXPECT_NEAR(fine, r.workspace, 1e-7 * r.workspace) << name;
    EXPECT_NEAR((4 * fine - coarse) / 3, r.workspace, 1e-11 * r.workspace) << name;
    EXPECT_GT(r.workspace, 0.0);
  }
}

TEST(KinematicReach, Design2StopsWhereTheFingertipsTouch) {
  const KinematicFinger f = design("design2");
  const auto r = kinematic_reach(f);
  ASSERT_EQ(r.stop_reason, ReachStop::contact);
  EXPECT_EQ(r.contact_vertex, 4);  // the fingertip
  // The thesis stops Design 2 at about 60 degrees of joint 1 (footnote 1).
  EXPECT_GT(r.stop_joint1, 55 * kDeg);
  EXPECT_LT(r.stop_joint1, 65 * kDeg);
  // At the stop the tip is on the mirror plane x = 0: it touches the facing finger.
  EXPECT_NEAR(r.tip_path.back().x(), 0.0, 1e-12);
  EXPECT_NEAR(chain_in_gripper_plane(f, r.stop_s)[4].x(), 0.0, 1e-12);
  // Before the stop every chain point stays on its own side.
  for (std::size_t i = 0; i + 1 < r.s.size(); ++i) {
    for (const auto& p : chain_in_gripper_plane(f, r.s[i])) EXPECT_GT(p.x(), 0.0) << i;
  }
  // Continuity: consecutive samples differ by at most |dr/ds| h <= sum c_k L_k h.
  const double h = r.s[1] - r.s[0];
  const double bound =
      h * (f.joint_ranges[0] * 0.2 + f.joint_ranges[1] * 0.1 + f.joint_ranges[2] * 0.04);
  for (std::size_t i = 0; i + 1 < r.reach.size(); ++i) {
    EXPECT_LE(std::abs(r.reach[i + 1] - r.reach[i]), bound) << i;
    EXPECT_LE(r.reach[i + 1], r.reach[i] + 1e-15) << i;  // closing shortens the reach here
  }
  // A clearance stops it earlier; without contact it runs to the joint limits.
  KinematicReachOptions o;
  o.contact_clearance = 0.0125;
  EXPECT_LT(kinematic_reach(f, o).stop_joint1, r.stop_joint1);
  o.contact_clearance = 0.0;
  o.stop_at_contact = false;
  const auto full = kinematic_reach(f, o);
  EXPECT_EQ(full.stop_reason, ReachStop::joint_limit);
  EXPECT_NEAR(full.stop_joint1, 90 * kDeg, 1e-15);
}

TEST(KinematicReach, Even60AndDesign1StopAtTheirJointLimits) {
  for (const char* name : {"even60", "design1"}) {
    const auto r = kinematic_reach(design(name));
    EXPECT_EQ(r.stop_reason, ReachStop::joint_limit) << name;
    EXPECT_NEAR(r.stop_joint1, 60 * kDeg, 1e-15) << name;
    EXPECT_NEAR(r.reach.back(), reach_at(design(name), 1.0), 1e-14);
  }
  KinematicReachOptions o;
  o.joint1_max = 30 * kDeg;
  const auto capped = kinematic_reach(design("even60"), o);
  EXPECT_EQ(capped.stop_reason, ReachStop::joint1_max);
  EXPECT_NEAR(capped.joint1.back(), 30 * kDeg, 1e-15);
}

TEST(KinematicReach, Design2ReachesFartherThanEven60Throughout) {
  // Thesis Fig. 3-4 (bottom): a property of the two designs that this model could fail.
  const KinematicFinger d2 = design("design2"), e60 = design("even60");
  const double stop = kinematic_reach(d2).stop_joint1;
  for (double a = 1 * kDeg; a <= std::min(stop, 60 * kDeg); a += 1 * kDeg) {
    EXPECT_GT(reach_at_joint1(d2, a), reach_at_joint1(e60, a)) << a / kDeg;
  }
  EXPECT_GT(kinematic_reach(d2).workspace, 0.0);
}

TEST(KinematicReach, AdaptabilityIndicators) {
  const auto r = kinematic_reach(design("design2"));
  const KinematicFinger f = design("design2");
  EXPECT_DOUBLE_EQ(r.longest_rigid_segment, f.segment_lengths[1]);  // the proximal (2.5 parts)
  EXPECT_NEAR(r.metacarpal_length, 3.5 / 8.5 * 0.27, 1e-12);        // Fig. 3-2, from palm middle
  const auto e = kinematic_reach(design("even60"));
  EXPECT_NEAR(e.longest_rigid_segment, 0.05, 1e-12);
}

TEST(KinematicReach, GradientsMatchFiniteDifferences) {
  struct Case {
    KinematicFinger finger;
    KinematicReachOptions options;
    ReachStop expected;
  };
  std::vector<Case> cases;
  KinematicReachOptions o;
  o.gradients = true;
  o.samples = 50;
  cases.push_back({design("design2"), o, ReachStop::contact});
  cases.push_back({design("even60"), o, ReachStop::joint_limit});
  KinematicReachOptions capped = o;
  capped.joint1_max = 40 * kDeg;
  cases.push_back({design("design1"), capped, ReachStop::joint1_max});
  KinematicReachOptions clear = o;
  clear.contact_clearance = 0.01;
  cases.push_back({design("design2"), clear, ReachStop::contact});

  for (const auto& c : cases) {
    const auto r = kinematic_reach(c.finger, c.options);
    ASSERT_EQ(r.stop_reason, c.expected) << c.finger.name;
    auto metric = [&](auto getter) {
      return
          [&c, getter](const KinematicFinger& g) { return getter(kinematic_reach(g, c.options)); };
    };
    EXPECT_LT(gradient_error(c.finger, r.d_workspace,
                             metric([](const KinematicReachResult& x) { return x.workspace; })),
              1e-6)
        << c.finger.name;
    EXPECT_LT(gradient_error(c.finger, r.d_reach_at_stop,
                             metric([](const KinematicReachResult& x) { return x.reach_at_stop; })),
              1e-6)
        << c.finger.name;
    EXPECT_LT(gradient_error(c.finger, r.d_stop_joint1,
                             metric([](const KinematicReachResult& x) { return x.stop_joint1; })),
              1e-6)
        << c.finger.name;
    EXPECT_LT(
        gradient_error(c.finger, r.d_metacarpal_length,
                       metric([](const KinematicReachResult& x) { return x.metacarpal_length; })),
        1e-6);
    const auto& L = c.finger.segment_lengths;
    if (L[1] != L[2] && L[2] != L[3] && L[1] != L[3]) {  // max() is not differentiable at ties
      EXPECT_LT(gradient_error(
                    c.finger, r.d_longest_rigid_segment,
                    metric([](const KinematicReachResult& x) { return x.longest_rigid_segment; })),
                1e-6);
    }
    for (int i : {0, 17, 49}) {
      const KinematicVector row = r.d_reach.row(i).transpose();
      EXPECT_LT(gradient_error(c.finger, row, metric([i](const KinematicReachResult& x) {
                                 return x.reach[static_cast<std::size_t>(i)];
                               })),
                1e-6)
          << c.finger.name << " sample " << i;
    }
  }
}

TEST(KinematicReach, BuildingBlockGradientsMatchFiniteDifferences) {
  const KinematicFinger f = design("design2");
  for (double s : {0.0, 0.3, 0.77}) {
    KinematicVector g;
    double d_ds = 0;
    reach_at(f, s, &g, &d_ds);
    EXPECT_LT(gradient_error(f, g, [s](const KinematicFinger& x) { return reach_at(x, s); }), 1e-7);
    EXPECT_NEAR(d_ds, (reach_at(f, s + 1e-6) - reach_at(f, s - 1e-6)) / 2e-6, 1e-8);
    swept_area(f, s, &g, &d_ds);
    if (s > 0) {
      EXPECT_LT(gradient_error(f, g, [s](const KinematicFinger& x) { return swept_area(x, s); }),
                1e-7);
    }
    EXPECT_NEAR(
        d_ds,
        (swept_area(f, s + 1e-6) - swept_area(f, std::max(0.0, s - 1e-6))) / (s > 0 ? 2e-6 : 1e-6),
        1e-7);
  }
  KinematicVector g;
  reach_at_joint1(f, 45 * kDeg, &g);
  EXPECT_LT(
      gradient_error(f, g, [](const KinematicFinger& x) { return reach_at_joint1(x, 45 * kDeg); }),
      1e-7);
  // The checker itself must catch a wrong derivative.
  KinematicVector wrong = g;
  wrong[kJoint1Range] *= 1.1;
  EXPECT_GT(gradient_error(f, wrong,
                           [](const KinematicFinger& x) { return reach_at_joint1(x, 45 * kDeg); }),
            1e-3);
}

TEST(KinematicReach, RatioParametersMatchTheDesignFileAndTheirJacobian) {
  RatioFingerParameters p;
  p.length = 0.2;
  p.palm_width = 0.14;
  p.mount_angle = 45 * kDeg;
  p.ratios = {3.5, 2.5, 1.5, 1.0};
  p.joint_ranges = {90 * kDeg, 90 * kDeg, 30 * kDeg};
  RatioJacobian J;
  const KinematicFinger f = kinematic_finger(p, &J);
  const KinematicFinger file = design("design2");
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_NEAR(f.segment_lengths[k], file.segment_lengths[k], 1e-15);
  auto pack = [](const RatioFingerParameters& q) {
    Eigen::Matrix<double, kRatioParameterCount, 1> v;
    v << q.length, q.palm_width, q.mount_angle, q.ratios[0], q.ratios[1], q.ratios[2], q.ratios[3],
        q.joint_ranges[0], q.joint_ranges[1], q.joint_ranges[2];
    return v;
  };
  auto unpack = [](const Eigen::Matrix<double, kRatioParameterCount, 1>& v) {
    RatioFingerParameters q;
    q.length = v[0];
    q.palm_width = v[1];
    q.mount_angle = v[2];
    q.ratios = {v[3], v[4], v[5], v[6]};
    q.joint_ranges = {v[7], v[8], v[9]};
    return q;
  };
  const auto v = pack(p);
  for (int j = 0; j < kRatioParameterCount; ++j) {
    auto vp = v, vm = v;
    vp[j] += 1e-6;
    vm[j] -= 1e-6;
    const KinematicVector fd =
        (kinematic_finger(unpack(vp)).parameters() - kinematic_finger(unpack(vm)).parameters()) /
        2e-6;
    EXPECT_LT((fd - J.col(j)).cwiseAbs().maxCoeff(), 1e-8) << j;
  }
}

TEST(KinematicReach, BadInputsGiveClearErrors) {
  KinematicFinger f = design("design2");
  f.joint_ranges[1] = 0.0;
  try {
    kinematic_reach(f);
    FAIL() << "a zero range must be rejected";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "joints[1].range");
    EXPECT_NE(std::string(e.what()).find("(0, 180) deg"), std::string::npos) << e.what();
  }
  f = design("design2");
  f.segment_lengths[2] = -0.01;
  EXPECT_THROW(kinematic_reach(f), InputError);
  f = design("design2");
  f.mount_angle = 0.0;
  EXPECT_THROW(kinematic_reach(f), InputError);
  KinematicReachOptions o;
  o.samples = 1;
  std::string error;
  EXPECT_FALSE(o.is_valid(&error));
  EXPECT_NE(error.find("samples"), std::string::npos);
  EXPECT_THROW(kinematic_reach(design("design2"), o), InputError);
  RatioFingerParameters p;
  p.length = 0.2;
  p.palm_width = 0.14;
  p.mount_angle = 45 * kDeg;
  p.ratios = {1.0, 2.5, 1.5, 1.0};  // metacarpal shorter than half the palm
  p.joint_ranges = {1, 1, 1};
  EXPECT_THROW(kinematic_finger(p).validate("ratios"), InputError);
}

}  // namespace
}  // namespace softdrone
