// The Design 2 mold, exported once (booleans are slow) and checked from every side: the files
// as written, the cavity, the fit of the parts, the features and the report.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include "softdrone/geometry/finger_design.hpp"
#include "softdrone/mesh/stl_io.hpp"
#include "softdrone/mold/lay_flat.hpp"
#include "softdrone/mold/mold.hpp"
#include "softdrone/mold/solid_ops.hpp"
#include "softdrone/mold/solid_primitives.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace softdrone {
namespace {
const std::filesystem::path kGeometry = std::filesystem::path(SOFTDRONE_SOURCE_DIR) / "geometry";

class Design2Mold : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_design = new FingerDesign(load_finger_design(kGeometry / "design2.json"));
    s_mold = new Mold(make_mold(*s_design, MoldOptions{}));
    s_dir = new test::TempDir("softdrone_mold_design2");
    s_report = new nlohmann::json(write_mold(*s_mold, *s_dir));
    // The parts as written, mapped back from the print pose (mm) to the finger frame (m).
    s_parts = new std::vector<TriMesh>;
    for (const auto& part : (*s_report)["parts"]) {
      const TriMesh print = read_stl(*s_dir / part["file"].get<std::string>());
      Eigen::Matrix4d m;
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) m(i, j) = part["print_transform"][i][j].get<double>();
      }
      s_parts->push_back(transformed(scaled(print, 1e-3), Eigen::Isometry3d(m).inverse()));
    }
  }
  static void TearDownTestSuite() {
    delete s_parts;
    delete s_report;
    delete s_dir;
    delete s_mold;
    delete s_design;
  }
  // The part as written (STL, mapped back to the finger frame).
  static const TriMesh& part(const std::string& name) { return (*s_parts)[index(name)]; }
  // The part as built (finger frame, exact result rounded to doubles), for booleans: the
  // float32 round trip leaves near-coincident faces that corefinement should not be fed.
  static const TriMesh& built(const std::string& name) {
    return s_mold->parts[index(name)].assembled;
  }
  static std::size_t index(const std::string& name) {
    for (std::size_t i = 0; i < s_mold->parts.size(); ++i) {
      if (s_mold->parts[i].name == name) return i;
    }
    throw std::runtime_error("no part " + name);
  }
  // +1 inside, 0 on the boundary, -1 outside PART for one point.
  static int side(const TriMesh& surface, const Eigen::Vector3d& p) {
    Eigen::MatrixX3d points(1, 3);
    points.row(0) = p.transpose();
    return side_of_surface(surface, points)[0];
  }

  static FingerDesign* s_design;
  static Mold* s_mold;
  static test::TempDir* s_dir;
  static nlohmann::json* s_report;
  static std::vector<TriMesh>* s_parts;
};
FingerDesign* Design2Mold::s_design = nullptr;
Mold* Design2Mold::s_mold = nullptr;
test::TempDir* Design2Mold::s_dir = nullptr;
nlohmann::json* Design2Mold::s_report = nullptr;
std::vector<TriMesh>* Design2Mold::s_parts = nullptr;

// Its speed (the 10 s target) is measured by bench_mold, not here: a timed unit test fails on
// a loaded machine or under the sanitizers (30.3 s there) without any defect.
TEST_F(Design2Mold, IsValid) {
  EXPECT_TRUE(s_mold->valid) << s_mold->status;
  EXPECT_EQ((*s_report)["status"], "ok");
  ASSERT_EQ(s_mold->parts.size(), 2u);
  EXPECT_GT(s_mold->seconds, 0.0);
}

TEST_F(Design2Mold, WrittenPartsAreClosedManifoldOutwardSolids) {
  for (std::size_t i = 0; i < s_parts->size(); ++i) {
    const SolidCheck check = check_solid((*s_parts)[i]);
    EXPECT_TRUE(check.ok()) << s_mold->parts[i].name << ": " << check.failures();
    EXPECT_NEAR(check.volume, s_mold->parts[i].check.volume, 1e-6 * check.volume);
    EXPECT_TRUE(std::filesystem::exists(*s_dir / ("mold_" + s_mold->parts[i].name + ".stl")));
  }
  EXPECT_TRUE(std::filesystem::exists(*s_dir / "assembly.vtu"));
  EXPECT_TRUE(std::filesystem::exists(*s_dir / "mold.json"));
}

