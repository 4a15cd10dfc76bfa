#pragma once
// Minimum-snap piecewise-polynomial trajectories (thesis Sec. 2.3.1; Mellinger & Kumar 2011,
// Bry, Richter, Bachrach & Roy 2015). Four flat outputs (x, y, z, yaw) are solved independently.
// Each segment is a polynomial of odd degree n = 2r - 1 >= 7 in the normalised time
// tau = (t - t_i) / T_i in [0, 1] (this scaling keeps the systems well conditioned for any T_i).
// The derivatives 0..r-1 at every waypoint are shared by the two adjacent segments (so they are
// continuous); each is either fixed by a constraint or free. The snap cost
// sum_axes integral |p''''(t)|^2 dt is minimised exactly over the free ones (Bry's unconstrained
// formulation); at the optimum the free derivatives r..2r-2 are continuous too.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace softdrone {

inline constexpr int kFlatOutputs = 4;  // x, y, z (m) and yaw (rad)

// A waypoint: a time and, per derivative order d (0 = position) and flat output, an optional
// fixed value (SI: m, m/s, m/s^2, m/s^3; rad, rad/s, ...). Unset values are free.
struct Waypoint {
  double t = 0.0;                                                      // s
  std::vector<std::array<std::optional<double>, kFlatOutputs>> fixed;  // [derivative][output]
};

struct MinSnapProblem {
  int degree = 7;  // odd, >= 7
  std::vector<Waypoint> waypoints;
  int shared_derivatives() const { return (degree + 1) / 2; }  // r
  int segments() const { return static_cast<int>(waypoints.size()) - 1; }
};

// Throws InputError (file and field empty) for a degree that is even or < 7, fewer than two
// waypoints, non-increasing times, or a fixed derivative of order >= r.
void validate_min_snap_problem(const MinSnapProblem& problem);

// A piecewise polynomial in the four flat outputs.
class PiecewisePolynomial {
 public:
  PiecewisePolynomial() = default;
  // TIMES: #segments+1 increasing (s); COEFFS[i]: (degree+1) by 4 coefficients of tau^k.
  PiecewisePolynomial(std::vector<double> times, std::vector<Eigen::MatrixXd> coeffs);

  double start_time() const { return m_times.front(); }
  double end_time() const { return m_times.back(); }
  int segments() const { return static_cast<int>(m_coeffs.size()); }
  int degree() const { return static_cast<int>(m_coeffs.front().rows()) - 1; }
  const std::vector<double>& times() const { return m_times; }
  const std::vector<Eigen::MatrixXd>& coefficients() const { return m_coeffs; }

  // The ORDER-th time derivative of the four outputs at T. T is clamped to the time range;
  // outside it, derivatives of order >= 1 are zero (the drone holds the end point).
  Eigen::Vector4d evaluate(double t, int order = 0) const;
  // The same within segment SEGMENT at its local time tau in [0, 1] (no clamping).
  Eigen::Vector4d evaluate_segment(int segment, double tau, int order) const;
  // The snap cost sum_axes integral |d^4 p / dt^4|^2 dt, per output.
  Eigen::Vector4d snap_cost_per_output() const;

 private:
  std::vector<double> m_times;
  std::vector<Eigen::MatrixXd> m_coeffs;
};

enum class MinSnapMethod { unconstrained, kkt };

struct MinSnapResult {
  PiecewisePolynomial trajectory;
  double snap_cost = 0.0;            // sum over the four outputs
  double constraint_residual = 0.0;  // max |violation| of fixed values and continuity (0..r-1)
  // Max jump at interior waypoints of the derivatives 7-d dual to the free derivatives d (zero at
  // the optimum by the Euler-Lagrange junction conditions); NaN unless degree == 7.
  double free_derivative_jump = 0.0;
};

// Solves PROBLEM exactly. Throws InputError if the problem is invalid, or if its constraints do
// not determine a unique trajectory (e.g. too few fixed values for a free end).
MinSnapResult solve_min_snap(const MinSnapProblem& problem,
                             MinSnapMethod method = MinSnapMethod::unconstrained);

// For checks and the KKT method: the coefficient-space snap cost matrix Q (block diagonal,
// #segments*(n+1) square, cost = c^T Q c for one output's stacked tau-coefficients) and the
// equality constraints A c = b (fixed values and continuity of derivatives 0..r-1) of OUTPUT.
Eigen::MatrixXd snap_cost_matrix(const MinSnapProblem& problem);
void constraint_system(const MinSnapProblem& problem, int output, Eigen::MatrixXd& a,
                       Eigen::VectorXd& b);

// Max violation of the constraints of PROBLEM by TRAJECTORY (evaluated, not from the solve).
double constraint_residual(const MinSnapProblem& problem, const PiecewisePolynomial& trajectory);

// Optional time allocation (Mellinger & Kumar 2011): keeps the first time and the total
// duration, and moves the interior waypoint times to minimise the snap cost (projected
// gradient descent with backtracking; derivatives by central differences). Returns the problem
// with the new times.
MinSnapProblem allocate_times(const MinSnapProblem& problem, int iterations = 50);

}  // namespace softdrone
