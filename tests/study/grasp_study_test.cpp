// The grasp model of studies on a small two-box-finger gripper: the study file's checks, and a
// grid of rigid-gripper trials over the start and the grasp speed, run and summarised (outcome
// map and rates with one entry per trial).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "softdrone/grasp/grasp_rom.hpp"
#include "softdrone/grasp/grasp_spec.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/finger_frame.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/study/grasp_study_model.hpp"
#include "softdrone/study/study_runner.hpp"
#include "softdrone/study/study_spec.hpp"
#include "softdrone/study/study_summary.hpp"
#include "support/coarse_design2_finger.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {

void write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// Two box fingers (inner faces 2 cm from the axis) flying a min-snap pass over a small sphere;
// the rigid comparator closes by 25 degrees around the grasp time.
void write_trial(const std::filesystem::path& dir) {
  write(dir / "scene.json", R"({
    "mesh": {"box": [0.02, 0.02, 0.1], "cells": [1, 1, 3],
             "copies": [{"center": [0.03, 0, -0.05]}, {"center": [-0.03, 0, -0.05], "yaw_deg": 180}]},
    "material": {"youngs_modulus": 1e5, "poisson_ratio": 0.3, "density": 500},
    "pins": {"box": [[-1, -1, -1e-9], [1, 1, 1]]}, "pin_stiffness": 1e5})");
  write(dir / "path.json", R"({"waypoints": [
    {"t": 0.0, "p": [-0.2, 0, 0.3]},
    {"t": 0.6, "p": [0, 0, 0.118], "v": [0.3, 0, 0]},
    {"t": 1.0, "p": [0.12, 0, 0.25]}]})");
  write(dir / "flight.json", R"({"duration": 1.0, "time_step": 0.001, "control_rate_hz": 100,
    "body": {"mass": 1.0}, "reference": {"type": "trajectory", "file": "path.json"},
    "initial": {"nominal": true}})");
  write(dir / "rigid.json", R"({"simulation": "flight.json",
    "gripper": {"scene": "scene.json",
                "rigid": {"times": [0, 0.5, 0.7], "angles_deg": [[0], [0], [25]], "max_torque": 0.2}},
    "object": {"shape": "sphere", "dimensions": [0.012], "mass": 0.02, "position": [0, 0, 0.0125]},
    "dynamics": {"time_step": 0.01}})");
}

std::string study_json(const std::string& extra) {
  return R"({"name": "grasp_grid", "model": "grasp", "trials": ["rigid.json"],
    "parameters": [{"name": "start.x", "values": [-0.25, -0.15]},
                   {"name": "grasp_speed_m_s", "values": [0.2, 0.4]}],
    "sampling": {"method": "grid"},
    "metrics": ["success", "outcome_code", "object_lift_m", "max_penetration_m"],
    "time_limit_s": 120)" +
         extra + "}";
}

TEST(GraspStudy, StudyFilesAreCheckedAgainstTheGraspModel) {
  const test::TempDir dir("softdrone_grasp_study_spec");
  write_trial(dir.path());
  auto refused = [&](const std::string& json, const std::string& needle) {
    write(dir / "study.json", json);
    try {
      (void)load_study(dir / "study.json");
      ADD_FAILURE() << "accepted: " << json;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  write(dir / "study.json", study_json(""));
  EXPECT_EQ(load_study(dir / "study.json").sample_count, 4);
  refused(
      R"({"model": "grasp", "trials": ["rigid.json"], "parameters": [{"name": "length_m", "values": [0.2]}],
              "sampling": {"method": "grid"}, "metrics": ["success"]})",
      "unknown parameter \"length_m\" of the grasp model");
  refused(
      R"({"model": "grasp", "trials": ["rigid.json"], "parameters": [{"name": "trial", "values": [1]}],
              "sampling": {"method": "grid"}, "metrics": ["success"]})",
      "not an index into \"trials\"");
  refused(
      R"({"model": "grasp", "trials": ["rigid.json", "rigid.json"], "parameters": [{"name": "repeat", "values": [0, 1]}],
              "sampling": {"method": "grid"}, "metrics": ["success"]})",
      "need the parameter \"trial\"");
  refused(
      R"({"model": "grasp", "trials": ["missing.json"], "parameters": [{"name": "repeat", "values": [0]}],
              "sampling": {"method": "grid"}, "metrics": ["success"]})",
      "no such trial file");
  refused(
      R"({"model": "grasp", "trial": "rigid.json", "parameters": [{"name": "repeat", "values": [0]}],
              "sampling": {"method": "grid"}, "metrics": ["workspace_m2"]})",
      "unknown metric \"workspace_m2\" of the grasp model");
  refused(
      R"({"model": "grasp", "trial": "rigid.json", "parameters": [{"name": "grasp_speed_m_s", "values": [0.2]}],
              "sampling": {"method": "grid"}, "metrics": ["success"],
              "summary": {"rates": {"x": "grasp_speed_m_s"}}})",
      "needs the metric \"outcome_code\"");
}

