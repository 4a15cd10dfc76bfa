#include "softdrone/metrics/reach_study.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/json_reader.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/io/plot.hpp"
#include "softdrone/io/units.hpp"

namespace softdrone {
namespace {
const char* const kColours[] = {"#1b9e77", "#7570b3", "#d95f02", "#e7298a", "#66a61e", "#e6ab02"};

std::string colour(std::size_t i) {
  return kColours[i % (sizeof kColours / sizeof kColours[0])];
}

std::string file_stem(const std::string& name) {
  std::string out;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_';
    out += ok ? c : '_';
  }
  return out.empty() ? "design" : out;
}

ReachDesign inline_design(JsonReader& j) {
  ReachDesign d;
  d.name = j.string("name");
  RatioFingerParameters p;
  p.length = j.number("length_m", Range::positive());
  p.palm_width = j.number("palm_width_m", Range::positive());
  p.mount_angle = j.number_or("mount_angle_deg", 45.0, Range::open(0.0, 90.0)) * kDeg;
  const auto ratios = j.numbers("segment_ratios", Range::positive());
  if (ratios.size() != 4) {
    j.fail("segment_ratios", "expected 4 ratios (metacarpal, proximal, medial, distal), got " +
                                 std::to_string(ratios.size()));
  }
  const auto ranges = j.numbers("joint_ranges_deg", Range::open(0.0, 180.0));
  if (ranges.size() != 3) {
    j.fail("joint_ranges_deg",
           "expected 3 joint ranges of motion in (0, 180) deg (metacarpal-proximal, "
           "proximal-medial, medial-distal), got " +
               std::to_string(ranges.size()));
  }
  for (std::size_t i = 0; i < 4; ++i) p.ratios[i] = ratios[i];
  for (std::size_t i = 0; i < 3; ++i) p.joint_ranges[i] = ranges[i] * kDeg;
  const double sum = p.ratios[0] + p.ratios[1] + p.ratios[2] + p.ratios[3];
  if (p.ratios[0] * (p.length + 0.5 * p.palm_width) / sum <= 0.5 * p.palm_width) {
    std::ostringstream msg;
    msg << "the metacarpal (measured from the middle of the palm, Fig. 3-2) must be longer than "
           "half the palm; the metacarpal ratio must exceed "
        << 0.5 * p.palm_width * (sum - p.ratios[0]) / p.length;  // r0 (L + P/2) / sum > P/2
    j.fail("segment_ratios", msg.str());
  }
  d.finger = kinematic_finger(p);
  d.finger.name = d.name;
  d.finger.thickness = j.number_or("thickness_m", 0.0, Range::non_negative());
  d.finger.validate(j.file().string());
  j.finish();
  return d;
}

}  // namespace

ReachDesign load_reach_design(const std::filesystem::path& path) {
  ReachDesign d;
  d.design = load_finger_design(path);
  d.name = d.design->name;
  d.finger = kinematic_finger(*d.design);
  return d;
}

ReachStudy load_reach_study(const std::filesystem::path& path) {
  JsonReader root = JsonReader::from_file(path);
  ReachStudy study;
  study.source = path;
  (void)root.one_of_or("study", "reach", {"reach"});
  study.description = root.string_or("description", "");
  auto designs = root.objects("designs");
  if (designs.empty()) root.fail("designs", "list at least one design");
  std::set<std::string> names;
  for (auto& j : designs) {
    if (j.has("design")) {
      ReachDesign d = load_reach_design(j.path("design"));
      if (j.has("name")) {
        d.name = j.string("name");
        d.finger.name = d.name;
      }
      j.finish();
      study.designs.push_back(std::move(d));
    } else {
      study.designs.push_back(inline_design(j));
    }
    if (!names.insert(study.designs.back().name).second) {
      root.fail("designs", "two designs are named \"" + study.designs.back().name +
                               "\"; names must be unique (they name the output files)");
    }
  }
  study.model = root.one_of_or("model", "kinematic", {"kinematic", "fem"});
  study.options.samples = root.integer_or("samples", 100, 2, 1000000);
  if (root.has("joint1_max_deg")) {
    study.options.joint1_max = root.number("joint1_max_deg", Range::open(0.0, 180.0)) * kDeg;
  }
  study.options.contact_clearance =
      root.number_or("contact_clearance_m", 0.0, Range::non_negative());
  study.options.stop_at_contact = root.boolean_or("stop_at_contact", true);
  if (root.has("pose_fractions"))
    study.pose_fractions = root.numbers("pose_fractions", Range::closed(0.0, 1.0));
  if (auto fem = root.optional_object("fem")) {
    read_fem_reach_options(*fem, study.fem);
    fem->finish();
  }
  study.fem.contact_clearance = study.options.contact_clearance;
  study.fem.stop_at_contact = study.options.stop_at_contact;
  if (root.has("report_joint1_deg")) {
    study.report_joint1 = root.numbers("report_joint1_deg", Range::closed(0.0, 180.0));
    for (double& a : study.report_joint1) a *= kDeg;
  }
  root.finish();
  return study;
}

