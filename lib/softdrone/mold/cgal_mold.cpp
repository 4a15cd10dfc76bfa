// The mold pipeline and the exact solid operations (CGAL Polygon_mesh_processing corefinement,
// Surface_mesh with exact constructions). The only file of lib/softdrone/mold that sees CGAL.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <cmath>
#include <map>
#include <string>

#include "softdrone/geometry/finger_surface.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/mold/lay_flat.hpp"
#include "softdrone/mold/mold.hpp"
#include "softdrone/mold/solid_ops.hpp"
#include "softdrone/mold/solid_primitives.hpp"

namespace softdrone {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using Inexact = CGAL::Exact_predicates_inexact_constructions_kernel;
using ExactMesh = CGAL::Surface_mesh<Exact::Point_3>;
using InexactMesh = CGAL::Surface_mesh<Inexact::Point_3>;

template <class Mesh>
Mesh to_cgal(const TriMesh& surface) {
  using Point = typename Mesh::Point;
  Mesh mesh;
  std::vector<typename Mesh::Vertex_index> vertices;
  vertices.reserve(static_cast<std::size_t>(surface.vertices.rows()));
  for (Eigen::Index v = 0; v < surface.vertices.rows(); ++v) {
    vertices.push_back(mesh.add_vertex(
        Point(surface.vertices(v, 0), surface.vertices(v, 1), surface.vertices(v, 2))));
  }
  for (Eigen::Index f = 0; f < surface.faces.rows(); ++f) {
    const auto face = mesh.add_face(vertices[static_cast<std::size_t>(surface.faces(f, 0))],
                                    vertices[static_cast<std::size_t>(surface.faces(f, 1))],
                                    vertices[static_cast<std::size_t>(surface.faces(f, 2))]);
    if (face == Mesh::null_face()) {
      throw ComputationError("triangle " + std::to_string(f) +
                             " cannot be added: the surface is not an oriented 2-manifold");
    }
  }
  return mesh;
}

template <class Mesh>
TriMesh to_plain(const Mesh& mesh) {
  TriMesh out;
  std::map<typename Mesh::Vertex_index, int> index;
  out.vertices.resize(static_cast<Eigen::Index>(mesh.number_of_vertices()), 3);
  int next = 0;
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    out.vertices.row(next) << CGAL::to_double(p.x()), CGAL::to_double(p.y()),
        CGAL::to_double(p.z());
    index[v] = next++;
  }
  out.faces.resize(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  int f = 0;
  for (auto face : mesh.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(face), mesh)) {
      if (k < 3) out.faces(f, k) = index.at(v);
      ++k;
    }
    if (k != 3) throw ComputationError("boolean result has a face that is not a triangle");
    ++f;
  }
  return out;
}

ExactMesh exact_boolean(ExactMesh a, ExactMesh b, BooleanOperation operation,
                        const std::string& what) {
  ExactMesh out;
  bool ok = false;
  switch (operation) {
    case BooleanOperation::union_of:
      ok = PMP::corefine_and_compute_union(a, b, out);
      break;
    case BooleanOperation::intersection_of:
      ok = PMP::corefine_and_compute_intersection(a, b, out);
      break;
    case BooleanOperation::difference_of:
      ok = PMP::corefine_and_compute_difference(a, b, out);
      break;
  }
  if (!ok) throw ComputationError("corefinement failed (non-manifold result) at: " + what);
  return out;
}

double exact_volume(const ExactMesh& mesh) {
  return CGAL::to_double(PMP::volume(mesh));
}

template <class Mesh>
SolidCheck check_cgal(const Mesh& mesh) {
  SolidCheck check;
  check.closed = CGAL::is_closed(mesh) && !mesh.is_empty();
  check.manifold = true;
  for (auto v : mesh.vertices()) {
    if (PMP::is_non_manifold_vertex(v, mesh)) {
      check.manifold = false;
      break;
    }
  }
  check.self_intersection_free = !PMP::does_self_intersect(mesh);
  if (check.closed) {
    check.volume = CGAL::to_double(PMP::volume(mesh));
    // does_bound_a_volume also checks the nesting and orientation of every component.
    check.outward_oriented = check.self_intersection_free && PMP::is_outward_oriented(mesh) &&
                             PMP::does_bound_a_volume(mesh) && check.volume > 0.0;
  }
  return check;
}

