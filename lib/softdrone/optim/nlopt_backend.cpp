// NLopt backend (C API, so that no exception crosses the library): LD_LBFGS, LD_MMA, LD_SLSQP
// and the derivative-free LN_BOBYQA and LN_COBYLA. NLopt has no gradient tolerance; for
// bounds-only problems the objective callback stops the run once the projected gradient is
// below Options::gradient_tolerance. NLopt counts evaluations, not iterations, so
// Summary::iterations is the number of objective evaluations.
#include <nlopt.h>

#include <cmath>
#include <exception>
#include <memory>

#include "softdrone/optim/evaluator.hpp"

namespace softdrone::optim::detail {
namespace {

struct Context {
  Evaluator* evaluator = nullptr;
  nlopt_opt opt = nullptr;
  bool bounds_only = false;
  bool gradient_converged = false;
  bool timed_out = false;
  std::exception_ptr error;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  try {
    const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x, n);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    const double f = c->evaluator->value(xv, grad ? &g : nullptr);
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = g;
    if (grad && c->bounds_only && std::isfinite(f) && g.allFinite() &&
        projected_gradient_norm(c->evaluator->problem(), xv, g) <=
            c->evaluator->options().gradient_tolerance) {
      c->gradient_converged = true;
      nlopt_force_stop(c->opt);
    }
    if (c->evaluator->past_deadline()) {
      c->timed_out = true;
      nlopt_force_stop(c->opt);
    }
    return std::isfinite(f) ? f : HUGE_VAL;
  } catch (...) {
    if (!c->error) c->error = std::current_exception();
    nlopt_force_stop(c->opt);
    return HUGE_VAL;
  }
}

template <bool Equality>
void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                 void* data) {
  auto* c = static_cast<Context*>(data);
  try {
    const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x, n);
    Eigen::VectorXd values;
    Eigen::MatrixXd jac;
    if (Equality) {
      c->evaluator->equality(xv, values, grad ? &jac : nullptr);
    } else {
      c->evaluator->inequality(xv, values, grad ? &jac : nullptr);
    }
    Eigen::Map<Eigen::VectorXd>(result, m) = values;
    if (grad) {
      // NLopt wants grad[i * n + j] = dc_i / dx_j (row major).
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(grad, m,
                                                                                         n) = jac;
    }
  } catch (...) {
    if (!c->error) c->error = std::current_exception();
    nlopt_force_stop(c->opt);
  }
}

nlopt_algorithm algorithm(Method method) {
  switch (method) {
    case Method::nlopt_lbfgs:
      return NLOPT_LD_LBFGS;
    case Method::nlopt_mma:
      return NLOPT_LD_MMA;
    case Method::nlopt_slsqp:
      return NLOPT_LD_SLSQP;
    case Method::nlopt_bobyqa:
      return NLOPT_LN_BOBYQA;
    case Method::nlopt_cobyla:
      return NLOPT_LN_COBYLA;
    default:
      break;
  }
  return NLOPT_LD_LBFGS;
}

}  // namespace

BackendResult run_nlopt(Evaluator& evaluator, const Eigen::VectorXd& x0) {
  const Problem& problem = evaluator.problem();
  const Options& options = evaluator.options();
  const auto n = static_cast<unsigned>(x0.size());
  BackendResult result;
  result.x = x0;
  std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> opt(
      nlopt_create(algorithm(options.method), n), &nlopt_destroy);
  if (!opt) {
    result.status = Status::failed;
    result.message = "nlopt_create failed";
    return result;
  }
  Context context;
  context.evaluator = &evaluator;
  context.opt = opt.get();
  context.bounds_only = problem.num_inequality == 0 && problem.num_equality == 0;
  const Eigen::VectorXd lo = lower_or_inf(problem), hi = upper_or_inf(problem);
  nlopt_set_lower_bounds(opt.get(), lo.data());
  nlopt_set_upper_bounds(opt.get(), hi.data());
  nlopt_set_min_objective(opt.get(), objective, &context);
  if (problem.num_inequality > 0) {
    const Eigen::VectorXd tol =
        Eigen::VectorXd::Constant(problem.num_inequality, options.constraint_tolerance);
    nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(problem.num_inequality),
                                     constraints<false>, &context, tol.data());
  }
  if (problem.num_equality > 0) {
    const Eigen::VectorXd tol =
        Eigen::VectorXd::Constant(problem.num_equality, options.constraint_tolerance);
    nlopt_add_equality_mconstraint(opt.get(), static_cast<unsigned>(problem.num_equality),
                                   constraints<true>, &context, tol.data());
  }
  double ftol = options.function_tolerance, xtol = options.parameter_tolerance;
  if (!method_uses_gradient(options.method) && ftol == 0.0 && xtol == 0.0) xtol = 1e-8;
  nlopt_set_ftol_rel(opt.get(), ftol);
  nlopt_set_xtol_rel(opt.get(), xtol);
  const int max_evaluations = options.max_function_evaluations > 0
                                  ? options.max_function_evaluations
                                  : options.max_iterations;
  nlopt_set_maxeval(opt.get(), max_evaluations);
  if (std::isfinite(options.time_limit_s)) nlopt_set_maxtime(opt.get(), options.time_limit_s);

  Eigen::VectorXd x = x0;
  double f = 0.0;
  const int evaluations_before = evaluator.function_evaluations();
  const nlopt_result code = nlopt_optimize(opt.get(), x.data(), &f);
  if (context.error) std::rethrow_exception(context.error);
  result.iterations = evaluator.function_evaluations() - evaluations_before;
  if (x.allFinite()) result.x = x;
  switch (code) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
      result.status = Status::converged;
      break;
    case NLOPT_FTOL_REACHED:
      result.status = Status::function_tolerance;
      break;
    case NLOPT_XTOL_REACHED:
      result.status = Status::parameter_tolerance;
      break;
    case NLOPT_MAXEVAL_REACHED:
      result.status = options.max_function_evaluations > 0 ? Status::max_function_evaluations
                                                           : Status::max_iterations;
      break;
    case NLOPT_MAXTIME_REACHED:
      result.status = Status::time_limit;
      break;
    case NLOPT_FORCED_STOP:
      result.status = context.gradient_converged ? Status::converged
                      : context.timed_out        ? Status::time_limit
                                                 : Status::failed;
      break;
    case NLOPT_ROUNDOFF_LIMITED:
      result.status = Status::function_tolerance;
      result.message = "NLopt: roundoff limited";
      break;
    default:
      result.status = Status::failed;
      result.message = std::string("NLopt: ") + nlopt_result_to_string(code);
      break;
  }
  return result;
}

}  // namespace softdrone::optim::detail
