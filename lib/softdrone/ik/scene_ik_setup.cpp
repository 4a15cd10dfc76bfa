#include "softdrone/ik/scene_ik_setup.hpp"

#include "softdrone/ik/kinematic_gripper_model.hpp"
#include "softdrone/ik/tendon_coupling.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone::ik {

void set_winch_travel(IkProblem& problem, const FemScene& scene, const FingerDesign& design,
                      const std::filesystem::path& scene_file,
                      const std::optional<Eigen::VectorXd>& initial,
                      const std::string& initial_field) {
  if (scene.num_groups != 4) {
    throw InputError(scene_file, "tendons",
                     "the IK needs the four coupled rest lengths of Sec. 3.1 (groups 0-3); "
                     "the scene has " +
                         std::to_string(scene.num_groups));
  }
  const double lo = design.tendons.rest_length_min, hi = design.tendons.rest_length_max;
  problem.lower = Eigen::Vector4d::Constant(lo);
  problem.upper = Eigen::Vector4d::Constant(hi);
  problem.initial_rest_lengths = initial ? *initial : scene.rest_lengths;
  const std::filesystem::path file = initial ? std::filesystem::path() : scene_file;
  const std::string field = initial ? initial_field : "tendons.rest_length";
  if (problem.initial_rest_lengths.size() != 4)
    throw InputError(file, field, "expected four rest lengths L0,L1,L2,L3 (m)");
  for (int k = 0; k < 4; ++k) {
    const double l = problem.initial_rest_lengths[k];
    if (!(l >= lo && l <= hi)) {
      throw InputError(file, field,
                       "initial rest length " + std::to_string(l) +
                           " m is outside the winch travel [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "] m");
    }
  }
}

void choose_plan_rom(GraspPlanSpec& spec, const std::optional<FemScene>& scene, bool full) {
  if (full) {
    spec.rom_path.reset();
  } else if (!spec.rom_path && scene && !scene->rom.empty()) {
    spec.rom_path = scene->rom;
  }
}

GraspPlanModel grasp_plan_model(const GraspPlanSpec& spec, const std::optional<FemScene>& scene,
                                const ReducedModel* rom) {
  GraspPlanModel m;
  if (!scene) {
    m.model =
        std::make_unique<KinematicGripperModel>(spec.design, TendonCoupling::thesis_default(4));
    m.name = "kinematic";
    return m;
  }
  if (scene->num_groups != 4) {
    throw InputError(spec.scene_path.value_or(std::filesystem::path()), "tendons",
                     "the grasp plan needs the four coupled rest lengths (groups 0-3)");
  }
  if (rom) {
    auto reduced = std::make_unique<RomFingertipModel>(*scene, *rom);
    m.reduced = reduced.get();
    m.model = std::move(reduced);
    m.name = "rom";
    return m;
  }
  auto fem = std::make_unique<FemFingertipModel>(*scene);
  m.fem = fem.get();
  m.model = std::move(fem);
  m.name = "fem";
  return m;
}

}  // namespace softdrone::ik