TEST_F(Design2Mold, CavityHasTheFingersVolume) {
  // Independent of the finger mesh: the outer box minus the written parts minus the designed
  // voids outside the finger's box (closed-form polygon prisms and frustums) is the cavity with
  // its tube holes; taking the holes (prisms of length L) out leaves the finger minus its tubes.
  const MoldLayout& layout = s_mold->layout;
  const int n = s_mold->options.circle_segments;
  const double wall = s_mold->options.wall, L = s_design->length, t = s_design->thickness;
  double voids = 0.0, holes = 0.0, holes_in_finger = 0.0;
  for (const auto& hole : layout.tendon_holes) {
    voids += frustum_volume(2.0 * wall, hole.start_radius, hole.start_radius, n);  // end walls
    holes += frustum_volume(L, hole.start_radius, hole.start_radius, n);
    // Each hole lies wholly above or below each apex here, where the gap length is linear in z.
    double inside = L;
    for (const auto& j : s_design->joints) {
      ASSERT_GT(std::abs(hole.start.z() - j.depth), hole.start_radius);
      if (hole.start.z() < j.depth) {
        inside -= 2.0 * (j.depth - hole.start.z()) * std::tan(0.5 * j.wedge_angle);
      }
    }
    holes_in_finger += frustum_volume(inside, hole.start_radius, hole.start_radius, n);
  }
  auto radius_at = [](const Channel& c, double z) {
    return c.start_radius +
           (c.end_radius - c.start_radius) * (z - c.start.z()) / (c.end.z() - c.start.z());
  };
  voids += frustum_volume(wall, radius_at(layout.spout, t), radius_at(layout.spout, t + wall), n);
  for (const auto& v : layout.vents) voids += frustum_volume(wall, v.start_radius, v.end_radius, n);
  ASSERT_TRUE(layout.pilot.has_value());
  voids += frustum_volume(wall, layout.pilot->start_radius, layout.pilot->start_radius, n);
  for (const auto& k : layout.keys) {
    voids += frustum_volume(k.socket_height, k.socket_base_radius, k.socket_tip_radius, n) -
             frustum_volume(k.height, k.base_radius, k.tip_radius, n);
  }
  const double box = layout.outer_box.volume();
  const double with_holes =
      box - signed_volume(part("top")) - signed_volume(part("bottom")) - voids;
  const double cavity = with_holes - holes;
  const double expected = s_design->volume() - holes_in_finger;
  EXPECT_NEAR(cavity, expected, 0.005 * expected);
  EXPECT_NEAR(cavity, expected, 1e-5 * expected);  // in fact exact up to float32 STL rounding
  // Counting the holes through the wedges as cavity, it is still the finger within 0.5%.
  EXPECT_NEAR(with_holes, s_design->volume(), 0.005 * s_design->volume());
  EXPECT_NEAR(s_mold->cavity_volume, s_design->volume(), 1e-9 * s_design->volume());
}

