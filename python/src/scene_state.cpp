#include "scene_state.hpp"

#include <pybind11/pybind11.h>

#include "softdrone/fem/equilibrium_output.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone::python {
namespace {

void require_current(const Equilibrium& e, const char* what) {
  if (e.solve != e.state->solves)
    throw ComputationError(std::string(what) +
                           ": the scene was solved again since this equilibrium; call it on the "
                           "scene's last answer");
}

}  // namespace

CancelHook::CancelHook(EquilibriumSolver& solver, std::function<bool()> cancel) : m_solver(solver) {
  NewtonOptions options = solver.options();
  options.cancel = std::move(cancel);
  solver.set_options(options);
}

CancelHook::~CancelHook() {
  NewtonOptions options = m_solver.options();
  options.cancel = {};
  m_solver.set_options(options);
}

ReducedScene& SceneState::reduced_scene(const RomHandle& rom) {
  if (!reduced || reduced_model != rom.model) {
    reduced.reset();
    reduced = std::make_unique<ReducedScene>(scene, *rom.model);
    reduced_model = rom.model;
  }
  return *reduced;
}

std::optional<RomArgument> SceneState::chosen_rom(const std::optional<RomArgument>& rom,
                                                  bool full) {
  if (full && rom) throw InputError("", "full", "excludes rom=");
  if (full) return std::nullopt;
  if (rom) return rom;
  if (scene.rom.empty()) return std::nullopt;
  if (!scene_rom) scene_rom = read_rom(scene.rom, &scene);
  return RomArgument(scene_rom);
}

Eigen::MatrixXd actuator_jacobian(const Equilibrium& e) {
  require_current(e, "actuator_jacobian");
  const pybind11::gil_scoped_release release;
  if (e.rom) return e.state->reduced->actuator_jacobian();
  return e.state->solver->actuator_jacobian();
}

void save_equilibrium(const Equilibrium& e, const std::filesystem::path& path) {
  require_current(e, "save");
  const pybind11::gil_scoped_release release;
  if (e.rom) {
    write_equilibrium_hdf5(path, *e.state->solver, e.rest_lengths,
                           {e.positions, e.tendon_tensions, e.summary, false});
  } else {
    write_equilibrium_hdf5(path, *e.state->solver, e.rest_lengths);
  }
}

}  // namespace softdrone::python
