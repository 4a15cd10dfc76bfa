#pragma once
// The fingertip objectives of the grasp plan (thesis Sec. 2.2.1). Fingertips are F by 3
// (world frame, m), ordered like the fingers of FingerDesign::finger_placements(): fingers 0, 1
// on the +x palm edge, 2, 3 on the -x edge, so (0, 1) and (2, 3) are the pairs facing the same
// way that (2.8) pairs up. The target centroid o is in the world frame (m).
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace softdrone::ik {

enum class IkObjective {
  grasp,        // (2.6)  C_grasp = sum_i |y_i - o|^2
  approach_c1,  // (2.7)  C_1 = -sum_i |y_i - o|^2
  approach_c2,  // (2.8)  C_2 = -sum_{i = 0, 2} |(y_i - o) x (y_{i+1} - o)|^2
};

// "grasp", "approach-c1", "approach-c2".
std::string to_string(IkObjective objective);
// Throws InputError naming FIELD (a JSON key or an option) and the allowed names.
IkObjective objective_from_string(const std::string& name, const std::string& field = "objective");
std::vector<std::string> objective_names();
bool is_approach(IkObjective objective);

// C(Y) of OBJECTIVE for FINGERTIPS (F by 3, m) and TARGET o (m); units m^2 for (2.6)/(2.7) and
// m^4 for (2.8). When D_FINGERTIPS is non-null it receives dC/dy_i (F by 3).
// @pre F >= 1; F even for approach_c2.
double fingertip_objective(IkObjective objective, const Eigen::MatrixXd& fingertips,
                           const Eigen::Vector3d& target, Eigen::MatrixXd* d_fingertips = nullptr);

}  // namespace softdrone::ik
