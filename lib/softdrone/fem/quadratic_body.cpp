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
  return body;
}

}  // namespace softdrone
