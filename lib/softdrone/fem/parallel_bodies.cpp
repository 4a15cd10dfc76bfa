#include "softdrone/fem/parallel_bodies.hpp"

namespace softdrone {

SolveSummary combine_body_summaries(const std::vector<SolveSummary>& bodies) {
  SolveSummary total;
  total.status = SolveStatus::converged;
  for (const SolveSummary& s : bodies) {
    if (!s.converged() && total.converged()) total.status = s.status;
    total.residual = std::max(total.residual, s.residual);
    total.load_scale = std::max(total.load_scale, s.load_scale);
    total.iterations = std::max(total.iterations, s.iterations);
    total.projected_iterations = std::max(total.projected_iterations, s.projected_iterations);
    total.factorizations += s.factorizations;  // the cost: summed over bodies
    total.pcg_iterations += s.pcg_iterations;
    total.continuation_steps += s.continuation_steps;
    total.rejected_steps += s.rejected_steps;
  }
  return total;
}

}  // namespace softdrone
