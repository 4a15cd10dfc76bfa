// The optimizer interface on analytic problems with known optima: every backend must reach the
// optimum (checked by KKT conditions and the known point), keep every iterate inside the
// bounds, and report early stops honestly.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "softdrone/io/input_error.hpp"
#include "softdrone/optim/gradient_check.hpp"
#include "softdrone/optim/optimizer.hpp"

namespace softdrone::optim {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// Rosenbrock in 2D: minimum 0 at (1, 1).
double rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  const double a = 1.0 - x[0], b = x[1] - x[0] * x[0];
  if (g) {
    (*g)[0] = -2.0 * a - 400.0 * x[0] * b;
    (*g)[1] = 200.0 * b;
  }
  return a * a + 100.0 * b * b;
}

Problem rosenbrock_problem() {
  Problem p;
  p.x0 = Eigen::Vector2d(-1.2, 1.0);
  p.objective = rosenbrock;
  return p;
}

// f = |x - c|^2 with c = (2, -3, 0.5) and bounds [-1, 1]^3: the optimum (1, -1, 0.5) has two
// active bounds. The wrapper records whether any evaluation left the box.
struct BoxQuadratic {
  Eigen::Vector3d c{2.0, -3.0, 0.5};
  bool violated = false;
  Problem problem() {
    Problem p;
    p.x0 = Eigen::Vector3d(0.3, 0.2, -0.9);
    p.lower = Eigen::Vector3d::Constant(-1.0);
    p.upper = Eigen::Vector3d::Constant(1.0);
    p.objective = [this](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
      if ((x.array() < -1.0).any() || (x.array() > 1.0).any()) violated = true;
      if (g) *g = 2.0 * (x - c);
      return (x - c).squaredNorm();
    };
    return p;
  }
};

// min x0 + x1 subject to x0^2 + x1^2 = 2: the optimum is (-1, -1), multiplier 1/2.
Problem circle_problem() {
  Problem p;
  p.x0 = Eigen::Vector2d(0.5, -1.5);
  p.objective = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g) g->setOnes();
    return x.sum();
  };
  p.num_equality = 1;
  p.equality = [](const Eigen::VectorXd& x, Eigen::VectorXd& v, Eigen::MatrixXd* j) {
    v[0] = x.squaredNorm() - 2.0;
    if (j) j->row(0) = 2.0 * x.transpose();
  };
  return p;
}

// min (x0 - 2)^2 + (x1 - 1)^2 subject to x0 + x1 <= 1: optimum (1, 0), multiplier 2.
Problem halfplane_problem() {
  Problem p;
  p.x0 = Eigen::Vector2d(-0.5, -0.5);
  p.objective = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const Eigen::Vector2d d(x[0] - 2.0, x[1] - 1.0);
    if (g) *g = 2.0 * d;
    return d.squaredNorm();
  };
  p.num_inequality = 1;
  p.inequality = [](const Eigen::VectorXd& x, Eigen::VectorXd& v, Eigen::MatrixXd* j) {
    v[0] = x[0] + x[1] - 1.0;
    if (j) j->row(0) = Eigen::RowVector2d(1.0, 1.0);
  };
  return p;
}

Options options_for(Method method) {
  Options o;
  o.method = method;
  o.gradient_tolerance = 1e-8;
  o.max_iterations = 5000;
  if (method == Method::nlopt_bobyqa || method == Method::nlopt_cobyla) {
    o.parameter_tolerance = 1e-10;
  }
  return o;
}

class AllMethods : public ::testing::TestWithParam<Method> {};

TEST_P(AllMethods, BoundConstrainedQuadraticStaysInBoxAndHitsActiveBounds) {
  BoxQuadratic q;
  const Problem p = q.problem();
  Options o = options_for(GetParam());
  if (GetParam() == Method::gradient_descent) o.gradient_descent.learning_rate = 0.25;
  const Summary s = minimize(p, o);
  SCOPED_TRACE(s.brief_report());
  EXPECT_TRUE(s.converged());
  EXPECT_FALSE(q.violated) << "an evaluation left the bounds";
  EXPECT_NEAR(s.x[0], 1.0, 1e-6);
  EXPECT_NEAR(s.x[1], -1.0, 1e-6);
  EXPECT_NEAR(s.x[2], 0.5, 1e-4);
  EXPECT_NEAR(s.objective, 1.0 + 4.0, 1e-6);
  EXPECT_LT(s.objective, s.initial_objective);
  if (method_uses_gradient(GetParam())) {
    EXPECT_LT(s.kkt_error, 1e-5);
  }
  EXPECT_GT(s.function_evaluations, 0);
}

