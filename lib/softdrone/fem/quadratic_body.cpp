#include "softdrone/fem/quadratic_body.hpp"

#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/quadratic_tet_mesh.hpp"

namespace softdrone {

FemBody quadratic_body(const FemBody& linear) {
  if (linear.quadratic_tets.size() > 0) throw InputError("the body already has 10-node tets");
  const QuadraticTetMesh q = quadratic_tet_mesh(linear.mesh);
  FemBody body = linear;
  body.mesh.nodes = q.nodes;
  body.quadratic_tets = q.tets;
  body.pins = with_edge_nodes(q, linear.pins);
  if (linear.frame_nodes.rows() == linear.mesh.nodes.rows())  // the same edge nodes, own frame
    body.frame_nodes = quadratic_nodes(q, linear.frame_nodes);
  return body;
}

}  // namespace softdrone
