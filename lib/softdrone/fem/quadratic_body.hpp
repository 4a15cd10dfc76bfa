#pragma once
// Element order 2 for a body: its linear tets upgraded to 10-node tets (one node per edge, at
// the midpoint; mesh/quadratic_tet_mesh.hpp), what FemModel then integrates with
// NeoHookeanP2Energy and the consistent gravity load.
#include "softdrone/fem/fem_model.hpp"

namespace softdrone {

// LINEAR with mesh.nodes = vertices then edge nodes (vertex indices unchanged), mesh.tets the
// corner tets (unchanged), quadratic_tets set (#tets by 10, VTK_QUADRATIC_TETRA order). Pins
// gain every edge node whose two end vertices are pinned (the edge lies on the pinned face /
// in the pinned set). Tendon via points and fingertips are vertices and stay as they are: a
// tendon is a polyline through its via points, whatever the element order.
// @pre LINEAR.quadratic_tets is empty (InputError otherwise).
FemBody quadratic_body(const FemBody& linear);

}  // namespace softdrone