INSTANTIATE_TEST_SUITE_P(Optim, AllMethods,
                         ::testing::Values(Method::ipopt, Method::nlopt_lbfgs, Method::nlopt_mma,
                                           Method::nlopt_slsqp, Method::nlopt_bobyqa,
                                           Method::nlopt_cobyla, Method::gradient_descent),
                         [](const auto& param_info) {
                           std::string name = to_string(param_info.param);
                           for (auto& ch : name) {
                             if (ch == '-') ch = '_';
                           }
                           return name;
                         });

TEST(Optim, RosenbrockIpoptAndLbfgs) {
  for (Method m : {Method::ipopt, Method::nlopt_lbfgs, Method::nlopt_slsqp}) {
    const Summary s = minimize(rosenbrock_problem(), options_for(m));
    SCOPED_TRACE(s.brief_report());
    EXPECT_TRUE(s.converged());
    EXPECT_NEAR(s.x[0], 1.0, 1e-4);
    EXPECT_NEAR(s.x[1], 1.0, 1e-4);
    EXPECT_LT(s.objective, 1e-8);
    EXPECT_LT(s.kkt_error, 1e-4);
  }
}

TEST(Optim, RosenbrockGradientDescentReachesStationaryPoint) {
  Options o = options_for(Method::gradient_descent);
  o.gradient_tolerance = 1e-4;
  o.max_iterations = 100000;
  o.gradient_descent.learning_rate = 1e-3;
  const Summary s = minimize(rosenbrock_problem(), o);
  SCOPED_TRACE(s.brief_report());
  EXPECT_EQ(s.status, Status::converged);
  EXPECT_LE(s.kkt_error, 1e-4);
  EXPECT_NEAR(s.x[0], 1.0, 1e-2);
}

TEST(Optim, EqualityConstrainedCircle) {
  for (Method m : {Method::ipopt, Method::nlopt_slsqp, Method::nlopt_cobyla}) {
    const Summary s = minimize(circle_problem(), options_for(m));
    SCOPED_TRACE(s.brief_report());
    EXPECT_TRUE(s.converged());
    EXPECT_NEAR(s.x[0], -1.0, 1e-4);
    EXPECT_NEAR(s.x[1], -1.0, 1e-4);
    EXPECT_LT(s.constraint_violation, 1e-6);
    if (method_uses_gradient(m)) {
      EXPECT_LT(s.kkt_error, 1e-5);
    }
  }
}

TEST(Optim, InequalityConstrainedHalfplane) {
  for (Method m : {Method::ipopt, Method::nlopt_mma, Method::nlopt_slsqp, Method::nlopt_cobyla}) {
    Options o = options_for(m);
    if (m == Method::nlopt_mma) o.parameter_tolerance = 1e-12;
    const Summary s = minimize(halfplane_problem(), o);
    SCOPED_TRACE(s.brief_report());
    EXPECT_TRUE(s.converged());
    EXPECT_NEAR(s.x[0], 1.0, 1e-4);
    EXPECT_NEAR(s.x[1], 0.0, 1e-4);
    EXPECT_LT(s.constraint_violation, 1e-6);
    if (method_uses_gradient(m)) {
      EXPECT_LT(s.kkt_error, 1e-4);
    }
  }
}

TEST(Optim, DerivativeFreeMethodsKeepTheEvaluationBudget) {
  // NLopt's COBYLA asks for one evaluation past maxeval on constrained problems; an evaluation
  // can be a whole FEM sweep (optimize --refine-fem), so the budget is a hard limit.
  for (Method m : {Method::nlopt_cobyla, Method::nlopt_bobyqa}) {
    for (int budget : {2, 3, 5, 8}) {
      int calls = 0;
      Problem p = m == Method::nlopt_cobyla ? halfplane_problem() : rosenbrock_problem();
      if (m == Method::nlopt_bobyqa) {
        p.lower = Eigen::Vector2d::Constant(-2.0);
        p.upper = Eigen::Vector2d::Constant(2.0);
      }
      const auto f = p.objective;
      p.objective = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
        ++calls;
        return f(x, g);
      };
      Options o = options_for(m);
      o.max_function_evaluations = budget;
      const Summary s = minimize(p, o);
      SCOPED_TRACE(s.brief_report());
      EXPECT_EQ(s.status, Status::max_function_evaluations) << budget;
      EXPECT_LE(s.function_evaluations, budget);
      EXPECT_EQ(s.function_evaluations, calls);
      EXPECT_TRUE(std::isfinite(s.objective));
      EXPECT_LE(s.objective, s.initial_objective);
    }
  }
}

