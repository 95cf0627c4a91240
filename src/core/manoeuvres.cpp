// The manoeuvre solvers of one ES decision and the side choice (core/manoeuvres.hpp).
//
// Heading and elevation modes are solved in the ownship's own angle, jointly over the constrained intruders: each
// scans the joint margin (core/joint_margin.hpp) from the current angle on one side for its first zero
// (core/root_scan.hpp), in tan(turn / 2) so that no step needs trigonometry. The slope of the most urgent
// intruder's margin picks the side; the closed forms of geometry.hpp give the combined mode's candidates.
// This replaces eqs 35-36's "largest turning angle" proxy, which is exact only for one intruder in the plane.
#include "manoeuvres.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace deconflict::core::internal {

namespace {

// Smallest scan step of heading and elevation: the safe steps of Constrained::evaluate shrink next to the
// tangency, and this floor ends the approach there with a bracket for the refinement. Only a clear gap narrower than
// this, right at the crossing, can be stepped over; the result is then a larger (still exact) turn.
constexpr double kMinScanStep_rad = degToRad(0.25);
// Heading scans run to u = +/-kHalfTurnSpan, a turn of pi - 2e-9 rad to either side: together they cover every
// heading but a gap of 4e-9 rad about the reverse one, far below the scan's floor.
constexpr double kHalfTurnSpan = 1e9;
// A combined candidate counts as clearing another intruder when its margin is at most this (cosine units):
// cone margins of exactly tangent candidates are ~1e-16; a real conflict has a margin orders larger while the cones
// are wide. It is absolute, and a margin m leaves a miss short of A_t by about m range^2 / A_t: 4e-8 m at 5 km with
// A_t = 562 m, but past range^2 / A_t = 1e6 m more than 1e-6 m, and needle-thin cones (range / A_t of 1e3-1e6, whose
// whole margin 1 - cos(delta) ~ (A_t / range)^2 / 2 is 5e-13 at 1e6) fit inside it entirely. So a candidate that
// passes it is also checked in distance (clearsInDistance; docs/reliability.md, finding 5).
constexpr double kMarginTolerance = 1e-12;
// How far short of A_t a combined candidate may leave a constrained intruder: 1e-6 m, or, for a closest approach so
// far ahead that one ulp of the command's angles moves the miss by more, tau |V_a| 1e-15 (docs/design.md section
// 9.3). The miss of a given velocity is R + tau V_ab, computed to about eps |R| (no cosine near 1 in it), so this
// holds at any range.
constexpr double kMissTolerance_m = 1e-6;
constexpr double kAngleResolutionPerMetre = 1e-15;

// Whether the ownship flying v_a (the command, as flown) leaves every constrained intruder at or beyond A_t to the
// tolerance above. An intruder that then recedes, or has no relative motion, stays at its range, beyond A_t.
bool clearsInDistance(const Constrained& c, const Vec3& v_a) noexcept {
  for (int i : c.order) {
    const IntruderState& b = c.intruders[static_cast<std::size_t>(i)];
    const ClosestApproach ca = closestApproach(b.position_m - c.own.position_m, b.velocity_mps - v_a);
    if (ca.approach != Approach::kClosing) continue;
    const double tolerance = std::max(kMissTolerance_m, kAngleResolutionPerMetre * ca.tau_s * c.speed);
    if (ca.miss_m < c.alert_m - tolerance) return false;
  }
  return true;
}

// `t` is dV_a / dx of the scanned angle x. With d(margin)/dx = 0 (exactly head-on, symmetric) the side is `tie`.
int preferredSide(const IntruderState& b, const IntruderAssessment& a, const Vec3& v_a, const Vec3& t, int tie) noexcept {
  const Vec3 v_ab = b.velocity_mps - v_a;
  const double slope = marginSlopeTimesSpeedCubed(v_ab, v_ab.squaredNorm(), a.cone_axis, t);
  // Relative to the scale of the terms, below round-off is a tie.
  const double scale = t.norm() * v_ab.squaredNorm();
  if (!(std::abs(slope) > 1e-12 * scale)) return tie;
  return slope < 0.0 ? 1 : -1;
}

// A turn t of the ownship velocity from its starting value in the plane of one manoeuvre: V_a(t) = offset +
// cos(t) base + sin(t) quarter, where quarter is base turned a right angle in that plane (a heading turn keeps
// the climb rate as the offset; an elevation turn has none). The scans run in u = tan(t / 2), whose
// cos t = (1 - u^2) / (1 + u^2) and sin t = 2 u / (1 + u^2) are rational, so no trigonometry is needed until the
// answer. dV_a/du = 2 / (1 + u^2) (cos(t) quarter - sin(t) base) has length 2 |base| / (1 + u^2), which falls as
// |u| grows: its value at the start of a scan step bounds it over the step (Constrained::evaluate's `rate`).
struct HalfAngleTurn {
  Vec3 offset;
  Vec3 base;
  Vec3 quarter;
  double inv_base_norm = 1.0 / base.norm();
  struct Angle {
    double w;  // 1 / (1 + u^2)
    double cos_t;
    double sin_t;
  };
  static Angle of(double u) noexcept {
    const double w = 1.0 / (1.0 + u * u);
    return {.w = w, .cos_t = (1.0 - u * u) * w, .sin_t = 2.0 * u * w};
  }
  Vec3 along(const Angle& a) const noexcept { return a.cos_t * base + a.sin_t * quarter; }  // V_a - offset
  Vec3 velocity(double u) const noexcept { return offset + along(of(u)); }
  RootScanSample operator()(const Constrained& c, double u) const noexcept {
    const Angle a = of(u);
    const double w = a.w;
    const Vec3 turned = along(a);
    const Vec3 across = a.cos_t * quarter - a.sin_t * base;  // dV_a/dt
    // d2V_a/du2 = d(2 w)/du across - (2 w)^2 turned, with dw/du = -2 u w^2.
    const double per_rad = 0.5 / w;  // du / dt
    RootScanSample e = c.evaluate(offset + turned, per_rad * inv_base_norm, 2.0 * w * across,
                                  -4.0 * w * w * (u * across + turned));
    e.per_unit = per_rad;
    return e;
  }
  static double angle(double u) noexcept { return 2.0 * std::atan(u); }
};

}  // namespace