std::vector<ReachEvaluation> evaluate_reach_study(const ReachStudy& study) {
  std::vector<ReachEvaluation> out;
  for (const auto& d : study.designs) {
    if (study.model == "fem" && !d.design) {
      throw InputError(study.source, "designs",
                       "design \"" + d.name +
                           "\" is given by parameters; the FEM model needs a design file "
                           "(tendon routing, cutout depths)");
    }
  }
  for (const auto& d : study.designs) {
    ReachEvaluation e{&d, kinematic_reach(d.finger, study.options), std::nullopt};
    if (study.model == "fem") {
      FemReachOptions o = study.fem;
      o.contact_clearance = study.options.contact_clearance;
      o.stop_at_contact = study.options.stop_at_contact;
      o.verbose = true;  // one line per step: a sweep at the default resolution takes ~30 s
      log_info("reach: meshing and sweeping " + d.name + " with the FEM (" +
               std::to_string(o.steps) + " steps)");
      e.fem = fem_reach(*d.design, o);
    }
    out.push_back(std::move(e));
  }
  return out;
}

nlohmann::json reach_at_report_angles(const ReachEvaluation& e, const ReachStudy& study) {
  nlohmann::json out = nlohmann::json::object();
  for (double a : study.report_joint1) {
    std::ostringstream key;
    key << a / kDeg;
    // A small slack so that "60 deg" is inside a motion that stops at exactly 60 deg.
    if (a <= e.kinematic.stop_joint1 * (1.0 + 1e-12)) {
      out[key.str()] = reach_at_joint1(e.design->finger, std::min(a, e.kinematic.stop_joint1));
    } else {
      out[key.str()] = nullptr;
    }
  }
  return out;
}

ReachCurve fem_curve(const FemReachResult& fem) {
  ReachCurve c;
  c.model = "fem";
  c.joint1 = fem.joint1();
  c.reach = fem.reach_values();
  c.tip_path = fem.tip_path_xz();
  return c;
}

