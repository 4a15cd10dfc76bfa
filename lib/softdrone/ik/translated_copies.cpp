#include "softdrone/ik/translated_copies.hpp"

namespace softdrone::ik {
namespace {

bool same_tendons(const std::vector<Tendon>& a, const std::vector<Tendon>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].nodes != b[i].nodes || a[i].group != b[i].group || a[i].stiffness != b[i].stiffness ||
        a[i].smoothing != b[i].smoothing)
      return false;
  }
  return true;
}

// The translation from A's rest positions to B's, if B is A moved by one (to TOLERANCE).
bool translation_between(const FemBody& a, const FemBody& b, double tolerance,
                         Eigen::Vector3d& offset) {
  if (a.mesh.nodes.rows() != b.mesh.nodes.rows() || a.mesh.tets.rows() != b.mesh.tets.rows() ||
      a.mesh.nodes.rows() == 0 || a.mesh.tets != b.mesh.tets || a.pins != b.pins ||
      a.fingertips != b.fingertips || !same_tendons(a.tendons, b.tendons))
    return false;
  offset = (b.mesh.nodes.row(0) - a.mesh.nodes.row(0)).transpose();
  const double deviation =
      ((b.mesh.nodes - a.mesh.nodes).rowwise() - offset.transpose()).cwiseAbs().maxCoeff();
  return deviation <= tolerance;
}

}  // namespace

std::vector<int> TranslatedCopies::representatives() const {
  std::vector<int> r;
  for (std::size_t b = 0; b < representative.size(); ++b)
    if (representative[b] == static_cast<int>(b)) r.push_back(static_cast<int>(b));
  return r;
}

TranslatedCopies find_translated_copies(const std::vector<FemBody>& bodies, double tolerance_m) {
  TranslatedCopies copies;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    copies.representative.push_back(static_cast<int>(b));
    copies.offset.push_back(Eigen::Vector3d::Zero());
    for (std::size_t r = 0; r < b; ++r) {
      Eigen::Vector3d offset;
      if (copies.representative[r] == static_cast<int>(r) &&
          translation_between(bodies[r], bodies[b], tolerance_m, offset)) {
        copies.representative[b] = static_cast<int>(r);
        copies.offset[b] = offset;
        break;
      }
    }
  }
  return copies;
}

}  // namespace softdrone::ik
