#pragma once
// Bodies of a scene that are exact translated copies of an earlier body. Fingers on the same
// palm edge are the same finger mesh shifted along y (Sec. 3.1: they are also coupled to the
// same rest lengths), so their equilibria are the same up to that shift: the energy (6.2) is
// invariant when positions and pin points move together by R t, and gravity adds only the
// constant m g.(R t). Solving one representative per class is exact, not an approximation.
#include <Eigen/Core>
#include <vector>

#include "softdrone/fem/fem_model.hpp"

namespace softdrone::ik {

struct TranslatedCopies {
  // For every body: the index of its representative (itself when it is not a copy) ...
  std::vector<int> representative;
  // ... and the base-frame translation from the representative's rest positions to its own (m).
  std::vector<Eigen::Vector3d> offset;
  // The representatives in increasing order.
  std::vector<int> representatives() const;
};

// Body b is a copy of an earlier body r when fem's translated_twins says so (tets, pins,
// fingertips, tendons with their anchors, contact surfaces and frame rotation identical, every
// rest position r's moved by one translation).
TranslatedCopies find_translated_copies(const std::vector<FemBody>& bodies);

}  // namespace softdrone::ik