// Cutters merged into as few meshes as possible: the members of a group have disjoint bounding
// boxes, so a group is a closed surface of disjoint components, and one boolean with it equals
// the booleans with its members in turn.
std::vector<ExactMesh> grouped(const std::vector<Channel>& cutters, int sides) {
  std::vector<TriMesh> groups;
  std::vector<std::vector<Eigen::AlignedBox3d>> boxes;
  for (const auto& c : cutters) {
    const TriMesh mesh = frustum_surface(c.start, c.end, c.start_radius, c.end_radius, sides);
    const Eigen::AlignedBox3d tight = bounding_box(mesh);
    const Eigen::AlignedBox3d box(tight.min().array() - 1e-6, tight.max().array() + 1e-6);
    std::size_t g = 0;
    for (; g < groups.size(); ++g) {
      bool disjoint = true;
      for (const auto& other : boxes[g]) disjoint = disjoint && !other.intersects(box);
      if (disjoint) break;
    }
    if (g == groups.size()) {
      groups.push_back(mesh);
      boxes.push_back({box});
    } else {
      groups[g] = concatenated(groups[g], mesh);
      boxes[g].push_back(box);
    }
  }
  std::vector<ExactMesh> out;
  for (const auto& group : groups) out.push_back(to_cgal<ExactMesh>(group));
  return out;
}

// A key or socket frustum extended below z = 0 by DEPTH along its own side, so that its base
// does not lie in the parting plane (no coplanar faces to corefine).
Channel key_channel(const Eigen::Vector3d& base, double base_radius, double tip_radius,
                    double height, double depth) {
  const double slope = (base_radius - tip_radius) / height;
  return {"key", base - Eigen::Vector3d(0.0, 0.0, depth), base + Eigen::Vector3d(0.0, 0.0, height),
          base_radius + slope * depth, tip_radius};
}

// Cutters pass this far beyond the faces they cut (m).
constexpr double kOver = 0.001;

// The top half: the box above the parting plane minus the finger's bounding box (a pocket open
// at z = 0), minus the tube holes in its end walls, spout, vents, pilot hole and key sockets.
ExactMesh top_half(const MoldLayout& layout, int sides) {
  const Eigen::Vector3d lo = layout.outer_box.min(), hi = layout.outer_box.max();
  const Eigen::Vector3d flo = layout.finger_box.min(), fhi = layout.finger_box.max();
  ExactMesh top = to_cgal<ExactMesh>(box_surface({Eigen::Vector3d(lo.x(), lo.y(), 0.0), hi}));
  ExactMesh pocket =
      to_cgal<ExactMesh>(box_surface({Eigen::Vector3d(flo.x(), flo.y(), -kOver), fhi}));
  top = exact_boolean(top, pocket, BooleanOperation::difference_of, "top pocket");
  std::vector<Channel> top_cutters = layout.tendon_holes;
  top_cutters.push_back(layout.spout);
  for (const auto& v : layout.vents) top_cutters.push_back(v);
  if (layout.pilot) top_cutters.push_back(*layout.pilot);
  for (const auto& key : layout.keys) {
    top_cutters.push_back(key_channel(key.base_center, key.socket_base_radius,
                                      key.socket_tip_radius, key.socket_height, kOver));
    top_cutters.back().name = "key socket";
  }
  for (const auto& group : grouped(top_cutters, sides)) {
    top = exact_boolean(top, group, BooleanOperation::difference_of, "top holes and sockets");
  }
  return top;
}

// The bottom half: the plate below z = 0 and a slab over the finger's footprint up to slab_top
// (above every cutout apex) minus the FINGER: the plate with the cutout wedges. Then the keys,
// and the tube holes through the wedges.
ExactMesh bottom_half(const MoldLayout& layout, const TriMesh& finger, int sides) {
  const Eigen::Vector3d lo = layout.outer_box.min(), hi = layout.outer_box.max();
  const Eigen::Vector3d flo = layout.finger_box.min(), fhi = layout.finger_box.max();
  ExactMesh bottom = to_cgal<ExactMesh>(box_surface({lo, Eigen::Vector3d(hi.x(), hi.y(), 0.0)}));
  ExactMesh slab =
      to_cgal<ExactMesh>(box_surface({Eigen::Vector3d(flo.x(), flo.y(), -kOver),
                                      Eigen::Vector3d(fhi.x(), fhi.y(), layout.slab_top)}));
  bottom = exact_boolean(bottom, slab, BooleanOperation::union_of, "bottom slab");
  std::vector<Channel> keys;
  for (const auto& key : layout.keys) {
    keys.push_back(
        key_channel(key.base_center, key.base_radius, key.tip_radius, key.height, kOver));
  }
  for (const auto& group : grouped(keys, sides)) {
    bottom = exact_boolean(bottom, group, BooleanOperation::union_of, "bottom keys");
  }
  bottom = exact_boolean(bottom, to_cgal<ExactMesh>(finger), BooleanOperation::difference_of,
                         "bottom minus finger");
  for (const auto& group : grouped(layout.tendon_holes, sides)) {
    bottom = exact_boolean(bottom, group, BooleanOperation::difference_of, "bottom tube holes");
  }
  return bottom;
}

