#include "softdrone/ik/translated_copies.hpp"

#include "softdrone/fem/translated_twins.hpp"

namespace softdrone::ik {

std::vector<int> TranslatedCopies::representatives() const {
  std::vector<int> r;
  for (std::size_t b = 0; b < representative.size(); ++b)
    if (representative[b] == static_cast<int>(b)) r.push_back(static_cast<int>(b));
  return r;
}

TranslatedCopies find_translated_copies(const std::vector<FemBody>& bodies) {
  TranslatedCopies copies;
  const std::vector<int> twins = translated_twins(bodies);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto r = static_cast<std::size_t>(twins[b] < 0 ? static_cast<int>(b) : twins[b]);
    copies.representative.push_back(static_cast<int>(r));
    copies.offset.push_back(rest_translation(bodies[b], bodies[r]));
  }
  return copies;
}

}  // namespace softdrone::ik
