// Ipopt backend: interior point with a limited-memory (L-BFGS) Hessian, dense constraint
// Jacobians. bound_relax_factor = 0 so that every iterate stays inside the bounds.
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <cmath>
#include <exception>

#include "softdrone/optim/evaluator.hpp"

namespace softdrone::optim::detail {
namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double ipopt_inf = 1e20;

class Adapter : public Ipopt::TNLP {
 public:
  Adapter(Evaluator& evaluator, const Eigen::VectorXd& x0)
      : m_evaluator(evaluator),
        m_problem(evaluator.problem()),
        m_x0(x0),
        m_n(static_cast<Index>(x0.size())),
        m_mi(m_problem.num_inequality),
        m_me(m_problem.num_equality) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = m_n;
    m = m_mi + m_me;
    nnz_jac_g = m * m_n;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    const Eigen::VectorXd lo = lower_or_inf(m_problem), hi = upper_or_inf(m_problem);
    for (Index i = 0; i < n; ++i) {
      x_l[i] = std::isfinite(lo[i]) ? lo[i] : -ipopt_inf;
      x_u[i] = std::isfinite(hi[i]) ? hi[i] : ipopt_inf;
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = j < m_mi ? -ipopt_inf : 0.0;  // g(x) <= 0, then h(x) = 0
      g_u[j] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index i = 0; i < n; ++i) x[i] = m_x0[i];
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    return guarded([&] {
      const double f = m_evaluator.value(as_vector(n, x), nullptr);
      obj_value = f;
      return std::isfinite(f);
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    return guarded([&] {
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      const double f = m_evaluator.value(as_vector(n, x), &g);
      Eigen::Map<Eigen::VectorXd>(grad_f, n) = g;
      return std::isfinite(f) && g.allFinite();
    });
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    return guarded([&] {
      const Eigen::VectorXd xv = as_vector(n, x);
      Eigen::VectorXd c;
      if (m_mi > 0) {
        m_evaluator.inequality(xv, c, nullptr);
        Eigen::Map<Eigen::VectorXd>(g, m_mi) = c;
      }
      if (m_me > 0) {
        m_evaluator.equality(xv, c, nullptr);
        Eigen::Map<Eigen::VectorXd>(g + m_mi, m_me) = c;
      }
      return Eigen::Map<const Eigen::VectorXd>(g, m).allFinite();
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {  // dense structure, row major
      for (Index j = 0; j < m; ++j) {
        for (Index i = 0; i < n; ++i) {
          iRow[j * n + i] = j;
          jCol[j * n + i] = i;
        }
      }
      return true;
    }
    return guarded([&] {
      const Eigen::VectorXd xv = as_vector(n, x);
      Eigen::VectorXd c;
      Eigen::MatrixXd jac;
      using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      if (m_mi > 0) {
        m_evaluator.inequality(xv, c, &jac);
        Eigen::Map<RowMajor>(values, m_mi, n) = jac;
      }
      if (m_me > 0) {
        m_evaluator.equality(xv, c, &jac);
        Eigen::Map<RowMajor>(values + m_mi * n, m_me, n) = jac;
      }
      return Eigen::Map<const Eigen::VectorXd>(values, m * n).allFinite();
    });
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    m_x = as_vector(n, x);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    m_iterations = iter;
    if (m_error) return false;
    if (m_evaluator.past_deadline()) {
      m_timed_out = true;
      return false;
    }
    return true;
  }

  const Eigen::VectorXd& x() const { return m_x; }
  int iterations() const { return m_iterations; }
  bool timed_out() const { return m_timed_out; }
  std::exception_ptr error() const { return m_error; }

 private:
  static Eigen::VectorXd as_vector(Index n, const Number* x) {
    return Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  // Exceptions must not cross Ipopt; remember the first and stop at the next iteration.
  template <class F>
  bool guarded(F&& f) {
    try {
      return f();
    } catch (...) {
      if (!m_error) m_error = std::current_exception();
      return false;
    }
  }

  Evaluator& m_evaluator;
  const Problem& m_problem;
  Eigen::VectorXd m_x0;
  Index m_n, m_mi, m_me;
  Eigen::VectorXd m_x;
  int m_iterations = 0;
  bool m_timed_out = false;
  std::exception_ptr m_error;
};

}  // namespace

BackendResult run_ipopt(Evaluator& evaluator, const Eigen::VectorXd& x0) {
  const Options& options = evaluator.options();
  BackendResult result;
  result.x = x0;
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(evaluator, x0);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.ipopt_print_level);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", std::max(options.gradient_tolerance, 1e-14));
  app->Options()->SetNumericValue("dual_inf_tol", std::max(options.gradient_tolerance, 1e-14));
  app->Options()->SetNumericValue("constr_viol_tol", std::max(options.constraint_tolerance, 1e-14));
  app->Options()->SetNumericValue("compl_inf_tol", std::max(options.gradient_tolerance, 1e-14));
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("honor_original_bounds", "yes");
  if (std::isfinite(options.time_limit_s)) {
    app->Options()->SetNumericValue("max_cpu_time", options.time_limit_s);
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.status = Status::failed;
    result.message = "Ipopt failed to initialize";
    return result;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(adapter);
  if (adapter->error()) std::rethrow_exception(adapter->error());
  if (adapter->x().size() == x0.size()) result.x = adapter->x();
  result.iterations = adapter->iterations();
  switch (status) {
    case Ipopt::Solve_Succeeded:
      result.status = Status::converged;
      break;
    case Ipopt::Solved_To_Acceptable_Level:
      result.status = Status::function_tolerance;
      result.message = "Ipopt: solved to acceptable level";
      break;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      result.status = Status::parameter_tolerance;
      result.message = "Ipopt: search direction becomes too small";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      result.status = Status::infeasible;
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
      result.status = Status::max_iterations;
      break;
    case Ipopt::Maximum_CpuTime_Exceeded:
      result.status = Status::time_limit;
      break;
    case Ipopt::User_Requested_Stop:
      result.status = adapter->timed_out() ? Status::time_limit : Status::failed;
      break;
    default:
      result.status = Status::failed;
      result.message = "Ipopt return status " + std::to_string(static_cast<int>(status));
      break;
  }
  return result;
}

}  // namespace softdrone::optim::detail
