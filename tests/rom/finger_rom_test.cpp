// A finger's reduced model end to end (lib/softdrone/rom): trained on a coarse Design 2 finger
// over a narrow box of rest lengths, it answers for two facing fingers (finger 2 is finger 0
// turned half a turn, so the loads are mapped into its frame) close to the full FEM, with the
// full model's certificate; loads outside the box are flagged; the file round-trips; a scene
// whose finger differs is refused with both fingerprints named; the IK's forward model on it has
// the fingertip Jacobian of its own finite differences.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/parallel_bodies.hpp"
#include "softdrone/fem/serial_openmp_scope.hpp"
#include "softdrone/ik/rom_fingertip_model.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/rom/finger_frame.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/rom/reduced_scene.hpp"
#include "softdrone/rom/rom_training.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "support/coarse_facing_fingers.hpp"

namespace softdrone {
namespace {

FemScene coarse_fingers(const test::TempDir& dir) {
  return test::coarse_facing_fingers(dir, "0.19, 0.19, 0.208, 0.208");
}

RomTrainingOptions narrow_box() {
  RomTrainingOptions o;
  o.samples = 10;
  o.validation = 2;
  o.rest_length_min = Eigen::Vector2d(0.185, 0.195);
  o.rest_length_max = Eigen::Vector2d(0.210, 0.220);
  o.max_acceleration = 3.0;
  return o;
}

// One trained model for the whole suite (training is the slow part).
const ReducedModel& trained(const FemScene& scene) {
  static const ReducedModel rom = train_reduced_model(scene, narrow_box());
  return rom;
}

TEST(FingerRom, AnswersCloseToTheFullFemForBothCopiesAndIsCertified) {
  const test::TempDir dir("softdrone_finger_rom");
  FemScene scene = coarse_fingers(dir);
  const ReducedModel& rom = trained(scene);
  ASSERT_GE(rom.modes(), 2);
  EXPECT_LT(rom.sample.elements.size(), static_cast<std::size_t>(rom.sample.num_elements));
  EXPECT_EQ(rom.errors.training_samples, 10);
  EXPECT_EQ(rom.errors.validation_samples, 2);
  // Scene groups: 0, 1 extensors of the two pairs, 2, 3 flexors; finger 0 has groups 2 and 0
  // (flexor first), finger 2 groups 3 and 1. Held-out lengths inside the box, different for
  // the two fingers, the base tilted by 10 degrees.
  const Eigen::Vector4d lengths(0.205, 0.214, 0.192, 0.200);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EquilibriumSolver full(scene);
  ASSERT_TRUE(full.solve(lengths, base).converged());
  ReducedScene reduced(scene, rom);
  const SolveSummary s = reduced.solve(lengths, base);
  ASSERT_TRUE(s.converged()) << s.report();
  EXPECT_FALSE(reduced.extrapolated());
  const Eigen::MatrixXd tips_full = full.fingertip_positions();
  const Eigen::MatrixXd tips_rom = reduced.fingertip_positions();
  ASSERT_EQ(tips_full.rows(), tips_rom.rows());
  const Eigen::MatrixXd rest = full.rest_positions();
  double bend = 0.0;  // the largest fingertip move from rest (m)
  for (std::size_t k = 0; k < full.fingertips().size(); ++k) {
    const Eigen::Vector3d at_rest = base * Eigen::Vector3d(rest.row(full.fingertips()[k]));
    bend = std::max(
        bend, (Eigen::Vector3d(tips_full.row(static_cast<Eigen::Index>(k))) - at_rest).norm());
  }
  const double error = (tips_full - tips_rom).rowwise().norm().maxCoeff();
  EXPECT_LT(error, 0.05 * bend) << "fingertip error " << error << " m of a " << bend << " m move";
  // The certificate: no inverted element, and the full residual smaller than at the state the
  // reduced solve started from (the nearest training state of finger 0).
  ASSERT_EQ(reduced.certificates().size(), 2u);
  for (const RomCertificate& c : reduced.certificates()) EXPECT_TRUE(c.admissible());
  {
    ReducedFinger finger(finger_frame_body(scene.bodies[0]), scene.material, scene.pin_stiffness,
                         scene.self_contact, rom);
    const Eigen::Vector3d g_base = base.linear().transpose() * scene.gravity;
    const Eigen::Vector2d own(lengths[2], lengths[0]);  // finger 0: flexor group 2, extensor 0
    const Eigen::Vector3d g_finger = scene.bodies[0].frame.linear().transpose() * g_base;
    const Eigen::VectorXd start = finger.nearest_training_state(own, g_finger);
    const RomCertificate at_start =
        finger.certificate(own, g_finger, finger.problem().reconstruct(start));
    EXPECT_LT(reduced.certificates()[0].residual, at_start.residual);
  }
  // Each finger's pulled tendons carry the full model's total tension (the split between the
  // two of a pair is what a few modes get least right).
  const Eigen::VectorXd t_full = full.tendon_tensions(), t_rom = reduced.tendon_tensions();
  ASSERT_EQ(t_full.size(), t_rom.size());
  for (Eigen::Index b = 0; b < 2; ++b)
    EXPECT_NEAR(t_rom.segment(4 * b, 4).sum(), t_full.segment(4 * b, 4).sum(),
                0.15 * t_full.segment(4 * b, 4).sum() + 1e-3);
  // Outside the box of rest lengths: still answered, but flagged.
  reduced.solve(Eigen::Vector4d(0.205, 0.214, 0.170, 0.200), base);
  EXPECT_TRUE(reduced.extrapolated());
}

// Two workers solve the training samples side by side (parallel_bodies.hpp) in an order that
// depends on which solve ends first; the snapshots are equilibria to the solver's tolerance
// whatever their start, so the model answers as the one trained on one thread.
TEST(FingerRom, TrainingOnOneOrTwoWorkersGivesTheSameAnswers) {
  if (body_workers(2) < 2) GTEST_SKIP() << "one thread here: no second worker to compare";
  const test::TempDir dir("softdrone_finger_rom_workers");
  const FemScene scene = coarse_fingers(dir);
  const ReducedModel& two = trained(scene);
  ReducedModel one;
  {
    const SerialOpenMpScope serial;  // body_workers(2) == 1 inside
    ASSERT_EQ(body_workers(2), 1);
    one = train_reduced_model(scene, narrow_box());
  }
  EXPECT_EQ(one.modes(), two.modes());
  EXPECT_EQ(one.errors.training_samples, two.errors.training_samples);
  const Eigen::Vector4d lengths(0.204, 0.212, 0.194, 0.199);
  ReducedScene a(scene, one), b(scene, two);
  ASSERT_TRUE(a.solve(lengths, Eigen::Isometry3d::Identity()).converged());
  ASSERT_TRUE(b.solve(lengths, Eigen::Isometry3d::Identity()).converged());
  const double moved =
      (a.fingertip_positions() - b.fingertip_positions()).rowwise().norm().maxCoeff();
  EXPECT_LT(moved, 1e-6) << "fingertips of the two models " << moved << " m apart";
}

// A sample whose full solve outlasts sample_time_limit_s is left out: with a limit of a
// microsecond none is solved, and the training says so instead of returning a model.
TEST(FingerRom, SamplesBeyondTheTimeLimitAreLeftOut) {
  const test::TempDir dir("softdrone_finger_rom_time_limit");
  const FemScene scene = coarse_fingers(dir);
  RomTrainingOptions o = narrow_box();
  o.samples = 3;
  o.validation = 0;
  o.sample_time_limit_s = 1e-6;
  std::vector<std::string> lines;
  o.progress = [&](const std::string& line) { lines.push_back(line); };
  try {
    train_reduced_model(scene, o);
    ADD_FAILURE() << "trained a model from samples that were never solved";
  } catch (const ComputationError& e) {
    EXPECT_NE(std::string(e.what()).find("only 0 of 3 training samples converged"),
              std::string::npos)
        << e.what();
  }
  ASSERT_EQ(lines.size(), 3u);
  for (const std::string& line : lines)
    EXPECT_NE(line.find("time_limit"), std::string::npos) << line;
  o.sample_time_limit_s = 0.0;
  EXPECT_THROW(train_reduced_model(scene, o), InputError);
}

// The four fingers of Design 2: fingers 1 and 3 have the groups and the frame rotation of 0 and
// 2 (moved sideways along the palm edge), so the reduced scene gives them their answers instead
// of solving them again; each is what a solve of its own loads gives, placed by its own frame.
TEST(FingerRom, TwinFingersTakeTheAnswerTheirOwnSolveWouldGive) {
  const test::TempDir dir("softdrone_finger_rom_twins");
  const FemScene two = coarse_fingers(dir);
  const ReducedModel& rom = trained(two);
  const test::TempDir dir4("softdrone_finger_rom_twins4");
  FemScene four = load_fem_scene(test::write_design2_scene(
      dir4, R"("fingers": [0, 1, 2, 3], "edge_length_m": 0.016, "facet_distance_m": 0.002)", 1,
      "0.19, 0.19, 0.208, 0.208"));
  four.finger_contact.enabled = false;
  ASSERT_EQ(four.bodies.size(), 4u);
  ReducedScene reduced(four, rom);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d(1.0, 0.5, 0.0).normalized()).matrix();
  const Eigen::Vector4d lengths(0.204, 0.213, 0.193, 0.199);
  ASSERT_TRUE(reduced.solve(lengths, base).converged());
  for (int b = 0; b < 4; ++b) {
    // Body B's own loads in its frame, solved alone from the nearest training state.
    ReducedFinger alone(finger_frame_body(four.bodies[static_cast<std::size_t>(b)]), four.material,
                        four.pin_stiffness, four.self_contact, rom, four.solver);
    const std::vector<int>& groups = reduced.groups(b);
    const Eigen::Vector2d own(lengths[groups[0]], lengths[groups[1]]);
    const Eigen::Vector3d g_base = base.linear().transpose() * four.gravity;
    const Eigen::Vector3d g_finger =
        four.bodies[static_cast<std::size_t>(b)].frame.linear().transpose() * g_base;
    ASSERT_TRUE(alone.solve(own, g_finger, g_base).converged());
    EXPECT_LT((alone.positions() - reduced.finger_positions(b)).cwiseAbs().maxCoeff(), 1e-12)
        << "body " << b;
    EXPECT_TRUE(
        reduced.placement(b).isApprox(base * four.bodies[static_cast<std::size_t>(b)].frame))
        << "body " << b;
  }
  // Twins, moved sideways: the same finger-frame answer, different world fingertips.
  EXPECT_EQ(reduced.finger_positions(1), reduced.finger_positions(0));
  EXPECT_GT((reduced.placement(1).translation() - reduced.placement(0).translation()).norm(), 0.01);
  ASSERT_EQ(reduced.certificates().size(), 4u);
  EXPECT_EQ(reduced.certificates()[3].residual, reduced.certificates()[2].residual);
}

TEST(FingerRom, IkModelJacobianMatchesFiniteDifferences) {
  const test::TempDir dir("softdrone_finger_rom_ik");
  const FemScene scene = coarse_fingers(dir);
  ik::RomFingertipModel model(scene, trained(scene));
  const Eigen::Vector4d l(0.205, 0.214, 0.188, 0.190);  // both flexor pairs pulling
  ik::BaseState base;
  base.acceleration = Eigen::Vector3d(1.0, 0.0, 0.5);
  ASSERT_TRUE(model.solve(l, base)) << model.last_error();
  const Eigen::MatrixXd j = model.fingertip_jacobian();
  ASSERT_EQ(j.rows(), 3 * model.num_fingertips());
  ASSERT_EQ(j.cols(), 4);
  const double h = 2e-5;
  Eigen::MatrixXd fd(j.rows(), j.cols());
  for (int g = 0; g < 4; ++g) {
    Eigen::Vector4d up = l, down = l;
    up[g] += h;
    down[g] -= h;
    ASSERT_TRUE(model.solve(up, base));
    const Eigen::MatrixXd tips_up = model.fingertips();
    ASSERT_TRUE(model.solve(down, base));
    const Eigen::MatrixXd tips_down = model.fingertips();
    for (int i = 0; i < model.num_fingertips(); ++i)
      fd.block(3 * i, g, 3, 1) = (tips_up.row(i) - tips_down.row(i)).transpose() / (2.0 * h);
  }
  EXPECT_LT((j - fd).norm(), 2e-2 * fd.norm()) << "analytic\n" << j << "\nfd\n" << fd;
  // Each finger moves with its own groups only (finger 0: 0, 2; finger 2: 1, 3).
  EXPECT_EQ(j.block(0, 1, 3, 1).norm(), 0.0);
  EXPECT_GT(j.block(0, 2, 3, 1).norm(), 0.0);
  // The adjoint is J^T dC/dY.
  ASSERT_TRUE(model.solve(l, base));
  const Eigen::MatrixXd dc = Eigen::MatrixXd::Ones(model.num_fingertips(), 3);
  EXPECT_LT((model.adjoint_gradient(dc) - j.transpose() * Eigen::VectorXd::Ones(j.rows())).norm(),
            1e-6 * j.norm());  // re-solved at l: the same state to the Newton tolerance
}

TEST(FingerRom, FileRoundTripsAndAnotherFingerIsRefused) {
  const test::TempDir dir("softdrone_finger_rom_file");
  FemScene scene = coarse_fingers(dir);
  const ReducedModel& rom = trained(scene);
  write_reduced_model(dir / "finger.rom.h5", rom);
  const ReducedModel back = read_reduced_model(dir / "finger.rom.h5");
  EXPECT_EQ(back.fingerprint, rom.fingerprint);
  EXPECT_EQ(back.basis, rom.basis);
  EXPECT_EQ(back.sample.elements, rom.sample.elements);
  EXPECT_EQ(back.sample.weights, rom.sample.weights);
  EXPECT_EQ(back.training_coordinates, rom.training_coordinates);
  EXPECT_EQ(back.box.rest_length_max, rom.box.rest_length_max);
  EXPECT_EQ(back.errors.validation_fingertip_error, rom.errors.validation_fingertip_error);
  EXPECT_THROW(read_reduced_model(dir / "missing.h5"), InputError);
  // A stiffer material is another finger.
  scene.material.youngs_modulus *= 10.0;
  try {
    ReducedScene refused(scene, back);
    ADD_FAILURE() << "a ROM of another material was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(rom.fingerprint), std::string::npos) << message;
    const std::string other = scene_body_fingerprint(scene, 0);
    EXPECT_NE(message.find(other), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace softdrone
