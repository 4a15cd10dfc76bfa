#include "softdrone/control/fem_gripper_nodes.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace softdrone {

Eigen::VectorXd lumped_node_masses(const FemBody& body, double density) {
  const Eigen::MatrixXd& x = body.mesh.nodes;
  Eigen::VectorXd m = Eigen::VectorXd::Zero(x.rows());
  for (Eigen::Index e = 0; e < body.mesh.tets.rows(); ++e) {
    const Eigen::Vector3d a = x.row(body.mesh.tets(e, 0)).transpose();
    Eigen::Matrix3d d;
    for (int k = 0; k < 3; ++k) d.col(k) = x.row(body.mesh.tets(e, k + 1)).transpose() - a;
    const double v = std::abs(d.determinant()) / 6.0;
    for (int k = 0; k < 4; ++k) m(body.mesh.tets(e, k)) += density * v / 4.0;
  }
  return m;
}

Eigen::VectorXd lumped_node_masses(const FemScene& scene) {
  Eigen::Index n = 0;
  for (const FemBody& b : scene.bodies) n += b.mesh.nodes.rows();
  Eigen::VectorXd m(n);
  Eigen::Index offset = 0;
  for (const FemBody& b : scene.bodies) {
    m.segment(offset, b.mesh.nodes.rows()) = lumped_node_masses(b, scene.material.density);
    offset += b.mesh.nodes.rows();
  }
  return m;
}

Eigen::MatrixXd rest_node_positions(const FemScene& scene) {
  Eigen::Index n = 0;
  for (const FemBody& b : scene.bodies) n += b.mesh.nodes.rows();
  Eigen::MatrixXd x(n, 3);
  Eigen::Index offset = 0;
  for (const FemBody& b : scene.bodies) {
    x.middleRows(offset, b.mesh.nodes.rows()) = b.mesh.nodes;
    offset += b.mesh.nodes.rows();
  }
  return x;
}

}  // namespace softdrone
