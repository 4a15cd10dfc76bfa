// The grasp plan: trajectory input, t_a by root finding, the schedule (2.5), the byte stream and
// plan-file validation, on the closed-form KinematicGripperModel.
#include <gtest/gtest.h>

#include <unistd.h>
#include <fstream>
#include <nlohmann/json.hpp>

#include "softdrone/ik/drone_trajectory.hpp"
#include "softdrone/ik/grasp_plan.hpp"
#include "softdrone/ik/kinematic_gripper_model.hpp"
#include "softdrone/ik/tendon_schedule.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/trajectory/trajectory_spec.hpp"
#include "support/temp_dir.hpp"

namespace softdrone::ik {
namespace {

namespace fs = std::filesystem;

// This process's folder (ctest runs each test in its own process).
const fs::path& scratch_dir() {
  static const test::TempDir dir("softdrone_ik");
  return dir;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

nlohmann::json base_plan() {
  return {{"design", SOFTDRONE_SOURCE_DIR "/geometry/design2.json"},
          {"target_m", {0.0, 0.0, 0.0}},
          {"grasp_time_s", 2.0},
          {"final_time_s", 3.0},
          {"trajectory",
           {{"straight_line", {{"start_m", {-2.0, 0.0, 0.2}}, {"end_m", {0.0, 0.0, 0.2}}}}}}};
}

fs::path write_plan(const nlohmann::json& plan, const std::string& name) {
  const fs::path p = scratch_dir() / name;
  write_text(p, plan.dump(2));
  return p;
}

TEST(Trajectory, HermiteReproducesCubicsAndCsvRoundTrips) {
  // p(t) = (t^3, 2t, 1 - t^2) sampled with exact velocities: Hermite interpolation is exact.
  std::vector<double> t{0.0, 0.4, 1.0, 1.7};
  Eigen::MatrixXd p(4, 3), v(4, 3);
  for (int i = 0; i < 4; ++i) {
    const double s = t[static_cast<std::size_t>(i)];
    p.row(i) << s * s * s, 2 * s, 1 - s * s;
    v.row(i) << 3 * s * s, 2, -2 * s;
  }
  const DroneTrajectory traj(t, p, v);
  for (double s : {0.1, 0.55, 1.3}) {
    EXPECT_NEAR(traj.position(s).x(), s * s * s, 1e-12);
    EXPECT_NEAR(traj.velocity(s).z(), -2 * s, 1e-12);
    EXPECT_NEAR(traj.acceleration(s).x(), 6 * s, 1e-9);
  }
  const fs::path csv = scratch_dir() / "traj.csv";
  write_trajectory_csv(csv, traj);
  const DroneTrajectory back = load_trajectory_csv(csv);
  EXPECT_TRUE(back.positions().isApprox(p));
  EXPECT_TRUE(back.velocities().isApprox(v));
}

TEST(Trajectory, CsvErrorsNameLineAndColumn) {
  const fs::path csv = scratch_dir() / "bad.csv";
  write_text(csv, "t,x,y,z,vx,vy,vz\n0,0,0,0,1,0,0\n1,1,0,zero,1,0,0\n");
  try {
    load_trajectory_csv(csv);
    FAIL() << "accepted a bad number";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3, column 4"), std::string::npos) << e.what();
  }
  write_text(csv, "time,x,y,z\n");
  EXPECT_THROW(load_trajectory_csv(csv), InputError);
  write_text(csv, "t,x,y,z,vx,vy,vz\n0,0,0,0,1,0,0\n0,1,0,0,1,0,0\n");
  EXPECT_THROW(load_trajectory_csv(csv), InputError);
}

TEST(ApproachTime, StraightLineClosedForm) {
  // Drone from (-2, 0.3, 0.2) to (0.5, 0.3, 0.2) in 2.5 s (1 m/s); target at x = 0.1: the
  // leading base (0.07 m ahead) is over the target when -2 + t + 0.07 = 0.1.
  const auto traj = DroneTrajectory::straight_line({-2.0, 0.3, 0.2}, {0.5, 0.3, 0.2}, 2.5);
  const ApproachTime a = find_approach_time(traj, {0.1, 0.0, 0.0}, 0.07, 2.5);
  EXPECT_NEAR(a.t_a, 2.03, 1e-10);
  EXPECT_EQ(a.leading_pair, 0);
  EXPECT_NEAR(a.direction.x(), 1.0, 1e-12);
  // Flying towards -x: fingers 2, 3 lead.
  const auto back = DroneTrajectory::straight_line({2.0, 0.0, 0.2}, {0.0, 0.0, 0.2}, 2.0);
  const ApproachTime b = find_approach_time(back, {0.0, 0.0, 0.0}, 0.07, 2.0);
  EXPECT_EQ(b.leading_pair, 1);
  EXPECT_NEAR(b.t_a, 2.0 * (2.0 - 0.07) / 2.0, 1e-10);
}

TEST(ApproachTime, OutsideTheGraspWindowIsAnInputError) {
  // Already past the target at t = 0.
  const auto past = DroneTrajectory::straight_line({0.0, 0.0, 0.2}, {1.0, 0.0, 0.2}, 1.0);
  EXPECT_THROW(find_approach_time(past, {0.02, 0.0, 0.0}, 0.07, 1.0), InputError);
  // Never gets there by t_g.
  const auto short_of = DroneTrajectory::straight_line({-2.0, 0.0, 0.2}, {-1.0, 0.0, 0.2}, 1.0);
  EXPECT_THROW(find_approach_time(short_of, {0.0, 0.0, 0.0}, 0.07, 1.0), InputError);
  // Hovering: no direction of travel.
  const auto hover = DroneTrajectory::straight_line({0.0, 0.0, 0.2}, {0.0, 0.0, 0.3}, 1.0);
  EXPECT_THROW(find_approach_time(hover, {0.0, 0.0, 0.0}, 0.07, 1.0), InputError);
}

TEST(Schedule, MeetsTheKeyLengthsAndItsMaxRateIsTheTendonCost) {
  const Eigen::Vector4d l0(0.19, 0.19, 0.208, 0.208), la(0.2, 0.21, 0.18, 0.17),
      lg(0.16, 0.16, 0.23, 0.23);
  const TendonSchedule s(l0, la, lg, 1.2, 2.0, 3.0);
  EXPECT_TRUE(s.at(0.0).isApprox(l0));
  EXPECT_TRUE(s.at(1.2).isApprox(la));
  EXPECT_TRUE(s.at(2.0).isApprox(lg));
  EXPECT_TRUE(s.at(2.7).isApprox(lg));
  // (2.5) in closed form: max(|la - l0|_inf / t_a, |lg - la|_inf / (t_g - t_a)).
  const double expected = std::max(0.038 / 1.2, 0.06 / 0.8);
  EXPECT_NEAR(s.max_rate(), expected, 1e-12);
  // No sampled slope exceeds it.
  const auto times = s.sample_times(200.0);
  for (std::size_t k = 1; k < times.size(); ++k) {
    const double dt = times[k] - times[k - 1];
    EXPECT_LE((s.at(times[k]) - s.at(times[k - 1])).lpNorm<Eigen::Infinity>() / dt,
              expected + 1e-9);
  }
  EXPECT_THROW(TendonSchedule(l0, la, lg, 2.5, 2.0, 3.0), std::invalid_argument);
}

TEST(ByteStream, RoundTripAndNoWrapping) {
  const Eigen::Vector4d l0(0.19, 0.19, 0.208, 0.208), la(0.2004, 0.2106, 0.1796, 0.17),
      lg(0.16, 0.255, 0.23, 0.0);
  const TendonSchedule s(l0, la, lg, 1.0, 2.0, 2.5);
  const auto bytes = encode_schedule(s, 20.0);
  ASSERT_EQ(bytes.size(), 51u * setpoint_frame_size);  // t = 0, 0.05, ..., 2.5
  const auto frames = decode_setpoints(bytes);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Eigen::Vector4d l = s.at(static_cast<double>(k) / 20.0);
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(frames[k][static_cast<std::size_t>(j)], static_cast<int>(std::lround(l[j] * 1e3)));
    }
  }
  EXPECT_EQ(bytes[0], 0xA5);
  EXPECT_EQ(bytes[5], 0x5A);
  EXPECT_THROW(encode_setpoints(Eigen::Vector4d(0.19, 0.2558, 0.2, 0.2)), InputError);
  EXPECT_THROW(encode_setpoints(Eigen::Vector4d(0.19, -0.001, 0.2, 0.2)), InputError);
  EXPECT_NO_THROW(encode_setpoints(Eigen::Vector4d(0.0, 0.2554, 0.2, 0.2)));
  auto corrupt = bytes;
  corrupt[6] = 0x00;
  EXPECT_THROW(decode_setpoints(corrupt), InputError);
  corrupt.pop_back();
  EXPECT_THROW(decode_setpoints(corrupt), InputError);
}

TEST(PlanFile, BadPlansGiveClearErrors) {
  auto expect_error = [](const nlohmann::json& plan, const std::string& needle) {
    const fs::path p = write_plan(plan, "bad_plan.json");
    try {
      load_grasp_plan(p);
      ADD_FAILURE() << "accepted: " << plan.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  auto plan = base_plan();
  plan["target_m"] = {0.0, 0.0, -1.0};
  expect_error(plan, "unreachable");
  plan = base_plan();
  plan["targte_m"] = {0.0, 0.0, 0.0};
  expect_error(plan, "targte_m");
  plan = base_plan();
  plan["initial_rest_lengths_m"] = {0.19, 0.19, 0.208, 0.3};
  expect_error(plan, "initial_rest_lengths_m");
  plan = base_plan();
  plan["final_time_s"] = 1.0;
  expect_error(plan, "final_time_s");
  plan = base_plan();
  plan["trajectory"] = nlohmann::json::object();
  expect_error(plan, "trajectory");
  // A design whose winch travel exceeds the byte range.
  std::ifstream in(SOFTDRONE_SOURCE_DIR "/geometry/design2.json");
  nlohmann::json design = nlohmann::json::parse(in);
  design["tendons"]["rest_length_max_m"] = 0.3;
  const fs::path design_path = scratch_dir() / "long_design.json";
  write_text(design_path, design.dump());
  plan = base_plan();
  plan["design"] = design_path.string();
  expect_error(plan, "255 mm");
}

// A plan flies the min-snap trajectory of a trajectory file: it meets the waypoints (position
// and the fixed velocity at the grasp) and covers [0, grasp_time_s] or is refused.
TEST(PlanFile, MinSnapTrajectoryMeetsItsWaypoints) {
  write_text(scratch_dir() / "waypoints.json", R"({"waypoints": [
    {"t": 0.0, "p": [-0.6, 0.0, 0.5]},
    {"t": 1.2, "p": [-0.2, 0.1, 0.3]},
    {"t": 2.0, "p": [0.0, 0.0, 0.2], "v": [0.5, 0.0, -0.125]},
    {"t": 3.0, "p": [0.4, 0.0, 0.4]}]})");
  auto plan = base_plan();
  plan["trajectory"] = {{"min_snap", (scratch_dir() / "waypoints.json").string()}};
  const GraspPlanSpec spec = load_grasp_plan(write_plan(plan, "min_snap_plan.json"));
  EXPECT_LT((spec.trajectory->position(0.0) - Eigen::Vector3d(-0.6, 0.0, 0.5)).norm(), 1e-9);
  EXPECT_LT((spec.trajectory->position(1.2) - Eigen::Vector3d(-0.2, 0.1, 0.3)).norm(), 1e-9);
  EXPECT_LT((spec.trajectory->position(2.0) - Eigen::Vector3d(0.0, 0.0, 0.2)).norm(), 1e-9);
  EXPECT_LT((spec.trajectory->velocity(2.0) - Eigen::Vector3d(0.5, 0.0, -0.125)).norm(), 1e-9);
  // Between the millisecond samples the Hermite interpolation stays on the polynomial.
  const PiecewisePolynomial exact =
      solve_trajectory_spec(load_trajectory_spec(scratch_dir() / "waypoints.json")).trajectory;
  for (double t : {0.0123, 1.0005, 2.7777}) {
    EXPECT_LT((spec.trajectory->position(t) - exact.evaluate(t).head<3>()).norm(), 1e-9) << t;
    EXPECT_LT((spec.trajectory->velocity(t) - exact.evaluate(t, 1).head<3>()).norm(), 1e-6) << t;
  }
  plan["grasp_time_s"] = 3.5;
  plan["final_time_s"] = 4.0;
  try {
    load_grasp_plan(write_plan(plan, "short_min_snap_plan.json"));
    ADD_FAILURE() << "accepted a trajectory that ends before the grasp";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.min_snap"), std::string::npos) << e.what();
  }
  plan = base_plan();
  plan["trajectory"]["min_snap"] = (scratch_dir() / "waypoints.json").string();
  EXPECT_THROW(load_grasp_plan(write_plan(plan, "two_trajectories.json")), InputError);
}

TEST(GraspPlan, KinematicModelEndToEnd) {
  const GraspPlanSpec spec = load_grasp_plan(write_plan(base_plan(), "plan.json"));
  KinematicGripperModel model(spec.design, TendonCoupling::thesis_default(4));
  const GraspPlan plan = plan_grasp(spec, model);
  ASSERT_EQ(plan.status, GraspPlanStatus::converged) << plan.approach.brief_report() << "\n"
                                                     << plan.grasp.brief_report();
  // 1 m/s towards +x from x = -2; leading base 0.07 m ahead; target at x = 0.
  EXPECT_NEAR(plan.approach_time.t_a, 2.0 - 0.07, 1e-9);
  ASSERT_TRUE(plan.schedule.has_value());
  EXPECT_TRUE(plan.schedule->at(plan.approach_time.t_a).isApprox(plan.approach.rest_lengths));
  EXPECT_TRUE(plan.schedule->at(spec.grasp_time).isApprox(plan.grasp.rest_lengths));
  EXPECT_NEAR(plan.j_tendon, plan.schedule->max_rate(), 1e-15);
  EXPECT_LT(plan.grasp.objective, plan.grasp.initial_objective);
  // The grasp brings the fingertips closer to the target than the approach.
  double approach_sum = 0.0, grasp_sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    approach_sum += (plan.approach.fingertips.row(i).transpose() - spec.target).squaredNorm();
    grasp_sum += (plan.grasp.fingertips.row(i).transpose() - spec.target).squaredNorm();
  }
  EXPECT_LT(grasp_sum, approach_sum);
  EXPECT_NO_THROW(encode_schedule(*plan.schedule, spec.stream_rate_hz));
}

