#include "softdrone/fem/lower_gather.hpp"

#include <algorithm>
#include <utility>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

void LowerGather::gather(const Eigen::SparseMatrix<double>& h_lower) {
  const double* from = h_lower.valuePtr();
  double* to = lower.valuePtr();
  const std::size_t count = source.size();
  for (std::size_t k = 0; k < count; ++k) to[k] = from[source[k]];
}

LowerGather make_lower_gather(const Eigen::SparseMatrix<double>& h_lower,
                              const std::vector<int>& index, int size) {
  if (static_cast<Eigen::Index>(index.size()) != h_lower.rows())
    throw ComputationError("lower gather: index size does not match the matrix");
  struct Entry {
    int row, source;
  };
  // Counting sort by target column, then by row within each column.
  std::vector<int> start(static_cast<std::size_t>(size) + 1, 0);
  auto target = [&](int r, int c) {
    const int i = index[static_cast<std::size_t>(r)], j = index[static_cast<std::size_t>(c)];
    return std::pair<int, int>{std::max(i, j), std::min(i, j)};
  };
  auto kept = [&](int r, int c) {
    return index[static_cast<std::size_t>(r)] >= 0 && index[static_cast<std::size_t>(c)] >= 0;
  };
  const int n = static_cast<int>(h_lower.outerSize());
  const int* outer = h_lower.outerIndexPtr();
  const int* inner = h_lower.innerIndexPtr();
  for (int c = 0; c < n; ++c)
    for (int k = outer[c]; k < outer[c + 1]; ++k)
      if (kept(inner[k], c)) ++start[static_cast<std::size_t>(target(inner[k], c).second) + 1];
  for (int c = 0; c < size; ++c)
    start[static_cast<std::size_t>(c) + 1] += start[static_cast<std::size_t>(c)];
  std::vector<Entry> entries(static_cast<std::size_t>(start.back()));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int c = 0; c < n; ++c)
      for (int k = outer[c]; k < outer[c + 1]; ++k) {
        if (!kept(inner[k], c)) continue;
        const auto [i, j] = target(inner[k], c);
        entries[static_cast<std::size_t>(fill[static_cast<std::size_t>(j)]++)] = {i, k};
      }
  }
  LowerGather g;
  g.lower.resize(size, size);
  g.lower.resizeNonZeros(static_cast<Eigen::Index>(entries.size()));
  g.source.resize(entries.size());
  for (int c = 0; c < size; ++c) {
    std::sort(entries.begin() + start[static_cast<std::size_t>(c)],
              entries.begin() + start[static_cast<std::size_t>(c) + 1],
              [](const Entry& x, const Entry& y) { return x.row < y.row; });
    g.lower.outerIndexPtr()[c] = start[static_cast<std::size_t>(c)];
  }
  g.lower.outerIndexPtr()[size] = start[static_cast<std::size_t>(size)];
  for (std::size_t k = 0; k < entries.size(); ++k) {
    g.lower.innerIndexPtr()[k] = entries[k].row;
    g.source[k] = entries[k].source;
  }
  g.gather(h_lower);
  return g;
}

}  // namespace softdrone
