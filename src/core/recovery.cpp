#include <deconflict/core/recovery.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace deconflict::core {

std::optional<Vec3> segmentSphereEntry(const Vec3& from, const Vec3& to, const Vec3& centre, double radius) noexcept {
  const Vec3 d = to - from;
  const Vec3 f = from - centre;
  const double c = f.squaredNorm() - radius * radius;
  if (c <= 0.0) return from;  // starts inside (or on) the sphere
  const double a = d.squaredNorm();
  if (a == 0.0) return std::nullopt;
  const double b = 2.0 * d.dot(f);
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return std::nullopt;
  // With c > 0 both roots have the sign of -b; the nearer one is the entry.
  const double s = (-b - std::sqrt(disc)) / (2.0 * a);
  if (s < 0.0 || s > 1.0) return std::nullopt;
  return from + s * d;
}

std::optional<BypassCommand> bypassCommand(const OwnshipState& own, const Vec3& goal_m,
                                           std::span<const IntruderState> intruders, double r_safe_m,
                                           double climb_max_rad, double dive_max_rad) noexcept {
  int nearest = -1;
  Vec3 entry = Vec3::Zero();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < intruders.size(); ++i) {
    const auto s = segmentSphereEntry(own.position_m, goal_m, intruders[i].position_m, r_safe_m);
    if (!s) continue;
    const double dist = (*s - own.position_m).norm();
    if (dist < best) {
      best = dist;
      entry = *s;
      nearest = static_cast<int>(i);
    }
  }
  if (nearest < 0) return std::nullopt;

  const IntruderState& b = intruders[static_cast<std::size_t>(nearest)];
  const Vec3 to_goal = goal_m - own.position_m;
  const Vec3 radial = entry - b.position_m;
  // Horizontal direction perpendicular to S - P_b. Straight above or below the intruder every horizontal
  // direction is perpendicular: take the one towards the goal.
  Vec3 dir(-radial.y(), radial.x(), 0.0);
  if (dir.norm() < 1e-9 * std::max(1.0, radial.norm())) dir = Vec3(to_goal.x(), to_goal.y(), 0.0);
  // The ownship moves relative to b along -V_ab: pick the sign that carries it towards the goal. (The printed
  // rule of eqs 44-45 depends on the frame and can point straight down.)
  if (dir.dot(to_goal) > 0.0) dir = -dir;

  BypassCommand cmd;
  cmd.intruder = nearest;
  cmd.heading_rad = headingOf(own.velocity_mps);
  cmd.elevation_rad = elevationOf(own.velocity_mps);
  const AngleSolution h = ownshipHeadingForRelativeHeading(own.velocity_mps, b.velocity_mps, headingOf(dir));
  if (h.feasible) {
    cmd.heading_rad = h.angle_rad;
    return cmd;
  }
  const AngleSolution e =
      ownshipElevationForRelativeElevation(own.velocity_mps, b.velocity_mps, 0.0, climb_max_rad, dive_max_rad);
  if (e.feasible) cmd.elevation_rad = e.angle_rad;
  return cmd;  // neither solves it: hold the current angles while the path stays blocked
}

