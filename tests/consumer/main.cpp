// Uses the installed library as another project would: a clamped box under gravity solved to
// equilibrium, then checks that linking softdrone left OpenMP and SuiteSparse as they were.
#include <SuiteSparse_config.h>
#include <dlfcn.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "softdrone/fem/equilibrium_solver.hpp"
#include "softdrone/mesh/structured_box_mesh.hpp"

int main() {
  using namespace softdrone;
  FemScene scene;
  FemBody body;
  body.mesh = structured_box_mesh({0.1, 0.02, 0.02}, {10, 2, 2});
  for (int i = 0; i < body.mesh.nodes.rows(); ++i)
    if (body.mesh.nodes(i, 0) == 0.0) body.pins.push_back(i);
  body.fingertips = {static_cast<int>(body.mesh.nodes.rows()) - 1};
  scene.bodies = {body, body};  // two bodies: solved on worker threads
  scene.pin_stiffness = 1e6;
  const int threads = omp_get_max_threads();
  EquilibriumSolver solver(scene);
  const SolveSummary s = solver.solve(Eigen::VectorXd());
  const double sag =
      solver.rest_positions()(body.fingertips[0], 2) - solver.positions()(body.fingertips[0], 2);
  std::printf("%s, tip sag %.6f mm\n", s.report().c_str(), 1e3 * sag);
  int team = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    team = omp_get_num_threads();
  }
  Dl_info info{};
  const bool libgomp = dladdr(dlsym(RTLD_DEFAULT, "GOMP_parallel"), &info) && info.dli_fname &&
                       std::string(info.dli_fname).find("libgomp") != std::string::npos;
  const bool ok = s.converged() && sag > 0.0 && omp_get_max_threads() == threads && team == 2 &&
                  libgomp && SuiteSparse_config.malloc_func == &std::malloc;
  std::printf("openmp team %d, threads %d -> %d, GOMP_parallel in %s, SuiteSparse malloc %s\n",
              team, threads, omp_get_max_threads(), info.dli_fname ? info.dli_fname : "?",
              SuiteSparse_config.malloc_func == &std::malloc ? "malloc" : "replaced");
  return ok ? 0 : 1;
}
