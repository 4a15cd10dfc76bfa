#include "softdrone/mesh/cgal_finger_mesher.hpp"

// CGAL stays in this unit (docs/architecture.md). Its halfedge lists trip GCC's flow-sensitive
// -Wnull-dereference, and boost graph edges -Wmaybe-uninitialized, once inlined here (false
// positives inside /usr/include/CGAL and boost).
#pragma GCC diagnostic ignored "-Wnull-dereference"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_polyhedron_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Random.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

#include "softdrone/geometry/finger_surface.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/mesh/mesh_quality.hpp"
#include "softdrone/mesh/sliver_removal.hpp"

namespace softdrone {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Polyhedron = CGAL::Mesh_polyhedron_3<Kernel>::type;
using Domain = CGAL::Polyhedral_mesh_domain_with_features_3<Kernel>;
using Triangulation = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation, Domain::Corner_index,
                                                     Domain::Curve_index>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation>;
using Polyline = std::vector<Point>;
using PolylineWithContext =
    CGAL::Mesh_3::Polyline_with_context<Domain::Surface_patch_index, Domain::Curve_index, Polyline>;

// The facet and cell size bound: the edge length, and near each place where slivers could not
// be removed a size that grows from that place's own (CENTRES, SIZES) by half the distance.
struct LocalSizing {
  double edge_length = 0.0;
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> sizes;

  template <class Index>
  double operator()(const Point& p, int /*dimension*/, const Index& /*index*/) const {
    double size = edge_length;
    const Eigen::Vector3d x(p.x(), p.y(), p.z());
    for (std::size_t i = 0; i < centres.size(); ++i)
      size = std::min(size, sizes[i] + 0.5 * (x - centres[i]).norm());
    return size;
  }
};

Polyhedron to_polyhedron(const TriMesh& surface) {
  std::vector<Point> points;
  for (Eigen::Index v = 0; v < surface.vertices.rows(); ++v) {
    points.emplace_back(surface.vertices(v, 0), surface.vertices(v, 1), surface.vertices(v, 2));
  }
  std::vector<std::vector<std::size_t>> polygons;
  for (Eigen::Index f = 0; f < surface.faces.rows(); ++f) {
    polygons.push_back({static_cast<std::size_t>(surface.faces(f, 0)),
                        static_cast<std::size_t>(surface.faces(f, 1)),
                        static_cast<std::size_t>(surface.faces(f, 2))});
  }
  Polyhedron polyhedron;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, polyhedron);
  return polyhedron;
}

// The sharpest dihedral deviation in the solid is min(90 - wedge/2) degrees (palm face to
// cutout flank); coplanar strip edges of finger_surface deviate by round-off only. Half of it
// separates the two.
double feature_angle_deg(const FingerDesign& design) {
  double smallest = 90.0;
  for (const auto& j : design.joints) {
    smallest = std::min(smallest, 90.0 - 0.5 * j.wedge_angle * 180.0 / std::numbers::pi);
  }
  return std::clamp(0.5 * smallest, 0.01, 60.0);
}

// Nodes on the line {(x, y, z): x in [x_min, x_max]} at the tendon's (y, z), tip first.
std::vector<int> nodes_on_tendon(const Eigen::MatrixXd& nodes, const TendonPath& path,
                                 double tolerance) {
  std::vector<std::pair<double, int>> found;
  for (Eigen::Index n = 0; n < nodes.rows(); ++n) {
    if (std::abs(nodes(n, 1) - path.attachment.y()) <= tolerance &&
        std::abs(nodes(n, 2) - path.attachment.z()) <= tolerance &&
        nodes(n, 0) <= path.attachment.x() + tolerance &&
        nodes(n, 0) >= path.exit.x() - tolerance) {
      found.emplace_back(nodes(n, 0), static_cast<int>(n));
    }
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<int> ordered;
  for (const auto& [x, n] : found) ordered.push_back(n);
  return ordered;
}
}  // namespace