TEST(Optim, KktErrorDetectsNonStationaryPoints) {
  const Problem p = halfplane_problem();
  EXPECT_LT(kkt_error(p, Eigen::Vector2d(1.0, 0.0)), 1e-12);
  // On the constraint but not at the optimum: tangential gradient remains.
  EXPECT_GT(kkt_error(p, Eigen::Vector2d(0.0, 1.0)), 0.1);
  // Inside, away from the optimum: the full gradient counts.
  EXPECT_GT(kkt_error(p, Eigen::Vector2d(0.0, 0.0)), 1.0);
  // Active constraint with the wrong multiplier sign: f = |x|^2 at (0.5, 0.5) on x0 + x1 <= 1
  // wants to move inward, so this point is not a KKT point.
  Problem q = p;
  q.objective = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g) *g = 2.0 * x;
    return x.squaredNorm();
  };
  EXPECT_GT(kkt_error(q, Eigen::Vector2d(0.5, 0.5)), 0.5);
}

TEST(Optim, MaxIterationsReportedHonestly) {
  for (Method m : {Method::ipopt, Method::nlopt_lbfgs, Method::gradient_descent}) {
    Options o = options_for(m);
    o.max_iterations = 3;
    o.gradient_descent.learning_rate = 1e-3;
    const Summary s = minimize(rosenbrock_problem(), o);
    SCOPED_TRACE(s.brief_report());
    EXPECT_EQ(s.status, Status::max_iterations);
    EXPECT_FALSE(s.converged());
    EXPECT_GT(s.kkt_error, 1e-3);
    EXPECT_LE(s.objective, s.initial_objective);
  }
}

TEST(Optim, GradientDescentStepNormIsClamped) {
  // f = 0.5 |x|^2 from (1, 0) with learning rate 1 would jump to 0 in one step; a maximum step
  // norm of 0.1 needs ten steps.
  Problem p;
  p.x0 = Eigen::Vector2d(1.0, 0.0);
  int evaluations = 0;
  double largest_step = 0.0;
  Eigen::VectorXd last = p.x0;
  p.objective = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    ++evaluations;
    largest_step = std::max(largest_step, (x - last).norm());
    last = x;
    if (g) *g = x;
    return 0.5 * x.squaredNorm();
  };
  Options o = options_for(Method::gradient_descent);
  o.gradient_descent.learning_rate = 1.0;
  o.gradient_descent.max_step_norm = 0.1;
  o.gradient_descent.min_step_norm = 0.01;
  o.gradient_tolerance = 1e-3;
  const Summary s = minimize(p, o);
  SCOPED_TRACE(s.brief_report());
  EXPECT_TRUE(s.converged());
  EXPECT_LE(largest_step, 0.1 + 1e-12);
  EXPECT_GE(s.iterations, 10);
}

TEST(Optim, ThrowingObjectiveGivesFailedStatus) {
  Problem p = rosenbrock_problem();
  int calls = 0;
  p.objective = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (++calls > 5) throw std::runtime_error("equilibrium did not converge");
    return rosenbrock(x, g);
  };
  for (Method m : {Method::ipopt, Method::nlopt_lbfgs, Method::gradient_descent}) {
    calls = 0;
    const Summary s = minimize(p, options_for(m));
    EXPECT_EQ(s.status, Status::failed) << s.brief_report();
    EXPECT_NE(s.message.find("equilibrium"), std::string::npos);
  }
}

TEST(Optim, InvalidInputIsRejected) {
  Problem p = rosenbrock_problem();
  p.lower = Eigen::Vector2d(0.0, 2.0);
  p.upper = Eigen::Vector2d(1.0, 1.0);
  EXPECT_EQ(minimize(p, Options{}).status, Status::invalid_input);
  Options o;
  o.method = Method::nlopt_lbfgs;
  EXPECT_EQ(minimize(circle_problem(), o).status, Status::invalid_input);
  o.method = Method::gradient_descent;
  o.gradient_descent.armijo_alpha = 1.5;
  EXPECT_EQ(minimize(rosenbrock_problem(), o).status, Status::invalid_input);
}

TEST(Optim, MethodNamesRoundTrip) {
  for (const auto& name : method_names()) {
    const Method m = method_from_string(name);
    if (name != "thesis") {
      EXPECT_EQ(to_string(m), name);
    }
  }
  EXPECT_EQ(method_from_string("thesis"), Method::gradient_descent);
  try {
    method_from_string("newton", "solver.method");
    ADD_FAILURE() << "an unknown method must be an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "solver.method");
    EXPECT_NE(std::string(e.what()).find("allowed: ipopt"), std::string::npos) << e.what();
  }
}

TEST(GradientCheck, AcceptsRightAndRejectsWrongGradient) {
  const Eigen::Vector2d x(0.3, -0.7);
  EXPECT_TRUE(check_gradient(rosenbrock, x).passed(1e-6));
  const Objective wrong = [](const Eigen::VectorXd& y, Eigen::VectorXd* g) {
    const double f = rosenbrock(y, g);
    if (g) (*g)[1] *= 1.01;  // deliberately wrong
    return f;
  };
  EXPECT_FALSE(check_gradient(wrong, x).passed(1e-4));
}

}  // namespace
}  // namespace softdrone::optim
