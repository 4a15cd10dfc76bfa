#include "softdrone/fem/active_set_assembly.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

Eigen::SparseMatrix<double> pattern_with_couplings(const Eigen::SparseMatrix<double>& base,
                                                   std::span<const std::span<const int>> node_sets,
                                                   std::vector<int>& base_to_union) {
  const auto n = static_cast<int>(base.rows());
  // Column lists of the union: the base entries, then the term's couplings (row >= col).
  std::vector<std::vector<int>> columns(static_cast<std::size_t>(n));
  for (int c = 0; c < n; ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(base, c); it; ++it)
      columns[static_cast<std::size_t>(c)].push_back(static_cast<int>(it.row()));
  for (const std::span<const int> nodes : node_sets) {
    for (int a : nodes)
      for (int b : nodes)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            const int r = 3 * a + i, c = 3 * b + j;
            if (r < 0 || r >= n || c < 0 || c >= n)
              throw InputError("element node index outside the mesh");
            if (r >= c) columns[static_cast<std::size_t>(c)].push_back(r);
          }
  }
  std::vector<int> outer(static_cast<std::size_t>(n) + 1, 0), inner;
  for (int c = 0; c < n; ++c) {
    auto& rows = columns[static_cast<std::size_t>(c)];
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    inner.insert(inner.end(), rows.begin(), rows.end());
    outer[static_cast<std::size_t>(c) + 1] = static_cast<int>(inner.size());
  }
  Eigen::SparseMatrix<double> out(n, n);
  out.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), out.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), out.innerIndexPtr());
  std::fill(out.valuePtr(), out.valuePtr() + inner.size(), 0.0);
  base_to_union.resize(static_cast<std::size_t>(base.nonZeros()));
  for (int c = 0; c < n; ++c) {
    const int* first = out.innerIndexPtr() + outer[static_cast<std::size_t>(c)];
    const int* last = out.innerIndexPtr() + outer[static_cast<std::size_t>(c) + 1];
    for (Eigen::Index k = base.outerIndexPtr()[c]; k < base.outerIndexPtr()[c + 1]; ++k)
      base_to_union[static_cast<std::size_t>(k)] = static_cast<int>(
          std::lower_bound(first, last, base.innerIndexPtr()[k]) - out.innerIndexPtr());
  }
  return out;
}

std::vector<std::span<const int>> element_node_sets(const ElementEnergy& term) {
  std::vector<std::span<const int>> sets;
  sets.reserve(static_cast<std::size_t>(term.num_elements()));
  for (int e = 0; e < term.num_elements(); ++e) sets.push_back(term.element_nodes(e));
  return sets;
}

void add_element_gradient(std::span<const int> nodes, const double* local,
                          Eigen::VectorXd& gradient) {
  const auto size = static_cast<std::size_t>(3 * nodes.size());
  for (std::size_t p = 0; p < size; ++p)
    gradient[3 * nodes[p / 3] + static_cast<int>(p % 3)] += local[p];
}

void add_element_hessian(std::span<const int> nodes, const double* local,
                         Eigen::SparseMatrix<double>& hessian) {
  const auto size = static_cast<int>(3 * nodes.size());
  auto dof = [&](int p) { return 3 * nodes[static_cast<std::size_t>(p / 3)] + p % 3; };
  for (int q = 0; q < size; ++q) {
    const int c = dof(q);
    const int* first = hessian.innerIndexPtr() + hessian.outerIndexPtr()[c];
    const int* last = hessian.innerIndexPtr() + hessian.outerIndexPtr()[c + 1];
    for (int p = 0; p < size; ++p) {
      const int r = dof(p);
      if (r < c) continue;
      const int* at = std::lower_bound(first, last, r);
      if (at == last || *at != r)
        throw ComputationError("active-set assembly: coupling missing from the pattern");
      hessian.valuePtr()[at - hessian.innerIndexPtr()] +=
          local[static_cast<std::size_t>(p) +
                static_cast<std::size_t>(size) * static_cast<std::size_t>(q)];
    }
  }
}

double add_elements(const ElementEnergy& term, std::span<const int> elements,
                    const Eigen::VectorXd& positions, Eigen::VectorXd* gradient,
                    Eigen::SparseMatrix<double>* hessian, bool project_psd, double* magnitude) {
  double total = 0.0, abs_total = 0.0;
  std::vector<double> x, g, h;
  for (int e : elements) {
    const auto nodes = term.element_nodes(e);
    const auto size = static_cast<int>(3 * nodes.size());
    x.resize(static_cast<std::size_t>(size));
    g.resize(static_cast<std::size_t>(size));
    h.resize(static_cast<std::size_t>(size) * static_cast<std::size_t>(size));
    for (int p = 0; p < size; ++p)
      x[static_cast<std::size_t>(p)] =
          positions[3 * nodes[static_cast<std::size_t>(p / 3)] + p % 3];
    const double energy = term.element_eval(e, x.data(), gradient ? g.data() : nullptr,
                                            hessian ? h.data() : nullptr, project_psd);
    total += energy;
    abs_total += std::abs(energy);
    if (!std::isfinite(energy)) continue;  // derivatives undefined; the total says so
    if (gradient) add_element_gradient(nodes, g.data(), *gradient);
    if (hessian) add_element_hessian(nodes, h.data(), *hessian);
  }
  if (magnitude) *magnitude = abs_total;
  return std::isnan(total) ? std::numeric_limits<double>::infinity() : total;
}

}  // namespace softdrone
