#pragma once
// Self-contact between facing surfaces of one body (the two cut faces of each finger joint
// cutout, lib/softdrone/mesh/cutout_faces.hpp), as a penalty energy: without it the faces of a
// closing joint pass through each other and the tets between them invert (docs/fem.md
// "Self-contact").
//
// Elements are node-triangle pairs: every node of one surface against every triangle of the
// facing one, and vice versa. FemModel assembles only the active ones (active_elements,
// lib/softdrone/fem/active_set_assembly.hpp). With d the signed distance of the node from the
// deformed triangle's plane (positive on the outward side, i.e. in the gap) and lambda_i the
// barycentric coordinates of its projection onto that plane,
//   E = k/3 max(0, margin - d)^3 * S(lambda_0) S(lambda_1) S(lambda_2),
// where S is the C2 smoothstep from 0 at lambda = -beta to 1 at +beta (S(l) + S(-l) = 1, so
// neighbouring triangles share an edge seamlessly). E is C2 in the positions, zero while the
// node is farther than margin from the plane or its projection is outside the triangle (by more
// than beta), and it keeps repelling when the node has passed the plane (d < 0). Which pairs
// are active is decided by every evaluation from the configuration it is given; the pair list
// itself is fixed (so the Hessian pattern is), so any node of a face can meet any triangle of
// the facing one.
//
// Scales: ContactOptions (contact_options.hpp), with h the mean edge length of the contact
// triangles.
#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "softdrone/fem/contact_options.hpp"
#include "softdrone/fem/element_energy.hpp"
#include "softdrone/mesh/cutout_faces.hpp"

namespace softdrone {

// What the contact does at a configuration (for reports and tests).
struct SelfContactState {
  int active_pairs = 0;       // pairs with nonzero energy
  double min_distance = 0.0;  // m, smallest signed distance d of an active pair (margin if none)
  double energy = 0.0;        // J
};

class SelfContactEnergy final : public ElementEnergy {
 public:
  // REST_NODES: #nodes by 3 rest positions (m, any rigid placement); SURFACES: the facing
  // surface pairs; YOUNGS_MODULUS in Pa. Pairs whose node is a vertex of the triangle or lies
  // closer than 2 margins to the triangle's plane at rest (near a cutout apex, where the faces
  // meet in the material) are left out, so the energy is zero at rest. InputError for invalid
  // options or node indices.
  SelfContactEnergy(const Eigen::MatrixXd& rest_nodes, const std::vector<FacingSurfaces>& surfaces,
                    double youngs_modulus, const ContactOptions& options = {});

  int num_elements() const override { return static_cast<int>(m_pairs.size() / 4); }
  // (node, triangle vertex 0, 1, 2)
  std::span<const int> element_nodes(int e) const override {
    return {m_pairs.data() + 4 * static_cast<std::size_t>(e), 4};
  }
  double element_eval(int e, const double* x, double* gradient, double* hessian,
                      bool project_psd) const override;

  double margin() const { return m_margin; }        // m
  double stiffness() const { return m_stiffness; }  // k, Pa
  double edge_length() const { return m_edge_length; }
  // The pairs with nonzero energy at global positions Y (3 #nodes, node-major), in element
  // order, into ACTIVE (a cheap test per pair: the distance and barycentric coordinates).
  void active_elements(const Eigen::VectorXd& y, std::vector<int>& active) const;
  // The same test over CANDIDATES only (pair indices, ascending).
  void active_elements(const Eigen::VectorXd& y, std::span<const int> candidates,
                       std::vector<int>& active) const;
  // The pairs whose node may be within DISTANCE of its triangle at Y (a bound: |p - c| - R <=
  // DISTANCE, c the triangle's centroid, R its largest vertex distance from c) or lies behind
  // its plane, ascending. A pair left out is inactive while no node moves more than
  // (DISTANCE - margin) / 2: the node-triangle distance changes by at most twice that, and an
  // active pair's node is within margin + a tenth of an edge of its triangle (the barycentric
  // blend), or behind it, which a node on the outward side cannot reach without coming near.
  void near_pairs(const Eigen::VectorXd& y, double distance, std::vector<int>& near) const;
  SelfContactState state(const Eigen::VectorXd& y) const;

  // Width of the barycentric blend (beta above).
  static constexpr double kBlend = 0.1;

 private:
  bool pair_active(int e, const Eigen::VectorXd& y) const;
  std::vector<int> m_pairs;  // 4 per element
  double m_margin = 0.0;
  double m_stiffness = 0.0;
  double m_edge_length = 0.0;
};

}  // namespace softdrone
