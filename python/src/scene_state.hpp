#pragma once
// What a Python Scene holds (the scene and its one solver, kept between solves so that no call
// meshes or analyses again; the reduced scene of the last ReducedModel it was solved on) and
// what an Equilibrium holds (its own arrays, and the scene so that its sensitivities come from
// the same solver while it is still at this answer).
#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "rom_handle.hpp"
#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/rom/reduced_scene.hpp"

namespace softdrone::python {

struct SceneState {
  FemScene scene;
  std::unique_ptr<EquilibriumSolver> solver;
  std::shared_ptr<const ReducedModel> reduced_model;  // what REDUCED was built from
  std::unique_ptr<ReducedScene> reduced;
  long solves = 0;  // counts Scene.solve calls: an Equilibrium knows whether it is the last
  std::shared_ptr<RomHandle> scene_rom;  // the scene's "rom", read at its first use
  // The reduced scene of ROM (built at its first use; InputError if the scene is not its finger).
  ReducedScene& reduced_scene(const RomHandle& rom);
  // The reduced model a call solves on: none with FULL (ValueError if ROM is given too), else
  // ROM, else the scene's "rom" (read once), as the CLI's --rom / --full.
  std::optional<RomArgument> chosen_rom(const std::optional<RomArgument>& rom, bool full);
};

struct Equilibrium {
  std::shared_ptr<SceneState> state;
  long solve = 0;  // its number in state->solves
  SolveSummary summary;
  Eigen::VectorXd rest_lengths;  // m, per group
  Eigen::MatrixXd positions;     // N x 3, m
  Eigen::MatrixXd fingertips;    // F x 3, m
  std::vector<int> fingertip_nodes;
  Eigen::VectorXd tendon_tensions;    // N
  std::optional<nlohmann::json> rom;  // a reduced answer's report (rom_answer_report)
};

// Puts CANCEL into SOLVER's Newton options for its lifetime.
class CancelHook {
 public:
  CancelHook(EquilibriumSolver& solver, std::function<bool()> cancel);
  CancelHook(const CancelHook&) = delete;
  CancelHook& operator=(const CancelHook&) = delete;
  ~CancelHook();

 private:
  EquilibriumSolver& m_solver;
};

// dY/dl at E (the GIL released; the reduced model's for a reduced answer); RuntimeError if the
// scene was solved since.
Eigen::MatrixXd actuator_jacobian(const Equilibrium& e);
// The HDF5 file of `softdrone solve --out` (`--rom` for a reduced answer); RuntimeError if the
// scene was solved since.
void save_equilibrium(const Equilibrium& e, const std::filesystem::path& path);

}  // namespace softdrone::python
