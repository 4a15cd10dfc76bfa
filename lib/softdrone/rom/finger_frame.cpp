#include "softdrone/rom/finger_frame.hpp"

#include "softdrone/io/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace softdrone {
namespace {

// FNV-1a over 64-bit words.
class Fnv1a {
 public:
  void add(std::uint64_t word) {
    for (int b = 0; b < 8; ++b) {
      m_hash ^= (word >> (8 * b)) & 0xffu;
      m_hash *= 0x100000001b3ull;
    }
  }
  void add_int(long long v) { add(static_cast<std::uint64_t>(v)); }
  // Rounded to UNIT so that round-off of a rigid placement and back does not change it.
  void add_real(double v, double unit) { add_int(std::llround(v / unit)); }
  void add_ints(const Eigen::MatrixXi& m) {
    add_int(m.rows());
    add_int(m.cols());
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) add_int(m(i, j));
  }
  void add_ints(const std::vector<int>& v) {
    add_int(static_cast<long long>(v.size()));
    for (int x : v) add_int(x);
  }
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(m_hash));
    return text;
  }

 private:
  std::uint64_t m_hash = 0xcbf29ce484222325ull;
};

}  // namespace

FemBody finger_frame_body(const FemBody& body) {
  FemBody f = body;
  if (body.frame_nodes.rows() == body.mesh.nodes.rows()) {
    f.mesh.nodes = body.frame_nodes;
  } else {
    const Eigen::Isometry3d inverse = body.frame.inverse();
    f.mesh.nodes = (body.mesh.nodes * inverse.linear().transpose()).rowwise() +
                   inverse.translation().transpose();
  }
  f.frame = Eigen::Isometry3d::Identity();
  const std::vector<int> groups = scene_groups(body);
  for (Tendon& t : f.tendons)
    t.group = static_cast<int>(std::find(groups.begin(), groups.end(), t.group) - groups.begin());
  return f;
}

std::vector<int> scene_groups(const FemBody& body) {
  std::vector<int> groups;
  for (const Tendon& t : body.tendons)
    if (std::find(groups.begin(), groups.end(), t.group) == groups.end()) groups.push_back(t.group);
  return groups;
}

std::string body_fingerprint(const FemBody& finger_body, const Material& material,
                             double pin_stiffness, const ContactOptions& self_contact) {
  Fnv1a h;
  const Eigen::MatrixXd& nodes = finger_body.mesh.nodes;
  h.add_int(nodes.rows());
  for (Eigen::Index i = 0; i < nodes.rows(); ++i)
    for (int c = 0; c < 3; ++c) h.add_real(nodes(i, c), 1e-9);
  h.add_ints(finger_body.mesh.tets);
  h.add_ints(finger_body.quadratic_tets);
  h.add_ints(finger_body.pins);
  h.add_int(static_cast<long long>(finger_body.tendons.size()));
  for (const Tendon& t : finger_body.tendons) {
    h.add_ints(t.nodes);
    h.add_real(t.stiffness, 1e-9);
    h.add_real(t.smoothing, 1e-12);
    h.add_int(t.group);
    if (t.anchor_radius > 0.0) h.add_real(t.anchor_radius, 1e-12);  // point attachments: as before
  }
  h.add_int(static_cast<long long>(finger_body.contact_surfaces.size()));
  for (const FacingSurfaces& s : finger_body.contact_surfaces) {
    h.add_ints(s.first);
    h.add_ints(s.second);
  }
  h.add_real(material.youngs_modulus, 1e-6);
  h.add_real(material.poisson_ratio, 1e-12);
  h.add_real(material.density, 1e-9);
  h.add_real(pin_stiffness, 1e-6);
  h.add_int(self_contact.enabled ? 1 : 0);
  h.add_real(self_contact.stiffness_scale, 1e-12);
  h.add_real(self_contact.margin_scale, 1e-12);
  return h.hex();
}

std::string scene_body_fingerprint(const FemScene& scene, std::size_t b) {
  return body_fingerprint(finger_frame_body(scene.bodies.at(b)), scene.material,
                          scene.pin_stiffness, scene.self_contact);
}

void require_trained_finger(const std::string& trained, const std::string& print,
                            const std::string& what) {
  if (print != trained)
    throw InputError("the reduced model was trained on a finger with fingerprint " + trained +
                     ", " + what + " has " + print +
                     " (mesh, material, tendons, pins or contact differ): retrain it");
}

}  // namespace softdrone
