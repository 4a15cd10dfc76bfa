// The FEM study model and the FEM refinement (issue 6): small meshes and few continuation steps,
// because each design is meshed and solved; the claims (rows equal the sweep of the design,
// resume equality, reasons, penalties) do not depend on the resolution.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "softdrone/io/input_error.hpp"
#include "softdrone/metrics/fem_reach.hpp"
#include "softdrone/study/design_optimizer.hpp"
#include "softdrone/study/fem_study_model.hpp"
#include "softdrone/study/study_runner.hpp"
#include "softdrone/study/study_spec.hpp"
#include "softdrone/study/study_table.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {
namespace fs = std::filesystem;
const fs::path kSource = SOFTDRONE_SOURCE_DIR;
const fs::path kData = kSource / "tests" / "study" / "data";
constexpr double kDeg = std::numbers::pi / 180.0;

// A path in this process's folder (ctest runs each test in its own process).
fs::path scratch(const std::string& name) {
  static const test::TempDir dir("softdrone_fem_study");
  const fs::path p = dir / name;
  fs::remove_all(p);
  return p;
}

int run_cli(const std::string& args, const std::string& env = "") {
  return test::run_cli(args, env).exit_code;
}

TEST(FemStudy, RowsAreTheSweepOfEachDesignAndResumeAfterAKillGivesTheSameTable) {
  const fs::path study = kData / "fem_small.json";
  const fs::path full = scratch("fem_full.h5"), killed = scratch("fem_killed.h5");
  ASSERT_EQ(run_cli("study run " + study.string() + " --out " + full.string() + " --threads 2"), 0);
  // Killed (std::_Exit) after the first row, then resumed with the same command.
  EXPECT_EQ(run_cli("study run " + study.string() + " --out " + killed.string() + " --threads 1",
                    "SOFTDRONE_STUDY_ABORT_AFTER_ROWS=1"),
            137);
  EXPECT_EQ(read_study_table(killed).rows.size(), 1u);
  ASSERT_EQ(run_cli("study run " + study.string() + " --out " + killed.string() + " --threads 2"),
            0);
  const StudyTable a = read_study_table(full), b = read_study_table(killed);
  ASSERT_EQ(a.rows.size(), 2u);
  ASSERT_EQ(b.rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_TRUE(same_result(a.rows[i], b.rows[i])) << i;

  // Columns: 2 parameters, then workspace, longest rigid, closing angle, stiffness, tension,
  // reach at 0, 5 and 60 degrees.
  const StudySpec spec = load_study(study);
  const auto& d2 = a.rows[0];  // split 0.5 / 0.2 = Design 2
  ASSERT_EQ(d2.status, RowStatus::ok) << d2.reason;
  StudyDesign design;
  design.finger = load_finger_design(kSource / "geometry" / "design2.json");
  design.material = spec.base.material;
  FemReachOptions o = spec.fem;
  o.fingertip_stiffness = true;
  const FemReachResult r = fem_design_sweep(design, o, nullptr);
  ASSERT_EQ(r.steps.size(), 3u);
  EXPECT_NEAR(d2.values[2], r.workspace, 1e-12);
  EXPECT_NEAR(d2.values[3], 0.0794, 1e-4);  // the proximal segment (geometric)
  EXPECT_NEAR(d2.values[4], r.final_joint1 / kDeg, 1e-9);
  EXPECT_NEAR(d2.values[5], r.fingertip_stiffness, 1e-9 * r.fingertip_stiffness);
  EXPECT_NEAR(d2.values[6], r.steps.back().flexor_tension, 1e-9);
  EXPECT_NEAR(d2.values[7], r.steps.front().reach, 1e-12);  // 0 degrees: the straight finger
  EXPECT_NEAR(d2.values[7], 0.2, 2e-3);
  EXPECT_EQ(fem_reach_at_joint1(r, 2 * kDeg), d2.values[8]);
  EXPECT_LT(d2.values[8], d2.values[7]);  // the tip comes in as the finger closes
  EXPECT_TRUE(std::isnan(d2.values[9]));  // the sweep ends near 4 degrees
  // Physical ranges: a silicone finger of 0.2 m has a fingertip stiffness of tens of N/m (the
  // cantilever 3 E I / L^3 = 3 * 1e6 * 0.02 * 0.025^3 / 12 / 0.2^3 = 9.8 N/m for the full
  // section; the cutouts soften it, the mount stiffens nothing), and closing ~4 degrees takes about
  // a newton (docs/reach.md: ~1.1 N at 2 degrees, the tension grows with the angle).
  EXPECT_GT(d2.values[5], 1.0);
  EXPECT_LT(d2.values[5], 100.0);
  EXPECT_GT(d2.values[6], 0.3);
  EXPECT_GT(d2.values[4], 3.0);
  // Sample 1 (0.75 / 0.2) cannot be built; its reason names the field.
  EXPECT_EQ(a.rows[1].status, RowStatus::infeasible);
  EXPECT_NE(a.rows[1].reason.find("cannot be built: joints["), std::string::npos)
      << a.rows[1].reason;
}

TEST(FemStudy, TheTimeLimitCutsTheSweepAndBadFemKeysNameTheField) {
  nlohmann::json j;
  std::ifstream(kData / "fem_small.json") >> j;
  j["parameters"] = {{{"name", "segment_split.proximal"}, {"values", {0.5}}}};
  j["time_limit_s"] = 1e-3;  // expires while the design is meshed
  const StudySpec spec = load_study_json(j, kData / "fem_small.json");
  const Evaluation e = evaluate_sample(spec, 0, Deadline::after(spec.time_limit_s));
  EXPECT_EQ(e.status, RowStatus::timeout);
  EXPECT_NE(e.reason.find("time limit"), std::string::npos) << e.reason;
  for (double v : e.metrics) EXPECT_TRUE(std::isnan(v));

  j["fem"]["steps"] = 0;
  try {
    load_study_json(j, kData / "fem_small.json");
    FAIL() << "accepted fem.steps = 0";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("fem.steps"), std::string::npos) << err.what();
  }
  j["fem"] = {{"steps", 2}};
  j["model"] = "kinematic";
  j["metrics"] = {"workspace_m2"};
  EXPECT_THROW(load_study_json(j, kData / "fem_small.json"), InputError);  // fem needs model fem
}

