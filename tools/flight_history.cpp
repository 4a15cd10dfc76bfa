#include "flight_history.hpp"

namespace softdrone::cli {

void write_run_history(Hdf5File& h5, const std::string& g, const SimulationResult& r) {
  h5.write(g + "time", r.time);
  h5.write(g + "position", r.position);
  h5.write(g + "velocity", r.velocity);
  h5.write(g + "rotation", r.rotation);
  h5.write(g + "angular_velocity", r.angular_velocity);
  h5.write(g + "desired_position", r.desired_position);
  h5.write(g + "desired_velocity", r.desired_velocity);
  h5.write(g + "rotor_forces", r.rotor_forces);
  h5.write(g + "force_estimate", r.force_estimate);
  h5.write(g + "torque_estimate", r.torque_estimate);
  h5.write(g + "error_position", r.error_position);
  h5.write(g + "error_velocity", r.error_velocity);
  h5.write(g + "error_rotation", r.error_rotation);
  h5.write(g + "error_omega", r.error_omega);
  h5.write(g + "thrust", r.thrust);
  h5.write(g + "saturated", r.saturated);
  h5.write(g + "load_force", r.load_force);
  h5.write(g + "load_torque", r.load_torque);
  if (r.load_solves > 0) {  // one entry per control step that solved the FEM gripper
    h5.write(g + "load_iterations", r.load_iterations);
    h5.write(g + "load_converged", r.load_converged);
    h5.write(g + "load_residual", r.load_residual);
    h5.write(g + "load_seconds", r.load_seconds);
  }
  h5.write_attribute(g + "time", "status", std::string(to_string(r.status)));
}

}  // namespace softdrone::cli
