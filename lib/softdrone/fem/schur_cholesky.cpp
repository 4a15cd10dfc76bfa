// GCC 12 reports a false -Wnull-dereference inside Eigen's CHOLMOD wrapper (as newton_solver.cpp).
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include "softdrone/fem/schur_cholesky.hpp"

#include <exception>
#include <string>
#include <thread>

#include "softdrone/fem/serial_openmp_scope.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {

// L22 of a supernodal factor of [L11 0; L21 L22] whose trailing SIZE - FIRST columns are the
// separator: those columns' entries, all on or below the diagonal, from CHOLMOD's supernodes.
Eigen::MatrixXd trailing_block(const cholmod_factor& f, int first) {
  const int size = static_cast<int>(f.n) - first;
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(size, size);
  const int* super = static_cast<const int*>(f.super);
  const int* pi = static_cast<const int*>(f.pi);
  const int* px = static_cast<const int*>(f.px);
  const int* rows = static_cast<const int*>(f.s);
  const double* x = static_cast<const double*>(f.x);
  for (std::size_t k = 0; k < f.nsuper; ++k) {
    const int c0 = super[k], c1 = super[k + 1];
    if (c1 <= first) continue;
    const int nrows = pi[k + 1] - pi[k];
    for (int c = std::max(c0, first); c < c1; ++c) {
      const int j = c - c0;  // the column's position in the supernode = its diagonal row's
      const double* column = x + px[k] + static_cast<std::ptrdiff_t>(j) * nrows;
      for (int i = j; i < nrows; ++i) l(rows[pi[k] + i] - first, c - first) = column[i];
    }
  }
  return l;
}

}  // namespace

bool SchurCholesky::runs_parallel() {
  return SerialOpenMpScope::may_use_threads();
}

template <typename Task>
void SchurCholesky::for_both_halves(const Task& task) const {
  if (!runs_parallel()) {
    const SerialOpenMpScope serial;
    task(0);
    task(1);
    return;
  }
  std::exception_ptr error[2];
  std::thread other([&] {
    const SerialOpenMpScope serial;
    try {
      task(1);
    } catch (...) {
      error[1] = std::current_exception();
    }
  });
  {
    const SerialOpenMpScope serial;
    try {
      task(0);
    } catch (...) {
      error[0] = std::current_exception();
    }
  }
  other.join();
  for (const auto& e : error)
    if (e) std::rethrow_exception(e);
}

