#include "softdrone/control/load_torque.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "softdrone/io/input_error.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

constexpr double pi = std::numbers::pi;

// dE/dtheta = -tau (6.29), by central differences, for any model.
void expect_energy_consistent(const LoadTorque& load, double lo, double hi) {
  const double h = 1e-6;
  for (int i = 0; i <= 40; ++i) {
    const double theta = lo + (hi - lo) * (i + 0.37) / 41.0;  // off the table nodes
    const double fd = (load.energy(theta + h) - load.energy(theta - h)) / (2 * h);
    EXPECT_NEAR(fd, -load.torque(theta), 1e-7 * std::max(1.0, std::abs(load.torque(theta))))
        << load.describe() << " at " << theta;
  }
  EXPECT_NEAR(load.energy(0.0), -load.first_moment() * load.gravity(), 1e-14);
}

TEST(LoadTorque, RigidIsMinusMLGSin) {
  const RigidLoad load(0.05, 9.81);
  EXPECT_DOUBLE_EQ(load.torque(0.3), -0.05 * 9.81 * std::sin(0.3));
  EXPECT_EQ(load.torque(0.0), 0.0);
  expect_energy_consistent(load, -1.5, 1.5);
}

TEST(LoadTorque, ScaledEnergyMatchesTorque) {
  for (double s : {0.0, 0.4, 1.0, 1.7}) {
    const ScaledLoad load(0.05, s, 9.81);
    EXPECT_DOUBLE_EQ(load.torque(-0.7), s * 0.05 * 9.81 * std::sin(0.7));
    expect_energy_consistent(load, -1.5, 1.5);
  }
  // (6.28): a soft load (s <= 1) lies above... below the rigid energy bound -m_L g cos theta.
  const ScaledLoad soft(0.05, 0.5);
  for (double theta : {-1.2, -0.3, 0.4, 1.1}) {
    EXPECT_LE(soft.energy(theta), -0.05 * standard_gravity * std::cos(theta) + 1e-15);
  }
  EXPECT_THROW(ScaledLoad(0.05, -0.1), InputError);
  EXPECT_THROW(RigidLoad(-0.05), InputError);
}

TEST(LoadTorque, TableInterpolatesAndIntegratesExactly) {
  std::vector<double> angles, torques;
  for (int i = -10; i <= 10; ++i) {
    angles.push_back(0.15 * i);
    torques.push_back(-0.3 * std::sin(0.15 * i));
  }
  const TableLoad table(angles, torques, 0.05);
  EXPECT_DOUBLE_EQ(table.torque(0.15 * 3), torques[13]);
  // Midpoint of a segment: the average of its ends.
  EXPECT_NEAR(table.torque(0.075), 0.5 * (torques[10] + torques[11]), 1e-15);
  expect_energy_consistent(table, -1.49, 1.49);
  EXPECT_EQ(table.domain().first, -1.5);
  EXPECT_EQ(table.domain().second, 1.5);
  // Integral of the interpolant, by a fine midpoint sum.
  double sum = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) sum += table.torque(1.2 * (i + 0.5) / n) * 1.2 / n;
  EXPECT_NEAR(table.energy(1.2) - table.energy(0.0), -sum, 1e-9);
}

TEST(LoadTorque, TableRejectsBadInput) {
  EXPECT_THROW(TableLoad({0.0, 0.1, 0.1}, {0.0, 0.0, 0.0}, 0.05), InputError);  // not increasing
  EXPECT_THROW(TableLoad({0.2, 0.1}, {0.0, 0.0}, 0.05), InputError);
  EXPECT_THROW(TableLoad({0.1, 0.2}, {0.0, 0.0}, 0.05), InputError);   // 0 not inside
  EXPECT_THROW(TableLoad({-0.1, 0.2}, {0.0}, 0.05), InputError);       // sizes differ
  EXPECT_THROW(TableLoad({0.0}, {0.0}, 0.05), InputError);             // too short
  EXPECT_THROW(TableLoad({-2.0, 0.2}, {0.0, 0.0}, 0.05), InputError);  // beyond pi/2
  EXPECT_THROW(TableLoad({-0.1, 0.2}, {0.0, NAN}, 0.05), InputError);
  try {
    TableLoad({-0.1, 0.3, 0.2}, {0.0, 0.0, 0.0}, 0.05, 9.81, "my.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("my.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("theta[2]"), std::string::npos);
  }
}

TEST(LoadTorque, TableFileAndSpecs) {
  const test::TempDir dir("softdrone_load_torque");
  {
    std::ofstream f(dir / "t.json");
    f << R"({"theta": [-1, 0, 1], "torque": [0.2, 0, -0.2], "first_moment": 0.03})";
  }
  {
    std::ofstream f(dir / "bad.json");
    f << R"({"theta": [-1, 0, 1], "torque": [0.2, 0, -0.2], "torqe": 1})";
  }
  const auto table = make_load_torque("table:t.json", 0.05, 9.81, dir);
  EXPECT_DOUBLE_EQ(table->first_moment(), 0.03);
  EXPECT_DOUBLE_EQ(table->torque(0.5), -0.1);
  EXPECT_THROW(make_load_torque("table:bad.json", 0.05, 9.81, dir), InputError);
  EXPECT_THROW(make_load_torque("table:missing.json", 0.05, 9.81, dir), InputError);
  EXPECT_EQ(make_load_torque("rigid", 0.05, 9.81, dir)->describe(), "rigid");
  EXPECT_DOUBLE_EQ(make_load_torque("soft:0.25", 0.05, 9.81, dir)->torque(pi / 2),
                   -0.25 * 0.05 * 9.81);
  EXPECT_THROW(make_load_torque("soft:-1", 0.05, 9.81, dir), InputError);
  EXPECT_THROW(make_load_torque("soft:abc", 0.05, 9.81, dir), InputError);
  EXPECT_THROW(make_load_torque("rigidd", 0.05, 9.81, dir), InputError);
}

}  // namespace
}  // namespace softdrone