TEST(GraspStudy, AGridOfRigidTrialsRunsAndIsSummarised) {
  const test::TempDir dir("softdrone_grasp_study_run");
  write_trial(dir.path());
  write(dir / "study.json",
        study_json(R"(, "summary": {"outcome_map": {"x": "start.x", "y": "grasp_speed_m_s"},
                                     "rates": {"x": "grasp_speed_m_s"}})"));
  const StudySpec spec = load_study(dir / "study.json");
  StudyRunOptions options;
  options.progress = false;
  options.threads = 1;
  const StudyRunSummary s = run_study(spec, dir / "table.h5", options);
  ASSERT_TRUE(s.complete);
  EXPECT_EQ(s.ok, 4) << "failed " << s.failed << ", infeasible " << s.infeasible;
  const StudyTable table = read_study_table(dir / "table.h5");
  ASSERT_EQ(table.rows.size(), 4u);
  for (const StudyRow& r : table.rows) {
    ASSERT_EQ(r.status, RowStatus::ok) << r.reason;
    EXPECT_FALSE(r.reason.empty());  // the outcome's reason in words
    const double success = r.values[2], code = r.values[3];
    EXPECT_TRUE(code == 0 || code == 1 || code == 2 || code == 3) << code;
    EXPECT_EQ(success, code == 0 ? 1.0 : 0.0);
    EXPECT_EQ(r.values[5], 0.0);  // no penetration
  }
  StudySummaryOptions summary;
  summary.plots = false;
  const nlohmann::json report = write_study_summary(dir / "table.h5", dir / "summary", summary);
  ASSERT_TRUE(report.contains("rates")) << report.dump(2);
  const nlohmann::json& rates = report["rates"]["groups"][0]["rates"];
  ASSERT_EQ(rates.size(), 2u);
  for (const auto& r : rates) EXPECT_EQ(r["trials"], 2);
  ASSERT_EQ(report["outcome_map"]["maps"].size(), 1u);
  EXPECT_EQ(report["outcome_map"]["maps"][0]["cells"], 4);
  EXPECT_TRUE(std::filesystem::exists(dir / "summary" / "outcome_map.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "summary" / "rates.csv"));
}

// A study of two moduli lists one reduced model per finger; each soft trial takes the one
// trained on its finger (by fingerprint) and a finger without one is refused by name.
TEST(GraspStudy, EachSoftTrialUsesTheReducedModelOfItsFinger) {
  const test::TempDir dir("softdrone_grasp_study_roms");
  const FemScene soft = test::coarse_design2_finger(dir);
  RomTrainingOptions options = test::narrow_training_box(0);
  options.samples = 4;
  write_reduced_model(dir / "soft.h5", train_reduced_model(soft, options));
  FemScene stiff = soft;
  stiff.material.youngs_modulus *= 10.0;
  ASSERT_NE(scene_body_fingerprint(stiff, 0), scene_body_fingerprint(soft, 0));
  EXPECT_EQ(grasp_reduced_model_for({dir / "soft.h5"}, soft)->fingerprint,
            scene_body_fingerprint(soft, 0));
  try {
    (void)grasp_reduced_model_for({dir / "soft.h5"}, stiff);
    ADD_FAILURE() << "the stiff finger took the soft finger's model";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("none of the study's reduced models"), std::string::npos) << what;
    EXPECT_NE(what.find(scene_body_fingerprint(stiff, 0)), std::string::npos) << what;
    EXPECT_NE(what.find("soft.h5"), std::string::npos) << what;
  }
  write_trial(dir.path());
  write(dir / "study.json", study_json(R"(, "grasp": {"rom": ["soft.h5", "soft.h5"]})"));
  EXPECT_EQ(load_study(dir / "study.json").grasp_roms.size(), 2u);
  write(dir / "study.json", study_json(R"(, "grasp": {"rom": "soft.h5"})"));
  EXPECT_EQ(load_study(dir / "study.json").grasp_roms.size(), 1u);
  // study run --rom: the models replace the study's and enter its fingerprint.
  write(dir / "study.json", study_json(""));
  StudySpec given = load_study(dir / "study.json");
  const std::string before = given.fingerprint;
  use_grasp_roms(given, {dir / "soft.h5"});
  EXPECT_EQ(given.grasp_roms.size(), 1u);
  EXPECT_NE(given.fingerprint, before);
  EXPECT_THROW(use_grasp_roms(given, {dir / "gone.h5"}), InputError);
  for (const std::string& bad : {std::string(R"([])"), std::string(R"(["soft.h5", "gone.h5"])")}) {
    write(dir / "study.json", study_json(R"(, "grasp": {"rom": )" + bad + "}"));
    EXPECT_THROW((void)load_study(dir / "study.json"), InputError) << bad;
  }
}

// "auto" for a grasp: the grasp training (contact snapshots, the force scaled with E) cached as
// <fingerprint>-grasp.h5; a study's "auto", a trial's own gripper.rom, or none (the full FEM).
TEST(GraspStudy, AutoAndTheTrialsOwnRomChooseTheSoftFingersModel) {
  const test::TempDir dir("softdrone_grasp_study_auto");
  const FemScene soft = test::coarse_design2_finger(dir);
  const RomTrainingOptions grasp = grasp_rom_training_options(soft);
  EXPECT_EQ(grasp.samples, 24);
  EXPECT_EQ(grasp.modes, 40);
  EXPECT_EQ(grasp.contact_points, 12);
  EXPECT_DOUBLE_EQ(grasp.contact_force, 2.0 * soft.material.youngs_modulus / 1e6);
  RomTrainingOptions travel;
  set_rest_length_box(travel, soft, std::nullopt, "rom");
  EXPECT_EQ(grasp.rest_length_min, travel.rest_length_min);
  EXPECT_EQ(grasp.rest_length_max, travel.rest_length_max);
  FemScene stiff = soft;
  stiff.material.youngs_modulus *= 10.0;
  EXPECT_DOUBLE_EQ(grasp_rom_training_options(stiff).contact_force, 10.0 * grasp.contact_force);

  // A small model stands in for the trained one, in the file and in the grasp cache slot: "auto"
  // must read it from there, not train (a trained one would have 24 samples).
  RomTrainingOptions small = test::narrow_training_box(0);
  small.samples = 4;
  const ReducedModel model = train_reduced_model(soft, small);
  write_reduced_model(dir / "soft.h5", model);
  const std::filesystem::path cache = dir / "cache";
  ASSERT_EQ(::setenv("XDG_CACHE_HOME", cache.c_str(), 1), 0);
  const std::filesystem::path slot = auto_rom_path(soft, "grasp");
  EXPECT_EQ(slot.filename().string(), scene_body_fingerprint(soft, 0) + "-grasp.h5");
  std::filesystem::create_directories(slot.parent_path());
  write_reduced_model(slot, model);

  StudySpec spec;
  EXPECT_EQ(trial_reduced_model(spec, soft), nullptr);  // nothing named: the full FEM
  FemScene named = soft;
  named.rom = dir / "soft.h5";
  ASSERT_NE(trial_reduced_model(spec, named), nullptr);
  EXPECT_EQ(trial_reduced_model(spec, named)->fingerprint, scene_body_fingerprint(soft, 0));
  spec.grasp_rom_auto = true;
  const auto cached = trial_reduced_model(spec, soft);
  ASSERT_NE(cached, nullptr);
  EXPECT_EQ(cached->errors.training_samples, model.errors.training_samples);
  EXPECT_EQ(cached->modes(), model.modes());
  ::unsetenv("XDG_CACHE_HOME");

  // The study's "auto" (file or --rom auto) enters its fingerprint.
  write_trial(dir.path());
  write(dir / "study.json", study_json(""));
  const StudySpec plain = load_study(dir / "study.json");
  write(dir / "study.json", study_json(R"(, "grasp": {"rom": "auto"})"));
  const StudySpec automatic = load_study(dir / "study.json");
  EXPECT_TRUE(automatic.grasp_rom_auto);
  EXPECT_TRUE(automatic.grasp_roms.empty());
  EXPECT_NE(automatic.fingerprint, plain.fingerprint);
  StudySpec given = plain;
  use_grasp_roms(given, {"auto"});
  EXPECT_TRUE(given.grasp_rom_auto);
  EXPECT_NE(given.fingerprint, plain.fingerprint);

  // A trial's gripper.rom: "auto" or a file relative to the trial; refused on a rigid gripper.
  const std::string object =
      R"("object": {"shape": "sphere", "dimensions": [0.012], "mass": 0.02, "position": [0, 0, 0.0125]})";
  write(dir / "soft.json", R"({"simulation": "flight.json",
    "gripper": {"scene": "scene.json", "rom": "auto"}, )" +
                               object + "}");
  EXPECT_EQ(load_grasp_trial_spec(dir / "soft.json").gripper.rom, "auto");
  write(dir / "soft.json", R"({"simulation": "flight.json",
    "gripper": {"scene": "scene.json", "rom": "soft.h5"}, )" +
                               object + "}");
  EXPECT_EQ(load_grasp_trial_spec(dir / "soft.json").gripper.rom, dir / "soft.h5");
  write(dir / "hinged.json", R"({"simulation": "flight.json",
    "gripper": {"scene": "scene.json", "rom": "auto",
                "rigid": {"times": [0, 1], "angles_deg": [[0], [10]], "max_torque": 0.2}}, )" +
                                 object + "}");
  try {
    (void)load_grasp_trial_spec(dir / "hinged.json");
    ADD_FAILURE() << "a rigid gripper took a reduced model";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rom"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace softdrone
