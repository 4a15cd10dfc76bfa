// The mold's files: laid-flat binary STL per part, an assembly preview (VTU) and a JSON report.
#include <numbers>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/vtu_writer.hpp"
#include "softdrone/mesh/stl_io.hpp"
#include "softdrone/mold/mold.hpp"
#include "softdrone/mold/solid_primitives.hpp"

namespace softdrone {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json box_json(const Eigen::AlignedBox3d& box) {
  return {{"min", vec(box.min())}, {"max", vec(box.max())}, {"size", vec(box.sizes())}};
}

nlohmann::json channel_json(const Channel& c) {
  return {{"name", c.name},
          {"start_m", vec(c.start)},
          {"end_m", vec(c.end)},
          {"start_diameter_m", 2.0 * c.start_radius},
          {"end_diameter_m", 2.0 * c.end_radius}};
}

std::string part_file(const MoldPart& part) {
  return "mold_" + part.name + ".stl";
}

}  // namespace

nlohmann::json mold_report(const Mold& mold) {
  const auto& o = mold.options;
  const auto& layout = mold.layout;
  nlohmann::json parts = nlohmann::json::array();
  for (const auto& part : mold.parts) {
    nlohmann::json transform = nlohmann::json::array();
    const Eigen::Matrix4d m = part.print_transform.matrix();
    for (int i = 0; i < 4; ++i) transform.push_back({m(i, 0), m(i, 1), m(i, 2), m(i, 3)});
    parts.push_back({{"name", part.name},
                     {"file", part.check.ok() ? part_file(part) : ""},
                     {"volume_m3", part.check.volume},
                     {"volume_ml", part.check.volume * 1e6},
                     {"bounding_box_m", box_json(bounding_box(part.assembled))},
                     {"print_bounding_box_mm", box_json(bounding_box(part.print))},
                     {"print_transform", transform},
                     {"print_face_area_m2", part.print_face_area},
                     {"triangles", part.print.faces.rows()},
                     {"closed", part.check.closed},
                     {"manifold", part.check.manifold},
                     {"outward_oriented", part.check.outward_oriented},
                     {"self_intersection_free", part.check.self_intersection_free}});
  }
  nlohmann::json keys = nlohmann::json::array();
  for (const auto& k : layout.keys) {
    keys.push_back({{"base_center_m", vec(k.base_center)},
                    {"base_diameter_m", 2.0 * k.base_radius},
                    {"tip_diameter_m", 2.0 * k.tip_radius},
                    {"height_m", k.height},
                    {"socket_base_diameter_m", 2.0 * k.socket_base_radius},
                    {"socket_tip_diameter_m", 2.0 * k.socket_tip_radius},
                    {"socket_depth_m", k.socket_height}});
  }
  nlohmann::json holes = nlohmann::json::array();
  for (const auto& h : layout.tendon_holes) holes.push_back(channel_json(h));
  nlohmann::json vents = nlohmann::json::array();
  for (const auto& v : layout.vents) vents.push_back(channel_json(v));
  return {{"status", mold.valid ? "ok" : "failed"},
          {"message", mold.status},
          {"design", mold.design.name},
          {"design_file", mold.design.source.string()},
          {"options",
           {{"wall_m", o.wall},
            {"clearance_m", o.clearance},
            {"key_diameter_m", o.key_diameter},
            {"tube_diameter_m", o.tube_diameter},
            {"spout_diameter_m", o.spout_diameter},
            {"vent_diameter_m", o.vent_diameter},
            {"pilot_diameter_m", o.pilot_diameter},
            {"circle_segments", o.circle_segments}}},
          {"silicone", "Smooth-On Dragon Skin 30"},
          {"silicone_density_kg_m3", kDragonSkin30Density},
          {"finger_volume_ml", mold.design.volume() * 1e6},
          {"cavity_volume_ml", mold.cavity_volume * 1e6},
          {"tube_volume_ml", mold.tube_volume * 1e6},
          {"silicone_volume_ml", mold.silicone_volume * 1e6},
          {"silicone_mass_g", mold.silicone_mass * 1e3},
          {"parting_plane", {{"normal", {0, 0, 1}}, {"offset_m", 0.0}}},
          {"outer_box_m", box_json(layout.outer_box)},
          {"finger_box_m", box_json(layout.finger_box)},
          {"parts", parts},
          {"part_overlap_volume_m3", mold.part_overlap_volume},
          {"finger_overlap_volume_m3", mold.finger_overlap_volume},
          {"keys", keys},
          {"tendon_holes", holes},
          {"spout", channel_json(layout.spout)},
          {"vents", vents},
          {"mount_pilot_hole", layout.pilot ? channel_json(*layout.pilot) : nlohmann::json()},
          {"print_stl_units", "mm"},
          {"assembly_file", "assembly.vtu"},
          {"seconds", mold.seconds}};
}

nlohmann::json write_mold(const Mold& mold, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  // Only parts that passed every check are written.
  for (const auto& part : mold.parts) {
    if (part.check.ok()) {
      write_stl(dir / part_file(part), part.print,
                "softdrone mold " + mold.design.name + " " + part.name + " (mm, print pose)");
    }
  }
  // Assembly preview in the finger frame (m): cell data "part" = index in parts, the finger
  // (cavity) last.
  VtuGrid grid;
  TriMesh all;
  std::vector<double> part_ids;
  auto append = [&](const TriMesh& surface, double id) {
    all = all.vertices.rows() == 0 ? surface : concatenated(all, surface);
    part_ids.insert(part_ids.end(), static_cast<std::size_t>(surface.faces.rows()), id);
  };
  for (std::size_t p = 0; p < mold.parts.size(); ++p) {
    append(mold.parts[p].assembled, static_cast<double>(p));
  }
  append(mold.finger, static_cast<double>(mold.parts.size()));
  grid.points = all.vertices;
  grid.cells = all.faces;
  grid.cell_data["part"] = Eigen::Map<const Eigen::VectorXd>(
      part_ids.data(), static_cast<Eigen::Index>(part_ids.size()));
  write_vtu(dir / "assembly.vtu", grid);
  nlohmann::json report = mold_report(mold);
  write_text_atomically(dir / "mold.json", report.dump(2) + "\n");
  return report;
}

}  // namespace softdrone
