#pragma once
// Where a soft body's unknowns put the nodes that can touch the world (its surface): the
// world position of contact node i is x_i = c_i + J_i z_S(i), an affine map of a few unknowns
// S(i) of the body's problem. The full FEM (positions in the world frame) maps each node to its
// own three coordinates; a reduced model maps it through its basis rows (a later addition).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <utility>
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
  // An upper bound on |x_i(Z) - x_i(Z_REF)| over every node (m), valid while frame_version()
  // stays what it was at Z_REF (the contact loops skip nodes that cannot have come near).
  virtual double motion_bound(const Eigen::VectorXd& z, const Eigen::VectorXd& z_ref) const = 0;
  // Changes whenever the map itself moves (a reduced finger's frame).
  virtual long frame_version() const { return 0; }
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
  // Exact: the largest node displacement.
  double motion_bound(const Eigen::VectorXd& z, const Eigen::VectorXd& z_ref) const override;

 private:
  std::vector<std::vector<int>> m_unknowns;
  Eigen::MatrixXd m_identity = Eigen::MatrixXd::Identity(3, 3);
};

// A reduced finger's contact nodes: x_i = T (x_n + Phi_n q), n = NODES[i], x the finger-frame
// rest positions, Phi the basis (3N by r), q the unknowns OFFSET .. OFFSET + r - 1 and T the
// finger frame in the world (set_frame, before each step: dx_i/dq = R Phi_n).
class ReducedNodeMap final : public ContactNodeMap {
 public:
  ReducedNodeMap(const std::vector<int>& nodes, const Eigen::VectorXd& rest,
                 const Eigen::MatrixXd& basis, int offset);
  void set_frame(const Eigen::Isometry3d& world_from_finger);
  int num_nodes() const override { return static_cast<int>(m_rest.size()); }
  Eigen::Vector3d position(int i, const Eigen::VectorXd& z) const override;
  const std::vector<int>& unknowns(int) const override { return m_unknowns; }
  const Eigen::MatrixXd& jacobian(int i) const override {
    return m_jacobians[static_cast<std::size_t>(i)];
  }
  // rho |q - q_ref|, rho the largest Frobenius norm of a node's rows Phi_n (T is rigid).
  double motion_bound(const Eigen::VectorXd& z, const Eigen::VectorXd& z_ref) const override;
  long frame_version() const override { return m_frame_version; }

 private:
  std::vector<Eigen::Vector3d> m_rest;                           // x_n, finger frame
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> m_rows;  // Phi_n (3 by r)
  std::vector<Eigen::MatrixXd> m_jacobians;                      // R Phi_n
  std::vector<int> m_unknowns;
  Eigen::Isometry3d m_frame = Eigen::Isometry3d::Identity();
  double m_rho = 0.0;
  long m_frame_version = 0;
};

// Several maps' nodes as one list (the fingers of a gripper), in the order given.
class CombinedNodeMap final : public ContactNodeMap {
 public:
  // MAPS must outlive this.
  explicit CombinedNodeMap(std::vector<const ContactNodeMap*> maps);
  int num_nodes() const override { return static_cast<int>(m_index.size()); }
  Eigen::Vector3d position(int i, const Eigen::VectorXd& z) const override {
    const auto& [m, j] = m_index[static_cast<std::size_t>(i)];
    return m_maps[static_cast<std::size_t>(m)]->position(j, z);
  }
  const std::vector<int>& unknowns(int i) const override {
    const auto& [m, j] = m_index[static_cast<std::size_t>(i)];
    return m_maps[static_cast<std::size_t>(m)]->unknowns(j);
  }
  const Eigen::MatrixXd& jacobian(int i) const override {
    const auto& [m, j] = m_index[static_cast<std::size_t>(i)];
    return m_maps[static_cast<std::size_t>(m)]->jacobian(j);
  }
  double motion_bound(const Eigen::VectorXd& z, const Eigen::VectorXd& z_ref) const override;
  long frame_version() const override;

 private:
  std::vector<const ContactNodeMap*> m_maps;
  std::vector<std::pair<int, int>> m_index;  // (map, its node) per node
};

// The nodes on BODY's boundary: the vertices of its boundary faces and, for 10-node tets, the
// edge nodes of those faces' edges (ascending).
std::vector<int> surface_nodes(const FemBody& body);

}  // namespace softdrone
