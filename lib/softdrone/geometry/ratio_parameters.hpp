#pragma once
// The coordinates of a finger design's ratio parameterization (thesis Fig. 3-2: total length,
// palm width, mount angle, the four segment ratios, the three joint ranges), in which the
// kinematic model of lib/softdrone/metrics gives its Jacobian and the design parameter registry
// its derivatives, for the optimizer's chain rule.
#include <Eigen/Core>

namespace softdrone {

enum RatioParameter : int {
  kRatioLength = 0,
  kRatioPalmWidth,
  kRatioMountAngle,
  kRatioMetacarpal,
  kRatioProximal,
  kRatioMedial,
  kRatioDistal,
  kRatioJoint1Range,
  kRatioJoint2Range,
  kRatioJoint3Range,
  kRatioParameterCount
};

// d(ratio parameters) / d(one design parameter), in the coordinates of RatioParameter.
using RatioColumn = Eigen::Matrix<double, kRatioParameterCount, 1>;

}  // namespace softdrone
