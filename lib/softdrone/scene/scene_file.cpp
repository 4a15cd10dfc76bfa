#include "softdrone/scene/scene_file.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "softdrone/fem/quadratic_body.hpp"
#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/mesh/cgal_finger_mesher.hpp"
#include "softdrone/mesh/cutout_faces.hpp"
#include "softdrone/mesh/finger_mesh.hpp"
#include "softdrone/mesh/mesh_io.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"

namespace softdrone {
namespace {

// One body as read, before loads: the mesh in the base frame and its markers.
struct SceneBody {
  FingerMesh mesh;
  int finger = 0;                                // finger index on the palm (0 for plain meshes)
  std::vector<FacingSurfaces> contact_surfaces;  // the cutout faces of a design's finger
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();  // base from finger frame
  Eigen::MatrixXd frame_nodes;  // a design's finger in the finger frame, as meshed
};

// Nodes on the mounting face: the smallest x of the mesh (within a relative 1e-9).
std::vector<int> min_x_nodes(const TetMesh& mesh) {
  const double xmin = mesh.nodes.col(0).minCoeff();
  const double tol =
      1e-9 *
      std::max(1.0, (mesh.nodes.colwise().maxCoeff() - mesh.nodes.colwise().minCoeff()).norm());
  std::vector<int> nodes;
  for (int i = 0; i < mesh.nodes.rows(); ++i)
    if (mesh.nodes(i, 0) <= xmin + tol) nodes.push_back(i);
  return nodes;
}

// The node farthest from the centroid of the pins: the default fingertip of a plain mesh.
int farthest_from_pins(const TetMesh& mesh, const std::vector<int>& pins) {
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  for (int p : pins) c += mesh.nodes.row(p);
  c /= static_cast<double>(pins.size());
  int best = 0;
  double best_d = -1.0;
  for (int i = 0; i < mesh.nodes.rows(); ++i) {
    const double d = (mesh.nodes.row(i) - c).squaredNorm();
    if (d > best_d) best = i, best_d = d;
  }
  return best;
}

// The scene's bodies as read, their meshing flavour and the palm's finger count.
struct SceneMeshes {
  std::vector<SceneBody> bodies;
  bool from_design = false;
  std::filesystem::path design;  // the design file of a design scene
  int finger_count = 1;
  bool multi_body() const { return bodies.size() > 1 || from_design; }
};

// "mesh": a .msh/.mesh path (one body), {"design": PATH, meshing options..., "fingers": [..]}
// (one body per finger, placed on the palm), or {"box": [sx, sy, sz], "cells": [nx, ny, nz],
// "copies": [{"center": [x, y, z], "yaw_deg": a}, ...]} (one box body per copy, e.g. the
// thesis' SOFA gripper of four fingers).
SceneMeshes read_mesh(JsonReader& scene, FingerMeshCache* meshes) {
  SceneMeshes out;
  const nlohmann::json& value = scene.raw("mesh");
  std::vector<SceneBody>& bodies = out.bodies;
  if (value.is_string()) {
    const std::filesystem::path path = scene.resolve(value.get<std::string>());
    if (!std::filesystem::exists(path))
      scene.fail("mesh", "mesh file " + path.string() + " does not exist");
    try {
      bodies.push_back({read_mesh_file(path), 0});
    } catch (const InputError& e) {
      scene.fail("mesh", std::string("cannot read the mesh: ") + e.what());
    }
    return out;
  }
  if (!value.is_object()) scene.fail("mesh", "expected a mesh file path or an object");
  JsonReader mesh = scene.nested(value, scene.field("mesh"));
  if (mesh.has("design")) {
    out.from_design = true;
    const std::filesystem::path path = mesh.path("design");
    if (!std::filesystem::exists(path))
      mesh.fail("design", "design file " + path.string() + " does not exist");
    const FingerDesign design = load_finger_design(path);
    out.finger_count = design.finger_count;
    out.design = path;
    const MeshingOptions options = read_meshing_options(mesh);
    std::vector<int> fingers(static_cast<std::size_t>(design.finger_count));
    for (int f = 0; f < design.finger_count; ++f) fingers[static_cast<std::size_t>(f)] = f;
    if (mesh.has("fingers")) fingers = mesh.indices("fingers", 0, design.finger_count - 1);
    mesh.finish();
    const FingerMesh finger = meshes ? meshes->mesh(design, options) : mesh_finger(design, options);
    const std::vector<FacingSurfaces> cutouts = find_cutout_faces(design, finger.mesh);
    const auto placements = design.finger_placements();
    for (int f : fingers) {
      const Eigen::Isometry3d& p = placements[static_cast<std::size_t>(f)];
      SceneBody body{finger, f, cutouts, p, finger.mesh.nodes};
      body.mesh.mesh.nodes =
          (finger.mesh.nodes * p.linear().transpose()).rowwise() + p.translation().transpose();
      bodies.push_back(std::move(body));
    }
    return out;
  }
  const std::vector<double> size = mesh.numbers("box", Range::positive());
  const std::vector<int> cells = mesh.indices("cells", 1, 1000);
  if (size.size() != 3) mesh.fail("box", "expected three edge lengths (m)");
  if (cells.size() != 3) mesh.fail("cells", "expected three cell counts");
  // "copies": one body per entry, the box rotated by yaw_deg about its vertical axis and its
  // centre moved to "center" (base frame); default one box with its min corner at the origin.
  std::vector<Eigen::Isometry3d> copies;
  const Eigen::Vector3d half(0.5 * size[0], 0.5 * size[1], 0.5 * size[2]);
  if (mesh.has("copies")) {
    for (JsonReader& c : mesh.objects("copies")) {
      const double yaw = c.number_or("yaw_deg", 0.0) * std::numbers::pi / 180.0;
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.translate(c.vector3("center"));
      t.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
      t.translate(-half);
      c.finish();
      copies.push_back(t);
    }
    if (copies.empty()) mesh.fail("copies", "expected at least one {\"center\": [x, y, z]}");
  } else {
    copies.push_back(Eigen::Isometry3d::Identity());
  }
  mesh.finish();
  const TetMesh box =
      structured_box_mesh({size[0], size[1], size[2]}, {cells[0], cells[1], cells[2]});
  for (std::size_t k = 0; k < copies.size(); ++k) {
    SceneBody body;
    body.mesh.mesh = box;
    const Eigen::Isometry3d& t = copies[k];
    body.mesh.mesh.nodes =
        (box.nodes * t.linear().transpose()).rowwise() + t.translation().transpose();
    body.finger = static_cast<int>(k);
    bodies.push_back(std::move(body));
  }
  return out;
}

// The pinned nodes of one body; a node list or box region applies to every body of a box scene
// (the same local node numbers, or the region in the base frame).
std::vector<int> read_pins(JsonReader& scene, const SceneBody& body, bool from_design,
                           std::size_t body_index, std::size_t body_count) {
  const TetMesh& mesh = body.mesh.mesh;
  const int last = static_cast<int>(mesh.nodes.rows()) - 1;
  const nlohmann::json& value = scene.raw("pins");
  std::vector<int> pins;
  if (value.is_string()) {
    if (value.get<std::string>() != "mount")
      scene.fail("pins", "expected \"mount\", {\"nodes\": [...]} or {\"box\": [[min], [max]]}");
    pins = body.mesh.pins.empty() ? min_x_nodes(mesh) : body.mesh.pins;
  } else {
    if (from_design) scene.fail("pins", "a design scene pins its fingers by \"mount\"");
    if (!value.is_object())
      scene.fail("pins", "expected \"mount\", {\"nodes\": [...]} or {\"box\": [[min], [max]]}");
    JsonReader p = scene.nested(value, scene.field("pins"));
    if (p.has("nodes")) {
      pins = p.indices("nodes", 0, last);
    } else {
      const nlohmann::json& box = p.raw("box");
      auto bad = [&]() { p.fail("box", "expected [[xmin, ymin, zmin], [xmax, ymax, zmax]] (m)"); };
      if (!box.is_array() || box.size() != 2) bad();
      Eigen::Vector3d lo, hi;
      for (std::size_t k = 0; k < 2; ++k)
        if (!box[k].is_array() || box[k].size() != 3) bad();
      for (int c = 0; c < 3; ++c) {
        const auto& a = box[0][static_cast<std::size_t>(c)];
        const auto& b = box[1][static_cast<std::size_t>(c)];
        if (!a.is_number() || !b.is_number()) bad();
        lo[c] = a.get<double>();
        hi[c] = b.get<double>();
      }
      for (int i = 0; i < mesh.nodes.rows(); ++i) {
        const Eigen::Vector3d x = mesh.nodes.row(i).transpose();
        if ((x.array() >= lo.array()).all() && (x.array() <= hi.array()).all()) pins.push_back(i);
      }
    }
    p.finish();
  }
  if (pins.empty())
    scene.fail("pins",
               std::string(body_count > 1 ? "body " + std::to_string(body_index) + ": " : "") +
                   "no mesh node is pinned: the body would have rigid-body modes and no "
                   "determined equilibrium");
  std::sort(pins.begin(), pins.end());
  pins.erase(std::unique(pins.begin(), pins.end()), pins.end());
  return pins;
}

// KEY: true / false, or {"enabled", "stiffness_scale", "margin_scale"} (a contact penalty's
// ContactOptions); nothing if the key is absent.
void read_contact(JsonReader& scene, const char* key, ContactOptions& options) {
  if (!scene.has(key)) return;
  const nlohmann::json& value = scene.raw(key);
  if (value.is_boolean()) {
    options.enabled = value.get<bool>();
  } else if (value.is_object()) {
    JsonReader c = scene.nested(value, scene.field(key));
    options.enabled = c.boolean_or("enabled", true);
    options.stiffness_scale =
        c.number_or("stiffness_scale", options.stiffness_scale, Range::positive());
    options.margin_scale = c.number_or("margin_scale", options.margin_scale, Range::open(0.0, 1.0));
    c.finish();
  } else {
    scene.fail(key, "expected true, false or {\"enabled\", \"stiffness_scale\", \"margin_scale\"}");
  }
}

// "self_contact" (read_contact). Only a design scene knows its cutout faces; elsewhere the key
// may only say false.
void read_self_contact(JsonReader& scene, bool from_design, ContactOptions& options) {
  options.enabled = from_design;
  read_contact(scene, "self_contact", options);
  if (options.enabled && !from_design)
    scene.fail("self_contact",
               "only a design scene ({\"mesh\": {\"design\": ...}}) knows its cutout faces; "
               "use false or leave the key out");
}

void read_material(JsonReader& scene, Material& material) {
  auto m = scene.optional_object("material");
  if (!m) return;
  material.youngs_modulus =
      m->number_or("youngs_modulus", material.youngs_modulus, Range::positive());
  material.poisson_ratio =
      m->number_or("poisson_ratio", material.poisson_ratio, Range::open(-1.0, 0.5));
  material.density = m->number_or("density", material.density, Range::non_negative());
  m->finish();
}

// {"routing": "design", stiffness, smoothing, rest_lengths: one per group, groups}: the tendon
// nodes marked by the mesher or the mesh file. Default coupling (thesis Sec. 3.1 and the
// numbering of its Sec. 4.2 lengths): extensors of each pair of fingers facing the same way
// share a group, and so do their flexors: for 4 fingers, 0: extensors of fingers 0, 1 (the
// leading pair, +x); 1: extensors of 2, 3; 2: flexors of 0, 1; 3: flexors of 2, 3. One body:
// extensors 0, flexors 1. The same numbering as lib/softdrone/ik/tendon_coupling.hpp.
void read_design_tendons(JsonReader& scene, const SceneMeshes& meshes, FemScene& out,
                         std::map<int, double>& group_length) {
  JsonReader t = scene.object("tendons");
  t.one_of("routing", {"design"});
  const double stiffness = t.number("stiffness", Range::non_negative());
  const double smoothing = t.number_or("smoothing", 0.0, Range::non_negative());
  const double anchor_radius = t.number_or("anchor_radius_m", 0.0, Range::non_negative());
  const std::vector<double> lengths = t.numbers("rest_lengths", Range::positive());
  const int pairs = std::max(1, meshes.finger_count / 2);
  std::vector<int> groups;
  const bool explicit_groups = t.has("groups");
  int marked = 0;
  for (const SceneBody& b : meshes.bodies) marked += static_cast<int>(b.mesh.tendons.size());
  if (explicit_groups) {
    groups = t.indices("groups", 0, static_cast<int>(lengths.size()) - 1);
    if (static_cast<int>(groups.size()) != marked)
      t.fail("groups", "expected one group per tendon (" + std::to_string(marked) + ")");
  }
  t.finish();
  if (marked == 0)
    scene.fail("tendons", "the mesh has no marked tendons for \"routing\": \"design\"");
  int k = 0;
  for (std::size_t b = 0; b < meshes.bodies.size(); ++b)
    for (const MeshedTendon& mt : meshes.bodies[b].mesh.tendons) {
      Tendon tendon;
      tendon.nodes = mt.nodes;
      tendon.stiffness = stiffness;
      tendon.smoothing = smoothing;
      tendon.anchor_radius = anchor_radius;
      const int side = mt.side == TendonSide::extensor ? 0 : 1;
      tendon.group = explicit_groups ? groups[static_cast<std::size_t>(k)]
                                     : side * pairs + meshes.bodies[b].finger / 2;
      ++k;
      if (tendon.group >= static_cast<int>(lengths.size()))
        t.fail("rest_lengths", "expected a rest length for group " + std::to_string(tendon.group) +
                                   " (" + std::to_string(lengths.size()) + " given)");
      out.bodies[b].tendons.push_back(tendon);
    }
  for (std::size_t g = 0; g < lengths.size(); ++g) group_length[static_cast<int>(g)] = lengths[g];
}

// A list of {nodes, rest_length, stiffness, group, smoothing} (scenes of one body). Tendons
// sharing a group share one actuator and so one rest length.
void read_listed_tendons(JsonReader& scene, const SceneMeshes& meshes, FemScene& out,
                         std::map<int, double>& group_length) {
  if (meshes.multi_body())
    scene.fail("tendons", meshes.from_design ? "a design scene takes {\"routing\": \"design\", ...}"
                                             : "tendon node lists need a scene of one body");
  const int last = static_cast<int>(out.bodies[0].mesh.nodes.rows()) - 1;
  std::vector<JsonReader> tendons = scene.objects("tendons");
  for (std::size_t i = 0; i < tendons.size(); ++i) {
    JsonReader& t = tendons[i];
    Tendon tendon;
    tendon.nodes = t.indices("nodes", 0, last);
    if (tendon.nodes.size() < 2) t.fail("nodes", "a tendon needs at least 2 via-point nodes");
    for (std::size_t k = 1; k < tendon.nodes.size(); ++k)
      if (tendon.nodes[k] == tendon.nodes[k - 1])
        t.fail("nodes", "consecutive via points must be different nodes");
    tendon.stiffness = t.number("stiffness", Range::non_negative());
    tendon.smoothing = t.number_or("smoothing", 0.0, Range::non_negative());
    tendon.group = t.integer_or("group", static_cast<int>(i), 0, 1000);
    const double rest = t.number("rest_length", Range::positive());
    const auto [it, inserted] = group_length.emplace(tendon.group, rest);
    if (!inserted && it->second != rest)
      t.fail("rest_length", "differs from another tendon of group " + std::to_string(tendon.group) +
                                " (" + std::to_string(it->second) +
                                " m); coupled tendons share one rest length");
    t.finish();
    out.bodies[0].tendons.push_back(tendon);
  }
}

// The tendons and the rest length of each group (numbered 0, 1, ... without gaps).
void read_tendons(JsonReader& scene, const SceneMeshes& meshes, FemScene& out) {
  std::map<int, double> group_length;
  if (scene.has("tendons") && scene.raw("tendons").is_object())
    read_design_tendons(scene, meshes, out, group_length);
  else if (scene.has("tendons"))
    read_listed_tendons(scene, meshes, out, group_length);
  out.num_groups = group_length.empty() ? 0 : group_length.rbegin()->first + 1;
  out.rest_lengths = Eigen::VectorXd::Zero(out.num_groups);
  for (int g = 0; g < out.num_groups; ++g) {
    const auto it = group_length.find(g);
    if (it == group_length.end())
      scene.fail("tendons", "groups must be numbered 0, 1, ... without gaps; group " +
                                std::to_string(g) + " has no tendon");
    out.rest_lengths[g] = it->second;
  }
}

// Node lists for a one-body scene; otherwise the mesher's or the mesh file's fingertips, or the
// node farthest from the pins.
void read_fingertips(JsonReader& scene, const SceneMeshes& meshes, FemScene& out) {
  if (scene.has("fingertips")) {
    if (meshes.multi_body())
      scene.fail("fingertips", meshes.from_design
                                   ? "a design scene takes the mesher's fingertips"
                                   : "fingertip node lists need a scene of one body");
    out.bodies[0].fingertips =
        scene.indices("fingertips", 0, static_cast<int>(out.bodies[0].mesh.nodes.rows()) - 1);
    return;
  }
  for (std::size_t b = 0; b < meshes.bodies.size(); ++b)
    out.bodies[b].fingertips =
        meshes.bodies[b].mesh.fingertips.empty()
            ? std::vector<int>{farthest_from_pins(out.bodies[b].mesh, out.bodies[b].pins)}
            : meshes.bodies[b].mesh.fingertips;
}

void read_solver(JsonReader& scene, NewtonOptions& solver) {
  auto s = scene.optional_object("solver");
  if (!s) return;
  solver.tolerance = s->number_or("tolerance", solver.tolerance, Range::positive());
  solver.max_iterations = s->integer_or("max_iterations", solver.max_iterations, 0, 100000);
  solver.max_line_search_steps =
      s->integer_or("max_line_search_steps", solver.max_line_search_steps, 1, 200);
  solver.reuse_factorization = s->boolean_or("reuse_factorization", solver.reuse_factorization);
  solver.force_floor = s->number_or("force_floor_N", solver.force_floor, Range::non_negative());
  solver.time_limit_s = s->number_or("time_limit_s", solver.time_limit_s, Range::positive());
  solver.continuation = s->boolean_or("continuation", solver.continuation);
  s->finish();
}

}  // namespace

FemScene load_fem_scene(const std::filesystem::path& path, FingerMeshCache* meshes) {
  JsonReader scene = JsonReader::from_file(path);
  return read_fem_scene(scene, meshes);
}

FemScene read_fem_scene(JsonReader& scene, FingerMeshCache* mesh_cache) {
  FemScene out;
  const SceneMeshes meshes = read_mesh(scene, mesh_cache);
  read_material(scene, out.material);
  for (std::size_t k = 0; k < meshes.bodies.size(); ++k) {
    const SceneBody& b = meshes.bodies[k];
    FemBody body;
    body.mesh = b.mesh.mesh;
    body.pins = read_pins(scene, b, meshes.from_design, k, meshes.bodies.size());
    body.contact_surfaces = b.contact_surfaces;
    body.frame = b.frame;
    if (meshes.from_design) body.frame_nodes = b.frame_nodes;
    out.bodies.push_back(std::move(body));
  }
  out.design = meshes.design;
  // "rom": a ROM file (relative to the scene) or "auto" (rom_choice.hpp).
  if (scene.has("rom")) out.rom = scene.path_or_keyword("rom", "auto");
  read_self_contact(scene, meshes.from_design, out.self_contact);
  read_contact(scene, "finger_contact", out.finger_contact);
  out.pin_stiffness = scene.number_or("pin_stiffness", out.pin_stiffness, Range::positive());
  read_tendons(scene, meshes, out);
  read_fingertips(scene, meshes, out);
  out.gravity = scene.vector3_or("gravity", out.gravity);
  out.body_acceleration = scene.vector3_or("body_acceleration", out.body_acceleration);
  read_solver(scene, out.solver);
  // "element_order": 1 linear tets, 2 10-node tets; node indices above (pins, tendons,
  // fingertips) are the mesh's vertices, which keep their numbers. Default: the FEM default
  // resolution (kDefaultElementOrder, with kDefaultEdgeLength) for a designed finger; linear for
  // box and file meshes, whose resolution the scene gives itself.
  const int default_order = meshes.from_design ? kDefaultElementOrder : 1;
  if (scene.integer_or("element_order", default_order, 1, 2) == 2)
    for (FemBody& body : out.bodies) body = quadratic_body(body);
  scene.finish();
  return out;
}

}  // namespace softdrone