TEST(FemRefinement, ImprovesOnAPoorKinematicOptimumAndWritesItsDesignFile) {
  DesignOptimizationSpec spec = load_design_optimization(kData / "fem_refinement_improves.json");
  EXPECT_FALSE(spec.fem_refinement);  // off unless enabled or --refine-fem
  spec.fem_refinement = true;
  const fs::path out = scratch("refine");
  const DesignOptimizationResult r = optimize_design(spec, out);
  ASSERT_TRUE(r.feasible);
  // The kinematic optimum is the 0.6 bound: the poor start for the FEM metric.
  EXPECT_NEAR(r.x[0], 0.6, 1e-6);
  ASSERT_TRUE(r.fem.is_object()) << r.fem.dump();
  EXPECT_EQ(r.fem["method"], "nlopt-cobyla") << r.fem.dump();  // the default
  EXPECT_LE(r.fem["evaluations"].get<int>(), 2) << r.fem.dump();
  EXPECT_EQ(r.fem["failed_evaluations"].get<int>(), 0);
  const double f0 = r.fem["initial_fem_objective"].get<double>();
  const double f = r.fem["fem_objective"].get<double>();
  ASSERT_GT(f0, 0.0);
  // Better by more than the remeshing noise (~0.6% for a change of 1e-10 in the split).
  EXPECT_GT(f, 1.02 * f0) << r.fem.dump();
  const double split = r.fem["parameters"]["segment_split.proximal"].get<double>();
  EXPECT_LT(split, 0.6 - 0.01) << r.fem.dump();  // towards the shorter proximal segment
  // The kinematic optimum's file and the refined one load as designs with their splits.
  EXPECT_NO_THROW(load_finger_design(r.design_file));
  ASSERT_TRUE(r.fem.contains("design_file")) << r.fem.dump();
  const FingerDesign refined = load_finger_design(r.fem["design_file"].get<std::string>());
  const auto& q = refined.segment_ratios;
  EXPECT_NEAR(q[1] / (q[1] + q[2] + q[3]), split, 1e-12);
}

TEST(FemRefinement, FailedCandidatesArePenalisedNotFatal) {
  DesignOptimizationSpec spec = load_design_optimization(kData / "fem_refinement.json");
  spec.fem_refinement = true;
  spec.fem_max_evaluations = 12;
  // The kinematic optimum is the 0.15 m bound. A stand-in FEM objective fails (throws as a
  // mesher would, or NaN as an unsolvable design) everywhere below it: every step the search
  // takes fails, and it must end at the start, never crash.
  set_fem_design_objective([](const StudyDesign& d, const nlohmann::json&) {
    if (d.finger.palm_width < 0.145) throw ComputationError("mesher failed (stand-in)");
    if (d.finger.palm_width < 0.15 - 1e-12) return std::numeric_limits<double>::quiet_NaN();
    return 0.5;
  });
  const DesignOptimizationResult r = optimize_design(spec, scratch("penalty"));
  set_fem_design_objective(fem_design_objective);
  ASSERT_TRUE(r.fem.is_object()) << r.fem.dump();
  EXPECT_GT(r.fem["failed_evaluations"].get<int>(), 0) << r.fem.dump();
  EXPECT_NEAR(r.fem["parameters"]["palm_width_m"].get<double>(), 0.15, 1e-12) << r.fem.dump();
  EXPECT_EQ(r.fem["fem_objective"].get<double>(), 0.5);
}

}  // namespace
}  // namespace softdrone
