#include "softdrone/grasp/grasp_outcome.hpp"

#include <cmath>
#include <cstdio>

namespace softdrone {
namespace {

std::string metres(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f m", value);
  return text;
}

}  // namespace

const char* to_string(GraspOutcome outcome) {
  switch (outcome) {
    case GraspOutcome::success:
      return "success";
    case GraspOutcome::miss:
      return "miss";
    case GraspOutcome::knocked_away:
      return "knocked_away";
    case GraspOutcome::post_grasp_failure:
      return "post_grasp_failure";
  }
  return "unknown";
}

bool GraspCriteria::is_valid(std::string* error) const {
  for (const double v : {lift_m, held_radius_m, knocked_m, stable_error_m})
    if (!(v > 0.0) || !std::isfinite(v)) {
      if (error)
        *error =
            "lift_m, held_radius_m, knocked_m and stable_error_m must be positive and finite (m)";
      return false;
    }
  return true;
  return false;
}

GraspVerdict classify_grasp(const GraspObservations& seen, const GraspCriteria& criteria) {
  const double lift = seen.end.z() - seen.start.z();
  const double sideways = (seen.end - seen.start).head<2>().norm();
  const bool held = seen.end_contacts > 0 && seen.end_axis_distance <= criteria.held_radius_m;
  if (!seen.drone_stable) {
    if (seen.touched)
      return {GraspOutcome::post_grasp_failure,
              "the controller diverged after the fingers touched the object"};
    return {GraspOutcome::miss, "the controller diverged before the fingers reached the object"};
  }
  if (lift >= criteria.lift_m && held)
    return {GraspOutcome::success, "lifted " + metres(lift) + " and held between the fingers"};
  if (seen.max_lift >= criteria.lift_m)
    return {GraspOutcome::post_grasp_failure,
            "lifted " + metres(seen.max_lift) + ", then dropped (" + metres(lift) + " at the end)"};
  if (!seen.touched) return {GraspOutcome::miss, "the fingers never touched the object"};
  if (sideways >= criteria.knocked_m)
    return {GraspOutcome::knocked_away,
            "touched and pushed " + metres(sideways) + " sideways without lifting it"};
  return {GraspOutcome::miss, "touched but not lifted (" + metres(lift) + " at the end)"};
}

}  // namespace softdrone