void MeshingOptions::validate(const std::string& file) const {
  auto check = [&](bool ok, const std::string& field, const std::string& message) {
    if (!ok) throw InputError(file, field, message);
  };
  check(std::isfinite(edge_length) && edge_length > 0.0, "edge_length_m",
        "edge length " + std::to_string(edge_length) + " m must lie in (0, inf)");
  check(std::isfinite(facet_distance) && facet_distance > 0.0, "facet_distance_m",
        "facet distance " + std::to_string(facet_distance) + " m must lie in (0, inf)");
  check(facet_angle_deg > 0.0 && facet_angle_deg <= 30.0, "facet_angle_deg",
        "must lie in (0, 30] (CGAL terminates only for bounds up to 30 degrees)");
  check(sliver_bound_deg >= 0.0 && sliver_bound_deg < 70.0, "sliver_bound_deg",
        "must lie in [0, 70) degrees");
  check(cell_radius_edge_ratio >= 2.0, "cell_radius_edge_ratio",
        "must lie in [2, inf) (Delaunay refinement terminates only for bounds >= 2)");
}

MeshingOptions read_meshing_options(JsonReader& reader) {
  MeshingOptions o;
  o.edge_length = reader.number_or("edge_length_m", o.edge_length, Range::positive());
  o.facet_distance = reader.number_or("facet_distance_m", o.facet_distance, Range::positive());
  o.optimize = reader.boolean_or("optimize", o.optimize);
  o.lloyd = reader.boolean_or("lloyd", o.lloyd);
  o.odt = reader.boolean_or("odt", o.odt);
  o.sliver_bound_deg =
      reader.number_or("sliver_bound_deg", o.sliver_bound_deg, Range{0.0, 70.0, false, true});
  o.validate(reader.file().string());
  return o;
}

namespace {

// The parts of the tendon paths inside material.
std::vector<FeatureLine> tendon_lines(const FingerDesign& design,
                                      const std::vector<TendonPath>& paths) {
  std::vector<FeatureLine> lines;
  for (const TendonPath& path : paths) {
    for (const auto& span : tendon_material_spans(design, path)) {
      lines.push_back({{span[0], path.attachment.y(), path.attachment.z()},
                       {span[1], path.attachment.y(), path.attachment.z()}});
    }
  }
  return lines;
}

// Tendon spans inside material as interior 1D features (incident to no surface patch).
void add_tendon_features(Domain& domain, const std::vector<FeatureLine>& lines) {
  std::vector<PolylineWithContext> tendon_features;
  for (const FeatureLine& line : lines) {
    PolylineWithContext feature;
    feature.polyline_content = {Point(line.from.x(), line.from.y(), line.from.z()),
                                Point(line.to.x(), line.to.y(), line.to.z())};
    tendon_features.push_back(feature);
  }
  domain.add_features_with_context(tendon_features.begin(), tendon_features.end());
}

// Our sliver removal after CGAL's (which keeps every feature vertex in place); the fingertip
// node stays where it is.
SliverRemovalReport remove_finger_slivers(TetMesh& mesh, const FingerDesign& design,
                                          const std::vector<FeatureLine>& lines,
                                          const MeshingOptions& options) {
  Eigen::Index tip = 0;
  (mesh.nodes.rowwise() - design.fingertip_point().transpose())
      .rowwise()
      .squaredNorm()
      .minCoeff(&tip);
  SliverRemovalOptions o;
  o.target_deg = options.sliver_bound_deg;
  o.tolerance = 1e-9 * std::max({design.length, design.width, design.thickness});
  const auto start = std::chrono::steady_clock::now();
  const SliverRemovalReport r = remove_slivers(mesh, lines, {static_cast<int>(tip)}, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log_info("sliver removal on " + design.name + ": smallest dihedral angle " +
           std::to_string(r.min_dihedral_before_deg) + " -> " +
           std::to_string(r.min_dihedral_after_deg) + " deg, tets below " +
           std::to_string(o.target_deg) + " deg " + std::to_string(r.slivers_before) + " -> " +
           std::to_string(r.slivers_after) + ", " + std::to_string(r.moved_vertices) +
           " vertices moved in " + std::to_string(r.sweeps) + " sweeps, " +
           std::to_string(seconds) + " s");
  return r;
}

// Where tets stay below the dihedral angle bound after sliver removal (typically a tendon
// chain sampled far finer than the cells beside it): each such tet's centroid, and its
// shortest edge as the size the cells around it should have.
void add_sizing_at_slivers(LocalSizing& sizing, const TetMesh& mesh, double bound_deg) {
  const Eigen::VectorXd angles = tet_min_dihedral_deg(mesh);
  for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t) {
    if (angles[t] >= bound_deg) continue;
    const auto x = tet_corners(mesh, static_cast<int>(t));
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double shortest = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < 4; ++a) {
      centre += 0.25 * x[a];
      for (std::size_t b = a + 1; b < 4; ++b) shortest = std::min(shortest, (x[a] - x[b]).norm());
    }
    sizing.centres.push_back(centre);
    sizing.sizes.push_back(shortest);
  }
}

