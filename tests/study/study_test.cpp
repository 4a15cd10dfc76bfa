#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <numbers>
#include <set>
#include <thread>

#include "softdrone/geometry/design_parameter_registry.hpp"
#include "softdrone/geometry/design_writer.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/metrics/kinematic_reach.hpp"
#include "softdrone/study/design_parameters.hpp"
#include "softdrone/study/sampling.hpp"
#include "softdrone/study/study_evaluator.hpp"
#include "softdrone/study/study_runner.hpp"
#include "softdrone/study/study_spec.hpp"
#include "softdrone/study/study_summary.hpp"
#include "softdrone/study/study_table.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {
namespace fs = std::filesystem;
const fs::path kSource = SOFTDRONE_SOURCE_DIR;
const fs::path kData = kSource / "tests" / "study" / "data";

// A path in this process's folder (ctest runs each test in its own process).
fs::path scratch(const std::string& name) {
  static const test::TempDir dir("softdrone_study");
  const fs::path p = dir / name;
  fs::remove_all(p);
  return p;
}

// Writes a study file next to the test data (so that relative paths resolve) with EDIT applied.
fs::path study_variant(const std::string& name, const std::function<void(nlohmann::json&)>& edit,
                       const std::string& from = "synthetic.json") {
  std::ifstream in(kData / from);
  nlohmann::json j;
  in >> j;
  edit(j);
  const fs::path dir = scratch("studies_" + name);
  fs::create_directories(dir);
  // The base design path is relative to the study file: make it absolute for the copy.
  j["base_design"] = (kData / j["base_design"].get<std::string>()).lexically_normal().string();
  const fs::path p = dir / (name + ".json");
  std::ofstream(p) << j.dump(2);
  return p;
}

int run_cli(const std::string& args, const std::string& env = "") {
  return test::run_cli(args, env).exit_code;
}

void expect_same_tables(const StudyTable& a, const StudyTable& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(a.header.columns, b.header.columns);
  EXPECT_EQ(a.header.fingerprint, b.header.fingerprint);
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_TRUE(same_result(a.rows[i], b.rows[i]))
        << "row " << i << " (sample " << a.rows[i].index << ")";
  }
}

// --- Sampling ---

TEST(Sampling, SobolMatchesTheFirstPointsOfTheStandardSequence) {
  // The unscrambled Joe-Kuo sequence in Gray-code order (as scipy.stats.qmc.Sobol(scramble=False)).
  const double expected[8][3] = {{0, 0, 0},
                                 {0.5, 0.5, 0.5},
                                 {0.75, 0.25, 0.25},
                                 {0.25, 0.75, 0.75},
                                 {0.375, 0.375, 0.625},
                                 {0.875, 0.875, 0.125},
                                 {0.625, 0.125, 0.875},
                                 {0.125, 0.625, 0.375}};
  const auto p = sobol_points(8, 3, 0);
  for (int i = 0; i < 8; ++i) {
    for (int d = 0; d < 3; ++d)
      EXPECT_DOUBLE_EQ(p[static_cast<std::size_t>(i)][static_cast<std::size_t>(d)], expected[i][d]);
  }
}

TEST(Sampling, SobolKeepsTheHandWrittenGeneratorsPointsDeepInTheSequence) {
  // boost::random::sobol replaced our Joe-Kuo generator; these are the old generator's points
  // 1000 and 4095 (all 10 dimensions), so shipped Sobol studies sample the same designs.
  const double expected[2][10] = {
      {0.2197265625, 0.0966796875, 0.5185546875, 0.6767578125, 0.2802734375, 0.9072265625,
       0.0458984375, 0.8994140625, 0.5009765625, 0.0693359375},
      {0.000244140625, 0.941162109375, 0.334228515625, 0.901611328125, 0.940185546875,
       0.078857421875, 0.949462890625, 0.390869140625, 0.191650390625, 0.246337890625}};
  const auto p = sobol_points(4096, kSobolMaxDimension, 0);
  for (int d = 0; d < kSobolMaxDimension; ++d) {
    EXPECT_EQ(p[1000][static_cast<std::size_t>(d)], expected[0][d]) << d;
    EXPECT_EQ(p[4095][static_cast<std::size_t>(d)], expected[1][d]) << d;
  }
  EXPECT_EQ(sobol_points(3, 2, 7)[2][1], 0.69930120278149843);  // with the digital shift
}

