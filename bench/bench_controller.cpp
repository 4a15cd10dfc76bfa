// Geometric controller step (thesis Sec. 4.1.1: ~0.01 s per step in Python; target <= 1 us)
// and a 10 s closed-loop simulation (Fig. 4-1 setup with the rigid gripper stand-in).
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "softdrone/control/adaptive_controller.hpp"
#include "softdrone/control/rotor_allocation.hpp"
#include "softdrone/control/simulator.hpp"
#include "softdrone/control/so3.hpp"

namespace {

void BM_GeometricControllerStep(benchmark::State& state) {
  const softdrone::RigidBodyParams model;
  const softdrone::GeometricController c(model, softdrone::GeometricGains{});
  softdrone::RigidBodyState s;
  s.position = {0.1, -0.2, 0.05};
  s.velocity = {0.3, 0.0, -0.1};
  s.rotation = softdrone::rotation_from_rpy(0.1, -0.05, 0.3);
  s.angular_velocity = {0.2, 0.1, -0.3};
  const auto ref = softdrone::lee2010_case1_reference()(0.7);
  const softdrone::RotorConfig rotors;
  for (auto _ : state) {
    const softdrone::ControlOutput o = c.compute(s, ref);
    const softdrone::RotorCommand cmd = softdrone::allocate_rotors(rotors, o.thrust, o.torque);
    benchmark::DoNotOptimize(cmd.forces);
  }
}
BENCHMARK(BM_GeometricControllerStep);

void BM_AdaptiveControllerStep(benchmark::State& state) {
  const softdrone::RigidBodyParams model;
  softdrone::AdaptiveGeometricController c(model, softdrone::GeometricGains{},
                                           softdrone::AdaptiveGains{});
  softdrone::RigidBodyState s;
  s.position = {0.1, -0.2, 0.05};
  const auto ref = softdrone::lee2010_case1_reference()(0.7);
  for (auto _ : state) {
    const softdrone::ControlOutput o = c.compute(s, ref);
    c.adapt(o, 0.01);
    benchmark::DoNotOptimize(o.torque);
  }
}
BENCHMARK(BM_AdaptiveControllerStep);

void BM_Simulate10s(benchmark::State& state) {
  softdrone::SimulationConfig cfg;
  cfg.duration = 10.0;
  cfg.time_step = 1e-3;
  cfg.control_rate_hz = static_cast<double>(state.range(0));
  cfg.rotors.enforce_limits = false;
  cfg.reference = softdrone::setpoint_reference(Eigen::Vector3d(1.0, 0.0, 0.0));
  cfg.load = softdrone::point_mass_load(0.1125, Eigen::Vector3d(0.0, 0.0, -0.11));
  for (auto _ : state) {
    const softdrone::SimulationResult r = softdrone::simulate(cfg);
    benchmark::DoNotOptimize(r.final_position_error);
  }
}
BENCHMARK(BM_Simulate10s)->Arg(100)->Arg(250)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