nlohmann::json fem_reach_json(const FemReachResult& fem) {
  nlohmann::json rest = nlohmann::json::array(), joint1 = nlohmann::json::array(),
                 joints = nlohmann::json::array(), reach = nlohmann::json::array(),
                 path = nlohmann::json::array(), tension = nlohmann::json::array(),
                 iterations = nlohmann::json::array(), pairs = nlohmann::json::array(),
                 gap = nlohmann::json::array(), volume = nlohmann::json::array();
  for (const auto& s : fem.steps) {
    pairs.push_back(s.contact_pairs);
    gap.push_back(s.contact_min_distance);
    volume.push_back(s.min_volume_ratio);
    rest.push_back(s.flexor_rest_length);
    joint1.push_back(s.joint_angles[0] / kDeg);
    joints.push_back(
        {s.joint_angles[0] / kDeg, s.joint_angles[1] / kDeg, s.joint_angles[2] / kDeg});
    reach.push_back(s.reach);
    path.push_back({s.tip.x(), s.tip.z()});
    tension.push_back(s.flexor_tension);
    iterations.push_back(s.summary.iterations);
  }
  nlohmann::json out = {{"status", to_string(fem.status)},
                        {"model", fem.rom.is_null() ? "fem" : "rom"},
                        {"stop_reason", to_string(fem.stop_reason)},
                        {"nodes", fem.nodes},
                        {"tets", fem.tets},
                        {"seconds", fem.seconds},
                        {"flexor_rest_length_m", rest},
                        {"joint1_deg", joint1},
                        {"joint_angles_deg", joints},
                        {"reach_m", reach},
                        {"tip_path_m", path},
                        {"flexor_tension_n", tension},
                        {"newton_iterations", iterations},
                        {"contact_pairs", pairs},
                        {"contact_min_distance_m", gap},
                        {"min_volume_ratio", volume},
                        {"contact_candidates", fem.contact_candidates},
                        {"workspace_m2", fem.workspace},
                        {"stop_joint1_deg", fem.final_joint1 / kDeg},
                        {"max_path_distance_m", fem.max_path_distance},
                        {"rms_path_distance_m", fem.rms_path_distance},
                        {"max_reach_difference_m", fem.max_reach_difference},
                        {"max_tip_offplane_m", fem.max_tip_offplane}};
  if (!fem.rom.is_null()) out["rom"] = fem.rom;
  return out;
}

nlohmann::json reach_designs_json(const std::vector<ReachEvaluation>& evaluations,
                                  const ReachStudy& study) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : evaluations) {
    const auto& r = e.kinematic;
    const auto& f = e.design->finger;
    nlohmann::json joint1 = nlohmann::json::array(), path = nlohmann::json::array();
    for (double a : r.joint1) joint1.push_back(a / kDeg);
    for (const auto& p : r.tip_path) path.push_back({p.x(), p.y()});
    list.push_back(
        {{"name", e.design->name},
         {"source", e.design->design ? e.design->design->source.string() : std::string()},
         {"model", "kinematic"},
         {"segment_lengths_m", f.segment_lengths},
         {"joint_ranges_deg",
          {f.joint_ranges[0] / kDeg, f.joint_ranges[1] / kDeg, f.joint_ranges[2] / kDeg}},
         {"s", r.s},
         {"joint1_deg", joint1},
         {"reach_m", r.reach},
         {"tip_path_m", path},
         {"workspace_m2", r.workspace},
         {"polar_monotone", r.polar_monotone},
         {"longest_rigid_segment_m", r.longest_rigid_segment},
         {"metacarpal_length_m", r.metacarpal_length},
         {"stop_reason", to_string(r.stop_reason)},
         {"stop_joint1_deg", r.stop_joint1 / kDeg},
         {"reach_at_stop_m", r.reach_at_stop},
         {"reach_at_deg_m", reach_at_report_angles(e, study)}});
    if (e.fem) list.back()["fem"] = fem_reach_json(*e.fem);
  }
  return list;
}

