#pragma once
// The FEM-in-the-loop refinement step of optimize_design (derivative-free, from the kinematic
// optimum; docs/study.md "FEM refinement").
#include <filesystem>

#include "softdrone/study/design_optimizer.hpp"

namespace softdrone {

// Fills RESULT.fem (and RESULT.evaluations); writes OUT_DIR/<design_name>_fem.json when the
// refinement improves on the kinematic optimum's FEM metric.
void refine_with_fem(const DesignOptimizationSpec& spec, const KinematicDesignProblem& problem,
                     const std::filesystem::path& out_dir, DesignOptimizationResult& result);

}  // namespace softdrone
