#include "softdrone/mesh/sliver_removal.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "softdrone/mesh/mesh_quality.hpp"
#include "softdrone/mesh/surface_topology.hpp"

namespace softdrone {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kInvalid = -std::numeric_limits<double>::infinity();

// The directions vertex V may move in (columns, orthonormal; none when it must stay) and the
// normals of the planes and lines it must stay on (to remove round-off drift).
struct Freedom {
  Eigen::Matrix3Xd directions;
  std::vector<Eigen::Vector3d> normals;
};

// The distinct outward normals of the boundary faces at each vertex (empty inside).
std::vector<std::vector<Eigen::Vector3d>> boundary_planes(const TetMesh& mesh,
                                                          double coplanar_deg) {
  const TriMesh boundary = boundary_surface(mesh);
  const double same = std::cos(coplanar_deg * kDegree);
  std::vector<std::vector<Eigen::Vector3d>> planes(static_cast<std::size_t>(mesh.nodes.rows()));
  for (Eigen::Index f = 0; f < boundary.faces.rows(); ++f) {
    const Eigen::Vector3d a = mesh.nodes.row(boundary.faces(f, 0)).transpose();
    const Eigen::Vector3d b = mesh.nodes.row(boundary.faces(f, 1)).transpose();
    const Eigen::Vector3d c = mesh.nodes.row(boundary.faces(f, 2)).transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    for (int k = 0; k < 3; ++k) {
      auto& list = planes[static_cast<std::size_t>(boundary.faces(f, k))];
      const bool known =
          std::any_of(list.begin(), list.end(), [&](const auto& m) { return m.dot(n) >= same; });
      if (!known) list.push_back(n);
    }
  }
  return planes;
}

// Whether P lies on LINE (inside its end points) and whether it is one of them.
std::pair<bool, bool> on_line(const Eigen::Vector3d& p, const FeatureLine& line, double tol) {
  const Eigen::Vector3d d = line.to - line.from;
  const double s = std::clamp((p - line.from).dot(d) / d.squaredNorm(), 0.0, 1.0);
  if ((line.from + s * d - p).norm() > tol) return {false, false};
  return {true, (p - line.from).norm() <= tol || (p - line.to).norm() <= tol};
}

// The orthogonal complement of CONSTRAINTS (unit normals) in R^3.
Eigen::Matrix3Xd complement(const std::vector<Eigen::Vector3d>& constraints) {
  if (constraints.empty()) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3Xd n(3, static_cast<Eigen::Index>(constraints.size()));
  for (std::size_t k = 0; k < constraints.size(); ++k)
    n.col(static_cast<Eigen::Index>(k)) = constraints[k];
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(n, Eigen::ComputeFullU);
  const auto& sigma = svd.singularValues();
  Eigen::Index rank = 0;
  while (rank < sigma.size() && sigma[rank] > 1e-3 * sigma[0]) ++rank;
  return svd.matrixU().rightCols(3 - rank);
}

Freedom freedom_of(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& planes,
                   const std::vector<FeatureLine>& lines, double tol) {
  Freedom f{Eigen::Matrix3Xd(3, 0), planes};
  for (const FeatureLine& line : lines) {
    const auto [on, end] = on_line(p, line, tol);
    if (!on) continue;
    if (end) return f;
    // Moving only along the line: its two normals join the planes'.
    const Eigen::Matrix3Xd across = complement({(line.to - line.from).normalized()});
    f.normals.push_back(across.col(0));
    f.normals.push_back(across.col(1));
  }
  f.directions = complement(f.normals);
  return f;
}

// The positions of tet T's corners with vertex V at P.
std::array<Eigen::Vector3d, 4> corners_with(const TetMesh& mesh, int t, int v,
                                            const Eigen::Vector3d& p) {
  std::array<Eigen::Vector3d, 4> x = tet_corners(mesh, t);
  for (int k = 0; k < 4; ++k)
    if (mesh.tets(t, k) == v) x[static_cast<std::size_t>(k)] = p;
  return x;
}

double volume6(const std::array<Eigen::Vector3d, 4>& x) {
  return (x[1] - x[0]).dot((x[2] - x[0]).cross(x[3] - x[0]));
}

double longest_edge(const std::array<Eigen::Vector3d, 4>& x) {
  double longest = 0.0;
  for (std::size_t a = 0; a < 4; ++a)
    for (std::size_t b = a + 1; b < 4; ++b) longest = std::max(longest, (x[a] - x[b]).norm());
  return longest;
}

class SliverRemoval {
 public:
  SliverRemoval(TetMesh& mesh, const std::vector<FeatureLine>& lines, const std::vector<int>& kept,
                const SliverRemovalOptions& options)
      : m_mesh(mesh), m_options(options), m_tets_of(static_cast<std::size_t>(mesh.nodes.rows())) {
    for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t)
      for (int k = 0; k < 4; ++k)
        m_tets_of[static_cast<std::size_t>(mesh.tets(t, k))].push_back(static_cast<int>(t));
    const auto planes = boundary_planes(mesh, options.coplanar_deg);
    m_freedom.reserve(m_tets_of.size());
    for (Eigen::Index v = 0; v < mesh.nodes.rows(); ++v) {
      m_freedom.push_back(freedom_of(mesh.nodes.row(v).transpose(),
                                     planes[static_cast<std::size_t>(v)], lines,
                                     options.tolerance));
    }
    for (const int v : kept) m_freedom[static_cast<std::size_t>(v)].directions.resize(3, 0);
    m_original = mesh.nodes;
  }