int preferredHeadingSide(const OwnshipState& own, const IntruderState& b, const IntruderAssessment& a) noexcept {
  const Vec3& v = own.velocity_mps;
  return preferredSide(b, a, v, Vec3(-v.y(), v.x(), 0.0), -1);  // tie: turn right
}

// Elevation: with no slope, away from the intruder (up when it is below).
int preferredElevationSide(const OwnshipState& own, const IntruderState& b, const IntruderAssessment& a) noexcept {
  const Vec3& v = own.velocity_mps;
  const double h = std::hypot(v.x(), v.y());
  const Vec3 up = h > 0.0 ? Vec3(-v.z() * v.x() / h, -v.z() * v.y() / h, h) : Vec3(1.0, 0.0, 0.0);
  return preferredSide(b, a, v, up, b.position_m.z() > own.position_m.z() ? -1 : 1);
}

Candidate solveHeading(const Constrained& c, int preferred, int locked) noexcept {
  const Vec3& v = c.own.velocity_mps;
  if (!(v.x() * v.x() + v.y() * v.y() > 1e-18)) return {};  // a vertical ownship (below 1 nm/s level) cannot turn
  const HalfAngleTurn turn{
      .offset = Vec3(0.0, 0.0, v.z()), .base = Vec3(v.x(), v.y(), 0.0), .quarter = Vec3(-v.y(), v.x(), 0.0)};
  const auto f = [&](double u) { return turn(c, u); };
  const RootScanSample e0 = f(0.0);
  // Already clear (a tangent heading whose miss round-off put just inside A_t): no turn.
  if (e0.value <= 0.0)
    return {.feasible = true, .heading_rad = c.gamma0, .elevation_rad = c.theta0, .velocity_mps = v};
  const int first = locked != 0 ? locked : preferred;
  for (int side : {first, -first}) {
    const std::optional<double> u = scanForRoot(f, 0.0, e0, side, kHalfTurnSpan, kMinScanStep_rad, kTangencyScan);
    if (!u) continue;
    Candidate out{.feasible = true,
                  .heading_rad = wrapAngle(c.gamma0 + HalfAngleTurn::angle(*u)),
                  .elevation_rad = c.theta0,
                  .side_h = side,
                  .velocity_mps = turn.velocity(*u)};
    if (c.farApproach(out.velocity_mps)) {
      const double level = c.speed * std::cos(c.theta0);  // velocityFrom's horizontal speed
      const auto flown = [&](double gamma) {
        const Vec3 dv(-level * std::sin(gamma), level * std::cos(gamma), 0.0);
        return c.evaluate(velocityFrom(c.speed, gamma, c.theta0), 0.0, dv, Vec3(-dv.y(), dv.x(), 0.0));
      };
      out.heading_rad = wrapAngle(polishRoot(flown, out.heading_rad, kTangencyScan));
      out.velocity_mps = velocityFrom(c.speed, out.heading_rad, c.theta0);
    }
    return out;
  }
  return {};
}

