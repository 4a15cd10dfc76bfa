#include "fem/fem_scene.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <string>

#include "io/json_reader.hpp"
#include "mesh/structured_box_mesh.hpp"

namespace softdrone {
namespace {

// Nodes on the mounting face: the smallest x of the mesh (within a relative 1e-9).
std::vector<int> mount_nodes(const TetMesh& mesh) {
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

TetMesh read_mesh(JsonReader& scene) {
  const nlohmann::json& value = scene.raw("mesh");
  if (value.is_string()) {
    const std::filesystem::path path = scene.resolve(value.get<std::string>());
    scene.fail("mesh", "reading mesh files (" + path.string() +
                           ") is not available yet: use {\"box\": ..., \"cells\": ...}");
  }
  JsonReader mesh = scene.nested(value, scene.field("mesh"));
  if (mesh.has("design"))
    scene.fail("mesh", "meshing a design is not available yet: use {\"box\": ..., \"cells\": ...}");
  const std::vector<double> size = mesh.numbers("box", Range::positive());
  const std::vector<int> cells = mesh.indices("cells", 1, 1000);
  if (size.size() != 3) mesh.fail("box", "expected three edge lengths (m)");
  if (cells.size() != 3) mesh.fail("cells", "expected three cell counts");
  mesh.finish();
  return structured_box_mesh({size[0], size[1], size[2]}, {cells[0], cells[1], cells[2]});
}

std::vector<int> read_pins(JsonReader& scene, const TetMesh& mesh) {
  const int last = static_cast<int>(mesh.nodes.rows()) - 1;
  const nlohmann::json& value = scene.raw("pins");
  std::vector<int> pins;
  if (value.is_string()) {
    if (value.get<std::string>() != "mount")
      scene.fail("pins", "expected \"mount\", {\"nodes\": [...]} or {\"box\": [[min], [max]]}");
    pins = mount_nodes(mesh);
  } else {
    JsonReader p = scene.nested(value, scene.field("pins"));
    if (p.has("nodes")) {
      pins = p.indices("nodes", 0, last);
    } else {
      const nlohmann::json& box = p.raw("box");
      if (!box.is_array() || box.size() != 2)
        p.fail("box", "expected [[xmin, ymin, zmin], [xmax, ymax, zmax]] (m)");
      Eigen::Vector3d lo, hi;
      for (int c = 0; c < 3; ++c) {
        for (std::size_t k = 0; k < 2; ++k)
          if (!box[k].is_array() || box[k].size() != 3 ||
              !box[k][static_cast<std::size_t>(c)].is_number())
            p.fail("box", "expected [[xmin, ymin, zmin], [xmax, ymax, zmax]] (m)");
        lo[c] = box[0][static_cast<std::size_t>(c)].get<double>();
        hi[c] = box[1][static_cast<std::size_t>(c)].get<double>();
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
               "no mesh node is pinned: the body would have rigid-body modes and no "
               "determined equilibrium");
  std::sort(pins.begin(), pins.end());
  pins.erase(std::unique(pins.begin(), pins.end()), pins.end());
  return pins;
}

}  // namespace

FemScene load_fem_scene(const std::filesystem::path& path) {
  JsonReader scene = JsonReader::from_file(path);
  FemScene out;
  FemBody body;
  body.mesh = read_mesh(scene);
  const int last = static_cast<int>(body.mesh.nodes.rows()) - 1;

  if (auto m = scene.optional_object("material")) {
    out.material.youngs_modulus =
        m->number_or("youngs_modulus", out.material.youngs_modulus, Range::positive());
    out.material.poisson_ratio =
        m->number_or("poisson_ratio", out.material.poisson_ratio, Range::open(-1.0, 0.5));
    out.material.density = m->number_or("density", out.material.density, Range::non_negative());
    m->finish();
  }
  body.pins = read_pins(scene, body.mesh);
  out.pin_stiffness = scene.number_or("pin_stiffness", out.pin_stiffness, Range::positive());

  // Tendons: a list of {nodes, rest_length, stiffness, group, smoothing}; tendons sharing a
  // group share one actuator and so must share the rest length.
  std::map<int, double> group_length;
  if (scene.has("tendons")) {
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
        t.fail("rest_length", "differs from another tendon of group " +
                                  std::to_string(tendon.group) + " (" + std::to_string(it->second) +
                                  " m); coupled tendons share one rest length");
      t.finish();
      body.tendons.push_back(tendon);
    }
  }
  out.num_groups = group_length.empty() ? 0 : group_length.rbegin()->first + 1;
  out.rest_lengths = Eigen::VectorXd::Zero(out.num_groups);
  for (int g = 0; g < out.num_groups; ++g) {
    const auto it = group_length.find(g);
    if (it == group_length.end())
      scene.fail("tendons", "groups must be numbered 0, 1, ... without gaps; group " +
                                std::to_string(g) + " has no tendon");
    out.rest_lengths[g] = it->second;
  }
  if (scene.has("fingertips")) {
    body.fingertips = scene.indices("fingertips", 0, last);
  } else {
    body.fingertips = {farthest_from_pins(body.mesh, body.pins)};
  }
  out.gravity = scene.vector3_or("gravity", out.gravity);
  out.body_acceleration = scene.vector3_or("body_acceleration", out.body_acceleration);
  if (auto s = scene.optional_object("solver")) {
    out.solver.tolerance = s->number_or("tolerance", out.solver.tolerance, Range::positive());
    out.solver.max_iterations =
        s->integer_or("max_iterations", out.solver.max_iterations, 0, 100000);
    out.solver.max_line_search_steps =
        s->integer_or("max_line_search_steps", out.solver.max_line_search_steps, 1, 200);
    s->finish();
  }
  scene.finish();
  out.bodies.push_back(std::move(body));
  return out;
}

}  // namespace softdrone