// Winches of a bounded speed: the closing ramp starts early enough to end at t_g, so the
// schedule's rate stays within the speed; a speed too slow for both ramps is refused by name.
TEST(GraspPlan, AWinchSpeedMovesTheApproachSetpointEarlier) {
  const Eigen::Vector4d l0(0.19, 0.19, 0.208, 0.208), la(0.16, 0.19, 0.208, 0.208),
      lg(0.21, 0.21, 0.16, 0.16);
  // Closing needs 0.05 m (group 0) at 0.1 m/s = 0.5 s: from t_g = 2 back to 1.5 (t_a = 1.93 is
  // later).
  EXPECT_NEAR(winch_approach_time(l0, la, lg, 1.93, 2.0, 0.1), 1.5, 1e-12);
  // Fast winches keep the thesis' timing.
  EXPECT_EQ(winch_approach_time(l0, la, lg, 1.93, 2.0, 10.0), 1.93);
  try {
    (void)winch_approach_time(l0, la, lg, 1.93, 2.0, 0.03, "plan.json");
    ADD_FAILURE() << "accepted winches too slow for both ramps";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("winch_speed_m_s"), std::string::npos) << e.what();
  }
  auto file = base_plan();
  file["winch_speed_m_s"] = 0.2;
  const GraspPlanSpec spec = load_grasp_plan(write_plan(file, "winch_plan.json"));
  KinematicGripperModel model(spec.design, TendonCoupling::thesis_default(4));
  const GraspPlan plan = plan_grasp(spec, model);
  ASSERT_TRUE(plan.schedule.has_value());
  EXPECT_LE(plan.approach_setpoint_time, plan.approach_time.t_a);
  EXPECT_LE(plan.j_tendon, 0.2 + 1e-12);
  EXPECT_TRUE(plan.schedule->at(spec.grasp_time).isApprox(plan.grasp.rest_lengths));
  EXPECT_TRUE(plan.schedule->at(plan.approach_setpoint_time).isApprox(plan.approach.rest_lengths));
}