Candidate solveElevation(const Constrained& c, const AvoidanceParams& p, int preferred, int locked) noexcept {
  const double speed = c.speed;
  const double gamma0 = c.gamma0;
  const double theta0 = std::clamp(c.theta0, -p.dive_max_rad, p.climb_max_rad);
  const Vec3 u_h = horizontalUnit(gamma0);
  const double ct = std::cos(theta0);
  const double st = std::sin(theta0);
  const HalfAngleTurn turn{.offset = Vec3::Zero(),
                           .base = speed * Vec3(ct * u_h.x(), ct * u_h.y(), st),
                           .quarter = speed * Vec3(-st * u_h.x(), -st * u_h.y(), ct)};
  const auto f = [&](double u) { return turn(c, u); };
  const RootScanSample e0 = f(0.0);
  if (e0.value <= 0.0) {  // clamping into the limits cleared it, or round-off put a tangent miss just inside A_t
    return {.feasible = true,
            .heading_rad = gamma0,
            .elevation_rad = theta0,
            .side_v = signOf(theta0 - c.theta0),
            .velocity_mps = turn.base};
  }
  const int first = locked != 0 ? locked : preferred;
  for (int side : {first, -first}) {
    const double span = side > 0 ? p.climb_max_rad - theta0 : theta0 + p.dive_max_rad;
    const std::optional<double> u =
        scanForRoot(f, 0.0, e0, side, std::tan(0.5 * span), kMinScanStep_rad, kTangencyScan);
    if (!u) continue;
    Candidate out{.feasible = true,
                  .heading_rad = gamma0,
                  .elevation_rad = std::clamp(theta0 + HalfAngleTurn::angle(*u), -p.dive_max_rad, p.climb_max_rad),
                  .side_v = side,
                  .velocity_mps = turn.velocity(*u)};
    if (c.farApproach(out.velocity_mps)) {
      const auto flown = [&](double theta) {
        const Vec3 v = velocityFrom(speed, gamma0, theta);
        const Vec3 dv = speed * Vec3(-std::sin(theta) * u_h.x(), -std::sin(theta) * u_h.y(), std::cos(theta));
        return c.evaluate(v, 0.0, dv, -v);
      };
      out.elevation_rad =
          std::clamp(polishRoot(flown, out.elevation_rad, kTangencyScan), -p.dive_max_rad, p.climb_max_rad);
      out.velocity_mps = velocityFrom(speed, gamma0, out.elevation_rad);
    }
    return out;
  }
  return {};
}

// Each constrained intruder's closed form (minimal rotation of its V_ab onto its alert cone, eqs 18a-18b) is a
// candidate; keep those inside the elevation limits that clear every other constrained intruder (in cone margin,
// then in distance), then the smallest change of the ownship velocity.
Candidate solveCombined(const Constrained& c, const AvoidanceParams& p) noexcept {
  const OwnshipState& own = c.own;
  Candidate out;
  double best_change = std::numeric_limits<double>::infinity();
  for (int i : c.order) {
    const IntruderState& b = c.intruders[static_cast<std::size_t>(i)];
    const Vec3 r = b.position_m - own.position_m;
    const Vec3 e = minimalTangentDirection(r, b.velocity_mps - own.velocity_mps, own.velocity_mps, c.alert_m);
    const VelocitySolution v = ownshipVelocityForRelativeDirection(own.velocity_mps, b.velocity_mps, e);
    if (!v.feasible) continue;
    const double theta = elevationOf(v.velocity_mps);
    if (theta > p.climb_max_rad || theta < -p.dive_max_rad) continue;
    if (c.evaluate(v.velocity_mps).value > kMarginTolerance) continue;
    const double change = (v.velocity_mps - own.velocity_mps).squaredNorm();
    if (!(change < best_change)) continue;
    const double gamma = headingOf(v.velocity_mps);
    // The command is its angles, flown at the current speed (which the closed form keeps only to round-off).
    const Vec3 flown = velocityFrom(c.speed, gamma, theta);
    if (!clearsInDistance(c, flown)) continue;
    best_change = change;
    out = {.feasible = true,
           .heading_rad = gamma,
           .elevation_rad = theta,
           .side_h = signOf(wrapAngle(gamma - c.gamma0)),
           .side_v = signOf(theta - c.theta0),
           .velocity_mps = flown};
  }
  return out;
}

}  // namespace deconflict::core::internal