SchurCholesky::SchurCholesky(const Eigen::SparseMatrix<double>& lower) {
  const int n = static_cast<int>(lower.rows());
  std::vector<int> part(static_cast<std::size_t>(n), 2);
  {
    const SerialOpenMpScope serial;
    cholmod_common c;
    cholmod_start(&c);
    c.print = 0;
    cholmod_sparse a = Eigen::viewAsCholmod(lower.selfadjointView<Eigen::Lower>());
    const SuiteSparse_long separator = cholmod_bisect(&a, nullptr, 0, 1, part.data(), &c);
    const bool ok = c.status == CHOLMOD_OK && separator >= 0;
    cholmod_finish(&c);
    if (!ok) throw ComputationError("CHOLMOD (METIS) could not bisect the Hessian's graph");
  }
  std::vector<int> index(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i)
    if (part[static_cast<std::size_t>(i)] == 2) {
      index[static_cast<std::size_t>(i)] = static_cast<int>(m_separator.size());
      m_separator.push_back(i);
    }
  const int ns = separator_size();
  const int* outer = lower.outerIndexPtr();
  const int* inner = lower.innerIndexPtr();
  for (int c = 0; c < n; ++c)
    for (int k = outer[c]; k < outer[c + 1]; ++k) {
      const int r = inner[k], pr = part[static_cast<std::size_t>(r)],
                pc = part[static_cast<std::size_t>(c)];
      if (pr != 2 && pc != 2 && pr != pc)
        throw ComputationError("the graph bisection left the halves coupled");
      if (pr == 2 && pc == 2)
        m_separator_entries.push_back(
            {k, index[static_cast<std::size_t>(r)], index[static_cast<std::size_t>(c)]});
    }
  for (int h = 0; h < 2; ++h) {
    Half& half = m_half[static_cast<std::size_t>(h)];
    std::vector<int> rows;
    std::vector<int> local(static_cast<std::size_t>(n), -1);
    for (int i = 0; i < n; ++i)
      if (part[static_cast<std::size_t>(i)] == h) {
        local[static_cast<std::size_t>(i)] = static_cast<int>(rows.size());
        rows.push_back(i);
      }
    const int interior = static_cast<int>(rows.size());
    if (interior == 0) throw ComputationError("the graph bisection left a half empty");
    // The interior in its own fill-reducing order, then the separator.
    const std::vector<int> order =
        fill_reducing_ordering(make_lower_gather(lower, local, interior).lower, true);
    half.interior.resize(rows.size());
    for (int k = 0; k < interior; ++k) {
      half.interior[static_cast<std::size_t>(k)] =
          rows[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
      local[static_cast<std::size_t>(half.interior[static_cast<std::size_t>(k)])] = k;
    }
    for (int j = 0; j < ns; ++j)
      local[static_cast<std::size_t>(m_separator[static_cast<std::size_t>(j)])] = interior + j;
    half.gather = make_lower_gather(lower, local, interior + ns);
    half.llt = std::make_unique<SupernodalCholesky>();
    half.llt->analyze_ordered(half.gather.lower);
  }
}

double SchurCholesky::flops() const {
  const double ns = separator_size();
  return m_half[0].llt->cholmod().fl + m_half[1].llt->cholmod().fl + 2.0 * ns * ns * ns +
         ns * ns * ns / 3.0;
}

double SchurCholesky::nonzeros() const {
  const double ns = separator_size();
  return m_half[0].llt->cholmod().lnz + m_half[1].llt->cholmod().lnz + 0.5 * ns * (ns + 1.0);
}

bool SchurCholesky::factorize(const Eigen::SparseMatrix<double>& lower) {
  const int ns = separator_size();
  bool ok[2] = {false, false};
  Eigen::MatrixXd product[2];  // L22 L22' of each half (lower triangle)
  for_both_halves([&](int h) {
    Half& half = m_half[static_cast<std::size_t>(h)];
    half.gather.gather(lower);
    half.llt->factorize(half.gather.lower);
    ok[h] = half.llt->info() == Eigen::Success;
    if (!ok[h]) return;
    half.l22 = trailing_block(*half.llt->factor(), static_cast<int>(half.interior.size()));
    product[h] = Eigen::MatrixXd::Zero(ns, ns);
    product[h].selfadjointView<Eigen::Lower>().rankUpdate(half.l22);
  });
  if (!ok[0] || !ok[1]) return false;
  const SerialOpenMpScope serial;  // Eigen's dense kernels stay on this thread
  Eigen::MatrixXd t = product[0] + product[1];
  const double* values = lower.valuePtr();
  for (const Entry& e : m_separator_entries) t(e.row, e.col) -= values[e.source];
  // t's lower triangle holds T (S's entries sit in H's lower triangle: row >= col there too).
  m_schur.compute(t.selfadjointView<Eigen::Lower>());
  return m_schur.info() == Eigen::Success;
}

Eigen::MatrixXd SchurCholesky::solve(const Eigen::MatrixXd& b) const {
  const int ns = separator_size();
  Eigen::MatrixXd y[2];
  for_both_halves([&](int h) {
    const Half& half = m_half[static_cast<std::size_t>(h)];
    const int interior = static_cast<int>(half.interior.size());
    Eigen::MatrixXd z = Eigen::MatrixXd::Zero(interior + ns, b.cols());
    for (int i = 0; i < interior; ++i) z.row(i) = b.row(half.interior[static_cast<std::size_t>(i)]);
    y[h] = half.llt->solve_triangular(CHOLMOD_L, z);
  });
  Eigen::MatrixXd x(b.rows(), b.cols());
  {
    const SerialOpenMpScope serial;
    Eigen::MatrixXd rhs(ns, b.cols());
    for (int j = 0; j < ns; ++j) rhs.row(j) = b.row(m_separator[static_cast<std::size_t>(j)]);
    for (int h = 0; h < 2; ++h)
      rhs.noalias() += m_half[static_cast<std::size_t>(h)].l22.triangularView<Eigen::Lower>() *
                       y[h].bottomRows(ns);
    const Eigen::MatrixXd xs = m_schur.solve(rhs);
    for (int j = 0; j < ns; ++j) x.row(m_separator[static_cast<std::size_t>(j)]) = xs.row(j);
    for (int h = 0; h < 2; ++h)
      y[h].bottomRows(ns) =
          m_half[static_cast<std::size_t>(h)].l22.triangularView<Eigen::Lower>().transpose() * xs;
  }
  for_both_halves([&](int h) {
    const Half& half = m_half[static_cast<std::size_t>(h)];
    const Eigen::MatrixXd w = half.llt->solve_triangular(CHOLMOD_Lt, y[h]);
    for (std::size_t i = 0; i < half.interior.size(); ++i)
      x.row(half.interior[i]) = w.row(static_cast<Eigen::Index>(i));
  });
  return x;
}

}  // namespace softdrone
