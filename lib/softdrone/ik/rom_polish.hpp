#pragma once
// `ik --polish`: the answer l* of an IK on the reduced model, solved once more on the full FEM
// (the reference), started from the reduced equilibrium, with what that changes: how far the
// fingertips move and the objective on both models (docs/rom.md "Polish").
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/ik/rom_fingertip_model.hpp"
#include "softdrone/ik/tendon_ik.hpp"

namespace softdrone::ik {

struct PolishedAnswer {
  SolveSummary summary;                         // of the full solve
  Eigen::MatrixXd rom_fingertips;               // F by 3, m, world: the reduced answer's
  Eigen::MatrixXd fingertips;                   // the full model's at the same rest lengths
  double fingertip_shift = 0.0;                 // m, the largest |full - reduced| over fingertips
  double rom_objective = 0.0, objective = 0.0;  // C on both
  // {status, iterations, residual, solve_s, fingertip_shift_m, rom_objective, objective,
  //  objective_change (relative to |rom_objective|), fingertips}.
  nlohmann::json to_json() const;
};

// ROM's equilibrium of SCENE at REST_LENGTHS under PROBLEM's base, then the full one (through
// SOLVER, a solver of SCENE) from it, and the change of the fingertips (fingertip i the mean of
// body i's fingertip nodes, as the IK's). None if ROM has no equilibrium there.
std::optional<PolishedAnswer> polish_on_full_model(const FemScene& scene, EquilibriumSolver& solver,
                                                   const IkProblem& problem,
                                                   const Eigen::VectorXd& rest_lengths,
                                                   RomFingertipModel& rom);

}  // namespace softdrone::ik
