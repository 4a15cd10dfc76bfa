#include "softdrone/control/theorem2_inputs.hpp"

#include <memory>

#include "softdrone/control/load_torque.hpp"
#include "softdrone/io/json_reader.hpp"

namespace softdrone {

Theorem2Inputs read_theorem2_inputs(const std::filesystem::path& config,
                                    const Theorem2Overrides& o) {
  Theorem2Inputs in;
  in.setup.params.m_L = 0.02;
  in.load_base_dir = std::filesystem::current_path();
  if (!config.empty()) {
    JsonReader r = JsonReader::from_file(config);
    in.setup = read_theorem2_setup(r, in.setup);
    in.load = r.string_or("load", in.load);
    in.load_base_dir = r.file().parent_path();
    r.finish();
  }
  auto set = [](const std::optional<double>& v, double& target) {
    if (v) target = *v;
  };
  Theorem2Setup& s = in.setup;
  set(o.k_v, s.params.k_v);
  set(o.k_r, s.params.k_r);
  set(o.k_omega, s.params.k_omega);
  set(o.mass, s.params.mass);
  set(o.inertia, s.params.inertia);
  set(o.m_L, s.params.m_L);
  set(o.theta_d, s.theta_d);
  set(o.theta0, s.theta0);
  set(o.duration, s.simulation.duration);
  if (o.load) {
    in.load = *o.load;
    in.load_base_dir = std::filesystem::current_path();
  }
  in.model = o.model;
  return in;
}

nlohmann::json Theorem2Answer::to_json() const {
  nlohmann::json out = report.to_json();
  out["load"] = load;
  if (!load_report.is_null()) out["load_report"] = load_report;
  const PlanarParams& p = setup.params;
  out["params"] = {{"k_v", p.k_v},           {"k_r", p.k_r},
                   {"k_omega", p.k_omega},   {"mass", p.mass},
                   {"inertia", p.inertia},   {"m_L", p.m_L},
                   {"gravity", p.gravity},   {"theta_d", setup.theta_d},
                   {"theta0", setup.theta0}, {"duration", setup.simulation.duration}};
  return out;
}

Theorem2Answer analyze_theorem2(const Theorem2Inputs& inputs, const std::string& load_option,
                                const std::function<bool()>& cancel) {
  inputs.setup.validate();
  Theorem2Answer a;
  a.setup = inputs.setup;
  const std::unique_ptr<LoadTorque> model =
      make_load_torque(inputs.load, a.setup.params.m_L, a.setup.params.gravity,
                       inputs.load_base_dir, load_option, cancel, inputs.model);
  // A model that knows its own first moment (a table or the FEM gripper) sets m_L.
  a.setup.params.m_L = model->first_moment();
  a.load = model->describe();
  a.load_report = model->report();
  a.report = analyze_theorem2(a.setup, *model);
  return a;
}

}  // namespace softdrone
