#include "softdrone/ik/rom_polish.hpp"

#include <cmath>

#include "softdrone/ik/grasp_objective.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone::ik {

nlohmann::json PolishedAnswer::to_json() const {
  nlohmann::json tips = nlohmann::json::array();
  for (Eigen::Index i = 0; i < fingertips.rows(); ++i)
    tips.push_back({fingertips(i, 0), fingertips(i, 1), fingertips(i, 2)});
  const double change = std::abs(objective - rom_objective) / std::abs(rom_objective);
  return {{"status", to_string(summary.status)},
          {"iterations", summary.iterations},
          {"residual", summary.residual},
          {"solve_s", summary.solve_seconds},
          {"fingertip_shift_m", fingertip_shift},
          {"rom_objective", rom_objective},
          {"objective", objective},
          {"objective_change", std::isfinite(change) ? nlohmann::json(change) : nullptr},
          {"fingertips", tips}};
}

std::optional<PolishedAnswer> polish_on_full_model(const FemScene& scene, EquilibriumSolver& solver,
                                                   const IkProblem& problem,
                                                   const Eigen::VectorXd& rest_lengths,
                                                   RomFingertipModel& rom) {
  if (!rom.solve(rest_lengths, problem.base)) return std::nullopt;
  const Eigen::MatrixXd rom_positions = rom.positions(), rom_fingertips = rom.fingertips();
  if (rom_positions.rows() != solver.num_nodes() ||
      rom_fingertips.rows() != static_cast<Eigen::Index>(scene.bodies.size()))
    throw ComputationError("polish: the reduced answer does not match the scene's bodies");
  PolishedAnswer p;
  p.rom_fingertips = rom_fingertips;
  solver.set_body_acceleration(problem.base.acceleration);
  p.summary = solver.solve(rest_lengths, problem.base.pose, &rom_positions);
  const Eigen::MatrixXd y = solver.positions();
  p.fingertips = Eigen::MatrixXd::Zero(rom_fingertips.rows(), 3);
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const std::vector<int>& tips = scene.bodies[b].fingertips;
    const int offset = solver.body_offsets()[b];
    for (int n : tips) p.fingertips.row(static_cast<Eigen::Index>(b)) += y.row(offset + n);
    p.fingertips.row(static_cast<Eigen::Index>(b)) /= static_cast<double>(tips.size());
  }
  p.fingertip_shift = (p.fingertips - rom_fingertips).rowwise().norm().maxCoeff();
  p.rom_objective = fingertip_objective(problem.objective, rom_fingertips, problem.target);
  p.objective = fingertip_objective(problem.objective, p.fingertips, problem.target);
  return p;
}

}  // namespace softdrone::ik
