// softdrone trajectory SPEC.json --out TRAJ.h5 [--csv FILE] [--rate HZ] [--json]: solves a
// minimum-snap trajectory (thesis Sec. 2.3.1) and writes its polynomials and timed samples.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/hdf5_file.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/io/log.hpp"
#include "softdrone/trajectory/trajectory_spec.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

struct Samples {
  Eigen::VectorXd t;
  Eigen::MatrixXd position, velocity, acceleration, yaw;
};

Samples sample(const PiecewisePolynomial& traj, double rate) {
  const auto n =
      static_cast<Eigen::Index>(std::floor((traj.end_time() - traj.start_time()) * rate + 1e-9)) +
      1;
  Samples s;
  s.t.resize(n);
  s.position.resize(n, 3);
  s.velocity.resize(n, 3);
  s.acceleration.resize(n, 3);
  s.yaw.resize(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = traj.start_time() + static_cast<double>(i) / rate;
    s.t(i) = t;
    const Eigen::Vector4d p = traj.evaluate(t, 0), v = traj.evaluate(t, 1), a = traj.evaluate(t, 2);
    s.position.row(i) = p.head<3>().transpose();
    s.velocity.row(i) = v.head<3>().transpose();
    s.acceleration.row(i) = a.head<3>().transpose();
    s.yaw(i, 0) = p(3);
    s.yaw(i, 1) = v(3);
  }
  return s;
}

Action setup(CLI::App& app) {
  auto spec_path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  auto rate = std::make_shared<double>(100.0);
  auto json = std::make_shared<bool>(false);
  app.add_option("SPEC", *spec_path, "Trajectory file (JSON: waypoints with t, p, v, a, j, yaw)")
      ->required();
  app.add_option("--out", *out, "Output HDF5 (polynomials and timed samples)")->required();
  app.add_option("--csv", *csv, "Also write timed samples as CSV (for the grasp planner)");
  app.add_option("--rate", *rate, "Sample rate of the samples in Hz (default 100)");
  app.add_flag("--json", *json, "Print one JSON object on stdout");
  return [=]() {
    if (!(*rate > 0.0 && *rate <= 1e5)) throw InputError("", "--rate", "must be in (0, 1e5] Hz");
    const TrajectorySpec spec = load_trajectory_spec(*spec_path);
    const auto start = std::chrono::steady_clock::now();
    const MinSnapResult res = solve_trajectory_spec(spec, *spec_path);
    const double solve_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const PiecewisePolynomial& traj = res.trajectory;
    const Samples s = sample(traj, *rate);
    write_atomically(*out, [&](const std::filesystem::path& tmp) {
      Hdf5File h5(tmp, Hdf5File::Mode::create);
      h5.write("trajectory/times", traj.times());
      Eigen::MatrixXd coeffs(traj.segments() * (traj.degree() + 1), 4);
      for (int i = 0; i < traj.segments(); ++i) {
        coeffs.middleRows(i * (traj.degree() + 1), traj.degree() + 1) =
            traj.coefficients()[static_cast<std::size_t>(i)];
      }
      h5.write("trajectory/coefficients", coeffs);
      h5.write_attribute("trajectory/coefficients", "layout",
                         std::string("per segment (degree+1) rows of tau^k coefficients, "
                                     "tau = (t - t_i)/(t_{i+1} - t_i); columns x, y, z, yaw"));
      h5.write_attribute("/", "degree", static_cast<long long>(traj.degree()));
      h5.write_attribute("/", "snap_cost", res.snap_cost);
      h5.write_attribute("/", "constraint_residual", res.constraint_residual);
      h5.write("samples/t", std::vector<double>(s.t.data(), s.t.data() + s.t.size()));
      h5.write("samples/position", s.position);
      h5.write("samples/velocity", s.velocity);
      h5.write("samples/acceleration", s.acceleration);
      h5.write("samples/yaw", s.yaw);
    });
    if (!csv->empty()) {
      std::ostringstream text;
      text << "t,x,y,z,vx,vy,vz,ax,ay,az,yaw,yaw_rate\n" << std::setprecision(12);
      for (Eigen::Index i = 0; i < s.t.size(); ++i) {
        text << s.t(i);
        for (int k = 0; k < 3; ++k) text << ',' << s.position(i, k);
        for (int k = 0; k < 3; ++k) text << ',' << s.velocity(i, k);
        for (int k = 0; k < 3; ++k) text << ',' << s.acceleration(i, k);
        text << ',' << s.yaw(i, 0) << ',' << s.yaw(i, 1) << '\n';
      }
      write_text_atomically(*csv, text.str());
    }
    const double jump = res.free_derivative_jump;
    nlohmann::json j = {{"status", "solved"},
                        {"snap_cost", res.snap_cost},
                        {"segments", traj.segments()},
                        {"degree", traj.degree()},
                        {"solve_s", solve_s},
                        {"constraint_residual", res.constraint_residual},
                        {"free_derivative_jump",
                         std::isfinite(jump) ? nlohmann::json(jump) : nlohmann::json(nullptr)},
                        {"times", traj.times()},
                        {"samples", s.t.size()},
                        {"out", *out}};
    if (!csv->empty()) j["csv"] = *csv;
    if (*json) {
      print_json(j);
    } else {
      std::cout << "min-snap: " << traj.segments() << " segments, degree " << traj.degree()
                << ", snap cost " << res.snap_cost << ", residual " << res.constraint_residual
                << ", solved in " << solve_s * 1e6 << " us -> " << *out << "\n";
    }
    return 0;
  };
}

const Registrar registrar("trajectory",
                          "Solve a minimum-snap trajectory through waypoints (thesis Sec. 2.3.1)",
                          setup);
}  // namespace
}  // namespace softdrone::cli
