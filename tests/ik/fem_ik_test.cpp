// The tendon IK on the FEM forward model (lib/softdrone/fem): a coarse four-finger gripper of
// Design 2's finger boxes (no joint cutouts) placed on the palm, two flexors and two extensors per
// finger, coupled as in Sec. 3.1.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/ik/fem_fingertip_model.hpp"
#include "softdrone/ik/grasp_plan.hpp"
#include "softdrone/ik/tendon_coupling.hpp"
#include "softdrone/ik/tendon_ik.hpp"
#include "softdrone/ik/translated_copies.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"
#include "softdrone/optim/gradient_check.hpp"

namespace softdrone::ik {
namespace {

FingerDesign design2() {
  return load_finger_design(SOFTDRONE_SOURCE_DIR "/geometry/design2.json");
}

// The box fingers' tendons are routed 0.2 m long: flexors (groups 2, 3) 10 mm taut, extensors
// (groups 0, 1) slack, so that the grasp IK has a gradient from the start.
const Eigen::Vector4d kTautFlexors(0.208, 0.208, 0.190, 0.190);

// Four box fingers (CELLS along the length) of DESIGN on its palm placements.
FemScene box_gripper(const FingerDesign& d, int cells) {
  FemScene scene;
  const TendonCoupling coupling = TendonCoupling::thesis_default(4);
  const auto placements = d.finger_placements();
  const int nx = cells + 1;
  auto node = [&](int i, int j, int k) { return i + nx * (j + 2 * k); };
  for (int f = 0; f < 4; ++f) {
    FemBody body;
    body.mesh = structured_box_mesh({d.length, d.width, d.thickness}, {cells, 1, 1});
    for (Eigen::Index n = 0; n < body.mesh.nodes.rows(); ++n) {
      Eigen::Vector3d p = body.mesh.nodes.row(n).transpose();
      p.y() -= 0.5 * d.width;
      body.mesh.nodes.row(n) = (placements[static_cast<std::size_t>(f)] * p).transpose();
    }
    for (int j = 0; j < 2; ++j) {
      for (int k = 0; k < 2; ++k) body.pins.push_back(node(0, j, k));
      body.fingertips.push_back(node(cells, j, 0));
      body.fingertips.push_back(node(cells, j, 1));
    }
    // Flexors on the palm side (k = 0), extensors on the back (k = 1), tip to base.
    for (int side = 0; side < 2; ++side) {
      for (int j = 0; j < 2; ++j) {
        Tendon t;
        for (int i = cells; i >= 0; --i) t.nodes.push_back(node(i, j, side));
        t.stiffness = 2000.0;
        t.group = coupling.group(4 * f + 2 * side + j);
        body.tendons.push_back(t);
      }
    }
    scene.bodies.push_back(body);
  }
  scene.material = Material{1.0e6, 0.25, 1000.0};  // Dragon Skin 30 (Sec. 4.1.2)
  scene.pin_stiffness = 1.0e4;
  scene.num_groups = 4;
  scene.rest_lengths = kTautFlexors;
  scene.solver.tolerance = 1e-11;
  return scene;
}

IkProblem problem_for(const FingerDesign& d, IkObjective c, const Eigen::Vector3d& o) {
  IkProblem p;
  p.objective = c;
  p.target = o;
  p.initial_rest_lengths = kTautFlexors;
  p.lower = Eigen::Vector4d::Constant(d.tendons.rest_length_min);
  p.upper = Eigen::Vector4d::Constant(d.tendons.rest_length_max);
  return p;
}

TEST(FemIk, AdjointGradientOfEachObjectiveMatchesFiniteDifferences) {
  const FingerDesign d = design2();
  FemFingertipModel model(box_gripper(d, 6));
  for (IkObjective c : {IkObjective::grasp, IkObjective::approach_c1, IkObjective::approach_c2}) {
    IkProblem p = problem_for(d, c, Eigen::Vector3d(0.03, 0.01, -0.2));
    p.base.acceleration = Eigen::Vector3d(1.5, 0.0, 0.0);
    const optim::Objective f = [&](const Eigen::VectorXd& l, Eigen::VectorXd* g) {
      return ik_objective(model, p, l, g);
    };
    const auto check = optim::check_gradient(f, Eigen::Vector4d(0.185, 0.192, 0.204, 0.21), 1e-6);
    EXPECT_TRUE(check.passed(1e-4))
        << to_string(c) << " relative error " << check.relative_error << "\nanalytic "
        << check.analytic.transpose() << "\nnumeric  " << check.numeric.transpose();
  }
}

// A tilted, accelerating base, so that a copy's offset must be rotated with the base.
BaseState tilted_base() {
  BaseState base;
  base.pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, 2.0, 0.5).normalized()).matrix();
  base.pose.translation() = Eigen::Vector3d(0.4, -0.2, 1.0);
  base.acceleration = Eigen::Vector3d(1.5, -0.7, 0.3);
  return base;
}