TEST(Sampling, SobolPointsAreStratifiedInEveryDimensionAndAreANetInTheFirstTwo) {
  for (std::uint64_t seed : {0ull, 7ull}) {
    const int m = 8, n = 1 << m;
    const auto p = sobol_points(n, kSobolMaxDimension, seed);
    for (int d = 0; d < kSobolMaxDimension; ++d) {
      std::set<int> strata;
      for (const auto& x : p) strata.insert(static_cast<int>(x[static_cast<std::size_t>(d)] * n));
      EXPECT_EQ(strata.size(), static_cast<std::size_t>(n))
          << "dimension " << d << " seed " << seed;
    }
    // (0, m, 2)-net: every elementary box of area 2^-m holds exactly one point.
    for (int k = 0; k <= m; ++k) {
      std::set<std::pair<int, int>> boxes;
      for (const auto& x : p)
        boxes.insert({static_cast<int>(x[0] * (1 << k)), static_cast<int>(x[1] * (1 << (m - k)))});
      EXPECT_EQ(boxes.size(), static_cast<std::size_t>(n)) << "k " << k;
    }
  }
  EXPECT_THROW(sobol_points(4, kSobolMaxDimension + 1, 0), std::invalid_argument);
}

TEST(Sampling, LatinHypercubeHasOnePointPerStratumAndIsSeeded) {
  const auto a = latin_hypercube(50, 4, 3), b = latin_hypercube(50, 4, 3),
             c = latin_hypercube(50, 4, 4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (int d = 0; d < 4; ++d) {
    std::set<int> strata;
    for (const auto& x : a) strata.insert(static_cast<int>(x[static_cast<std::size_t>(d)] * 50));
    EXPECT_EQ(strata.size(), 50u);
  }
}

TEST(Sampling, FullGridIsRowMajor) {
  const auto g = full_grid({2, 3});
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(g[0], (std::vector<int>{0, 0}));
  EXPECT_EQ(g[1], (std::vector<int>{0, 1}));
  EXPECT_EQ(g[3], (std::vector<int>{1, 0}));
  EXPECT_EQ(g[5], (std::vector<int>{1, 2}));
}

// --- Design parameters ---

TEST(DesignParameters, TheHumanSplitReproducesDesign2) {
  StudyDesign base{load_finger_design(kSource / "geometry" / "design2.json"), {}};
  EXPECT_NEAR(parameter_value(base, "segment_split.proximal"), 0.5, 1e-12);
  EXPECT_NEAR(parameter_value(base, "segment_split.distal"), 0.2, 1e-12);
  const StudyDesign same =
      apply_parameters(base, {"segment_split.proximal", "segment_split.distal"}, {0.5, 0.2});
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(same.finger.joints[static_cast<std::size_t>(i)].position,
                base.finger.joints[static_cast<std::size_t>(i)].position, 1e-12);
  }
  // An even split at the same length: the phalanges share their length equally.
  const StudyDesign even = apply_parameters(
      base, {"segment_split.proximal", "segment_split.distal"}, {1.0 / 3.0, 1.0 / 3.0});
  const auto s = even.finger.segment_lengths();
  EXPECT_NEAR(s[1], s[2], 1e-12);
  EXPECT_NEAR(s[2], s[3], 1e-12);
  EXPECT_NEAR(s[0] + s[1] + s[2] + s[3], 0.2, 1e-12);
  EXPECT_THROW(
      apply_parameters(base, {"segment_split.proximal", "segment_split.distal"}, {0.6, 0.5}),
      InputError);
  EXPECT_THROW(apply_parameters(base, {"joints[1].wedge_angle_deg"}, {170.0}),
               InputError);  // too wide
  EXPECT_FALSE(check_parameter_name("joints[3].depth_m").empty());
  EXPECT_TRUE(check_parameter_name("joints[2].depth_m").empty());
}