namespace {

// isReachableGoal with what depends on the ownship alone computed once, for the scan over planned points.
class GoalReach {
 public:
  GoalReach(const OwnshipState& own, double turn_rate_max_rad_s, double climb_max_rad, double dive_max_rad) noexcept
      : own_(own), climb_max_(climb_max_rad), dive_max_(dive_max_rad) {
    const double v_h = std::hypot(own.velocity_mps.x(), own.velocity_mps.y());
    r_min_ = v_h / turn_rate_max_rad_s;
    const double heading = headingOf(own.velocity_mps);
    left_ = Eigen::Vector2d(-std::sin(heading), std::cos(heading));
    speed_ = own.velocity_mps.norm();
  }
  bool operator()(const Vec3& point_m) const noexcept {
    double depth_m = 0.0;
    return reachable(point_m, depth_m);
  }
  // The same test; when the point is behind or inside a turn circle, depth_m is how far it would have to move to
  // leave that region (how far behind the ownship's abeam plane, how deep inside the circle): a point within that
  // distance of it is unreachable too. 0 when the point is reachable or only too steep.
  bool reachable(const Vec3& point_m, double& depth_m) const noexcept {
    depth_m = 0.0;
    const Vec3 d = point_m - own_.position_m;
    const double along = d.dot(own_.velocity_mps);
    if (along <= 0.0) {  // not ahead
      depth_m = -along / speed_;
      return false;
    }
    // Outside both minimum-radius turn circles; tested before the elevation, whose atan2 is the dearer test.
    const double inside_m = turnCircleDepth(d);
    if (!(inside_m < 0.0)) {
      depth_m = inside_m;
      return false;
    }
    const double elevation = elevationOf(d);
    return !(elevation > climb_max_ || elevation < -dive_max_);
  }
  // How deep the point at `d` from the ownship lies inside the nearer of its two minimum-radius turn circles
  // (centres r_min to the left and to the right, horizontally): > 0 inside, <= 0 on or outside both.
  double turnCircleDepth(const Vec3& d) const noexcept {
    const Eigen::Vector2d p(d.x(), d.y());
    const double to_left = (p - r_min_ * left_).norm(), to_right = (p + r_min_ * left_).norm();
    return r_min_ - std::min(to_left, to_right);
  }

 private:
  const OwnshipState& own_;
  double climb_max_, dive_max_;
  double r_min_ = 0.0;
  double speed_ = 0.0;
  Eigen::Vector2d left_ = Eigen::Vector2d::Zero();
};

}  // namespace

bool isReachableGoal(const OwnshipState& own, const Vec3& point_m, double turn_rate_max_rad_s,
                     double climb_max_rad, double dive_max_rad) noexcept {
  return GoalReach(own, turn_rate_max_rad_s, climb_max_rad, dive_max_rad)(point_m);
}

double turnCircleDepth(const OwnshipState& own, const Vec3& point_m, double turn_rate_max_rad_s) noexcept {
  return GoalReach(own, turn_rate_max_rad_s, 0.0, 0.0).turnCircleDepth(point_m - own.position_m);
}

int selectApproachGoal(const OwnshipState& own, const PlannedPath& plan, double t0_s, double t_sam_s, int count,
                       double turn_rate_max_rad_s, double climb_max_rad, double dive_max_rad) noexcept {
  const GoalReach reachable(own, turn_rate_max_rad_s, climb_max_rad, dive_max_rad);
  // Two prunings that keep the answer: a closed-form plan moves at most |V| t_sam between its points, so
  // - while the last point computed, at distance d_k, minus that much per point since exceeds the best distance so
  //   far, a point can be neither nearer nor chosen, whether reachable or not;
  // - while the last point computed was behind the ownship or inside a turn circle by more than that much per point
  //   since, a point is still there: unreachable (the scan from a recovery's start runs through the points the
  //   ownship has passed).
  // The margin (1e-6 m and 1e-9 relative) is far above the round-off of these distances. A recorded plan's speed
  // varies: every point of it is computed.
  const double spacing_m = plan.recorded() ? 0.0 : plan.speed() * t_sam_s;
  int best = -1;
  double best_dist = std::numeric_limits<double>::infinity();  // squared
  double skip_above_m = std::numeric_limits<double>::infinity();
  double last_m = 0.0, unreachable_within_m = 0.0;
  int last = 0;
  for (int n = 0; n < count; ++n) {
    if (spacing_m > 0.0 && (last_m - spacing_m * (n - last) > skip_above_m ||
                            spacing_m * (n - last) < unreachable_within_m)) {
      continue;
    }
    const Vec3 p = plan.positionAt(t0_s + n * t_sam_s);
    const double dist = (p - own.position_m).squaredNorm();
    last_m = std::sqrt(dist);
    last = n;
    double depth_m = 0.0;
    const bool ok = reachable.reachable(p, depth_m);
    unreachable_within_m = depth_m * (1.0 - 1e-9) - 1e-6 - 1e-9 * last_m;
    if (!ok) continue;
    if (dist < best_dist) {
      best_dist = dist;
      best = n;
      skip_above_m = last_m * (1.0 + 1e-9) + 1e-6;
    }
  }
  return best;
}

}  // namespace deconflict::core
