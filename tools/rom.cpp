// softdrone rom train SCENE.json --out ROM.h5 [--modes N] [--samples N] [--validation N]
// [--max-acceleration A] [--json]: a finger's reduced-order model trained from full-FEM
// equilibria over the winch travel and the base loads, with its errors against held-out full
// solves (docs/rom.md).
#include <iostream>
#include <optional>
#include <utility>

#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/rom/reduced_model_file.hpp"
#include "softdrone/rom/rom_training.hpp"
#include "softdrone/scene/scene_file.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

struct TrainArguments {
  std::string scene, out, length_range;
  RomTrainingOptions options;
  bool json = false;
};

// --rest-length-range MIN,MAX (m), if given.
std::optional<std::pair<double, double>> length_range(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const auto comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument("no comma");
    return std::make_pair(std::stod(text.substr(0, comma)), std::stod(text.substr(comma + 1)));
  } catch (const std::exception&) {
    throw InputError("", "--rest-length-range", "expected MIN,MAX in m, got \"" + text + "\"");
  }
}

Action setup(CLI::App& app) {
  app.require_subcommand(1);
  CLI::App* train = app.add_subcommand("train", "Train a finger's ROM from full-FEM equilibria");
  auto a = std::make_shared<TrainArguments>();
  train->add_option("SCENE", a->scene, "Scene file (a design scene, docs/fem.md)")->required();
  train->add_option("--out", a->out, "ROM file to write (HDF5, docs/rom.md)")->required();
  train->add_option("--modes", a->options.modes, "POD modes (default: by energy tolerance)")
      ->check(CLI::NonNegativeNumber);
  train->add_option("--samples", a->options.samples, "Training equilibria")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  train->add_option("--validation", a->options.validation, "Held-out equilibria for the errors")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  train
      ->add_option("--max-acceleration", a->options.max_acceleration,
                   "m/s^2: body accelerations and tilts covered (effective gravity ball)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  train
      ->add_option("--contact-points", a->options.contact_points,
                   "Surface nodes whose static responses to a contact force join the snapshots "
                   "(contact deformations for the dynamic grasp; 0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  train
      ->add_option("--contact-force", a->options.contact_force,
                   "N: the force of those responses, in each direction")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  train
      ->add_option("--ecsw-tolerance", a->options.ecsw_tolerance,
                   "Relative error of the sampled elastic forces")
      ->capture_default_str();
  train
      ->add_option("--sample-time-limit", a->options.sample_time_limit_s,
                   "s: a sample's full solve unfinished by then is left out")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  train->add_flag("--ecsw-per-snapshot", a->options.ecsw_per_snapshot,
                  "Weigh each snapshot's forces by their own size in ECSW's tolerance");
  train->add_flag("--tangent-snapshots", a->options.tangent_snapshots,
                  "Add each training state's tangents dY/dl, dY/dg to the POD snapshots");
  train->add_flag("--energy-norm-pod", a->options.energy_norm_pod,
                  "Choose the POD modes in the energy norm of the stiffness at rest");
  train->add_option("--rest-length-range", a->length_range,
                    "MIN,MAX (m): rest lengths trained over (default: the design's winch travel)");
  train->add_flag("--json", a->json, "Print one JSON object on stdout");
  return [=]() {
    const FemScene scene = load_fem_scene(a->scene);
    RomTrainingOptions o = a->options;
    set_rest_length_box(o, scene, length_range(a->length_range), "--rest-length-range");
    o.progress = [](const std::string& line) { log_info(line); };
    const ReducedModel rom = train_reduced_model(scene, o);
    write_reduced_model(a->out, rom);
    nlohmann::json result = rom.summary();
    result["out"] = a->out;
    if (a->json) {
      print_json(result);
    } else {
      std::cout << "rom train: " << rom.modes() << " modes, " << rom.sample.elements.size()
                << " of " << rom.sample.num_elements << " elements sampled; validation fingertip "
                << "error " << 1e3 * rom.errors.validation_fingertip_error << " mm; "
                << rom.errors.training_seconds << " s -> " << a->out << "\n";
    }
    return 0;
  };
}

const Registrar registrar("rom", "Reduced-order model of a finger: train (docs/rom.md)", setup);
}  // namespace
}  // namespace softdrone::cli
