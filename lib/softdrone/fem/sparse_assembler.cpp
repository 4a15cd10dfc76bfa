#include "softdrone/fem/sparse_assembler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

SparseAssembler::SparseAssembler(int num_nodes, std::vector<const ElementEnergy*> terms)
    : m_num_nodes(num_nodes) {
  int grad_offset = 0;
  long hess_offset = 0;
  for (const ElementEnergy* term : terms) {
    for (int e = 0; e < term->num_elements(); ++e) {
      const auto nodes = term->element_nodes(e);
      const int size = 3 * static_cast<int>(nodes.size());
      m_elements.push_back(
          {term, e, size, static_cast<int>(m_nodes.size()), grad_offset, hess_offset});
      for (int node : nodes) {
        if (node < 0 || node >= num_nodes)
          throw InputError("element node index " + std::to_string(node) + " outside [0, " +
                           std::to_string(num_nodes) + ")");
        m_nodes.push_back(node);
      }
      grad_offset += size;
      hess_offset += static_cast<long>(size) * size;
      m_max_size = std::max(m_max_size, size);
    }
  }
  m_energy_buffer.resize(m_elements.size());
  m_grad_buffer.resize(static_cast<std::size_t>(grad_offset));
  m_hess_size = hess_offset;
  const int n = num_dofs();

  // Gradient gather lists, by counting sort on the global dof (element order kept).
  m_grad_ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const Element& el : m_elements)
    for (int p = 0; p < el.size; ++p)
      ++m_grad_ptr[static_cast<std::size_t>(
                       3 * m_nodes[static_cast<std::size_t>(el.node_offset + p / 3)] + p % 3) +
                   1];
  for (int r = 0; r < n; ++r)
    m_grad_ptr[static_cast<std::size_t>(r) + 1] += m_grad_ptr[static_cast<std::size_t>(r)];
  m_grad_src.resize(static_cast<std::size_t>(grad_offset));
  {
    std::vector<int> fill(m_grad_ptr.begin(), m_grad_ptr.end() - 1);
    for (const Element& el : m_elements)
      for (int p = 0; p < el.size; ++p) {
        const int r = 3 * m_nodes[static_cast<std::size_t>(el.node_offset + p / 3)] + p % 3;
        m_grad_src[static_cast<std::size_t>(fill[static_cast<std::size_t>(r)]++)] =
            el.grad_offset + p;
      }
  }
}

void SparseAssembler::build_hessian_maps() const {
  if (m_hessian_ready) return;
  m_hessian_ready = true;
  const int n = num_dofs();
  m_hess_buffer.resize(static_cast<std::size_t>(m_hess_size));
  // Hessian: every lower-triangle (row >= col) local entry, bucketed by column, then sorted by
  // row within the column (stable, so contributions keep the element order).
  struct Entry {
    int row;
    long src;
  };
  std::vector<long> col_count(static_cast<std::size_t>(n) + 1, 0);
  auto dof = [&](const Element& el, int p) {
    return 3 * m_nodes[static_cast<std::size_t>(el.node_offset + p / 3)] + p % 3;
  };
  for (const Element& el : m_elements)
    for (int q = 0; q < el.size; ++q)
      for (int p = 0; p < el.size; ++p)
        if (dof(el, p) >= dof(el, q)) ++col_count[static_cast<std::size_t>(dof(el, q)) + 1];
  for (int c = 0; c < n; ++c)
    col_count[static_cast<std::size_t>(c) + 1] += col_count[static_cast<std::size_t>(c)];
  std::vector<Entry> entries(static_cast<std::size_t>(col_count.back()));
  {
    std::vector<long> fill(col_count.begin(), col_count.end() - 1);
    for (const Element& el : m_elements)
      for (int q = 0; q < el.size; ++q)
        for (int p = 0; p < el.size; ++p) {
          const int r = dof(el, p), c = dof(el, q);
          if (r >= c)
            entries[static_cast<std::size_t>(fill[static_cast<std::size_t>(c)]++)] = {
                r, el.hess_offset + p + static_cast<long>(el.size) * q};
        }
  }
  std::vector<int> outer(static_cast<std::size_t>(n) + 1, 0);
  std::vector<int> inner;
  m_hess_ptr.clear();
  m_hess_src.clear();
  m_hess_src.reserve(entries.size());
  for (int c = 0; c < n; ++c) {
    auto first = entries.begin() + col_count[static_cast<std::size_t>(c)];
    auto last = entries.begin() + col_count[static_cast<std::size_t>(c) + 1];
    std::stable_sort(first, last, [](const Entry& a, const Entry& b) { return a.row < b.row; });
    bool has_diagonal = first != last && first->row == c;
    if (!has_diagonal) {  // keep every diagonal entry, for regularisation
      inner.push_back(c);
      m_hess_ptr.push_back(static_cast<long>(m_hess_src.size()));
    }
    for (auto it = first; it != last; ++it) {
      if (it == first || it->row != (it - 1)->row) {
        inner.push_back(it->row);
        m_hess_ptr.push_back(static_cast<long>(m_hess_src.size()));
      }
      m_hess_src.push_back(it->src);
    }
    outer[static_cast<std::size_t>(c) + 1] = static_cast<int>(inner.size());
  }
  m_hess_ptr.push_back(static_cast<long>(m_hess_src.size()));
  m_pattern.resize(n, n);
  m_pattern.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), m_pattern.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), m_pattern.innerIndexPtr());
  std::fill(m_pattern.valuePtr(), m_pattern.valuePtr() + inner.size(), 0.0);
}

