#include "softdrone/rom/reduced_model_file.hpp"

#include <limits>
#include <string>
#include <vector>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/hdf5_file.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

constexpr const char* kFormat = "softdrone-rom";
constexpr long long kVersion = 1;

Eigen::MatrixXd column(const Eigen::VectorXd& v) {
  return v;
}
Eigen::Vector3d vector3(const Eigen::MatrixXd& m) {
  return Eigen::Map<const Eigen::Vector3d>(m.data());
}

void write_errors(Hdf5File& f, const RomErrors& e) {
  const std::string o = "/rom";
  f.write_attribute(o, "training_samples", static_cast<long long>(e.training_samples));
  f.write_attribute(o, "validation_samples", static_cast<long long>(e.validation_samples));
  f.write_attribute(o, "pod_captured", e.pod_captured);
  f.write_attribute(o, "ecsw_training_error", e.ecsw_training_error);
  f.write_attribute(o, "validation_fingertip_error_m", e.validation_fingertip_error);
  f.write_attribute(o, "validation_position_error_m", e.validation_position_error);
  f.write_attribute(o, "validation_residual", e.validation_residual);
  f.write_attribute(o, "validation_projection_error_m", e.validation_projection_error);
  f.write_attribute(o, "training_seconds", e.training_seconds);
}

RomErrors read_errors(const Hdf5File& f) {
  const std::string o = "/rom";
  RomErrors e;
  e.training_samples = static_cast<int>(f.read_int_attribute(o, "training_samples"));
  e.validation_samples = static_cast<int>(f.read_int_attribute(o, "validation_samples"));
  e.pod_captured = f.read_double_attribute(o, "pod_captured");
  e.ecsw_training_error = f.read_double_attribute(o, "ecsw_training_error");
  e.validation_fingertip_error = f.read_double_attribute(o, "validation_fingertip_error_m");
  e.validation_position_error = f.read_double_attribute(o, "validation_position_error_m");
  e.validation_residual = f.read_double_attribute(o, "validation_residual");
  e.validation_projection_error = f.has_attribute(o, "validation_projection_error_m")
                                      ? f.read_double_attribute(o, "validation_projection_error_m")
                                      : std::numeric_limits<double>::quiet_NaN();
  e.training_seconds = f.read_double_attribute(o, "training_seconds");
  return e;
}

}  // namespace

void write_reduced_model(const std::filesystem::path& path, const ReducedModel& m) {
  write_atomically(path, [&](const std::filesystem::path& temporary) {
    Hdf5File f(temporary, Hdf5File::Mode::create);
    f.write("rom/basis", m.basis);
    f.write("rom/singular_values", column(m.singular_values));
    f.write("rom/ecsw/elements", m.sample.elements);
    f.write("rom/ecsw/weights", m.sample.weights);
    f.write_attribute("/rom/ecsw", "num_elements", static_cast<long long>(m.sample.num_elements));
    f.write_attribute("/rom/ecsw", "training_error", m.sample.training_error);
    f.write("rom/box/rest_length_min", column(m.box.rest_length_min));
    f.write("rom/box/rest_length_max", column(m.box.rest_length_max));
    f.write("rom/box/gravity", column(m.box.gravity));
    f.write_attribute("/rom/box", "max_acceleration", m.box.max_acceleration);
    f.write("rom/training/rest_lengths", m.training_lengths);
    f.write("rom/training/gravity", m.training_gravity);
    f.write("rom/training/coordinates", m.training_coordinates);
    f.write_attribute("/rom", "format", std::string(kFormat));
    f.write_attribute("/rom", "version", kVersion);
    f.write_attribute("/rom", "fingerprint", m.fingerprint);
    f.write_attribute("/rom", "num_nodes", static_cast<long long>(m.num_nodes));
    write_errors(f, m.errors);
  });
}

ReducedModel read_reduced_model(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError("ROM file " + path.string() + " does not exist");
  try {
    const Hdf5File f(path, Hdf5File::Mode::read);
    if (!f.exists("rom") || f.read_string_attribute("/rom", "format") != kFormat)
      throw InputError("ROM file " + path.string() + " is not a softdrone reduced model");
    const long long version = f.read_int_attribute("/rom", "version");
    if (version != kVersion)
      throw InputError("ROM file " + path.string() + " has format version " +
                       std::to_string(version) + ", this softdrone reads " +
                       std::to_string(kVersion) + ": retrain it");
    ReducedModel m;
    m.fingerprint = f.read_string_attribute("/rom", "fingerprint");
    m.num_nodes = static_cast<int>(f.read_int_attribute("/rom", "num_nodes"));
    m.basis = f.read_matrix("rom/basis");
    m.singular_values = f.read_matrix("rom/singular_values");
    const Eigen::MatrixXi elements = f.read_int_matrix("rom/ecsw/elements");
    const Eigen::MatrixXd weights = f.read_matrix("rom/ecsw/weights");
    m.sample.elements.assign(elements.data(), elements.data() + elements.size());
    m.sample.weights.assign(weights.data(), weights.data() + weights.size());
    m.sample.num_elements = static_cast<int>(f.read_int_attribute("/rom/ecsw", "num_elements"));
    m.sample.training_error = f.read_double_attribute("/rom/ecsw", "training_error");
    m.box.rest_length_min = f.read_matrix("rom/box/rest_length_min");
    m.box.rest_length_max = f.read_matrix("rom/box/rest_length_max");
    m.box.gravity = vector3(f.read_matrix("rom/box/gravity"));
    m.box.max_acceleration = f.read_double_attribute("/rom/box", "max_acceleration");
    m.training_lengths = f.read_matrix("rom/training/rest_lengths");
    m.training_gravity = f.read_matrix("rom/training/gravity");
    m.training_coordinates = f.read_matrix("rom/training/coordinates");
    m.errors = read_errors(f);
    if (m.basis.rows() != 3 * m.num_nodes || m.basis.cols() < 1 ||
        m.training_coordinates.cols() != m.basis.cols() ||
        m.sample.elements.size() != m.sample.weights.size())
      throw InputError("ROM file " + path.string() + " is inconsistent (basis " +
                       std::to_string(m.basis.rows()) + " by " + std::to_string(m.basis.cols()) +
                       " for " + std::to_string(m.num_nodes) + " nodes): retrain it");
    return m;
  } catch (const ComputationError& e) {
    throw InputError("ROM file " + path.string() + ": " + e.what());
  }
}

}  // namespace softdrone
