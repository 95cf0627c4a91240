#pragma once
/// @file plan.hpp
/// A planned path: the nominal motion from an initial state at constant speed, heading rate and climb
/// angle, i.e. a helix about a vertical axis, or a straight line when the heading rate is zero. Or a recorded
/// path (e.g. the ownship of a DAIDALUS .daa file): timed records followed along the curve of recorded.hpp. Or a
/// waypoint route: straight legs from the start through 3-D waypoints at one speed, the plan's velocity turning at
/// each waypoint at once (the tracking law, returnVelocity, pulls the aircraft onto the next leg within its limits);
/// before the start and past the last waypoint the route goes on along its first and last leg.

#include <deconflict/recorded.hpp>
#include <deconflict/types.hpp>

#include <memory>
#include <span>
#include <vector>

namespace deconflict::core {

struct PlanSample {
  Vec3 position_m;
  Vec3 velocity_mps;
  double heading_rad = 0.0;
  double elevation_rad = 0.0;
};

/// One step of dt along a helix whose horizontal velocity turns at w (vertical speed constant), its trigonometry
/// computed once: apply() moves a position by the chord V_h dt sinc(w dt / 2) along the heading turned by w dt / 2
/// and turns the velocity by w dt. One formula for the helix and the line (sinc's series below |u| = 1e-4, where it
/// is exact).
class HelixStep {
 public:
  HelixStep(double turn_rate_rad_s, double dt_s) noexcept;
  void apply(Vec3& position_m, Vec3& velocity_mps) const noexcept;

 private:
  double ch_, sh_, c_, s_, k_, dt_;
};
/// The displacement over dt along that helix from a start velocity.
Vec3 helixDisplacement(const Vec3& velocity_mps, double turn_rate_rad_s, double dt_s) noexcept;
/// `velocity` turned about the vertical by `angle` (v_z kept).
Vec3 turnedHorizontally(const Vec3& velocity_mps, double angle_rad) noexcept;
/// Positions and velocities of that helix at k ds from (p0, v0), k = 0 .. positions.size() - 1: one HelixStep
/// applied over and over.
void sampleHelix(const Vec3& p0_m, const Vec3& v0_mps, double turn_rate_rad_s, double ds_s, std::span<Vec3> positions,
                 std::span<Vec3> velocities) noexcept;

class PlannedPath {
 public:
  PlannedPath() = default;
  /// Throws PreconditionError on non-finite input or zero speed.
  PlannedPath(const Vec3& position_m, const Vec3& velocity_mps, double heading_rate_rad_s);
  /// A recorded path; plan time is the records' time. Throws PreconditionError on records validateRecords
  /// refuses or a record of zero speed. Copies of the path share the records.
  explicit PlannedPath(std::vector<TimedState> records);
  /// A waypoint route from `start_m` through `waypoints_m` (at least one) at `speed_mps`, plan time 0 at the start.
  /// Throws PreconditionError naming waypoints_m[k] on a non-finite or out-of-bounds waypoint or one that repeats
  /// the point before it, and on a speed that is not finite and > 0. Copies share the legs.
  static PlannedPath route(const Vec3& start_m, std::vector<Vec3> waypoints_m, double speed_mps);

  /// The planned state at plan time t (seconds from the start); closed form, any t. No allocation.
  PlanSample at(double t_s) const noexcept;
  /// at(t).position_m, without the velocity's trigonometry. No allocation.
  Vec3 positionAt(double t_s) const noexcept;
  /// at(t_s).elevation_rad, the same bits, without the rest of the sample (a constant for the helix).
  double elevationAt(double t_s) const noexcept;

  /// The planned positions and velocities at t0 + k ds, k = 0 .. positions.size() - 1 (both spans the same size):
  /// at() at every node, the helix by a rotation recurrence (no trigonometry per node; it agrees with at() to a few
  /// ulps per node). No allocation.
  void sample(double t0_s, double ds_s, std::span<Vec3> positions, std::span<Vec3> velocities) const noexcept;

  /// The plan time of the point abeam `position` ((P(t) - p) . V(t) = 0) nearest `t_guess` along the path, to a
  /// nanosecond, in at most `steps` iterations (`t_guess` itself for steps <= 0). A line: one step, exact. A helix:
  /// Newton's iteration on (P(t) - p) . V(t) in closed form (one sincos per iteration; from a guess of a few
  /// hundredths of a second, as a flight's next node is, one iteration), its slope replaced by |V|^2 where the
  /// point is nearly a turn radius inside the turn. A recorded path: Gauss-Newton steps t -= abeamStep(at(t), p),
  /// stopping once a step is below 1 ns. No allocation.
  double abeamTime(const Vec3& position_m, double t_guess_s, int steps = 1) const noexcept;
  /// One of abeamTime's steps from g = at(t): the plan time t - abeamStep(g, position) (for a caller that has g).
  static double abeamStep(const PlanSample& g, const Vec3& position_m) noexcept;

  /// The velocity that flies the plan and pulls back onto it: v_plan(t + t_sam) + k (p_plan(t) - p). On the plan
  /// it is the planned velocity one sample ahead, which the ideal-response model then flies exactly; off it the
  /// position error decays with a time constant of about 1 / k. Used by ES's nominal flight and the baselines.
  Vec3 returnVelocity(double t_s, double t_sam_s, const Vec3& position_m, double gain_1_s) const noexcept;
  /// The same from here = at(t) and ahead = at(t + t_sam) (for a caller that has them).
  static Vec3 returnVelocity(const PlanSample& here, const PlanSample& ahead, const Vec3& position_m,
                             double gain_1_s) noexcept;

  /// The planned heading rate: the helix's constant rate; for a recorded path, the rate at its first record
  /// (callers that fly a recorded path for long want headingRateAt).
  double headingRate() const noexcept { return heading_rate_; }
  /// The planned heading rate at plan time t: headingRate() for the helix, the local rate of a recorded path.
  double headingRateAt(double t_s) const noexcept;
  /// The planned speed: the helix's constant speed; for a recorded path, the speed of its first record (the
  /// speed the ownship starts at and, under ES, keeps).
  double speed() const noexcept { return speed_; }
  /// True for a recorded path.
  bool recorded() const noexcept { return records_ != nullptr; }
  /// True for a waypoint route; then its last waypoint and the plan time it is reached at.
  bool isRoute() const noexcept { return route_ != nullptr; }
  Vec3 routeEnd() const noexcept;
  double routeDuration() const noexcept;

 private:
  Vec3 p0_ = Vec3::Zero();
  double speed_ = 1.0;
  double heading0_ = 0.0;
  double elevation_ = 0.0;
  double heading_rate_ = 0.0;
  // The trigonometry at() would otherwise repeat on every call (the same values it computes): the speed's
  // components, and a line's heading.
  double horizontal_speed_ = 1.0, vertical_speed_ = 0.0;
  double cos_heading0_ = 1.0, sin_heading0_ = 0.0, wrapped_heading0_ = 0.0;
  Vec3 velocity0_ = Vec3::UnitX();
  // A helix's axis (horizontal position) and signed turn radius V_h / w, for abeamTime.
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();
  double turn_radius_ = 0.0;
  std::shared_ptr<const std::vector<TimedState>> records_;  // null: the closed form above
  struct Route {
    std::vector<Vec3> points;      // the start, then the waypoints
    std::vector<Vec3> velocity;    // per leg (points.size() - 1 legs)
    std::vector<double> t_s;       // plan time at each point
  };
  std::shared_ptr<const Route> route_;  // null: not a route
  PlanSample routeAt(double t_s) const noexcept;
};

}  // namespace deconflict::core
