#include "softdrone/fem/translated_twins.hpp"

#include <algorithm>

namespace softdrone {
namespace {

bool same_tendons(const std::vector<Tendon>& a, const std::vector<Tendon>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const Tendon& s, const Tendon& t) {
    return s.nodes == t.nodes && s.stiffness == t.stiffness && s.smoothing == t.smoothing &&
           s.group == t.group && s.anchor_radius == t.anchor_radius;
  });
}

bool same_surfaces(const std::vector<FacingSurfaces>& a, const std::vector<FacingSurfaces>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const FacingSurfaces& s, const FacingSurfaces& t) {
                      return s.first.rows() == t.first.rows() && s.first == t.first &&
                             s.second.rows() == t.second.rows() && s.second == t.second;
                    });
}

bool same_matrix(const Eigen::MatrixXi& a, const Eigen::MatrixXi& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

// Whether COPY's rest positions are TWIN's moved by one translation (to 1e-12 of the extent).
bool translated(const FemBody& copy, const FemBody& twin) {
  const Eigen::MatrixXd &x = copy.mesh.nodes, &x_twin = twin.mesh.nodes;
  if (x.rows() != x_twin.rows() || x.rows() == 0) return false;
  const Eigen::RowVector3d shift = rest_translation(copy, twin).transpose();
  const double extent = (x_twin.colwise().maxCoeff() - x_twin.colwise().minCoeff()).norm();
  return ((x - x_twin).rowwise() - shift).cwiseAbs().maxCoeff() <= 1e-12 * extent;
}

bool translated_copy(const FemBody& copy, const FemBody& twin) {
  return same_matrix(copy.mesh.tets, twin.mesh.tets) &&
         same_matrix(copy.quadratic_tets, twin.quadratic_tets) && copy.pins == twin.pins &&
         copy.fingertips == twin.fingertips && same_tendons(copy.tendons, twin.tendons) &&
         same_surfaces(copy.contact_surfaces, twin.contact_surfaces) &&
         copy.frame.linear() == twin.frame.linear() && translated(copy, twin);
}

}  // namespace

Eigen::Vector3d rest_translation(const FemBody& copy, const FemBody& twin) {
  return (copy.mesh.nodes.row(0) - twin.mesh.nodes.row(0)).transpose();
}

std::vector<int> translated_twins(const std::vector<FemBody>& bodies) {
  std::vector<int> twins(bodies.size(), -1);
  for (std::size_t b = 1; b < bodies.size(); ++b)
    for (std::size_t a = 0; a < b; ++a)
      if (twins[a] < 0 && translated_copy(bodies[b], bodies[a])) {
        twins[b] = static_cast<int>(a);
        break;
      }
  return twins;
}

}  // namespace softdrone