  SliverRemovalReport run() {
    SliverRemovalReport report;
    report.min_dihedral_before_deg = tet_min_dihedral_deg(m_mesh).minCoeff();
    // Sweeps over the slivers left, worst first, while they become fewer or the worst of them
    // better by a hundredth of a degree.
    auto bad = slivers();
    report.slivers_before = static_cast<int>(bad.size());
    while (!bad.empty() && report.sweeps < m_options.max_sweeps) {
      ++report.sweeps;
      std::vector<char> visited(static_cast<std::size_t>(m_mesh.nodes.rows()), 0);
      for (const auto& [angle, t] : bad) {
        for (int k = 0; k < 4; ++k) {
          const int v = m_mesh.tets(t, k);
          if (visited[static_cast<std::size_t>(v)]++ == 0) improve_vertex(v);
        }
      }
      auto left = slivers();
      const bool fewer = left.size() < bad.size();
      const bool better = !left.empty() && left.front().first > bad.front().first + 0.01 * kDegree;
      bad = std::move(left);
      if (!fewer && !better) break;
    }
    report.min_dihedral_after_deg = tet_min_dihedral_deg(m_mesh).minCoeff();
    report.slivers_after = static_cast<int>(bad.size());  // the last sweep's count
    for (Eigen::Index v = 0; v < m_mesh.nodes.rows(); ++v)
      if (m_mesh.nodes.row(v) != m_original.row(v)) ++report.moved_vertices;
    return report;
  }

 private:
  // The tets below the target, worst first, with their smallest angle (rad).
  std::vector<std::pair<double, int>> slivers() const {
    std::vector<std::pair<double, int>> bad;
    for (Eigen::Index t = 0; t < m_mesh.tets.rows(); ++t) {
      const double angle = smallest_dihedral_angle(tet_corners(m_mesh, static_cast<int>(t)));
      if (angle < m_options.target_deg * kDegree) bad.emplace_back(angle, static_cast<int>(t));
    }
    std::sort(bad.begin(), bad.end());
    return bad;
  }

  // The smallest dihedral angle of the tets around V with V at P, or any value at most ABOVE
  // once one of them is no better than ABOVE; kInvalid if one would be flat or inverted.
  double local_quality(int v, const Eigen::Vector3d& p, double above) const {
    double worst = std::numeric_limits<double>::infinity();
    for (const int t : m_tets_of[static_cast<std::size_t>(v)]) {
      const auto x = corners_with(m_mesh, t, v, p);
      const double longest = longest_edge(x);
      if (!(volume6(x) > 1e-9 * longest * longest * longest)) return kInvalid;
      worst = std::min(worst, smallest_dihedral_angle(x));
      if (worst <= above) return worst;
    }
    return worst;
  }

  // The pattern's directions in V's free subspace: the axes and the diagonals.
  static std::vector<Eigen::Vector3d> pattern(const Eigen::Matrix3Xd& basis) {
    std::vector<Eigen::Vector3d> out;
    const Eigen::Index k = basis.cols();
    const int combinations = static_cast<int>(std::pow(3, k));
    for (int c = 0; c < combinations; ++c) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      int code = c;
      for (Eigen::Index i = 0; i < k; ++i, code /= 3)
        d += static_cast<double>(code % 3 - 1) * basis.col(i);
      if (d.norm() > 0.0) out.push_back(d.normalized());
    }
    return out;
  }

  // Moves V where the smallest angle around it is largest (compass search from a fifth of its
  // shortest edge down to a hundredth).
  void improve_vertex(int v) {
    const Freedom& freedom = m_freedom[static_cast<std::size_t>(v)];
    if (freedom.directions.cols() == 0) return;
    Eigen::Vector3d p = m_mesh.nodes.row(v).transpose();
    const Eigen::Vector3d start = p;
    double best = local_quality(v, p, kInvalid);
    double shortest = std::numeric_limits<double>::infinity();
    for (const int t : m_tets_of[static_cast<std::size_t>(v)])
      for (int k = 0; k < 4; ++k)
        if (m_mesh.tets(t, k) != v)
          shortest =
              std::min(shortest, (m_mesh.nodes.row(m_mesh.tets(t, k)).transpose() - p).norm());
    const auto directions = pattern(freedom.directions);
    for (double step = 0.2 * shortest; step > 1e-2 * shortest;) {
      double trial_best = best;
      Eigen::Vector3d trial_point = p;
      for (const Eigen::Vector3d& d : directions) {
        Eigen::Vector3d q = p + step * d;
        for (const Eigen::Vector3d& n : freedom.normals) q -= n * n.dot(q - start);
        const double quality = local_quality(v, q, trial_best);
        if (quality > trial_best) {
          trial_best = quality;
          trial_point = q;
        }
      }
      if (trial_best > best + 1e-9) {
        best = trial_best;
        p = trial_point;
      } else {
        step *= 0.5;
      }
    }
    m_mesh.nodes.row(v) = p.transpose();
  }

  TetMesh& m_mesh;
  SliverRemovalOptions m_options;
  std::vector<std::vector<int>> m_tets_of;
  std::vector<Freedom> m_freedom;
  Eigen::MatrixXd m_original;
};

}  // namespace

SliverRemovalReport remove_slivers(TetMesh& mesh, const std::vector<FeatureLine>& lines,
                                   const std::vector<int>& kept,
                                   const SliverRemovalOptions& options) {
  return SliverRemoval(mesh, lines, kept, options).run();
}

}  // namespace softdrone
