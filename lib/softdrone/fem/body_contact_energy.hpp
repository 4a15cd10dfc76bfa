#pragma once
// Contact between different bodies of a scene (the fingers of a gripper, which meet at full
// closure), as a penalty energy over node-triangle pairs: every boundary node of one body against
// the boundary triangles of the others, with the point-triangle kernel of
// point_triangle_penalty.hpp (the Euclidean distance to the triangle's face, edges or corners;
// margin and stiffness from ContactOptions, h the mean boundary edge length of the bodies).
// Positions are assembled: the nodes of body 0, then body 1, ... (EquilibriumSolver's order).
//
// The pairs are candidates found by a broad phase (a uniform grid) within a radius of each other
// at a given configuration; the set only grows (add_candidates) until cleared, so a Hessian
// pattern built on it holds for a whole solve. Which candidates are active (closer than the
// margin) is decided at every evaluation. A boundary node inside a tet of another body has
// passed through it (the penalty, unsigned, would then push it the wrong way): such a state is
// inadmissible, and the Newton loop's line search never accepts it.
// With 10-node tets only the corner nodes and corner triangles take part.
#include <Eigen/Core>
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "softdrone/fem/contact_options.hpp"
#include "softdrone/fem/element_energy.hpp"
#include "softdrone/mesh_data/tet_mesh.hpp"

namespace softdrone {

// What the contact does at a configuration (for reports and tests).
struct BodyContactState {
  int active_pairs = 0;       // candidate pairs closer than the margin
  double min_distance = 0.0;  // m, smallest distance of an active pair (the margin if none)
  double energy = 0.0;        // J
  int penetrating_nodes = 0;  // boundary nodes inside a tet of another body
  double margin = 0.0;        // m
};

class BodyContactEnergy final : public ElementEnergy {
 public:
  // MESHES: each body's rest mesh (corner tets; nodes in any rigid placement); OFFSETS: the first
  // assembled node of each body, then the total (MESHES.size() + 1 entries). InputError for
  // invalid options or offsets.
  BodyContactEnergy(std::vector<TetMesh> meshes, std::vector<int> offsets, double youngs_modulus,
                    const ContactOptions& options = {});

  int num_elements() const override { return static_cast<int>(m_pairs.size() / 4); }
  // (node, triangle vertex 0, 1, 2), assembled indices
  std::span<const int> element_nodes(int e) const override {
    return {m_pairs.data() + 4 * static_cast<std::size_t>(e), 4};
  }
  double element_eval(int e, const double* x, double* gradient, double* hessian,
                      bool project_psd) const override;

  double margin() const { return m_margin; }        // m
  double stiffness() const { return m_stiffness; }  // k, Pa
  // The broad-phase radius a solve's candidates are gathered with: a few margins and at least a
  // tenth of the mean boundary edge, room for the nodes to move during the solve.
  double candidate_radius() const { return m_radius; }

  // Adds every pair of a boundary node and a boundary triangle of another body that are closer
  // than RADIUS at Y (3 * total nodes) to the candidates; returns whether any was new.
  bool add_candidates(const Eigen::VectorXd& y, double radius);
  void clear_candidates();
  // The candidates closer than the margin at Y, in element order, into ACTIVE.
  void active_elements(const Eigen::VectorXd& y, std::vector<int>& active) const;
  // The pairs of bodies (a < b) of which a boundary node of one is closer than the margin to a
  // boundary triangle of the other at Y (candidate or not), or inside one of its tets: their
  // equilibria are coupled. Sorted.
  std::vector<std::pair<int, int>> touching_bodies(const Eigen::VectorXd& y) const;
  bool touching(const Eigen::VectorXd& y) const { return !touching_bodies(y).empty(); }
  // Boundary nodes inside a tet of another body at Y (0 for an admissible state).
  int penetrating_nodes(const Eigen::VectorXd& y) const;
  BodyContactState state(const Eigen::VectorXd& y) const;
  // Per assembled node, its smallest distance to a boundary triangle of another body where that
  // is below the margin (active candidates), the margin elsewhere (m).
  Eigen::VectorXd contact_gaps(const Eigen::VectorXd& y) const;

 private:
  struct Triangle {
    int body;
    std::array<int, 3> nodes;  // assembled
  };
  // (node, triangle) pairs of different bodies closer than RADIUS at Y, as triangle indices per
  // boundary node (m_nodes order).
  std::vector<std::vector<int>> near_pairs(const Eigen::VectorXd& y, double radius) const;
  // Candidate E's 12 coordinates (node, triangle) at Y into X.
  void pair_coordinates(const Eigen::VectorXd& y, int e, double* x) const;
  // For each boundary node (m_nodes order) the first other body it is inside at Y, or -1.
  std::vector<int> penetrated_bodies(const Eigen::VectorXd& y) const;

  std::vector<TetMesh> m_meshes;
  std::vector<int> m_offsets;
  std::vector<int> m_nodes, m_node_body;  // boundary nodes (assembled) and their bodies
  std::vector<Triangle> m_triangles;
  std::vector<int> m_pairs;                // 4 per candidate
  std::vector<std::vector<int>> m_paired;  // per boundary node: its candidate triangles, sorted
  double m_margin = 0.0, m_stiffness = 0.0, m_radius = 0.0;
};

}  // namespace softdrone
