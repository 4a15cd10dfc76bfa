// Design: a finger design file and the material of its FEM evaluations (StudyDesign), its
// derived sizes and its typed parameters (the design parameter registry).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "softdrone/geometry/design_parameter_registry.hpp"
#include "softdrone/geometry/design_writer.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/study/design_parameters.hpp"

namespace softdrone::python {
namespace {

std::vector<Eigen::Matrix4d> placements(const StudyDesign& d) {
  std::vector<Eigen::Matrix4d> out;
  for (const Eigen::Isometry3d& p : d.finger.finger_placements()) out.push_back(p.matrix());
  return out;
}

py::dict parameter_values(const StudyDesign& d) {
  py::dict out;
  for (const DesignParameter& p : design_parameters()) out[py::str(p.name)] = p.get(d);
  return out;
}

py::list parameter_info() {
  py::list out;
  for (const DesignParameter& p : design_parameters()) {
    py::dict entry;
    entry["name"] = p.name;
    entry["unit"] = p.unit;
    entry["range"] = p.range.describe();
    entry["lo"] = p.range.lo;
    entry["hi"] = p.range.hi;
    entry["file_key"] = p.file_key;
    out.append(entry);
  }
  return out;
}

double parameter(const StudyDesign& d, const std::string& name) {
  if (find_design_parameter(name) == nullptr)
    throw InputError("", name, check_parameter_name(name));
  return parameter_value(d, name);
}

StudyDesign with_parameters(const StudyDesign& d, const std::map<std::string, double>& values) {
  std::vector<std::string> names;
  std::vector<double> numbers;
  for (const auto& [name, value] : values) {
    names.push_back(name);
    numbers.push_back(value);
  }
  return apply_parameters(d, names, numbers);
}

StudyDesign with_ratios(const StudyDesign& d, std::optional<double> metacarpal,
                        std::optional<double> proximal, std::optional<double> medial,
                        std::optional<double> distal) {
  std::map<std::string, double> values;
  const std::pair<const char*, std::optional<double>> given[] = {
      {"metacarpal", metacarpal}, {"proximal", proximal}, {"medial", medial}, {"distal", distal}};
  for (const auto& [segment, value] : given)
    if (value) values[std::string("segment_ratios.") + segment] = *value;
  return with_parameters(d, values);
}

void bind_joint(py::module_& m) {
  py::class_<JointCutout>(m, "JointCutout", "A wedge cutout across the palm side of a finger")
      .def_readonly("position_m", &JointCutout::position, "m from the finger base to its centre")
      .def_readonly("wedge_angle_rad", &JointCutout::wedge_angle, "rad, the joint's range")
      .def_readonly("depth_m", &JointCutout::depth, "m below the palm-side face")
      .def_property_readonly(
          "opening_m", [](const JointCutout& j) { return 2.0 * j.half_width(); },
          "m, the opening at the palm-side face")
      .def("__repr__", [](const JointCutout& j) {
        return "JointCutout(position_m=" + std::to_string(j.position) +
               ", wedge_angle_rad=" + std::to_string(j.wedge_angle) +
               ", depth_m=" + std::to_string(j.depth) + ")";
      });
  py::class_<TendonRouting>(m, "TendonRouting", "Tendon offsets and winch travel (m)")
      .def_readonly("flexor_offset_m", &TendonRouting::flexor_offset)
      .def_readonly("extensor_offset_m", &TendonRouting::extensor_offset)
      .def_readonly("lateral_offset_m", &TendonRouting::lateral_offset)
      .def_readonly("tip_inset_m", &TendonRouting::tip_inset)
      .def_readonly("rest_length_min_m", &TendonRouting::rest_length_min)
      .def_readonly("rest_length_max_m", &TendonRouting::rest_length_max);
}

}  // namespace

void bind_design(py::module_& m) {
  bind_joint(m);
  using F = FingerDesign;
  auto finger = [](double F::*member) {
    return [member](const StudyDesign& d) { return d.finger.*member; };
  };
  py::class_<StudyDesign>(m, "Design", "A finger design (design file) and its FEM material")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            return StudyDesign{load_finger_design(path), {}};
          },
          py::arg("path"), "Reads and validates a design file; ValueError names the field.")
      .def_property_readonly("name", [](const StudyDesign& d) { return d.finger.name; })
      .def_property_readonly("source", [](const StudyDesign& d) { return d.finger.source; })
      .def_property_readonly("length_m", finger(&F::length))
      .def_property_readonly("width_m", finger(&F::width))
      .def_property_readonly("thickness_m", finger(&F::thickness))
      .def_property_readonly("palm_width_m", finger(&F::palm_width))
      .def_property_readonly("mount_angle_rad", finger(&F::mount_angle))
      .def_property_readonly("finger_edge_offset_m", finger(&F::finger_edge_offset))
      .def_property_readonly("finger_count",
                             [](const StudyDesign& d) { return d.finger.finger_count; })
      .def_property_readonly(
          "segment_ratios",
          [](const StudyDesign& d) { return Eigen::Vector4d(d.finger.segment_ratios.data()); },
          "metacarpal, proximal, medial, distal (shape (4,))")
      .def_property_readonly("joints", [](const StudyDesign& d) { return d.finger.joints; })
      .def_property_readonly("tendons", [](const StudyDesign& d) { return d.finger.tendons; })
      .def_property_readonly("youngs_modulus_pa",
                             [](const StudyDesign& d) { return d.material.youngs_modulus; })
      .def_property_readonly("poisson_ratio",
                             [](const StudyDesign& d) { return d.material.poisson_ratio; })
      .def_property_readonly("density_kg_m3",
                             [](const StudyDesign& d) { return d.material.density; })
      .def_property_readonly(
          "metacarpal_length_m", [](const StudyDesign& d) { return d.finger.metacarpal_length(); },
          "m, half the palm plus the first finger segment")
      .def_property_readonly(
          "segment_lengths_m",
          [](const StudyDesign& d) { return Eigen::Vector4d(d.finger.segment_lengths().data()); },
          "m, base to joint 1, joint 1 to 2, 2 to 3, 3 to tip (shape (4,))")
      .def_property_readonly(
          "volume_m3", [](const StudyDesign& d) { return d.finger.volume(); },
          "m^3, one finger with its cutouts")
      .def_property_readonly(
          "fingertip_point_m",
          [](const StudyDesign& d) { return Eigen::Vector3d(d.finger.fingertip_point()); },
          "m, finger frame (shape (3,))")
      .def("finger_placements", &placements,
           "Gripper from finger frame of each finger, 4 x 4 homogeneous (list of finger_count)")
      .def("parameter", &parameter, py::arg("name"),
           "The value of a design parameter in its unit (Design.parameter_info())")
      .def("parameters", &parameter_values, "Every design parameter: {name: value}")
      .def_static("parameter_info", &parameter_info,
                  "Every design parameter: name, unit, range, design file key")
      .def("with_parameters", &with_parameters, py::arg("values"),
           "A copy with {name: value} written (joints follow the ratios when a length, ratio "
           "or the palm moves) and validated; ValueError names the field")
      .def("with_ratios", &with_ratios, py::arg("metacarpal") = py::none(),
           py::arg("proximal") = py::none(), py::arg("medial") = py::none(),
           py::arg("distal") = py::none(), "A copy with the given segment ratios (with_parameters)")
      .def(
          "save",
          [](const StudyDesign& d, const std::filesystem::path& path) {
            write_finger_design(path, d.finger);
          },
          py::arg("path"), "Writes the design file (atomically)")
      .def("__repr__", [](const StudyDesign& d) { return "Design('" + d.finger.name + "')"; });
}

}  // namespace softdrone::python
