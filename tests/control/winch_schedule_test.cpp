#include "softdrone/control/winch_schedule.hpp"

#include <gtest/gtest.h>

#include "softdrone/control/simulator_fem_load.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// Group 0 steps from 0.19 to 0.24 m at t = 1 s; group 1 ramps 0.21 -> 0.20 m over 1-2 s (slower
// than the winch); group 2 steps down 0.20 -> 0.16 m at t = 1 s.
std::function<Eigen::VectorXd(double)> setpoints() {
  Eigen::MatrixXd l(4, 3);
  l << 0.19, 0.21, 0.20,   //
      0.19, 0.21, 0.20,    //
      0.24, 0.2095, 0.16,  //
      0.24, 0.20, 0.16;
  return linear_schedule({0.0, 1.0, 1.001, 2.0}, l);
}

TEST(WinchSchedule, WindsStepsAtTheSpeedLimitAndFollowsSlowSetpoints) {
  const double v = 0.1;
  const auto w = winch_limited_schedule(setpoints(), v, 3.0);
  const auto u = setpoints();
  // Before the step: the setpoints exactly.
  EXPECT_LT((w(0.5) - u(0.5)).norm(), 1e-15);
  // The 50 mm step takes 0.5 s at 0.1 m/s: half way at 1.25 s, done by 1.5 s (one sample late).
  EXPECT_NEAR(w(1.25)(0), 0.19 + v * 0.25, 2e-4);
  EXPECT_NEAR(w(1.502)(0), 0.24, 1e-12);
  // The 40 mm shortening: 0.4 s.
  EXPECT_NEAR(w(1.2)(2), 0.20 - v * 0.2, 2e-4);
  EXPECT_NEAR(w(1.402)(2), 0.16, 1e-12);
  // The slow ramp (10 mm/s after its 0.5 mm step) is followed to within one sample.
  EXPECT_NEAR(w(1.5)(1), u(1.5)(1), 2e-5);
  EXPECT_NEAR(w(2.5)(1), 0.20, 1e-12);
  // Never faster than the winch.
  for (double t = 0.0; t < 3.0; t += 0.0007) {
    const Eigen::VectorXd rate = (w(t + 0.0007) - w(t)) / 0.0007;
    EXPECT_LE(rate.cwiseAbs().maxCoeff(), v * (1.0 + 1e-9)) << "t = " << t;
  }
  // Held after the end.
  EXPECT_LT((w(10.0) - u(10.0)).norm(), 1e-12);
}

TEST(WinchSchedule, RejectsBadInput) {
  EXPECT_THROW(winch_limited_schedule(setpoints(), 0.0, 1.0), InputError);
  EXPECT_THROW(winch_limited_schedule(setpoints(), 0.1, -1.0), InputError);
  EXPECT_THROW(winch_limited_schedule(setpoints(), 0.1, 1.0, 0.0), InputError);
}

}  // namespace
}  // namespace softdrone