TEST(DesignParameters, EveryRegistryEntryRoundTripsThroughApplyParameters) {
  StudyDesign base{load_finger_design(kSource / "geometry" / "design2.json"), {}};
  std::set<std::string> names;
  for (const auto& p : design_parameters()) {
    EXPECT_TRUE(names.insert(p.name).second) << "listed twice: " << p.name;
    EXPECT_FALSE(p.unit.empty()) << p.name;
    const double v = p.get(base);
    EXPECT_TRUE(p.range.contains(v)) << p.name << " = " << v;
    // Writing the base value back leaves the design (and the value) unchanged.
    const StudyDesign same = apply_parameters(base, {p.name}, {v});
    EXPECT_NEAR(p.get(same), v, 1e-12 * std::abs(v)) << p.name;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(same.finger.joints[i].position, base.finger.joints[i].position, 1e-12) << p.name;
    }
    // A value outside the entry's bounds is refused with the field named.
    const double outside = std::isfinite(p.range.lo) ? p.range.lo : p.range.hi;
    try {
      (void)apply_parameters(base, {p.name}, {outside});
      ADD_FAILURE() << p.name << " accepted " << outside;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p.name), std::string::npos) << e.what();
    }
  }
  // The joint entries exist for i = 0, 1, 2 only, with their design file keys.
  for (int i = 0; i < 3; ++i) {
    const std::string j = "joints[" + std::to_string(i) + "].";
    ASSERT_NE(find_design_parameter(j + "wedge_angle_deg"), nullptr);
    EXPECT_EQ(find_design_parameter(j + "depth_m")->file_key,
              "/joints/" + std::to_string(i) + "/depth_m");
  }
  EXPECT_EQ(find_design_parameter("joints[3].wedge_angle_deg"), nullptr);
  EXPECT_EQ(find_design_parameter("joints[0].wedge_angle_degx"), nullptr);
  EXPECT_EQ(names.size(), 20u);  // 5 sizes and angles, 4 ratios, 2 splits, 3 x 2 joint, 3 material
  // The writer writes every entry with a file key: the written file has Design 2's values.
  const nlohmann::json file = design_to_json(base.finger);
  for (const auto& p : design_parameters()) {
    if (p.file_key.empty()) continue;
    EXPECT_NEAR(file.at(nlohmann::json::json_pointer(p.file_key)).get<double>(), p.get(base),
                1e-12 * std::abs(p.get(base)))
        << p.name;
  }
}

TEST(HeadlineFigures, Fig34ReachRatioAndContactAngleAtTheReadmesPrecision) {
  // README "Readings of the thesis": Design 2 stops by fingertip contact at a joint-1 angle of
  // 60.55 degrees and reaches 55% farther than the even 60/60/60 finger at 60 degrees (Fig. 3-4).
  constexpr double kDeg = std::numbers::pi / 180.0;
  const KinematicFinger d2 =
      kinematic_finger(load_finger_design(kSource / "geometry" / "design2.json"));
  const KinematicFinger even =
      kinematic_finger(load_finger_design(kSource / "geometry" / "even60.json"));
  const double ratio = reach_at_joint1(d2, 60.0 * kDeg) / reach_at_joint1(even, 60.0 * kDeg);
  EXPECT_NEAR(ratio, 1.55, 0.005) << ratio;  // "55%": whole percent
  KinematicReachOptions options;
  const KinematicReachResult r = kinematic_reach(d2, options);
  EXPECT_EQ(r.stop_reason, ReachStop::contact);
  EXPECT_NEAR(r.stop_joint1 / kDeg, 60.55, 0.005) << r.stop_joint1 / kDeg;
}

// --- Study files ---

