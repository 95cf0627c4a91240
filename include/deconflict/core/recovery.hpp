#pragma once
/// @file recovery.hpp
/// Trajectory recovery (section VI, Table 3): the geometric pieces of the three stages.
/// The state machine that strings them together is in guidance.hpp.

#include <deconflict/core/avoidance.hpp>
#include <deconflict/core/plan.hpp>

#include <optional>
#include <span>

namespace deconflict::core {

/// First point where the segment from `from` to `to` enters the sphere of radius r about `centre`, using the
/// vector form of the line-sphere quadratic (A = |d|^2, B = 2 d.(from - centre), C = |from - centre|^2 - r^2).
/// Empty when the segment (parameter in [0, 1]) does not enter it. A start inside the sphere returns `from`.
std::optional<Vec3> segmentSphereEntry(const Vec3& from, const Vec3& to, const Vec3& centre, double radius) noexcept;

/// Stage 1 (bypass): if the straight path to `goal` enters an intruder's r_safe sphere, the ownship heading or
/// elevation that makes V_ab horizontal and perpendicular to (S - P_b) at the entry point S, on the side on
/// which the ownship progresses towards the goal (eq 14, else eq 17). Empty when the path is clear.
struct BypassCommand {
  double heading_rad = 0.0;
  double elevation_rad = 0.0;
  int intruder = -1;
};
std::optional<BypassCommand> bypassCommand(const OwnshipState& own, const Vec3& goal_m,
                                           std::span<const IntruderState> intruders, double r_safe_m,
                                           double climb_max_rad, double dive_max_rad) noexcept;

/// Stage 2 (approach): a planned point is a candidate when it is ahead ((OP - P_a).V_a > 0) and reachable
/// (elevation to it within the limits, and outside both minimum-radius turn circles of radius V_h / turn_rate_max).
bool isReachableGoal(const OwnshipState& own, const Vec3& point_m, double turn_rate_max_rad_s,
                     double climb_max_rad, double dive_max_rad) noexcept;

/// How deep `point` lies inside the nearer of the ownship's two minimum-radius turn circles (horizontally; radius
/// V_h / turn_rate_max, left and right of its heading): > 0 inside (no turn flies through it, a pursuit of it orbits
/// it), <= 0 on or outside both (a turn at it at the maximum rate passes within that depth of it or through it).
double turnCircleDepth(const OwnshipState& own, const Vec3& point_m, double turn_rate_max_rad_s) noexcept;

/// Stage 2: index n >= 0 of the nearest candidate among plan.at(t0 + n t_sam), n = 0..count-1, or -1.
int selectApproachGoal(const OwnshipState& own, const PlannedPath& plan, double t0_s, double t_sam_s, int count,
                       double turn_rate_max_rad_s, double climb_max_rad, double dive_max_rad) noexcept;

}  // namespace deconflict::core
