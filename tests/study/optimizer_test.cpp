#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/metrics/kinematic_reach.hpp"
#include "softdrone/optim/gradient_check.hpp"
#include "softdrone/study/design_optimizer.hpp"
#include "softdrone/study/fem_study_model.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {
namespace fs = std::filesystem;
const fs::path kSource = SOFTDRONE_SOURCE_DIR;
const fs::path kData = kSource / "tests" / "study" / "data";

// A path in this process's folder (ctest runs each test in its own process).
fs::path scratch(const std::string& name) {
  static const test::TempDir dir("softdrone_optimizer");
  return dir / name;
}

DesignOptimizationSpec workspace_spec() {
  DesignOptimizationSpec s;
  s.name = "gradients";
  s.base.finger = load_finger_design(kSource / "geometry" / "design2.json");
  s.variables = {{"segment_ratios.proximal", 1.0, 4.0},  {"segment_ratios.medial", 0.5, 3.0},
                 {"segment_ratios.distal", 0.5, 2.0},    {"palm_width_m", 0.1, 0.18},
                 {"joints[0].wedge_angle_deg", 30, 100}, {"joints[1].wedge_angle_deg", 30, 100},
                 {"joints[2].wedge_angle_deg", 10, 60}};
  s.longest_rigid_segment_max = 0.07;
  s.metacarpal_min = 0.1;
  s.require_contact = true;
  return s;
}

TEST(DesignOptimizer, AnalyticGradientsMatchFiniteDifferences) {
  const DesignOptimizationSpec spec = workspace_spec();
  const KinematicDesignProblem problem(spec);
  Eigen::VectorXd x = problem.base_point();
  for (const Eigen::VectorXd& point :
       {x, Eigen::VectorXd(x + 0.03 * Eigen::VectorXd::Ones(x.size()))}) {
    const auto g = optim::check_gradient(
        [&](const Eigen::VectorXd& y, Eigen::VectorXd* grad) { return problem.objective(y, grad); },
        point, 1e-6, 1e-8);
    EXPECT_TRUE(g.passed(1e-5)) << g.relative_error << "\n"
                                << g.analytic.transpose() << "\n"
                                << g.numeric.transpose();
    const auto j = optim::check_jacobian([&](const Eigen::VectorXd& y, Eigen::VectorXd& v,
                                             Eigen::MatrixXd* J) { problem.constraints(y, v, J); },
                                         point, 1e-6, 1e-8);
    EXPECT_TRUE(j.passed(1e-5)) << j.relative_error;
  }
  // The checker itself catches a wrong derivative (the gradient of the wrong sign).
  const auto bad = optim::check_gradient(
      [&](const Eigen::VectorXd& y, Eigen::VectorXd* grad) {
        const double v = problem.objective(y, grad);
        if (grad) *grad *= -1.0;
        return v;
      },
      x, 1e-6, 1e-8);
  EXPECT_FALSE(bad.passed(1e-3));
}

TEST(DesignOptimizer, ConstraintsAreSatisfiedExactlyWhenTheDesignValidates) {
  // At Design 2 itself, the cutout constraints hold (it is a valid design file), the rigid
  // segment bound 0.07 m is violated by the 0.079 m proximal segment.
  const DesignOptimizationSpec spec = workspace_spec();
  const KinematicDesignProblem problem(spec);
  Eigen::VectorXd g;
  problem.constraints(problem.base_point(), g, nullptr);
  ASSERT_EQ(g.size(), problem.constraint_count());
  EXPECT_NEAR(g[0], 2.5 * 0.27 / 8.5 - 0.07, 1e-12);
  const int cutouts = static_cast<int>(cutout_inequalities().size());
  ASSERT_EQ(cutouts, 9);  // 6 inside a segment, 2 overlaps, the tendon attachment
  for (int i = 3; i < 3 + cutouts; ++i)
    EXPECT_LT(g[i], 0.0) << problem.constraint_names()[static_cast<std::size_t>(i)];
  EXPECT_LT(g[3 + cutouts], 0.0);  // metacarpal 3.5 / 8.5 * 0.27 = 0.111 m >= 0.1 m
  // Design 2's fingertips touch near 60 degrees, before the 90-degree limit.
  EXPECT_LT(g[4 + cutouts], 0.0);
}

TEST(DesignOptimizer, CutoutConstraintsAreTheDesignValidationsInequalities) {
  // Without a margin the optimizer's cutout constraints hold exactly where the design file
  // validates: one inequality in one place (the old optimizer required 2 h + margin <= s).
  DesignOptimizationSpec spec;
  spec.base.finger = load_finger_design(kSource / "geometry" / "design2.json");
  spec.cutout_margin = 0.0;
  for (const char* name :
       {"joints[0].wedge_angle_deg", "joints[1].wedge_angle_deg", "joints[2].wedge_angle_deg"}) {
    spec.variables = {{name, 1.0, 179.0}};
    const KinematicDesignProblem problem(spec);
    int feasible = 0, infeasible = 0;
    for (double angle = 20.0; angle < 178.0; angle += 1.0) {
      Eigen::VectorXd x(1), g;
      x << angle;
      problem.constraints(x, g, nullptr);
      bool validates = true;
      try {
        (void)problem.design(x);
      } catch (const InputError&) {
        validates = false;
      }
      EXPECT_EQ(g.maxCoeff() < 0.0, validates) << name << " = " << angle << " deg";
      (validates ? feasible : infeasible) += 1;
    }
    EXPECT_GT(feasible, 0) << name;  // the sweep crosses the boundary
    EXPECT_GT(infeasible, 0) << name;
  }
}

