#pragma once
// One body's equilibrium for given rest lengths and loads, found even where Newton's method from
// the given start stalls (a finger pulled hard from rest, a far jump of the rest lengths). First
// the direct Newton solve; if its residual stops contracting, natural-parameter continuation
// (homotopy) from the nearest solved state: the rest lengths and the effective gravity move
// linearly from that state's to the target's, t = 0 .. 1, each step a Newton solve from a secant
// prediction, the step length grown or cut by how fast Newton contracted. The solved states are
// the body's last converged equilibrium, its rest state (every tendon slack, no gravity: an
// exact equilibrium, so a path from it always starts) and, after a solve that did not finish,
// the furthest state its paths reached (a solve of the same problem again, after the contact
// candidates grew or with a longer time limit, goes on from there). A solve ends converged, stalled
// (no step of the shortest length converges) or time_limit (NewtonOptions::time_limit_s); the
// summary counts the continuation steps, and progress goes to stderr when it takes long.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <string>

#include "softdrone/fem/fem_model.hpp"
#include "softdrone/fem/newton_solver.hpp"

namespace softdrone {

// The parameters of one equilibrium problem of a body: rest lengths (one per group), the base
// pose (world from base) and the effective gravity g - a (world).
struct BodyLoads {
  Eigen::VectorXd rest_lengths;
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d effective_gravity = Eigen::Vector3d::Zero();
};

// What a path moves: a problem whose loads can be set, with its rest state (one body's FemModel,
// or several bodies solved together when they touch).
class LoadedProblem {
 public:
  virtual ~LoadedProblem() = default;
  virtual int num_groups() const = 0;
  // Per group, a rest length at which every tendon of the group is slack at rest, i.e. the
  // longest routed length plus epsilon (0 for a group with no tendon here).
  virtual Eigen::VectorXd slack_lengths() const = 0;
  // The stress-free positions in the base frame (3N).
  virtual Eigen::VectorXd base_rest_positions() const = 0;
  virtual void set_loads(const Eigen::Isometry3d& base_pose,
                         const Eigen::Vector3d& effective_gravity,
                         const Eigen::VectorXd& rest_lengths) = 0;
};

// One body's FemModel as a LoadedProblem.
class ModelLoads final : public LoadedProblem {
 public:
  explicit ModelLoads(FemModel& model) : m_model(model) {}
  int num_groups() const override { return m_model.num_groups(); }
  Eigen::VectorXd slack_lengths() const override;
  Eigen::VectorXd base_rest_positions() const override;
  void set_loads(const Eigen::Isometry3d& base_pose, const Eigen::Vector3d& effective_gravity,
                 const Eigen::VectorXd& rest_lengths) override {
    m_model.set_base(base_pose, effective_gravity);
    m_model.set_rest_lengths(rest_lengths);
  }

 private:
  FemModel& m_model;
};

class EquilibriumContinuation {
 public:
  // PROBLEM and LOOP (minimising PROBLEM's energy) must outlive this; NAME labels the progress
  // lines ("body 2").
  EquilibriumContinuation(LoadedProblem& problem, NewtonLoop& loop, std::string name);

  // The equilibrium for LOADS from INITIAL (3N), by the scene's NewtonOptions (loop.options():
  // tolerance, iterations, continuation, time_limit_s) until DEADLINE. The loop holds the result
  // (positions()) and the problem the target loads afterwards, whatever the status.
  SolveSummary solve(const BodyLoads& loads, const Eigen::VectorXd& initial,
                     std::chrono::steady_clock::time_point deadline);

  // When a Newton solve is given up as stalled (with continuation on; defined in the .cpp).
  struct StallRule;

  // Forgets the last converged state and the furthest unfinished one (the rest state stays).
  void forget() { m_solved = m_reached = {}; }

 private:
  // A solved state in the base frame: positions, rest lengths and effective gravity.
  struct Anchor {
    Eigen::VectorXd positions;  // 3N, base frame
    Eigen::VectorXd rest_lengths;
    Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  // base frame
    bool valid() const { return positions.size() > 0; }
  };
  Anchor rest_anchor(const Eigen::VectorXd& target_lengths) const;
  // max_g |l_g - m_g| with every length above its group's slack length counted as slack.
  double distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  // The loads of the path from FROM to TO at T: rest lengths and the base-frame gravity
  // linear in T, at TO's base pose.
  static BodyLoads loads_at(const Anchor& from, const BodyLoads& to, double t);
  // The state Y (world) under LOADS as an anchor (base frame).
  static Anchor anchor_of(const BodyLoads& loads, const Eigen::VectorXd& y);
  void set_loads(const Anchor& from, const BodyLoads& to, double t);
  // Newton from Y (world frame) with at most MAX_ITERATIONS to TOLERANCE; stops on STALL or at
  // DEADLINE. Adds the iteration counts into TOTAL.
  SolveSummary newton(const Eigen::VectorXd& y, int max_iterations, double tolerance,
                      const StallRule& stall, std::chrono::steady_clock::time_point deadline,
                      SolveSummary& total);
  // The homotopy from FROM to LOADS; converged, stalled or time_limit.
  SolveStatus continue_from(const Anchor& from, const BodyLoads& loads,
                            std::chrono::steady_clock::time_point deadline, SolveSummary& total);
  // The eigenvector of the Hessian's smallest eigenvalue at the equilibrium Y of the path at T
  // (inverse iteration), scaled to 1 mm at its largest node; empty if it cannot be had.
  Eigen::VectorXd softest_mode(const Anchor& from, const BodyLoads& loads, double t,
                               const Eigen::VectorXd& y,
                               std::chrono::steady_clock::time_point deadline, SolveSummary& total);
  // "NAME: WHAT, ELAPSED s" on stderr; restarts the progress interval.
  void progress(const std::string& what);
  void set_target_loads(const BodyLoads& loads);

  LoadedProblem& m_problem;
  NewtonLoop& m_loop;
  std::string m_name;
  NewtonOptions m_options;          // the scene's, restored after each solve
  Eigen::VectorXd m_slack_lengths;  // per group: every tendon of the group slack at rest
  Anchor m_solved;
  // The last converged step of the last path that did not reach its target (to the paths'
  // tolerance, an equilibrium of its own loads); cleared by a converged solve.
  Anchor m_reached;
  std::chrono::steady_clock::time_point m_start, m_last_progress;
};

}  // namespace softdrone
