#include "softdrone/rom/load_samples.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace softdrone {
namespace {

// The radical inverse of INDEX in BASE (a Halton coordinate in [0, 1)).
double halton(int index, int base) {
  double f = 1.0, r = 0.0;
  for (int i = index; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

}  // namespace

double distance(const LoadSample& a, const LoadSample& b, const RomTrainingBox& box) {
  const Eigen::VectorXd extent = (box.rest_length_max - box.rest_length_min).cwiseMax(1e-3);
  const double g_extent = std::max(box.max_acceleration, 1e-3);
  return std::sqrt((a.lengths - b.lengths).cwiseQuotient(extent).squaredNorm() +
                   (a.g_finger - b.g_finger).squaredNorm() / (g_extent * g_extent));
}

// Bases 2, 3 for the first two lengths (13, 17 for more), 5, 7, 11 for the acceleration.
LoadSample halton_sample(int index, const RomTrainingBox& box,
                         const std::vector<Eigen::Matrix3d>& frames) {
  static constexpr int kBases[] = {2, 3, 13, 17, 5, 7, 11};
  const Eigen::Index t = box.rest_length_min.size();
  LoadSample s;
  s.lengths.resize(t);
  for (Eigen::Index k = 0; k < t; ++k)
    s.lengths[k] = box.rest_length_min[k] + halton(index, kBases[std::min<Eigen::Index>(k, 3)]) *
                                                (box.rest_length_max[k] - box.rest_length_min[k]);
  const double radius = box.max_acceleration * std::cbrt(halton(index, 5));
  const double z = 2.0 * halton(index, 7) - 1.0;
  const double phi = 2.0 * std::numbers::pi * halton(index, 11);
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  s.g_base = box.gravity + radius * Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z);
  s.g_finger = frames[static_cast<std::size_t>(index) % frames.size()].transpose() * s.g_base;
  return s;
}

std::vector<LoadSample> corner_samples(const RomTrainingBox& box, const Eigen::Matrix3d& frame) {
  const auto t = static_cast<int>(box.rest_length_min.size());
  std::vector<LoadSample> corners;
  for (int mask = 0; mask < (1 << t); ++mask) {
    LoadSample s;
    s.lengths.resize(t);
    for (int k = 0; k < t; ++k)
      s.lengths[k] = (mask >> k) & 1 ? box.rest_length_max[k] : box.rest_length_min[k];
    s.g_base = box.gravity;
    s.g_finger = frame.transpose() * s.g_base;
    corners.push_back(s);
  }
  return corners;
}

}  // namespace softdrone
