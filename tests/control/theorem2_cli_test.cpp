// The `softdrone stability` command line: JSON keys, exit codes, and the study runner.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "softdrone/control/theorem2_study.hpp"
#include "softdrone/io/input_error.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

// `softdrone stability ARGS`.
test::CliResult run_cli(const std::string& args) {
  return test::run_cli("stability " + args);
}

TEST(Theorem2Cli, JsonHasTheIssueKeys) {
  const test::CliResult r = run_cli(
      "--kv 5.6 --kr 8.81 --kw 2.54 --mass 1 --inertia 0.08 --mL 0.02 "
      "--load soft:0.5 --theta-d 0.4 --theta0 -0.2 --duration 4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"eta", "theta_eq", "theta_eq_lower", "theta_eq_upper", "er_eq", "er_eq_bound", "ev_stable",
        "evx_stable", "evz_stable", "assumptions_hold", "assumption_margin", "V_monotone",
        "V_max_increase", "theta_final"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["assumptions_hold"].get<bool>());
  EXPECT_NEAR(j["assumption_margin"].get<double>(), 0.5, 1e-12);
  EXPECT_TRUE(j["V_monotone"].get<bool>());
  EXPECT_NEAR(j["theta_final"].get<double>(), j["theta_eq"].get<double>(), 1e-6);
  EXPECT_GE(j["theta_eq"].get<double>(), j["theta_eq_lower"].get<double>());
  EXPECT_LE(j["theta_eq"].get<double>(), j["theta_eq_upper"].get<double>());
}

TEST(Theorem2Cli, RigidLoadSitsOnTheLowerBound) {
  const test::CliResult r = run_cli("--load rigid --mL 0.1 --theta-d -0.5 --duration 2 --json");
  ASSERT_EQ(r.exit_code, 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(std::abs(j["theta_eq"].get<double>()), j["theta_eq_lower"].get<double>(), 1e-14);
}

TEST(Theorem2Cli, BadParametersExitTwo) {
  const test::TempDir dir("softdrone_theorem2_cli");
  const std::string out = "--out " + (dir / "x").string();  // --out without --study
  for (const std::string& args : std::vector<std::string>{
           "--kv 0", "--kr -1", "--kw 0", "--mass -2", "--inertia 0", "--mL -0.1",
           "--theta-d 1.5708", "--theta-d -2", "--theta0 1.6", "--duration 0", "--load soft:-1",
           "--load bogus", "--load table:no.json", "--config /nonexistent.json", out}) {
    const test::CliResult r = run_cli(args + " --json");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_TRUE(r.out.empty()) << args;  // nothing on stdout when the input is rejected
  }
}

TEST(Theorem2Study, SmallSweepWritesTablesAndReportsViolations) {
  const test::TempDir dir("softdrone_theorem2_study");
  {
    std::ofstream f(dir / "study.json");
    f << R"({"duration": 3, "plots": false, "theta_d": [0.5], "theta0": [0.0],
             "loads": ["soft:0.5", "soft:2"],
             "cases": [{"name": "pre", "k_v": 5.6, "k_r": 8.81, "k_omega": 2.54, "mass": 1.0,
                        "inertia": 0.08, "m_L": 0.1}]})";
  }
  const nlohmann::json s = run_theorem2_study(dir / "study.json", dir / "out");
  EXPECT_EQ(s["runs"].get<int>(), 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.md"));
  // soft:2 breaks (6.26): the e_r bound (6.43) fails in the coupled loop, and the report names
  // the run.
  bool found = false;
  for (const auto& v : s["violations"]) {
    if (v["check"] == "er_bound") {
      EXPECT_NE(v["run"].get<std::string>().find("soft:2"), std::string::npos);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  {
    std::ofstream f(dir / "bad.json");
    f << R"({"loads": ["rigid"], "cases": [{"name": "x", "k_r": -1}]})";
  }
  EXPECT_THROW(run_theorem2_study(dir / "bad.json", dir / "out2"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "out2"));
}

}  // namespace
}  // namespace softdrone