TEST(FemIk, FingersOnOnePalmEdgeAreTranslatedCopies) {
  const FemScene scene = box_gripper(design2(), 6);
  const TranslatedCopies copies = find_translated_copies(scene.bodies);
  EXPECT_EQ(copies.representative, (std::vector<int>{0, 0, 2, 2}));
  EXPECT_NEAR((copies.offset[1] - copies.offset[0]).norm(), 2.0 * design2().finger_edge_offset,
              1e-12);
  // Anything that changes the physics of one finger breaks the copy.
  FemScene changed = scene;
  changed.bodies[1].tendons[0].stiffness *= 1.01;
  EXPECT_EQ(find_translated_copies(changed.bodies).representative, (std::vector<int>{0, 1, 2, 2}));
  changed = scene;
  changed.bodies[3].mesh.nodes(5, 2) += 1e-6;
  EXPECT_EQ(find_translated_copies(changed.bodies).representative, (std::vector<int>{0, 0, 2, 3}));
}

TEST(FemIk, SolvingTranslatedCopiesOnceGivesTheFullSolution) {
  const FemScene scene = box_gripper(design2(), 6);
  FemFingertipModel reduced(scene);
  FemFingertipModel full(scene, {.solve_translated_copies_once = false});
  EXPECT_EQ(2 * reduced.num_solved_nodes(), full.num_solved_nodes());
  EXPECT_EQ(reduced.num_nodes(), full.num_nodes());
  const BaseState base = tilted_base();
  const Eigen::Vector4d l(0.186, 0.192, 0.203, 0.2);
  ASSERT_TRUE(reduced.solve(l, base)) << reduced.last_error();
  ASSERT_TRUE(full.solve(l, base)) << full.last_error();
  EXPECT_LT((reduced.fingertips() - full.fingertips()).cwiseAbs().maxCoeff(), 1e-10);
  Eigen::MatrixXd dc = Eigen::MatrixXd::Zero(4, 3);
  fingertip_objective(IkObjective::approach_c2, full.fingertips(), Eigen::Vector3d(0.1, 0, -0.2),
                      &dc);
  const Eigen::VectorXd g_reduced = reduced.adjoint_gradient(dc),
                        g_full = full.adjoint_gradient(dc);
  EXPECT_LT((g_reduced - g_full).norm(), 1e-8 * g_full.norm()) << g_reduced.transpose() << "\n"
                                                               << g_full.transpose();
  const VtuGrid a = reduced.grid(), b = full.grid();
  ASSERT_EQ(a.points.rows(), b.points.rows());
  ASSERT_EQ(a.cells, b.cells);
  EXPECT_LT((a.points - b.points).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(
      (a.point_data.at("rest_position") - b.point_data.at("rest_position")).cwiseAbs().maxCoeff(),
      1e-12);
  EXPECT_LT((a.cell_data.at("volume_ratio") - b.cell_data.at("volume_ratio")).cwiseAbs().maxCoeff(),
            1e-10);
}

TEST(FemIk, RepeatedPointIsNotSolvedAgain) {
  FemFingertipModel model(box_gripper(design2(), 6));
  const Eigen::Vector4d l(0.186, 0.192, 0.203, 0.2);
  BaseState base = tilted_base();
  ASSERT_TRUE(model.solve(l, base));
  ASSERT_TRUE(model.solve(l, base));
  EXPECT_EQ(model.equilibrium_solves(), 1);
  base.acceleration.x() += 0.1;  // a new load is a new equilibrium
  ASSERT_TRUE(model.solve(l, base));
  EXPECT_EQ(model.equilibrium_solves(), 2);
  ASSERT_TRUE(model.solve(l + Eigen::Vector4d::Constant(1e-4), base));
  EXPECT_EQ(model.equilibrium_solves(), 3);
}

TEST(FemIk, SolversConvergeAgreeAndStayInBounds) {
  const FingerDesign d = design2();
  FemFingertipModel model(box_gripper(d, 6));
  const IkProblem p = problem_for(d, IkObjective::grasp, Eigen::Vector3d(0.0, 0.0, -0.2));
  double reference = 0.0;
  bool first = true;
  for (IkStrategy strategy : {IkStrategy::trust_region, IkStrategy::direct}) {
    for (optim::Method m :
         {optim::Method::ipopt, optim::Method::nlopt_lbfgs, optim::Method::gradient_descent}) {
      IkOptions o;
      o.method = m;
      o.strategy = strategy;
      const IkResult r = solve_tendon_ik(model, p, o);
      SCOPED_TRACE(r.brief_report());
      ASSERT_TRUE(r.converged());
      EXPECT_LT(r.objective, r.initial_objective);
      EXPECT_TRUE((r.rest_lengths.array() >= p.lower.array()).all());
      EXPECT_TRUE((r.rest_lengths.array() <= p.upper.array()).all());
      // The projected gradient at l*, recomputed by the adjoint (not the solver's own figure).
      optim::Problem check;
      check.x0 = r.rest_lengths;
      check.lower = p.lower;
      check.upper = p.upper;
      check.objective = [&](const Eigen::VectorXd& l, Eigen::VectorXd* g) {
        return ik_objective(model, p, l, g);
      };
      EXPECT_LT(optim::kkt_error(check, r.rest_lengths),
                1e-4 * std::abs(r.initial_objective) / 0.01);
      if (first) {
        reference = r.objective;
        first = false;
      } else {
        EXPECT_NEAR(r.objective, reference, 0.01 * std::abs(reference));
      }
    }
  }
}

TEST(FemIk, FingertipJacobianMatchesFiniteDifferences) {
  FemFingertipModel model(box_gripper(design2(), 6));
  const BaseState base = tilted_base();
  const Eigen::Vector4d l(0.186, 0.192, 0.203, 0.2);
  ASSERT_TRUE(model.solve(l, base));
  const Eigen::MatrixXd j = model.fingertip_jacobian();
  ASSERT_EQ(j.rows(), 12);
  ASSERT_EQ(j.cols(), 4);
  const double h = 1e-6;
  Eigen::MatrixXd numeric(12, 4);
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d lp = l, lm = l;
    lp[k] += h;
    lm[k] -= h;
    ASSERT_TRUE(model.solve(lp, base));
    const Eigen::MatrixXd tp = model.fingertips();
    ASSERT_TRUE(model.solve(lm, base));
    const Eigen::MatrixXd tm = model.fingertips();
    const Eigen::MatrixXd d = ((tp - tm) / (2.0 * h)).transpose();  // rows 3i + k
    numeric.col(k) = Eigen::Map<const Eigen::VectorXd>(d.data(), 12);
  }
  EXPECT_LT((j - numeric).norm(), 1e-4 * numeric.norm()) << "analytic\n"
                                                         << j << "\nnumeric\n"
                                                         << numeric;
}