// No overlap: the union's volume is the sum of the volumes (exact meshes), for the two parts
// and for the parts with the finger (the cavity).
void measure_overlaps(Mold& mold, const ExactMesh& top, const ExactMesh& bottom) {
  const double v_top = exact_volume(top), v_bottom = exact_volume(bottom);
  const ExactMesh parts = exact_boolean(top, bottom, BooleanOperation::union_of, "overlap check");
  mold.part_overlap_volume = v_top + v_bottom - exact_volume(parts);
  const ExactMesh all = exact_boolean(parts, to_cgal<ExactMesh>(mold.finger),
                                      BooleanOperation::union_of, "finger overlap check");
  mold.finger_overlap_volume = v_top + v_bottom + mold.cavity_volume - exact_volume(all);
}

// The part's print pose and its float32 millimetre mesh, checked as it will be written.
void finish_part(MoldPart& part) {
  const FlatFace face = largest_flat_face(part.assembled, 1e-9);
  part.print_face_area = face.area;
  part.print_transform = lay_flat_transform(part.assembled, face);
  part.print = scaled(transformed(part.assembled, part.print_transform), 1000.0);
  for (Eigen::Index i = 0; i < part.print.vertices.size(); ++i) {
    part.print.vertices.data()[i] =
        static_cast<double>(static_cast<float>(part.print.vertices.data()[i]));
  }
  part.check = check_cgal(to_cgal<InexactMesh>(part.print));
  part.check.volume *= 1e-9;  // mm^3 -> m^3
}

// The parts as they will be written, each checked (mold.valid, mold.status), then the overlaps
// against a tolerance of 1e-3 mm^3, far below any printable feature.
void add_checked_parts(Mold& mold, const ExactMesh& top, const ExactMesh& bottom) {
  std::vector<std::pair<std::string, const ExactMesh*>> named = {{"top", &top},
                                                                 {"bottom", &bottom}};
  mold.valid = true;
  mold.status = "ok";
  for (const auto& [name, mesh] : named) {
    // Checked as written (float32 mm, re-read into an Epick mesh): what the printer gets.
    MoldPart part;
    part.name = name;
    part.assembled = to_plain(*mesh);
    finish_part(part);
    if (!part.check.ok()) {
      mold.valid = false;
      mold.status = "part " + name + " failed its checks: " + part.check.failures();
    }
    mold.parts.push_back(std::move(part));
  }
  const double tolerance = 1e-12;
  if (mold.valid && std::abs(mold.part_overlap_volume) > tolerance) {
    mold.valid = false;
    mold.status =
        "the parts overlap by " + std::to_string(mold.part_overlap_volume * 1e9) + " mm^3";
  }
  if (mold.valid && std::abs(mold.finger_overlap_volume) > tolerance) {
    mold.valid = false;
    mold.status = "the parts overlap the cavity by " +
                  std::to_string(mold.finger_overlap_volume * 1e9) + " mm^3";
  }
}

}  // namespace

SolidCheck check_solid(const TriMesh& surface) {
  return check_cgal(to_cgal<InexactMesh>(surface));
}

TriMesh boolean_operation(const TriMesh& a, const TriMesh& b, BooleanOperation operation) {
  return to_plain(
      exact_boolean(to_cgal<ExactMesh>(a), to_cgal<ExactMesh>(b), operation, "boolean_operation"));
}

std::vector<int> side_of_surface(const TriMesh& surface, const Eigen::MatrixX3d& points) {
  const InexactMesh mesh = to_cgal<InexactMesh>(surface);
  const CGAL::Side_of_triangle_mesh<InexactMesh, Inexact> side(mesh);
  std::vector<int> out;
  out.reserve(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const auto s = side(Inexact::Point_3(points(i, 0), points(i, 1), points(i, 2)));
    out.push_back(s == CGAL::ON_BOUNDED_SIDE ? 1 : s == CGAL::ON_BOUNDARY ? 0 : -1);
  }
  return out;
}

Mold make_mold(const FingerDesign& design, const MoldOptions& options) {
  validate_mold_options(options, design);
  const auto started = std::chrono::steady_clock::now();
  Mold mold;
  mold.design = design;
  mold.options = options;
  mold.layout = mold_layout(design, options);
  mold.finger = finger_surface(design);
  mold.cavity_volume = signed_volume(mold.finger);
  mold.tube_volume = tube_volume_in_finger(design, options.tube_diameter);
  mold.silicone_volume = mold.cavity_volume - mold.tube_volume;
  mold.silicone_mass = mold.silicone_volume * kDragonSkin30Density;

  try {
    const ExactMesh top = top_half(mold.layout, options.circle_segments);
    const ExactMesh bottom = bottom_half(mold.layout, mold.finger, options.circle_segments);
    measure_overlaps(mold, top, bottom);
    add_checked_parts(mold, top, bottom);
  } catch (const ComputationError& e) {
    mold.valid = false;
    mold.status = e.what();
  }
  mold.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return mold;
}

}  // namespace softdrone