void expect_input_error(const fs::path& study, const std::string& field) {
  try {
    (void)load_study(study);
    ADD_FAILURE() << "no error for " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(study.filename().string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(StudySpec, BadStudyFilesNameTheFileAndField) {
  expect_input_error(study_variant("typo", [](auto& j) { j["sampling"]["metod"] = "grid"; }),
                     "sampling.metod");
  expect_input_error(
      study_variant("param", [](auto& j) { j["parameters"][0]["name"] = "palm_widht_m"; }),
      "parameters[0].name");
  expect_input_error(study_variant("metric", [](auto& j) { j["metrics"] = {"workspace"}; }),
                     "metrics[0]");
  expect_input_error(study_variant("fem_metric",
                                   [](auto& j) {
                                     j["model"] = "kinematic";
                                     j["metrics"] = {"closing_tension_n"};
                                   }),
                     "metrics[0]");
  expect_input_error(study_variant("levels", [](auto& j) { j["parameters"][0].erase("levels"); }),
                     "parameters[0].levels");
  expect_input_error(
      study_variant("sobol",
                    [](auto& j) {
                      j["sampling"] = {{"method", "sobol"}, {"samples", 16}};
                      j["parameters"][0].erase("levels");
                      for (const char* n : {"length_m", "width_m", "thickness_m", "mount_angle_deg",
                                            "segment_ratios.metacarpal", "segment_ratios.proximal",
                                            "segment_ratios.medial", "segment_ratios.distal",
                                            "joints[0].depth_m"}) {
                        j["parameters"].push_back({{"name", n}, {"min", 1}, {"max", 2}});
                      }
                    }),
      "sobol sampling supports at most 10");
  expect_input_error(
      study_variant("heat",
                    [](auto& j) {
                      j["summary"] = {
                          {"heat_map",
                           {{"x", "palm_width_m"}, {"y", "length_m"}, {"value", "workspace_m2"}}}};
                    }),
      "summary.heat_map.y");
  // The command line maps them to exit code 2 and writes nothing.
  const fs::path out = scratch("bad.h5");
  EXPECT_EQ(run_cli("study run " + study_variant("cli", [](auto& j) { j["bogus"] = 1; }).string() +
                    " --out " + out.string()),
            2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run_cli("study run " + (kData / "synthetic.json").string() + " --out " + out.string() +
                    " --shard 3/3"),
            2);
  EXPECT_EQ(run_cli("study run " + (kData / "missing.json").string() + " --out " + out.string()),
            2);
  EXPECT_FALSE(fs::exists(out));
}

// --- Runner ---

TEST(StudyRunner, RowsHoldTheModelValuesInSampleOrder) {
  const StudySpec spec = load_study(kData / "synthetic.json");
  ASSERT_EQ(spec.sample_count, 40);
  const fs::path out = scratch("full.h5");
  StudyRunOptions options;
  options.progress = false;
  options.threads = 2;
  const StudyRunSummary s = run_study(spec, out, options);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.evaluated, 40);
  const StudyTable t = read_study_table(out);
  EXPECT_TRUE(t.header.complete);
  ASSERT_EQ(t.rows.size(), 40u);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    EXPECT_EQ(r.index, static_cast<long long>(i));
    ASSERT_EQ(r.status, RowStatus::ok) << r.reason;
    // Grid order: the last parameter varies fastest. Metric k = (k+1) (x0 + 2 x1).
    EXPECT_NEAR(r.values[0], 0.12 + 0.01 * static_cast<double>(i / 8), 1e-12);
    EXPECT_NEAR(r.values[1], 20.0 + 5.0 * static_cast<double>(i % 8), 1e-9);
    EXPECT_NEAR(r.values[2], r.values[0] + 2 * r.values[1], 1e-9);
    EXPECT_NEAR(r.values[3], 2 * (r.values[0] + 2 * r.values[1]), 1e-9);
  }
  // Running again finds everything present and changes nothing.
  const StudyRunSummary again = run_study(spec, out, options);
  EXPECT_EQ(again.evaluated, 0);
  EXPECT_EQ(again.existing, 40);
  expect_same_tables(read_study_table(out), t);
}

TEST(StudyRunner, ResumeAfterASimulatedKillGivesTheUninterruptedResult) {
  const fs::path study = kData / "synthetic.json";
  const fs::path full = scratch("uninterrupted.h5"), killed = scratch("killed.h5");
  ASSERT_EQ(run_cli("study run " + study.string() + " --out " + full.string()), 0);
  // The process ends abruptly (std::_Exit, nothing closed) after 13 rows.
  EXPECT_EQ(run_cli("study run " + study.string() + " --out " + killed.string() + " --threads 2",
                    "SOFTDRONE_STUDY_ABORT_AFTER_ROWS=13"),
            137);
  const StudyTable partial = read_study_table(killed);
  EXPECT_EQ(partial.rows.size(), 13u);
  EXPECT_FALSE(partial.header.complete);
  ASSERT_EQ(run_cli("study run " + study.string() + " --out " + killed.string() + " --threads 2"),
            0);
  expect_same_tables(read_study_table(killed), read_study_table(full));
}

TEST(StudyRunner, ResumeAfterARealKillGivesTheUninterruptedResult) {
  // 40 samples of 5 ms each on one thread: SIGKILL lands in the middle of the run.
  const fs::path study = study_variant("slow", [](auto& j) {
    j["synthetic"] = {{"delay_s", 0.005}};
  });
  const fs::path full = scratch("slow_full.h5"), killed = scratch("slow_killed.h5");
  ASSERT_EQ(run_cli("study run " + study.string() + " --out " + full.string() + " --threads 2"), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string out = killed.string(), path = study.string();
    ::execl(SOFTDRONE_CLI, SOFTDRONE_CLI, "study", "run", path.c_str(), "--out", out.c_str(),
            "--threads", "1", static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_EQ(run_cli("study run " + study.string() + " --out " + killed.string() + " --threads 2"),
            0);
  expect_same_tables(read_study_table(killed), read_study_table(full));
}

TEST(StudyRunner, ResumeFromATruncatedTable) {
  const StudySpec spec = load_study(kData / "synthetic.json");
  StudyRunOptions options;
  options.progress = false;
  const fs::path full = scratch("trunc_full.h5"), cut = scratch("trunc_cut.h5");
  run_study(spec, full, options);
  StudyTable t = read_study_table(full);
  StudyTable partial = t;
  partial.header.complete = false;
  partial.rows.clear();
  for (const auto& r : t.rows) {
    if (r.index % 3 == 1) partial.rows.push_back(r);  // a ragged subset, as after a kill
  }
  write_study_table(cut, partial);
  const StudyRunSummary s = run_study(spec, cut, options);
  EXPECT_EQ(s.existing, static_cast<long long>(partial.rows.size()));
  EXPECT_EQ(s.evaluated, 40 - s.existing);
  expect_same_tables(read_study_table(cut), t);
}

TEST(StudyRunner, ADifferentStudyIsNotResumedIntoAnotherTable) {
  const fs::path out = scratch("other.h5");
  StudyRunOptions options;
  options.progress = false;
  run_study(load_study(kData / "synthetic.json"), out, options);
  const StudySpec changed =
      load_study(study_variant("changed", [](auto& j) { j["parameters"][0]["max"] = 0.17; }));
  EXPECT_THROW(run_study(changed, out, options), InputError);
}

TEST(StudyRunner, ShardsMergedEqualOneRun) {
  const fs::path study = kData / "synthetic.json";
  const fs::path full = scratch("shard_full.h5");
  ASSERT_EQ(run_cli("study run " + study.string() + " --out " + full.string()), 0);
  std::string parts;
  for (int k = 0; k < 3; ++k) {
    const fs::path part = scratch("shard" + std::to_string(k) + ".h5");
    ASSERT_EQ(run_cli("study run " + study.string() + " --out " + part.string() + " --shard " +
                      std::to_string(k) + "/3"),
              0);
    EXPECT_EQ(read_study_table(part).rows.size(), k == 0 ? 14u : 13u);
    parts += " " + part.string();
  }
  const fs::path merged = scratch("merged.h5");
  ASSERT_EQ(run_cli("study merge" + parts + " --out " + merged.string()), 0);
  const StudyTable m = read_study_table(merged);
  EXPECT_TRUE(m.header.complete);
  expect_same_tables(m, read_study_table(full));
  // A shard of another study does not merge.
  const fs::path other = scratch("other_shard.h5");
  StudyRunOptions options;
  options.progress = false;
  run_study(load_study(study_variant("other", [](auto& j) { j["parameters"][0]["min"] = 0.11; })),
            other, options);
  EXPECT_EQ(run_cli("study merge" + parts + " " + other.string() + " --out " +
                    scratch("bad_merge.h5").string()),
            2);
}

TEST(StudyRunner, InfeasibleDesignsAndTimeoutsAreRecordedWithReasons) {
  const fs::path study = study_variant("infeasible", [](auto& j) {
    j["parameters"] = {{{"name", "segment_split.proximal"}, {"values", {0.3, 0.5, 0.75}}},
                       {{"name", "segment_split.distal"}, {"values", {0.2, 0.25}}}};
    j["synthetic"] = {{"hang_samples", {0}}};
    j["time_limit_s"] = 0.05;
  });
  const StudySpec spec = load_study(study);
  StudyRunOptions options;
  options.progress = false;
  const fs::path out = scratch("infeasible.h5");
  const StudyRunSummary s = run_study(spec, out, options);
  EXPECT_TRUE(s.complete);
  const StudyTable t = read_study_table(out);
  ASSERT_EQ(t.rows.size(), 6u);
  // Sample 0 (0.3, 0.2) hangs: cut off at the limit.
  EXPECT_EQ(t.rows[0].status, RowStatus::timeout);
  EXPECT_NE(t.rows[0].reason.find("time limit"), std::string::npos) << t.rows[0].reason;
  // (0.75, 0.2): a 7.9 mm medial segment cannot hold the 25 mm cutout of joint 2.
  EXPECT_EQ(t.rows[4].status, RowStatus::infeasible);
  EXPECT_NE(t.rows[4].reason.find("cannot be built: joints["), std::string::npos)
      << t.rows[4].reason;
  // (0.75, 0.25) leaves no medial segment at all.
  EXPECT_EQ(t.rows[5].status, RowStatus::infeasible);
  EXPECT_NE(t.rows[5].reason.find("segment_split"), std::string::npos) << t.rows[5].reason;
  EXPECT_TRUE(std::isnan(t.rows[5].values[2]));
  for (int i : {1, 2, 3})
    EXPECT_EQ(t.rows[static_cast<std::size_t>(i)].status, RowStatus::ok)
        << t.rows[static_cast<std::size_t>(i)].reason;
  EXPECT_EQ(s.timeout, 1);
  EXPECT_EQ(s.infeasible, 2);
  EXPECT_EQ(s.ok, 3);
}

TEST(StudyRunner, KinematicRowsEqualTheMetricsOfTheDesign) {
  const fs::path study = study_variant("kinematic", [](auto& j) {
    j["model"] = "kinematic";
    j["parameters"] = {{{"name", "segment_split.proximal"}, {"values", {0.4, 0.5}}},
                       {{"name", "segment_split.distal"}, {"values", {0.2, 0.3}}}};
    j["metrics"] = {"workspace_m2", "longest_rigid_segment_m", "tendon_force_proxy_per_m",
                    "closing_angle_deg"};
    j["reach_at_deg"] = {0, 30};
  });
  const StudySpec spec = load_study(study);
  StudyRunOptions options;
  options.progress = false;
  const fs::path out = scratch("kinematic.h5");
  run_study(spec, out, options);
  const StudyTable t = read_study_table(out);
  ASSERT_EQ(t.rows.size(), 4u);
  // Sample 2 = (0.5, 0.2) is Design 2 itself (grid order: the last parameter varies fastest).
  const FingerDesign d2 = load_finger_design(kSource / "geometry" / "design2.json");
  const KinematicFinger f = kinematic_finger(d2);
  const KinematicReachResult r = kinematic_reach(f);
  const auto& row = t.rows[2];
  ASSERT_EQ(row.status, RowStatus::ok) << row.reason;
  EXPECT_NEAR(row.values[2], r.workspace, 1e-12);
  EXPECT_NEAR(row.values[3], r.longest_rigid_segment, 1e-12);
  EXPECT_NEAR(row.values[4], 1.0 / d2.metacarpal_length(), 1e-9);
  EXPECT_NEAR(row.values[5], r.stop_joint1 * 180 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(row.values[6], d2.length, 1e-9);  // straight finger: reach = length
  EXPECT_NEAR(row.values[7], reach_at_joint1(f, std::numbers::pi / 6), 1e-12);
}

// --- Summary ---

TEST(StudySummary, ParetoFrontKeepsExactlyTheNonDominatedRows) {
  std::vector<StudyRow> rows;
  const double pts[][2] = {{1, 1}, {2, 2}, {1.5, 2.5}, {3, 3}, {2.5, 2}, {0.5, 0.5}, {3, 4}};
  for (int i = 0; i < 7; ++i) rows.push_back({i, RowStatus::ok, "", 0.0, {pts[i][0], pts[i][1]}});
  rows.push_back({7, RowStatus::infeasible, "x", 0.0, {100, 0.1}});
  // Maximise column 0, minimise column 1: (0.5,0.5), (1,1), (2.5,2), (3,3) are non-dominated.
  const auto front = pareto_front(rows, 0, 1);
  std::vector<long long> indices;
  for (auto i : front) indices.push_back(rows[i].index);
  EXPECT_EQ(indices, (std::vector<long long>{5, 0, 4, 3}));
}

TEST(StudySummary, WritesTheCsvFrontAndReferences) {
  const fs::path study = study_variant("summary", [](auto& j) {
    j["model"] = "kinematic";
    j["parameters"] = {
        {{"name", "segment_split.proximal"}, {"min", 0.3}, {"max", 0.5}, {"levels", 3}},
        {{"name", "segment_split.distal"}, {"min", 0.2}, {"max", 0.3}, {"levels", 3}}};
    j["summary"] = {{"reference_designs", {"../../geometry/design2.json"}}};
  });
  // The reference path is relative to the study copy: point it at the repository design.
  nlohmann::json j;
  std::ifstream(study) >> j;
  j["summary"]["reference_designs"] = {(kSource / "geometry" / "design2.json").string()};
  std::ofstream(study) << j.dump(2);
  StudyRunOptions options;
  options.progress = false;
  const fs::path out = scratch("summary.h5"), dir = scratch("summary_dir");
  run_study(load_study(study), out, options);
  StudySummaryOptions so;
  so.plots = false;
  const nlohmann::json report = write_study_summary(out, dir, so);
  EXPECT_TRUE(fs::exists(dir / "rows.csv"));
  EXPECT_TRUE(fs::exists(dir / "pareto.csv"));
  EXPECT_TRUE(fs::exists(dir / "summary.md"));
  ASSERT_EQ(report["reference_designs"].size(), 1u);
  EXPECT_EQ(report["reference_designs"][0]["name"], "design2");
  EXPECT_NEAR(report["reference_designs"][0]["parameters"]["segment_split.proximal"].get<double>(),
              0.5, 1e-12);
  EXPECT_FALSE(report["pareto"]["front"].empty());
  std::ifstream csv(dir / "rows.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 10);  // header + 9 rows
}

// Every study file shipped in studies/ loads: a file a user is pointed at must not fail on its
// own keys (the study files are those with "parameters" and "sampling").
TEST(ShippedStudies, EveryStudyFileLoads) {
  int studies = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "studies")) {
    if (entry.path().extension() != ".json") continue;
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(entry.path()));
    if (!j.is_object() || !j.contains("parameters") || !j.contains("sampling")) continue;
    ++studies;
    try {
      const StudySpec spec = load_study(entry.path());
      EXPECT_GT(spec.sample_count, 0) << entry.path();
    } catch (const std::exception& e) {
      ADD_FAILURE() << entry.path() << ": " << e.what();
    }
  }
  EXPECT_GE(studies, 3);
}

}  // namespace
}  // namespace softdrone