TEST(FemIk, FailedSolveIsCappedAndKeepsTheRememberedEquilibria) {
  FemFingertipModel model(box_gripper(design2(), 6), {.warm_max_newton_iterations = 2});
  const Eigen::Vector4d l = kTautFlexors;
  ASSERT_TRUE(model.solve(l, {}));
  model.set_trial_mode(true);  // as the IK does for its trial points
  const Eigen::MatrixXd tips = model.fingertips();
  const int newton = model.newton_iterations();
  // Flexors 35 mm shorter: far more than two Newton iterations from any warm start.
  EXPECT_FALSE(model.solve(Eigen::Vector4d(0.208, 0.208, 0.155, 0.155), {}));
  EXPECT_EQ(model.failed_solves(), 1);
  EXPECT_NE(model.last_error().find("equilibrium"), std::string::npos) << model.last_error();
  EXPECT_LE(model.newton_iterations() - newton, 2 * 2);  // the cap (and one plain retry)
  EXPECT_THROW(model.fingertips(), std::logic_error);
  // The start is remembered: asked again it is not solved, and its gradient is still at hand.
  const int solves = model.equilibrium_solves();
  ASSERT_TRUE(model.solve(l, {}));
  EXPECT_EQ(model.equilibrium_solves(), solves);
  EXPECT_EQ(model.fingertips(), tips);
  EXPECT_EQ(model.fingertip_jacobian().rows(), 12);
  // Outside trial mode the same lengths get the full effort (the scene's iterations, then a
  // retry from rest): the box gripper has an equilibrium there.
  model.set_trial_mode(false);
  EXPECT_TRUE(model.solve(Eigen::Vector4d(0.208, 0.208, 0.155, 0.155), {})) << model.last_error();
}