// Delaunay refinement and the optional optimisers; NAME is for the error message.
C3t3 refine_mesh(const Domain& domain, const MeshingOptions& options, const LocalSizing& sizing,
                 const std::string& name) {
  namespace params = CGAL::parameters;
  const double h = options.edge_length;
  Criteria criteria(params::edge_size = h, params::facet_angle = options.facet_angle_deg,
                    params::facet_size = sizing, params::facet_distance = options.facet_distance,
                    params::cell_radius_edge_ratio = options.cell_radius_edge_ratio,
                    params::cell_size = sizing);
  C3t3 c3t3;
  try {
    // Explicit time limits of 0 (none): CGAL's defaults tie the optimisers' time budget to the
    // refinement's wall time, which makes the result depend on the machine load.
    c3t3 = CGAL::make_mesh_3<C3t3>(
        domain, criteria,
        options.lloyd ? params::lloyd(params::time_limit = 0, params::max_iteration_number = 20)
                      : params::no_lloyd(),
        options.odt ? params::odt(params::time_limit = 0, params::max_iteration_number = 20)
                    : params::no_odt(),
        options.optimize ? params::perturb(params::time_limit = 0,
                                           params::sliver_bound = options.sliver_bound_deg)
                         : params::no_perturb(),
        // Exudation always runs: without it Delaunay refinement can leave flat (zero-volume)
        // slivers, which no FEM can use.
        params::exude(params::time_limit = 0, params::sliver_bound = options.sliver_bound_deg));
  } catch (const std::exception& e) {
    throw ComputationError(std::string("CGAL Mesh_3 failed on ") + name + ": " + e.what());
  }
  return c3t3;
}

// Nodes in the triangulation's vertex order, restricted to vertices of cells in the complex.
TetMesh tet_mesh_of(const C3t3& c3t3) {
  std::map<Triangulation::Vertex_handle, int> index;
  const auto& tr = c3t3.triangulation();
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    for (int k = 0; k < 4; ++k) index.emplace(c->vertex(k), -1);
  }
  TetMesh mesh;
  mesh.nodes.resize(static_cast<Eigen::Index>(index.size()), 3);
  int next = 0;
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v) {
    auto it = index.find(v);
    if (it == index.end()) continue;
    it->second = next;
    const auto& p = tr.geom_traits().construct_point_3_object()(v->point());
    mesh.nodes.row(next) << p.x(), p.y(), p.z();
    ++next;
  }
  mesh.tets.resize(static_cast<Eigen::Index>(c3t3.number_of_cells_in_complex()), 4);
  Eigen::Index t = 0;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c, ++t) {
    for (int k = 0; k < 4; ++k) mesh.tets(t, k) = index.at(c->vertex(k));
  }
  return mesh;
}