TEST_F(Design2Mold, PartsAndFingerFillTheBoxWithoutOverlap) {
  EXPECT_NEAR(s_mold->part_overlap_volume, 0.0, 1e-12);
  EXPECT_NEAR(s_mold->finger_overlap_volume, 0.0, 1e-12);
  // A grid of points in the outer box (offsets irrational to avoid the faces): each lies in
  // exactly one of top, bottom, finger, or in a designed void (hole, spout, vent, socket gap).
  const MoldLayout& layout = s_mold->layout;
  const Eigen::Vector3d lo = layout.outer_box.min(), size = layout.outer_box.sizes();
  const int nx = 90, ny = 17, nz = 17;
  Eigen::MatrixX3d points(nx * ny * nz, 3);
  int k = 0;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int l = 0; l < nz; ++l) {
        points.row(k++) =
            (lo + Eigen::Vector3d((i + 0.5 + 0.01 * std::numbers::sqrt2) / nx * size.x(),
                                  (j + 0.5 + 0.01 * std::numbers::pi) / ny * size.y(),
                                  (l + 0.5 + 0.01 * std::numbers::e) / nz * size.z()))
                .transpose();
      }
    }
  }
  const auto in_top = side_of_surface(part("top"), points);
  const auto in_bottom = side_of_surface(part("bottom"), points);
  const auto in_finger = side_of_surface(s_mold->finger, points);
  const double to_vertex = 1.0 / std::cos(std::numbers::pi / s_mold->options.circle_segments);
  auto in_void = [&](const Eigen::Vector3d& p) {
    std::vector<Channel> voids = layout.tendon_holes;
    voids.push_back(layout.spout);
    for (const auto& v : layout.vents) voids.push_back(v);
    if (layout.pilot) voids.push_back(*layout.pilot);
    for (const auto& key : layout.keys) {
      voids.push_back({"socket", key.base_center,
                       key.base_center + Eigen::Vector3d(0, 0, key.socket_height),
                       key.socket_base_radius, key.socket_tip_radius});
    }
    for (const auto& c : voids) {
      if (inside_frustum(p, c.start, c.end, c.start_radius * to_vertex + 1e-9,
                         c.end_radius * to_vertex + 1e-9)) {
        return true;
      }
    }
    return false;
  };
  int overlaps = 0, unexplained = 0, in_voids = 0;
  for (int i = 0; i < points.rows(); ++i) {
    const int inside = (in_top[i] > 0) + (in_bottom[i] > 0) + (in_finger[i] > 0);
    const bool boundary = in_top[i] == 0 || in_bottom[i] == 0 || in_finger[i] == 0;
    if (inside > 1) ++overlaps;
    if (inside == 0 && !boundary) {
      if (in_void(points.row(i).transpose())) {
        ++in_voids;
      } else {
        ++unexplained;
      }
    }
  }
  EXPECT_EQ(overlaps, 0);
  EXPECT_EQ(unexplained, 0);
  EXPECT_GT(in_voids, 0);  // the grid does see holes
}

TEST_F(Design2Mold, KeysSitInSocketsWithClearance) {
  const double c = s_mold->options.clearance;
  ASSERT_EQ(s_mold->layout.keys.size(), 4u);
  for (const auto& key : s_mold->layout.keys) {
    const Eigen::Vector3d axis_mid = key.base_center + Eigen::Vector3d(0, 0, 0.5 * key.height);
    EXPECT_EQ(side(part("bottom"), axis_mid), 1);  // the key is on the bottom part
    EXPECT_EQ(side(part("top"), axis_mid), -1);    // in the top's socket
    // Above the key's tip: the clearance gap, in neither part.
    const Eigen::Vector3d gap = key.base_center + Eigen::Vector3d(0, 0, key.height + 0.5 * c);
    EXPECT_EQ(side(part("bottom"), gap), -1);
    EXPECT_EQ(side(part("top"), gap), -1);
    // Beside the socket: the top's rim.
    const Eigen::Vector3d rim = axis_mid + Eigen::Vector3d(key.socket_base_radius + 0.0005, 0, 0);
    EXPECT_EQ(side(part("top"), rim), 1);
  }
}

TEST_F(Design2Mold, SpoutAndVentsOpenTheCeiling) {
  const auto& layout = s_mold->layout;
  const double z_wall = s_design->thickness + 0.5 * s_mold->options.wall;
  std::vector<Channel> openings = layout.vents;
  openings.push_back(layout.spout);
  for (const auto& c : openings) {
    const Eigen::Vector3d axis(c.start.x(), c.start.y(), z_wall);
    EXPECT_EQ(side(part("top"), axis), -1) << c.name;
    const double r = std::max(c.start_radius, c.end_radius) * 1.1 + 0.0005;
    EXPECT_EQ(side(part("top"), axis + Eigen::Vector3d(0, r, 0)), 1) << c.name;
  }
  // The spout is a funnel, widest outside.
  EXPECT_GT(layout.spout.end_radius, layout.spout.start_radius);
  EXPECT_GT(layout.spout.end.z(), s_design->thickness + s_mold->options.wall);
}