TEST(FemIk, GraspPlanClosesTheFingers) {
  // plan-grasp on the box gripper from the thesis' calibrated lengths (taut extensors, flexors
  // 8 mm slack): the grasp IK takes up the flexors' slack (else dY/dl = 0 in their groups) and
  // closes the fingers (fingertips nearer the target than at the start and at the approach).
  const FingerDesign d = design2();
  FemFingertipModel model(box_gripper(d, 6));
  GraspPlanSpec spec;
  spec.design = d;
  spec.target = Eigen::Vector3d(0.0, 0.0, 0.0);
  spec.grasp_time = 2.0;
  spec.final_time = 3.0;
  spec.trajectory = std::make_shared<DroneTrajectory>(DroneTrajectory::straight_line(
      Eigen::Vector3d(-2.0, 0.0, 0.2), Eigen::Vector3d(0.0, 0.0, 0.2), spec.grasp_time));
  spec.initial_rest_lengths = Eigen::Vector4d(0.190, 0.190, 0.208, 0.208);
  spec.leading_offset = 0.5 * d.palm_width;
  const GraspPlan plan = plan_grasp(spec, model);
  ASSERT_EQ(plan.status, GraspPlanStatus::converged) << plan.approach.brief_report() << "\n"
                                                     << plan.grasp.brief_report();
  // Slack taken up: the taut extensors keep their lengths, the flexors start just taut (the box
  // tendons are routed 0.2 m long at rest, a little shorter in the calibrated equilibrium).
  EXPECT_EQ(plan.grasp.initial_rest_lengths.head<2>(), spec.initial_rest_lengths.head<2>());
  for (int g : {2, 3}) {
    EXPECT_LT(plan.grasp.initial_rest_lengths[g], 0.2005);
    EXPECT_GT(plan.grasp.initial_rest_lengths[g], 0.19);
  }
  EXPECT_LT(plan.grasp.objective, 0.9 * plan.grasp.initial_objective);
  double approach = 0.0;
  for (int i = 0; i < 4; ++i)
    approach += (plan.approach.fingertips.row(i).transpose() - spec.target).squaredNorm();
  EXPECT_LT(plan.grasp.objective, approach);
  // The flexors shorten to close.
  EXPECT_LT(plan.grasp.rest_lengths[2], plan.grasp.initial_rest_lengths[2] - 1e-3);
  EXPECT_LT(plan.grasp.rest_lengths[3], plan.grasp.initial_rest_lengths[3] - 1e-3);
}

TEST(FemIk, C2OpensTheLeadingPairMoreThanTheTrailingPair) {
  const FingerDesign d = design2();
  FemFingertipModel model(box_gripper(d, 6));
  // Flying towards +x (fingers 0, 1 lead), target ahead of the drone (Fig. 2-2).
  IkProblem p = problem_for(d, IkObjective::approach_c2, Eigen::Vector3d(0.12, 0.0, -0.2));
  // All tendons just taut (the box routing is 0.2 m long), so that both sides can act, and a
  // winch travel down to 0.10 m: with Design 2's 0.15 m both pairs open to the limit, here the
  // trailing pair's optimum is interior (its triangle area peaks near 0.12 m).
  p.initial_rest_lengths = Eigen::Vector4d::Constant(0.198);
  p.lower = Eigen::Vector4d::Constant(0.10);
  const IkResult r = solve_tendon_ik(model, p, {});
  SCOPED_TRACE(r.brief_report());
  ASSERT_TRUE(r.converged());
  // Opening = the extensors pull the fingertips up: the leading tips rise higher.
  const Eigen::MatrixXd tips = r.fingertips;
  const bool leading_higher = tips(0, 2) > tips(2, 2) + 1e-3 && tips(1, 2) > tips(3, 2) + 1e-3;
  EXPECT_TRUE(leading_higher) << "fingertips\n"
                              << tips << "\nrest lengths " << r.rest_lengths.transpose();
  EXPECT_LT(r.rest_lengths[0], r.rest_lengths[1]);  // leading extensors shorter
}

}  // namespace
}  // namespace softdrone::ik
