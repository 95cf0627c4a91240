#pragma once
// The manoeuvre solvers of one ES decision (heading, elevation, combined) and the choice of side (private to
// src/core). Each returns the candidate command that puts every constrained intruder at or beyond A_t, the binding
// one exactly at A_t, or a candidate that is not feasible.
#include "joint_margin.hpp"

namespace deconflict::core::internal {

inline int signOf(double x) noexcept { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }

// A command of one decision, with the sides it turns to and the velocity it flies.
struct Candidate {
  bool feasible = false;
  double heading_rad = 0.0;
  double elevation_rad = 0.0;
  int side_h = 0;
  int side_v = 0;
  Vec3 velocity_mps = Vec3::Zero();  // V_a of the command, whose predicted miss the decision reports
};

// The side of a manoeuvre: the direction of the scanned ownship angle in which the most urgent intruder's cone
// margin falls, i.e. its V_ab leaves the alert cone with the smaller change (section 3.1). An exact tie (exactly
// head-on) turns right, and dives or climbs away from the intruder.
int preferredHeadingSide(const OwnshipState& own, const IntruderState& b, const IntruderAssessment& a) noexcept;
int preferredElevationSide(const OwnshipState& own, const IntruderState& b, const IntruderAssessment& a) noexcept;

// Heading mode: the smallest turn, elevation kept, on the `locked` side when nonzero, else first on `preferred`.
Candidate solveHeading(const Constrained& c, int preferred, int locked) noexcept;
// Elevation mode: the smallest change of elevation inside the limits, heading kept; sides as for heading.
Candidate solveElevation(const Constrained& c, const AvoidanceParams& p, int preferred, int locked) noexcept;
// Combined mode: the closed form of the intruder whose solution clears all the others with the smallest change.
Candidate solveCombined(const Constrained& c, const AvoidanceParams& p) noexcept;

}  // namespace deconflict::core::internal