TEST(GraspPlan, BothIksStartFromTheInitialLengths) {
  // Sec. 2.2.1 / 2.3.3: l*(t_a) and l*(t_g) are separate problems from the initial actuation;
  // the grasp does not start where the approach ended.
  nlohmann::json json = base_plan();
  json["initial_rest_lengths_m"] = {0.192, 0.188, 0.206, 0.21};
  const GraspPlanSpec spec = load_grasp_plan(write_plan(json, "plan_start.json"));
  KinematicGripperModel model(spec.design, TendonCoupling::thesis_default(4));
  const GraspPlan plan = plan_grasp(spec, model);
  ASSERT_EQ(plan.status, GraspPlanStatus::converged) << plan.grasp.brief_report();
  const Eigen::VectorXd l0 = spec.initial_rest_lengths;
  EXPECT_EQ(plan.approach.initial_rest_lengths, l0);
  EXPECT_EQ(plan.grasp.initial_rest_lengths, l0);
  ASSERT_GT((plan.approach.rest_lengths - l0).norm(), 1e-3);  // the approach moved
  // The grasp's starting objective is C_grasp of the initial lengths at the pose at t_g.
  ASSERT_TRUE(model.solve(l0, plan.grasp_base));
  const double c0 = fingertip_objective(IkObjective::grasp, model.fingertips(), spec.target);
  EXPECT_NEAR(plan.grasp.initial_objective, c0, 1e-12 * c0);
  // The schedule still passes l0 -> l*(t_a) -> l*(t_g).
  EXPECT_TRUE(plan.schedule->at(0.0).isApprox(l0));
}

}  // namespace
}  // namespace softdrone::ik