double SparseAssembler::evaluate(const Eigen::VectorXd& positions, bool want_gradient,
                                 bool want_hessian, bool project_psd) const {
  if (positions.size() != num_dofs())
    throw InputError("expected " + std::to_string(num_dofs()) + " position coordinates, got " +
                     std::to_string(positions.size()));
  const auto count = static_cast<long>(m_elements.size());
#pragma omp parallel
  {
    std::vector<double> local(static_cast<std::size_t>(m_max_size));
#pragma omp for schedule(static)
    for (long i = 0; i < count; ++i) {
      const Element& el = m_elements[static_cast<std::size_t>(i)];
      for (int p = 0; p < el.size; ++p)
        local[static_cast<std::size_t>(p)] =
            positions[3 * m_nodes[static_cast<std::size_t>(el.node_offset + p / 3)] + p % 3];
      double* g = want_gradient ? m_grad_buffer.data() + el.grad_offset : nullptr;
      double* h = want_hessian ? m_hess_buffer.data() + el.hess_offset : nullptr;
      const double e = el.term->element_eval(el.index, local.data(), g, h, project_psd);
      m_energy_buffer[static_cast<std::size_t>(i)] = e;
      if (!std::isfinite(e)) {  // derivatives are undefined: keep the buffers finite
        if (g) std::fill(g, g + el.size, 0.0);
        if (h) std::fill(h, h + static_cast<long>(el.size) * el.size, 0.0);
      }
    }
  }
  double total = 0.0, magnitude = 0.0;
  for (double e : m_energy_buffer) total += e, magnitude += std::abs(e);  // fixed order
  m_energy_magnitude = magnitude;
  if (std::isnan(total)) return std::numeric_limits<double>::infinity();
  return total;
}

void SparseAssembler::gather_gradient(Eigen::VectorXd& gradient) const {
  const int n = num_dofs();
  gradient.resize(n);
#pragma omp parallel for schedule(static)
  for (int r = 0; r < n; ++r) {
    double sum = 0.0;
    for (int s = m_grad_ptr[static_cast<std::size_t>(r)];
         s < m_grad_ptr[static_cast<std::size_t>(r) + 1]; ++s)
      sum += m_grad_buffer[static_cast<std::size_t>(m_grad_src[static_cast<std::size_t>(s)])];
    gradient[r] = sum;
  }
}

double SparseAssembler::energy(const Eigen::VectorXd& positions) const {
  return evaluate(positions, false, false, false);
}

double SparseAssembler::gradient(const Eigen::VectorXd& positions,
                                 Eigen::VectorXd& gradient) const {
  const double e = evaluate(positions, true, false, false);
  gather_gradient(gradient);
  return e;
}

double SparseAssembler::hessian(const Eigen::VectorXd& positions, bool project_psd,
                                Eigen::SparseMatrix<double>& hessian,
                                Eigen::VectorXd* gradient) const {
  build_hessian_maps();
  const double e = evaluate(positions, gradient != nullptr, true, project_psd);
  if (gradient) gather_gradient(*gradient);
  if (hessian.nonZeros() != m_pattern.nonZeros() || hessian.rows() != m_pattern.rows())
    hessian = m_pattern;
  double* values = hessian.valuePtr();
  const auto nnz = static_cast<long>(m_pattern.nonZeros());
#pragma omp parallel for schedule(static)
  for (long k = 0; k < nnz; ++k) {
    double sum = 0.0;
    for (long s = m_hess_ptr[static_cast<std::size_t>(k)];
         s < m_hess_ptr[static_cast<std::size_t>(k) + 1]; ++s)
      sum += m_hess_buffer[static_cast<std::size_t>(m_hess_src[static_cast<std::size_t>(s)])];
    values[k] = sum;
  }
  return e;
}

}  // namespace softdrone
