#pragma once
// Where a soft body's unknowns put the nodes that can touch the world (its surface): the
// world position of contact node i is x_i = c_i + J_i z_S(i), an affine map of a few unknowns
// S(i) of the body's problem. The full FEM (positions in the world frame) maps each node to its
// own three coordinates; a reduced model maps it through its basis rows (a later addition).
#include <Eigen/Core>
#include <vector>

#include "softdrone/fem/fem_model.hpp"

namespace softdrone {

class ContactNodeMap {
 public:
  virtual ~ContactNodeMap() = default;
  virtual int num_nodes() const = 0;
  // x_i at the problem's unknowns Z.
  virtual Eigen::Vector3d position(int i, const Eigen::VectorXd& z) const = 0;
  // The unknowns x_i depends on (ascending) and dx_i/dz on them (3 by their count).
  virtual const std::vector<int>& unknowns(int i) const = 0;
  virtual const Eigen::MatrixXd& jacobian(int i) const = 0;
};

// Node-major world positions (the full FEM): node NODES[i] is unknowns 3 n .. 3 n + 2.
class PositionNodeMap final : public ContactNodeMap {
 public:
  // OFFSET: the first unknown of the body in the problem (several bodies side by side).
  explicit PositionNodeMap(const std::vector<int>& nodes, int offset = 0) { append(nodes, offset); }
  // Adds another body's NODES whose unknowns start at OFFSET.
  void append(const std::vector<int>& nodes, int offset);
  int num_nodes() const override { return static_cast<int>(m_unknowns.size()); }
  Eigen::Vector3d position(int i, const Eigen::VectorXd& z) const override {
    return z.segment<3>(m_unknowns[static_cast<std::size_t>(i)][0]);
  }
  const std::vector<int>& unknowns(int i) const override {
    return m_unknowns[static_cast<std::size_t>(i)];
  }
  const Eigen::MatrixXd& jacobian(int) const override { return m_identity; }

 private:
  std::vector<std::vector<int>> m_unknowns;
  Eigen::MatrixXd m_identity = Eigen::MatrixXd::Identity(3, 3);
};

// The nodes on BODY's boundary: the vertices of its boundary faces and, for 10-node tets, the
// edge nodes of those faces' edges (ascending).
std::vector<int> surface_nodes(const FemBody& body);

}  // namespace softdrone
