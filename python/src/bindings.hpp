#pragma once
// The areas of the `softdrone` Python module, one file each, registered by module.cpp.
#include <pybind11/pybind11.h>

namespace softdrone::python {

namespace py = pybind11;

void bind_errors(py::module_& m);  // InputError -> ValueError, ComputationError -> RuntimeError
void bind_design(py::module_& m);  // Design
void bind_mesh(py::module_& m);    // mesh(), Mesh
void bind_reduced_model(py::module_& m);  // ReducedModel (before bind_scene)
void bind_rom_training(py::module_& m);   // train_rom() (after bind_scene)
void bind_scene(py::module_& m);          // Scene, Equilibrium
void bind_reach(py::module_& m);          // reach(), Reach
void bind_ik(py::module_& m);             // ik(), IkResult
void bind_grasp_plan(py::module_& m);     // plan_grasp(), GraspPlan (after bind_ik)
void bind_trajectory(py::module_& m);     // min_snap(), PiecewisePolynomial
void bind_simulate(py::module_& m);       // simulate(), SimulationResult
void bind_stability(py::module_& m);      // stability(), StabilityResult, stability_study()
void bind_mold(py::module_& m);           // export_mold()
void bind_study(py::module_& m);          // softdrone.study: run(), read_table()
void bind_bench(py::module_& m);          // _timed_cpp_solves (the overhead benchmark)

}  // namespace softdrone::python
