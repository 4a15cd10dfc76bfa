// mesh(design, ...): one finger of a design meshed by CGAL (the CLI's `softdrone mesh`), its
// nodes and tets as numpy views of the mesh the Mesh object holds, and its marked node sets.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "interrupt.hpp"
#include "softdrone/geometry/study_design.hpp"
#include "softdrone/io/input_error.hpp"
#include "softdrone/mesh/cgal_finger_mesher.hpp"
#include "softdrone/mesh/mesh_quality.hpp"
#include "softdrone/mesh/quadratic_tet_mesh.hpp"

namespace softdrone::python {
namespace {

// The meshed finger; with element order 2 the 10-node upgrade of the same mesh (the pins then
// include their edge nodes; tendon and fingertip nodes keep their vertex numbers).
struct Mesh {
  FingerMesh finger;
  int element_order = 1;
  Eigen::MatrixXd nodes;  // m, finger frame
  Eigen::MatrixXi tets;   // zero-based, 4 or 10 per tet (VTK_QUADRATIC_TETRA order)
  std::vector<int> pins;
};

Mesh make_mesh(const StudyDesign& design, double edge_length, double facet_distance, bool optimize,
               double sliver_bound_deg, int element_order) {
  if (element_order != 1 && element_order != 2)
    throw InputError("", "element_order", "must be 1 or 2, got " + std::to_string(element_order));
  MeshingOptions options;
  options.edge_length = edge_length;
  options.facet_distance = facet_distance;
  options.optimize = optimize;
  options.sliver_bound_deg = sliver_bound_deg;
  options.validate();
  Mesh m;
  {
    const py::gil_scoped_release release;  // CGAL polls nothing: not interruptible
    m.finger = mesh_finger(design.finger, options);
  }
  m.element_order = element_order;
  if (element_order == 2) {
    QuadraticTetMesh q = quadratic_tet_mesh(m.finger.mesh);
    m.pins = with_edge_nodes(q, m.finger.pins);
    m.nodes = std::move(q.nodes);
    m.tets = std::move(q.tets);
  } else {
    m.pins = m.finger.pins;
    m.nodes = m.finger.mesh.nodes;
    m.tets = m.finger.mesh.tets;
  }
  return m;
}

py::dict quality(const Mesh& m) {
  const MeshQuality q = mesh_quality(m.finger.mesh);
  py::dict out;
  out["nodes"] = q.nodes;
  out["tets"] = q.tets;
  out["volume_m3"] = q.volume;
  out["min_dihedral_deg"] = q.min_dihedral_deg;
  out["max_dihedral_deg"] = q.max_dihedral_deg;
  out["max_radius_edge_ratio"] = q.max_radius_edge_ratio;
  out["min_tet_volume_m3"] = q.min_tet_volume;
  out["tets_below_10_deg"] = q.tets_below_10_deg;
  return out;
}

py::list tendons(const Mesh& m) {
  py::list out;
  for (const MeshedTendon& t : m.finger.tendons) {
    py::dict entry;
    entry["side"] = t.side == TendonSide::flexor ? "flexor" : "extensor";
    entry["lateral"] = t.lateral;
    entry["nodes"] = py::array_t<int>(static_cast<py::ssize_t>(t.nodes.size()), t.nodes.data());
    out.append(entry);
  }
  return out;
}

}  // namespace

void bind_mesh(py::module_& m) {
  py::class_<Mesh>(m, "Mesh", "One finger meshed in its finger frame (m)")
      .def_readonly("element_order", &Mesh::element_order, "1: 4-node tets, 2: 10-node tets")
      .def_property_readonly(
          "nodes", [](const Mesh& self) -> const Eigen::MatrixXd& { return self.nodes; },
          py::return_value_policy::reference_internal, "rest positions (N, 3) float64, m")
      .def_property_readonly(
          "tets", [](const Mesh& self) -> const Eigen::MatrixXi& { return self.tets; },
          py::return_value_policy::reference_internal,
          "node indices (M, 4) or (M, 10) int32, zero-based, positively oriented")
      .def_property_readonly(
          "pins",
          [](const Mesh& self) {
            return py::array_t<int>(static_cast<py::ssize_t>(self.pins.size()), self.pins.data());
          },
          "nodes on the mounting face x = 0, (P,) int32")
      .def_property_readonly(
          "fingertips",
          [](const Mesh& self) {
            const std::vector<int>& f = self.finger.fingertips;
            return py::array_t<int>(static_cast<py::ssize_t>(f.size()), f.data());
          },
          "the fingertip node(s), (F,) int32")
      .def_property_readonly("tendons", &tendons,
                             "per tendon {side, lateral, nodes: int32 tip to base}")
      .def("quality", &quality, "Quality of the linear mesh (as `softdrone mesh --json`)");
  m.def("mesh", &make_mesh, py::arg("design"), py::arg("edge_length_m") = kDefaultEdgeLength,
        py::arg("facet_distance_m") = kDefaultFacetDistance, py::arg("optimize") = true,
        py::arg("sliver_bound_deg") = kDefaultSliverBoundDeg, py::arg("element_order") = 1,
        "Meshes one finger of DESIGN with CGAL (deterministic); ValueError for bad options");
}

}  // namespace softdrone::python
