// softdrone stability: Theorem 2 numerics for the planar quadrotor with a load (thesis Sec.
// 2.3.2, App. 6.2): closed-form bounds, the load assumptions (6.26)-(6.27), and closed-loop
// simulations checking the Lyapunov functions. With --study FILE --out DIR: a sweep.
#include <cmath>
#include <iostream>
#include <map>
#include <memory>

#include "softdrone/control/theorem2_inputs.hpp"
#include "softdrone/control/theorem2_study.hpp"
#include "softdrone/io/input_error.hpp"
#include "subcommand.hpp"

namespace softdrone::cli {
namespace {

struct Options {
  std::string config;
  Theorem2Overrides given;
  std::string study;
  std::string out;
  bool json = false;
};

void print_text(const Theorem2Report& r, const std::string& load) {
  std::cout << "load " << load << ": eta = " << r.eta << ", theta_eq = " << r.theta_eq.theta
            << " rad in [" << r.bounds.lower << ", " << r.bounds.upper << "] (6.39)"
            << (r.theta_eq_within_bounds ? "" : " OUTSIDE the bounds") << "\n"
            << "  |e_r(theta_eq)| = " << r.er_eq << " <= " << r.er_eq_bound << " (6.42)\n"
            << "  assumptions (6.26)-(6.27): " << (r.assumptions.holds ? "hold" : "VIOLATED")
            << ", margin " << r.assumptions.margin << " at theta = " << r.assumptions.worst_theta
            << "\n";
  if (r.attitude) {
    std::cout << "  attitude loop: " << to_string(r.attitude->status) << ", V_theta "
              << (r.attitude->v_monotone ? "non-increasing" : "INCREASES") << " (max rise "
              << r.attitude->v_max_increase << "), theta_final "
              << r.attitude->samples.back().state.theta << "\n";
  }
  if (r.coupled) {
    const auto& f = r.coupled->samples.back();
    std::cout << "  coupled loop: " << to_string(r.coupled->status) << ", ||e_v|| final "
              << std::hypot(f.state.evx, f.state.evz) << ", violations "
              << r.coupled->total_violations() << "\n";
    for (const auto& v : r.coupled->violations) {
      std::cout << "    t = " << v.t << " " << v.check << ": " << v.detail << "\n";
    }
  }
}

Action setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.add_option("--config", o->config, "JSON file with any of the keys below (flags override)");
  app.add_option("--kv", o->given.k_v, "Velocity gain k_v, N s/m (> 0)");
  app.add_option("--kr", o->given.k_r, "Attitude gain k_r, N m (> 0)");
  app.add_option("--kw", o->given.k_omega, "Angular rate gain k_Omega, N m s (> 0)");
  app.add_option("--mass", o->given.mass, "Total mass m, kg (> 0)");
  app.add_option("--inertia", o->given.inertia, "Pitch inertia J, kg m^2 (> 0)");
  app.add_option("--mL", o->given.m_L, "Load first moment of mass m_L, kg m (>= 0)");
  app.add_option("--load", o->given.load, "rigid | soft:S (S >= 0) | table:FILE | fem:SCENE.json");
  app.add_option("--rom", o->given.model.rom,
                 "fem:SCENE (of --load or the --study) on a reduced model: ROM.h5 or auto "
                 "(default: the scene's \"rom\")");
  app.add_flag("--full", o->given.model.full,
               "fem:SCENE on the full FEM, whatever the scene's \"rom\"");
  app.add_option("--theta-d", o->given.theta_d, "Desired angle theta_d, rad, |theta_d| < pi/2");
  app.add_option("--theta0", o->given.theta0, "Initial angle, rad, |theta0| < pi/2");
  app.add_option("--duration", o->given.duration, "Simulated time, s (> 0)");
  app.add_option("--study", o->study, "Study file (studies/theorem2_gains.json)");
  app.add_option("--out", o->out, "Output folder of --study");
  app.add_flag("--json", o->json, "Print one JSON object on stdout");
  return [o]() {
    if (!o->study.empty()) {
      if (o->out.empty()) throw InputError("", "--out", "--study needs --out DIR");
      const nlohmann::json summary = run_theorem2_study(o->study, o->out, o->given.model);
      if (o->json) {
        print_json(summary);
      } else {
        std::cout << summary.value("summary_markdown", std::string()) << "\n";
      }
      return summary.value("status", std::string("ok")) == "ok" ? 0 : 1;
    }
    if (!o->out.empty()) throw InputError("", "--out", "only used with --study");
    const Theorem2Inputs inputs = read_theorem2_inputs(o->config, o->given);
    try {
      inputs.setup.validate();
    } catch (const InputError& e) {
      // Name the flag as well as the field ("k_r (--kr)").
      static const std::map<std::string, std::string> flags = {
          {"k_v", "--kv"},          {"k_r", "--kr"},          {"k_omega", "--kw"},
          {"mass", "--mass"},       {"inertia", "--inertia"}, {"m_L", "--mL"},
          {"theta_d", "--theta-d"}, {"theta0", "--theta0"},   {"duration", "--duration"}};
      const auto it = flags.find(e.field());
      if (it == flags.end()) throw;
      std::string message = e.what();
      const std::string prefix = e.field() + ": ";
      if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
      throw InputError(o->config, e.field() + " (" + it->second + ")", message);
    }
    const Theorem2Answer answer = analyze_theorem2(inputs, "--load");
    const Theorem2Report& report = answer.report;
    const nlohmann::json out = answer.to_json();
    if (o->json) {
      print_json(out);
    } else {
      print_text(report, answer.load);
      if (answer.load_report.contains("rom")) {
        const nlohmann::json& r = answer.load_report["rom"];
        std::cout << "  reduced model " << r["file"].get<std::string>()
                  << ": worst certificate residual " << r["certificate_residual"]
                  << (r["extrapolated"].get<bool>() ? ", EXTRAPOLATED (loads left the training box)"
                                                    : "")
                  << "\n";
      }
    }
    return report.ok() ? 0 : 1;
  };
}

const Registrar registrar("stability",
                          "Theorem 2 numerics: stability bounds, Lyapunov checks and load "
                          "assumptions for the planar quadrotor with a soft load",
                          setup);
}  // namespace
}  // namespace softdrone::cli
