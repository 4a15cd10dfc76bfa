#pragma once
// A uniform grid of axis-aligned boxes for proximity queries (the broad phase of contact between
// bodies): items are inserted with their box, a query visits every item whose box overlaps the
// query point's cell. Cells live in a hash map, so the grid costs memory only where items are.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace softdrone {

class AabbGrid {
 public:
  // CELL: the cell edge (m, > 0); about the size of the boxes or of the query radius.
  explicit AabbGrid(double cell) : m_inverse_cell(1.0 / cell) {}

  void insert(int item, const Eigen::Vector3d& low, const Eigen::Vector3d& high) {
    const Eigen::Vector3i a = cell_of(low), b = cell_of(high);
    for (int i = a.x(); i <= b.x(); ++i)
      for (int j = a.y(); j <= b.y(); ++j)
        for (int k = a.z(); k <= b.z(); ++k) m_cells[key(i, j, k)].push_back(item);
  }
  // The items whose boxes may contain P (every item whose box does is among them, in insertion
  // order; an item may also be listed whose box does not).
  const std::vector<int>& candidates(const Eigen::Vector3d& p) const {
    static const std::vector<int> none;
    const Eigen::Vector3i c = cell_of(p);
    const auto it = m_cells.find(key(c.x(), c.y(), c.z()));
    return it == m_cells.end() ? none : it->second;
  }

 private:
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    return (p * m_inverse_cell).array().floor().cast<int>();
  }
  static std::uint64_t key(int i, int j, int k) {
    // 21 bits per axis: cells of a millimetre or more cover kilometres.
    auto u = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFFull; };
    return u(i) | (u(j) << 21) | (u(k) << 42);
  }

  double m_inverse_cell;
  std::unordered_map<std::uint64_t, std::vector<int>> m_cells;
};

}  // namespace softdrone