TEST_F(Design2Mold, TubeHolesRunAlongTheRoutingThroughBothEnds) {
  const auto paths = s_design->tendon_paths();
  const auto& holes = s_mold->layout.tendon_holes;
  ASSERT_EQ(holes.size(), paths.size());
  const double wall = s_mold->options.wall;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const Eigen::Vector3d& e = paths[i].exit;
    EXPECT_DOUBLE_EQ(holes[i].start.y(), e.y());
    EXPECT_DOUBLE_EQ(holes[i].start.z(), e.z());
    const double r = holes[i].start_radius;
    for (double x : {-0.5 * wall, s_design->length + 0.5 * wall}) {
      const Eigen::Vector3d on_axis(x, e.y(), e.z());
      EXPECT_EQ(side(part("top"), on_axis), -1) << holes[i].name << " at x = " << x;
      EXPECT_EQ(side(part("top"), on_axis + Eigen::Vector3d(0, 0, 1.3 * r + 0.0003)), 1);
    }
    // Through the cutout wedges where a flexor crosses them.
    for (const auto& j : s_design->joints) {
      if (e.z() + r >= j.depth) continue;
      const Eigen::Vector3d in_wedge(j.position, e.y(), e.z());
      EXPECT_EQ(side(part("bottom"), in_wedge), -1) << holes[i].name;
      EXPECT_EQ(side(part("bottom"), in_wedge + Eigen::Vector3d(0, 0, -1.3 * r - 0.0003)), 1);
    }
  }
  // The pilot hole for the mount screw on the finger axis through the base end wall.
  ASSERT_TRUE(s_mold->layout.pilot.has_value());
  EXPECT_EQ(side(part("top"), Eigen::Vector3d(-0.5 * wall, 0, 0.5 * s_design->thickness)), -1);
}

TEST_F(Design2Mold, PartsLieFlatForPrinting) {
  for (const auto& p : s_mold->parts) {
    const Eigen::AlignedBox3d box = bounding_box(p.print);
    EXPECT_NEAR(box.min().z(), 0.0, 1e-6) << p.name;
    EXPECT_NEAR(box.min().x(), 0.0, 1e-6);
    EXPECT_NEAR(box.min().y(), 0.0, 1e-6);
    const FlatFace bed = largest_flat_face(p.print, 1e-6);
    EXPECT_NEAR(bed.normal.z(), -1.0, 1e-9) << p.name;
    EXPECT_NEAR(bed.offset, 0.0, 1e-6);
    // The bed face is at least as large as the part's footprint minus its openings.
    EXPECT_GT(bed.area * 1e-6,
              0.8 * s_mold->layout.outer_box.sizes().x() * s_mold->layout.outer_box.sizes().y());
  }
}

TEST_F(Design2Mold, ReportGivesSiliconeAndParts) {
  const auto& r = *s_report;
  const double ml = r["silicone_volume_ml"].get<double>();
  EXPECT_NEAR(r["silicone_mass_g"].get<double>(), 1.08 * ml, 1e-9);
  EXPECT_NEAR(ml, (s_design->volume() - tube_volume_in_finger(*s_design, 0.002)) * 1e6, 1e-6);
  EXPECT_NEAR(r["cavity_volume_ml"].get<double>(), s_design->volume() * 1e6, 1e-6);
  ASSERT_EQ(r["parts"].size(), 2u);
  for (const auto& p : r["parts"]) {
    EXPECT_GT(p["volume_ml"].get<double>(), 0.0);
    EXPECT_TRUE(p["closed"].get<bool>());
    EXPECT_EQ(p["bounding_box_m"]["min"].size(), 3u);
  }
  std::ifstream file(*s_dir / "mold.json");
  EXPECT_EQ(nlohmann::json::parse(file)["silicone_mass_g"], r["silicone_mass_g"]);
}

// The command line, for options rejected before any boolean runs.
int run_cli(const std::string& args, std::string& err) {
  const test::CliResult r = test::run_cli(args);
  err = r.err;
  return r.exit_code;
}

TEST(ExportMoldCli, BadOptionsExitTwoNamingTheOptionAndWriteNothing) {
  const test::TempDir dir("softdrone_mold_cli");
  const auto out = dir / "out";
  const std::string design = (kGeometry / "design2.json").string();
  std::string err;
  for (const auto& [args, option] :
       {std::pair{"--wall 0.003", "--wall"}, std::pair{"--clearance -0.0001", "--clearance"},
        std::pair{"--tube-diameter 0.01", "--tube-diameter"}}) {
    EXPECT_EQ(run_cli("export-mold " + design + " --out " + out.string() + " " + args, err), 2)
        << args;
    EXPECT_NE(err.find(option), std::string::npos) << err;
    EXPECT_NE(err.find("allowed"), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  EXPECT_EQ(run_cli("export-mold " + design + " --out " + out.string() + " --wall abc", err), 2);
  EXPECT_EQ(run_cli("export-mold " + design, err), 2);  // --out is required
}

}  // namespace
}  // namespace softdrone