namespace {

// Per evaluation: its FEM sweep (if any), then the caller's extra curves.
std::vector<std::vector<ReachCurve>> curves_over_kinematic(
    const std::vector<ReachEvaluation>& evaluations,
    const std::vector<std::vector<ReachCurve>>& extra_curves) {
  std::vector<std::vector<ReachCurve>> all_extra(evaluations.size());
  for (std::size_t i = 0; i < evaluations.size(); ++i) {
    if (evaluations[i].fem) all_extra[i].push_back(fem_curve(*evaluations[i].fem));
    if (i < extra_curves.size()) {
      all_extra[i].insert(all_extra[i].end(), extra_curves[i].begin(), extra_curves[i].end());
    }
  }
  return all_extra;
}

// The first N samples of one curve as CSV rows.
void write_curve_rows(std::ostream& csv, const std::string& design, const std::string& model,
                      std::size_t n, const std::vector<double>& joint1,
                      const std::vector<double>& reach, const std::vector<Eigen::Vector2d>& tip) {
  for (std::size_t k = 0; k < n; ++k) {
    csv << design << ',' << model << ',' << k << ',' << joint1[k] / kDeg << ',' << reach[k] << ','
        << tip[k].x() << ',' << tip[k].y() << '\n';
  }
}

// Every curve, long format.
std::string reach_curves_csv(const std::vector<ReachEvaluation>& evaluations,
                             const std::vector<std::vector<ReachCurve>>& extras) {
  std::ostringstream csv;
  csv << std::setprecision(17);
  csv << "design,model,sample,joint1_deg,reach_m,tip_x_m,tip_z_m\n";
  for (std::size_t i = 0; i < evaluations.size(); ++i) {
    const auto& name = evaluations[i].design->name;
    const auto& r = evaluations[i].kinematic;
    write_curve_rows(csv, name, "kinematic", r.s.size(), r.joint1, r.reach, r.tip_path);
    for (const auto& c : extras[i]) {
      write_curve_rows(csv, name, c.model, c.reach.size(), c.joint1, c.reach, c.tip_path);
    }
  }
  return csv.str();
}

// The first N samples of reach against joint 1 (deg).
PlotSeries reach_series(std::size_t n, const std::vector<double>& joint1,
                        const std::vector<double>& reach) {
  PlotSeries s;
  for (std::size_t k = 0; k < n; ++k) {
    s.x.push_back(joint1[k] / kDeg);
    s.y.push_back(reach[k]);
  }
  return s;
}

// Fig. 3-4 bottom: reach against the joint-1 angle.
PlotSpec reach_vs_joint1_plot(const std::vector<ReachEvaluation>& evaluations,
                              const std::vector<std::vector<ReachCurve>>& extras) {
  PlotSpec spec;
  spec.title = "Fingertip reach (base to tip) through the range of motion";
  spec.x_label = "joint 1 angle (deg)";
  spec.y_label = "reach (m)";
  for (std::size_t i = 0; i < evaluations.size(); ++i) {
    const auto& r = evaluations[i].kinematic;
    PlotSeries s = reach_series(r.s.size(), r.joint1, r.reach);
    s.title = evaluations[i].design->name + " (1-DOF, stop: " + to_string(r.stop_reason) + ")";
    s.extra = "lw 2 lc rgb '" + colour(i) + "'";
    spec.series.push_back(s);
    for (const auto& c : extras[i]) {
      PlotSeries f = reach_series(c.reach.size(), c.joint1, c.reach);
      f.title = evaluations[i].design->name + " (" + c.model + ")";
      f.style = "linespoints";
      f.extra = "lw 1 dt 2 pt 7 ps 0.5 lc rgb '" + colour(i) + "'";
      spec.series.push_back(f);
    }
  }
  return spec;
}

// Appends the finger's outlines at relative joint rate SV, x scaled by MIRROR (1 or -1).
void add_outlines(PlotSeries& s, const KinematicFinger& f, double sv, double mirror) {
  for (const auto& outline : finger_outline(f, sv)) {
    for (const auto& p : outline) {
      s.x.push_back(mirror * p.x());
      s.y.push_back(p.y());
    }
    s.x.push_back(std::numeric_limits<double>::quiet_NaN());  // breaks the line
    s.y.push_back(std::numeric_limits<double>::quiet_NaN());
  }
}

PlotSeries path_series(const std::vector<Eigen::Vector2d>& path, double mirror) {
  PlotSeries s;
  for (const auto& p : path) {
    s.x.push_back(mirror * p.x());
    s.y.push_back(p.y());
  }
  return s;
}

// Fig. 3-4 top, one picture per design: the finger (and its facing mirror image) at a few
// poses, the palm, and the fingertip path.
PlotSpec motion_plot(const ReachEvaluation& e, const std::vector<ReachCurve>& extras,
                     const std::vector<double>& pose_fractions) {
  const auto& r = e.kinematic;
  PlotSpec spec;
  std::ostringstream title;
  title << std::fixed << std::setprecision(1) << e.design->name << ": 1-DOF motion, stop ("
        << to_string(r.stop_reason) << ") at joint 1 = " << r.stop_joint1 / kDeg << " deg";
  spec.title = title.str();
  spec.x_label = "x (m), palm centre at 0";
  spec.y_label = "z (m), palm plane at 0";
  spec.equal_axes = true;
  PlotSeries palm;
  palm.title = "palm";
  palm.x = {-0.5 * e.design->finger.palm_width, 0.5 * e.design->finger.palm_width};
  palm.y = {0.0, 0.0};
  palm.extra = "lw 4 lc rgb '#404040'";
  PlotSeries own, facing;
  own.title = "finger at poses";
  own.extra = "lw 1 lc rgb '#808080'";
  facing.title = "facing finger (mirror)";
  facing.extra = "lw 1 lc rgb '#c0c0c0'";
  for (double frac : pose_fractions) {
    add_outlines(own, e.design->finger, frac * r.stop_s, 1.0);
    add_outlines(facing, e.design->finger, frac * r.stop_s, -1.0);
  }
  PlotSeries tip = path_series(r.tip_path, 1.0);
  tip.title = "fingertip path (1-DOF)";
  tip.extra = "lw 2 lc rgb '#7570b3'";
  PlotSeries tip_mirror = path_series(r.tip_path, -1.0);
  tip_mirror.title = "";
  tip_mirror.extra = "lw 2 dt 2 lc rgb '#7570b3'";
  spec.series = {palm, facing, own, tip, tip_mirror};
  for (const auto& c : extras) {
    PlotSeries f = path_series(c.tip_path, 1.0);
    f.title = "fingertip path (" + c.model + ")";
    f.style = "linespoints";
    f.extra = "lw 1 pt 7 ps 0.6 lc rgb '#1b9e77'";
    spec.series.push_back(f);
  }
  return spec;
}

// All fingertip paths together over the straight and final poses.
PlotSpec fingertip_paths_plot(const std::vector<ReachEvaluation>& evaluations) {
  PlotSpec spec;
  spec.title = "Fingertip paths (1-DOF model), straight and final poses";
  spec.x_label = "x (m), palm centre at 0";
  spec.y_label = "z (m), palm plane at 0";
  spec.equal_axes = true;
  for (std::size_t i = 0; i < evaluations.size(); ++i) {
    const auto& e = evaluations[i];
    PlotSeries outline;
    outline.title = e.design->name + " straight / final";
    add_outlines(outline, e.design->finger, 0.0, 1.0);
    add_outlines(outline, e.design->finger, e.kinematic.stop_s, 1.0);
    outline.extra = "lw 1 lc rgb '" + colour(i) + "'";
    PlotSeries tip = path_series(e.kinematic.tip_path, 1.0);
    tip.title = e.design->name + " fingertip path";
    tip.extra = "lw 3 lc rgb '" + colour(i) + "'";
    spec.series.push_back(outline);
    spec.series.push_back(tip);
  }
  PlotSeries mirror;
  mirror.title = "mirror plane x = 0";
  mirror.x = {0.0, 0.0};
  mirror.y = {0.02, -0.22};
  mirror.extra = "lw 1 dt 3 lc rgb '#000000'";
  spec.series.push_back(mirror);
  return spec;
}

}  // namespace

std::vector<std::filesystem::path> write_reach_outputs(
    const std::filesystem::path& dir, const std::vector<ReachEvaluation>& evaluations,
    const ReachStudy& study, const std::vector<std::vector<ReachCurve>>& extra_curves) {
  std::vector<std::filesystem::path> written;
  std::filesystem::create_directories(dir);
  const auto extras = curves_over_kinematic(evaluations, extra_curves);
  written.push_back(dir / "reach_curves.csv");
  write_text_atomically(written.back(), reach_curves_csv(evaluations, extras));
  written.push_back(dir / "reach_vs_joint1.png");
  write_plot_png(written.back(), reach_vs_joint1_plot(evaluations, extras));
  for (std::size_t i = 0; i < evaluations.size(); ++i) {
    const auto& e = evaluations[i];
    written.push_back(dir / (file_stem(e.design->name) + "_motion.png"));
    write_plot_png(written.back(), motion_plot(e, extras[i], study.pose_fractions));
  }
  written.push_back(dir / "fingertip_paths.png");
  write_plot_png(written.back(), fingertip_paths_plot(evaluations));
  return written;
}

}  // namespace softdrone