TEST(DesignOptimizer, FindsTheClosedFormOptimumAndWritesALoadableDesign) {
  const DesignOptimizationSpec spec = load_design_optimization(kData / "closed_form_reach.json");
  const fs::path out = scratch("closed_form");
  const DesignOptimizationResult r = optimize_design(spec, out);
  ASSERT_TRUE(r.feasible) << optim::to_string(r.status);
  EXPECT_EQ(r.status, optim::Status::converged);
  EXPECT_EQ(r.starts.size(), 3u);
  EXPECT_LT(r.gradient_check_error, 1e-5);
  // Closed form: proximal = medial = 0.4 of the phalanges (the bound), distal the rest.
  EXPECT_NEAR(r.x[0], 0.4, 1e-6);
  EXPECT_NEAR(r.x[1], 0.2, 1e-6);
  EXPECT_LE(r.constraint_violation, 1e-8);
  // (The base design, Design 2, reaches further but violates the bound: proximal 0.5 > 0.4.)
  // The design file loads like any other and has the optimum's segments and reach.
  const FingerDesign d = load_finger_design(r.design_file);
  const auto s = d.segment_lengths();
  const double phalanges = s[1] + s[2] + s[3];
  EXPECT_NEAR(s[1] / phalanges, 0.4, 1e-6);
  EXPECT_NEAR(s[3] / phalanges, 0.2, 1e-6);
  EXPECT_NEAR(s[0] + phalanges, 0.2, 1e-12);  // fixed total length
  EXPECT_NEAR(reach_at_joint1(kinematic_finger(d), 30.0 * std::numbers::pi / 180.0), r.objective,
              1e-9);
  // Every other feasible split on a fine grid reaches less (the optimum is global here).
  for (double p = 0.16; p <= 0.4 + 1e-9; p += 0.02) {
    for (double q = 0.06; q <= 0.6; q += 0.02) {
      if (1.0 - p - q > 0.4 + 1e-9 || 1.0 - p - q < 0.05) continue;
      Eigen::VectorXd x(2);
      x << p, q;
      const KinematicDesignProblem problem(spec);
      Eigen::VectorXd g;
      problem.constraints(x, g, nullptr);
      if (g.maxCoeff() > 0.0) continue;
      EXPECT_LE(problem.metric(x), r.objective + 1e-12) << p << " " << q;
    }
  }
}

TEST(DesignOptimizer, BadOptimizationFilesNameTheField) {
  nlohmann::json j;
  std::ifstream(kData / "closed_form_reach.json") >> j;
  j["base_design"] = (kSource / "geometry" / "design2.json").string();
  j["variables"][0]["name"] = "length_m";
  const fs::path p = scratch("bad_opt.json");
  std::ofstream(p) << j.dump();
  try {
    (void)load_design_optimization(p);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("variables[0].name"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("total length is fixed"), std::string::npos) << e.what();
  }
  EXPECT_EQ(
      test::run_cli("optimize " + p.string() + " --out " + scratch("bad_out").string()).exit_code,
      2);
  EXPECT_FALSE(fs::exists(scratch("bad_out")));
}

TEST(DesignOptimizer, RefineFemWithoutAFemRefinementBlockKeepsTheKinematicConstraints) {
  // `softdrone optimize --refine-fem` on a file without "fem_refinement": the one default
  // method (COBYLA) keeps the kinematic constraints; the old struct default (BOBYQA, bounds
  // only) dropped them.
  DesignOptimizationSpec spec = load_design_optimization(kData / "refine_without_block.json");
  EXPECT_FALSE(spec.fem_refinement);
  EXPECT_EQ(spec.fem_method, kDefaultFemRefinementMethod);
  spec.fem_refinement = true;  // what --refine-fem does
  spec.fem_max_evaluations = 20;
  // A stand-in FEM metric growing with the palm: unconstrained, the refinement would take the
  // 0.2 m bound, past the rigid-segment bound at 0.1508 m.
  set_fem_design_objective(
      [](const StudyDesign& d, const nlohmann::json&) { return d.finger.palm_width; });
  const DesignOptimizationResult r = optimize_design(spec, scratch("refine_default"));
  set_fem_design_objective(fem_design_objective);
  ASSERT_TRUE(r.feasible) << optim::to_string(r.status);
  ASSERT_TRUE(r.fem.is_object()) << r.fem.dump();
  EXPECT_EQ(r.fem["method"], "nlopt-cobyla") << r.fem.dump();
  Eigen::VectorXd x(1), g;
  x << r.fem["parameters"]["palm_width_m"].get<double>();
  KinematicDesignProblem(spec).constraints(x, g, nullptr);
  EXPECT_LE(g.maxCoeff(), 1e-6) << r.fem.dump();
  EXPECT_LE(x[0], 0.1508 + 1e-6) << r.fem.dump();
}

}  // namespace
}  // namespace softdrone