// Orientation: CGAL cells are positively oriented, but check and repair rather than assume.
// A degenerate tet (flat to round-off: volume below 1e-12 of its longest edge cubed) is an
// error the FEM could not recover from; slivers of small but real volume are reported by
// mesh_quality instead (and removed by exudation when optimisation is on).
void orient_and_check_tets(TetMesh& mesh, const std::string& name) {
  for (Eigen::Index e = 0; e < mesh.tets.rows(); ++e) {
    double v6 = tet_signed_volume6(mesh, static_cast<int>(e));
    if (v6 < 0.0) {
      std::swap(mesh.tets(e, 2), mesh.tets(e, 3));
      v6 = -v6;
    }
    double longest = 0.0;
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) {
        longest = std::max(
            longest, (mesh.nodes.row(mesh.tets(e, a)) - mesh.nodes.row(mesh.tets(e, b))).norm());
      }
    }
    if (!(v6 > 6e-12 * longest * longest * longest)) {
      std::ostringstream message;
      message << "mesh of " << name << " has a degenerate tet " << e << " (volume " << v6 / 6.0
              << " m^3, longest edge " << longest << " m); try another edge length";
      throw ComputationError(message.str());
    }
  }
}

// The pinned base (x = 0), the fingertip nodes and each tendon's nodes of OUT.mesh.
void mark_nodes(FingerMesh& out, const FingerDesign& design, const std::vector<TendonPath>& paths) {
  const TetMesh& mesh = out.mesh;
  const double tolerance = 1e-9 * std::max({design.length, design.width, design.thickness});
  for (Eigen::Index n = 0; n < mesh.nodes.rows(); ++n) {
    if (std::abs(mesh.nodes(n, 0)) <= tolerance) out.pins.push_back(static_cast<int>(n));
  }
  const Eigen::Vector3d tip = design.fingertip_point();
  const Eigen::VectorXd distance = (mesh.nodes.rowwise() - tip.transpose()).rowwise().norm();
  const double nearest = distance.minCoeff();
  for (Eigen::Index n = 0; n < mesh.nodes.rows(); ++n) {
    if (distance[n] <= nearest + tolerance) out.fingertips.push_back(static_cast<int>(n));
  }
  for (const TendonPath& path : paths) {
    MeshedTendon tendon{path.side, path.lateral, nodes_on_tendon(mesh.nodes, path, tolerance)};
    if (tendon.nodes.size() < 2) {
      throw ComputationError("mesh of " + design.name + ": a tendon path is not resolved by nodes");
    }
    out.tendons.push_back(std::move(tendon));
  }
}

}  // namespace

FingerMesh mesh_finger(const FingerDesign& design, const MeshingOptions& options) {
  options.validate();
  CGAL::get_default_random() = CGAL::Random(options.seed);
  CGAL::Random domain_random(options.seed);
  Domain domain(to_polyhedron(finger_surface(design)), &domain_random);
  domain.detect_features(feature_angle_deg(design));
  const auto paths = design.tendon_paths();
  const auto lines = tendon_lines(design, paths);
  add_tendon_features(domain, lines);
  FingerMesh out;
  LocalSizing sizing{options.edge_length, {}, {}};
  for (int pass = 0;; ++pass) {
    out.mesh = tet_mesh_of(refine_mesh(domain, options, sizing, design.name));
    orient_and_check_tets(out.mesh, design.name);
    if (!options.optimize) break;
    const SliverRemovalReport r = remove_finger_slivers(out.mesh, design, lines, options);
    if (r.min_dihedral_after_deg >= kMinDihedralDeg || pass == 2) break;
    add_sizing_at_slivers(sizing, out.mesh, kMinDihedralDeg);
    log_info("meshing " + design.name + " again, finer where tets stay below " +
             std::to_string(kMinDihedralDeg) + " deg");
  }
  mark_nodes(out, design, paths);
  return out;
}

}  // namespace softdrone
