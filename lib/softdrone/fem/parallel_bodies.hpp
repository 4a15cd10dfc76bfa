#pragma once
// Independent bodies solved side by side (EquilibriumSolver, ReducedScene): each body on a
// worker thread of its own, as many workers as OpenMP would use, each running its OpenMP regions
// serially, so the cores go to whole bodies and no thread waits at a nested barrier. Inside an
// enclosing parallel region (a study evaluating designs in parallel) they run one after the
// other on the caller. The arithmetic of a body is the same either way: results do not depend
// on the thread count.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <optional>
#include <thread>
#include <vector>

#include "softdrone/fem/newton_loop.hpp"
#include "softdrone/fem/serial_openmp_scope.hpp"

namespace softdrone {

// The number of workers for_each_body uses for BODIES bodies here: one inside any enclosing
// OpenMP region, also a team of one (a study run with --threads 1 means one thread a sample).
inline int body_workers(int bodies) {
  return omp_get_level() > 0 ? 1 : std::max(1, std::min(bodies, omp_get_max_threads()));
}

// Runs TASK(b, w) for every body b on worker w < body_workers(BODIES) (a worker runs one body
// at a time) and rethrows the first body's exception.
template <typename Task>
void for_each_body(int bodies, const Task& task) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(bodies));
  auto run = [&](int b, int w) {
    try {
      task(b, w);
    } catch (...) {
      errors[static_cast<std::size_t>(b)] = std::current_exception();
    }
  };
  const int workers = body_workers(bodies);
  if (workers <= 1) {
    // Nested in any region (a study's designs in parallel, or its num_threads(1) region), the
    // solve's own regions would be nested teams, which libgomp starts afresh every time: run
    // them on this thread instead. At the top level a single body keeps its parallel assembly.
    std::optional<SerialOpenMpScope> serial;
    if (omp_get_level() > 0) serial.emplace();
    for (int b = 0; b < bodies; ++b) run(b, 0);
  } else {
    std::atomic<int> next{0};
    auto work = [&](int w) {
      const SerialOpenMpScope serial;
      for (int b = next++; b < bodies; b = next++) run(b, w);
    };
    std::vector<std::thread> threads;
    for (int w = 1; w < workers; ++w) threads.emplace_back(work, w);
    work(0);
    for (std::thread& t : threads) t.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// The summary of bodies solved side by side: the first failing status, the worst residual and
// load scale, the most iterations (the bodies ran in parallel), the costs (factorisations, CG
// iterations, continuation steps) summed. solve_seconds is left to the caller.
SolveSummary combine_body_summaries(const std::vector<SolveSummary>& bodies);

}  // namespace softdrone
