#pragma once
// Setting up the IK and the grasp plan on a gripper scene, as `softdrone ik` / `plan-grasp` and
// the Python ik() / plan_grasp() do: the design's winch travel as the bounds, the start inside
// it, and the plan's forward model.
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "softdrone/fem/fem_scene.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/ik/fem_fingertip_model.hpp"
#include "softdrone/ik/grasp_plan.hpp"
#include "softdrone/ik/rom_fingertip_model.hpp"
#include "softdrone/ik/tendon_ik.hpp"

namespace softdrone::ik {

// PROBLEM's bounds: DESIGN's winch travel (tendons.rest_length_min_m .. rest_length_max_m) for
// the four coupled rest lengths of Sec. 3.1; its start: INITIAL, or the scene's rest lengths.
// InputError naming SCENE_FILE's "tendons" for a scene without four groups, and INITIAL_FIELD
// (or SCENE_FILE's tendons.rest_length) for a start outside the travel.
void set_winch_travel(IkProblem& problem, const FemScene& scene, const FingerDesign& design,
                      const std::filesystem::path& scene_file,
                      const std::optional<Eigen::VectorXd>& initial,
                      const std::string& initial_field);

// The reduced model SPEC's IKs solve on: its own "rom", else its loaded SCENE's "rom"; none with
// FULL (the full FEM one flag away).
void choose_plan_rom(GraspPlanSpec& spec, const std::optional<FemScene>& scene, bool full);

// The forward model of a grasp plan: the FEM of SCENE (the plan's scene, loaded by the caller;
// InputError naming it unless it has the four coupled groups), on ROM if given (the reduced
// model of the scene's finger), or without a scene the closed-form kinematic stand-in of the
// plan's design.
struct GraspPlanModel {
  std::unique_ptr<FingertipModel> model;
  FemFingertipModel* fem = nullptr;      // the model, if it is the full FEM
  RomFingertipModel* reduced = nullptr;  // the model, if it is the reduced one
  std::string name;                      // "fem", "rom" or "kinematic"
};
GraspPlanModel grasp_plan_model(const GraspPlanSpec& spec, const std::optional<FemScene>& scene,
                                const ReducedModel* rom = nullptr);

}  // namespace softdrone::ik
