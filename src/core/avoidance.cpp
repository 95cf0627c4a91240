// One ES decision (Table 1, section V) with exact tangency in 3-D (DESIGN.md 3.1-3.3).
//
// Every mode is solved in the ownship's own angle, jointly over the constrained intruders: the joint margin
// F(x) = max_i coneMargin(R_i, V_b,i - V_a(x), A_t) is positive while some constrained intruder would pass
// inside A_t and zero at exact tangency. Heading mode scans the turn from the current heading on the chosen
// side, elevation mode the change of elevation inside the limits, both in tan(turn / 2) so that no step needs
// trigonometry. Steps come from a quadratic model of the binding intruder's margin (cubic convergence) or from
// a step that provably stays in conflict; the first sign change is refined inside its bracket, and a clear
// point at the tangency is returned. The slope of the most urgent intruder's margin
// picks the side (its V_ab leaves the cone with the smaller change); the closed forms of geometry.hpp give the
// combined mode's candidates.
// This replaces eqs 35-36's "largest turning angle" proxy, which is exact only for one intruder in the plane.
#include <deconflict/avoidance.hpp>

#include "core/root_scan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <limits>
#include <string>

namespace deconflict::core {

namespace {

using internal::polishRoot;
using internal::RootScanSample;
using internal::scanForRoot;

// Smallest scan step of heading and elevation: the safe steps of Constrained::evaluate shrink next to the
// tangency, and this floor ends the approach there with a bracket for the refinement. Only a clear gap narrower than
// this, right at the crossing, can be stepped over; the result is then a larger (still exact) turn.
constexpr double kMinScanStep_rad = degToRad(0.25);
// How the scans accept a tangency and stop (root_scan.hpp); steps in radians of the manoeuvre.
constexpr internal::RootScanLimits kTangencyScan{
    // A clear point whose cone margin is within this of 0 is the tangency: a few ulps of a cosine near 1. It moves
    // the relative path by about range^2 / A_t times this: 1e-10 m at 10 km, 1e-6 m at 1000 km.
    .window = 5e-16,
    // 1e-13 rad moves a relative path by < 1e-9 m at 10 km.
    .tolerance = 1e-13,
    .max_root_step = degToRad(30.0),
    .max_short_steps = 3,
    .max_refinement_steps = 200,
    .max_polish_steps = 8,
};
// Beyond this distance flown to a closest approach (tau |V_a|), a few ulps of the ownship velocity move the miss by
// more than 1e-8 m, and the scan's rational V_a(u) and the command (angles flown at the current speed) differ by
// such ulps: there the tangency is refined again in the command's own form (polishRoot).
constexpr double kFarApproach_m = 1e7;
// Best-effort grid when nothing is feasible (DESIGN 3.2: maximise the miss distance).
// A coarse grid, then a pattern search around its best point down to the tolerance.
constexpr double kBestEffortHeadingStep_rad = degToRad(10.0);
constexpr double kBestEffortElevationStep_rad = degToRad(5.0);
constexpr double kBestEffortRefineTolerance_rad = degToRad(0.05);
// Scan step along the path from the current angles to a clear grid point, as a fraction of the path.
constexpr double kPathScanStep = 0.02;
// A combined candidate counts as clearing another intruder when its margin is at most this (cosine units):
// cone margins of exactly tangent candidates are ~1e-16; a real conflict has a margin orders larger.
constexpr double kMarginTolerance = 1e-12;

// Predicted miss of one intruder with the ownship at p_a flying v_a: the closest-approach distance when the
// pair closes, the current range otherwise.
double predictedMiss(const Vec3& p_a, const Vec3& v_a, const IntruderState& b) noexcept {
  const Vec3 r = b.position_m - p_a;
  const ClosestApproach ca = closestApproach(r, b.velocity_mps - v_a);
  return ca.approach == Approach::kClosing ? ca.miss_m : r.norm();
}

// d(margin)/dx times |V_ab|^3 for a cone of axis n, where dV_a/dx = dv (so dV_ab/dx = -dv) and v2 = |V_ab|^2:
// d(margin)/dx = [-(dv . n) |V_ab|^2 + (V_ab . n)(V_ab . dv)] / |V_ab|^3.
double marginSlopeTimesSpeedCubed(const Vec3& v_ab, double v2, const Vec3& n, const Vec3& dv) noexcept {
  return -dv.dot(n) * v2 + v_ab.dot(n) * v_ab.dot(dv);
}

// The constrained intruders of one decision: the first `count` entries of the priority order, with their
// alert cones precomputed in the assessments.
struct Constrained {
  const OwnshipState& own;
  std::span<const IntruderState> intruders;
  std::span<const IntruderAssessment> cones;
  std::span<const int> order;
  double alert_m;
  // The ownship's speed, heading and elevation, computed once per decision.
  double speed;
  double gamma0;
  double theta0;

  // The joint margin of an ownship velocity V_a(x) (> 0 while some constrained intruder passes inside A_t),
  // with its first two derivatives and a safe step of the scanned angle x.
  //
  // `dv` and `ddv` are dV_a/dx and d2V_a/dx2. `slope` and `curvature` are those of the margin of the intruder
  // that sets the joint margin (the binding one), for the root steps of scanForRoot.
  //
  // The safe step cannot reach the first tangency: the ownship velocity moves at most `rate` m/s per unit of x
  // over the step, so V_ab's direction turns by at most -ln(1 - rate s / |V_ab|) over a step s, and an intruder
  // whose V_ab lies psi < delta inside its cone stays in conflict for s < |V_ab| / rate (1 - exp(-(delta - psi))).
  // The joint margin stays positive while any one intruder does, so the largest such step is safe: no clear gap
  // is stepped over. The caller passes `inv_rate` = 1 / rate; 0 means no safe step.
  //
  // The sample's per_unit is left at 1 (x is the manoeuvre angle itself); a caller that scans another variable
  // sets it to dx / dangle.
  RootScanSample evaluate(const Vec3& v_a, double inv_rate = 0.0, const Vec3& dv = Vec3::Zero(),
                          const Vec3& ddv = Vec3::Zero()) const noexcept {
    RootScanSample e{.value = -std::numeric_limits<double>::infinity(), .safe_step = 0.0, .slope = 0.0, .curvature = 0.0};
    std::size_t binding = 0;
    Vec3 binding_v_ab = Vec3::Zero();
    double binding_inv_v = 0.0;
    for (int i : order) {
      const auto u = static_cast<std::size_t>(i);
      const Vec3 v_ab = intruders[u].velocity_mps - v_a;
      const double v = v_ab.norm();
      const double inv_v = v > 0.0 ? 1.0 / v : 0.0;
      const double cos_psi = v_ab.dot(cones[u].cone_axis) * inv_v;
      const double m = cos_psi - cones[u].cos_delta;
      if (m > e.value) {
        e.value = m;
        binding = u;
        binding_v_ab = v_ab;
        binding_inv_v = inv_v;
      }
      if (m > 0.0 && inv_rate > 0.0) {
        // Lower bounds keep the step safe without acos and exp: gap >= sin(gap) = sin(delta) cos(psi) -
        // cos(delta) sin(psi), and 1 - exp(-x) >= x (1 - x / 2) for x >= 0.
        const double sin_psi = std::sqrt(std::max(0.0, 1.0 - cos_psi * cos_psi));
        const double gap = std::max(0.0, cones[u].sin_delta * cos_psi - cones[u].cos_delta * sin_psi);
        e.safe_step = std::max(e.safe_step, v * inv_rate * gap * (1.0 - 0.5 * gap));
      }
    }
    if (binding_inv_v > 0.0) {
      // The binding margin is f / g - cos(delta) with f = V_ab . n, g = |V_ab|, V_ab' = -dv, V_ab'' = -ddv:
      // m' = f'/g - f g'/g^2 and m'' = f''/g - 2 f' g'/g^2 + f (2 g'^2 - g g'') / g^3, where
      // g' = V_ab . V_ab' / g and g g'' = |V_ab'|^2 + V_ab . V_ab'' - g'^2.
      const Vec3& n = cones[binding].cone_axis;
      const double h = binding_inv_v;  // 1 / g
      const double f = binding_v_ab.dot(n);
      const double g1 = -binding_v_ab.dot(dv) * h;
      const double gg2 = dv.squaredNorm() - binding_v_ab.dot(ddv) - g1 * g1;
      e.slope = marginSlopeTimesSpeedCubed(binding_v_ab, binding_v_ab.squaredNorm(), n, dv) * (h * h * h);
      e.curvature = (-ddv.dot(n) + (2.0 * dv.dot(n) * g1 + f * (2.0 * g1 * g1 - gg2) * h) * h) * h;
    }
    return e;
  }

  // Smallest predicted miss (current range for receding ones) over the constrained intruders. The search
  // stops at the first intruder whose miss is at or below `floor`: the caller only needs to know that the
  // smallest miss does not exceed it (the most urgent intruders come first, so this is usually the first).
  double minMiss(const Vec3& v_a, double floor = -1.0) const noexcept {
    double worst = std::numeric_limits<double>::infinity();
    for (int i : order) {
      worst = std::min(worst, predictedMiss(own.position_m, v_a, intruders[static_cast<std::size_t>(i)]));
      if (worst <= floor) break;
    }
    return worst;
  }

  // Whether some constrained intruder's closest approach lies beyond kFarApproach_m of flight at this velocity:
  // tau |V_a| > kFarApproach_m with tau = -R . V_ab / |V_ab|^2, multiplied out. closestApproach's division and
  // square root, on every heading or elevation answer, measured 3 % of a one-intruder decision.
  bool farApproach(const Vec3& v_a) const noexcept {
    for (int i : order) {
      const IntruderState& b = intruders[static_cast<std::size_t>(i)];
      const Vec3 v_ab = b.velocity_mps - v_a;
      if (-(b.position_m - own.position_m).dot(v_ab) * speed > kFarApproach_m * v_ab.squaredNorm()) return true;
    }
    return false;
  }
};

int signOf(double x) noexcept { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }

struct Candidate {
  bool feasible = false;
  double heading_rad = 0.0;
  double elevation_rad = 0.0;
  int side_h = 0;
  int side_v = 0;
  Vec3 velocity_mps = Vec3::Zero();  // V_a of the command, whose predicted miss the decision reports
};

// The side of a manoeuvre: the direction of the scanned ownship angle in which the most urgent intruder's cone
// margin falls, i.e. its V_ab leaves the alert cone with the smaller change (section 3.1). `t` is dV_a / dx of
// the scanned angle x. With d(margin)/dx = 0 (exactly head-on, symmetric) it is `tie`.
int preferredSide(const IntruderState& b, const IntruderAssessment& a, const Vec3& v_a, const Vec3& t, int tie) noexcept {
  const Vec3 v_ab = b.velocity_mps - v_a;
  const double slope = marginSlopeTimesSpeedCubed(v_ab, v_ab.squaredNorm(), a.cone_axis, t);
  // Relative to the scale of the terms, below round-off is a tie.
  const double scale = t.norm() * v_ab.squaredNorm();
  if (!(std::abs(slope) > 1e-12 * scale)) return tie;
  return slope < 0.0 ? 1 : -1;
}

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
    return {w, (1.0 - u * u) * w, 2.0 * u * w};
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

// Heading scans run to u = +/-kHalfTurnSpan, a turn of pi - 2e-9 rad to either side: together they cover every
// heading but a gap of 4e-9 rad about the reverse one, far below the scan's floor.
constexpr double kHalfTurnSpan = 1e9;

Candidate solveHeading(const Constrained& c, int preferred, int locked) noexcept {
  Candidate out;
  const Vec3& v = c.own.velocity_mps;
  if (!(v.x() * v.x() + v.y() * v.y() > 1e-18)) return out;  // a vertical ownship (below 1 nm/s level) cannot turn
  const HalfAngleTurn turn{Vec3(0.0, 0.0, v.z()), Vec3(v.x(), v.y(), 0.0), Vec3(-v.y(), v.x(), 0.0)};
  const auto f = [&](double u) { return turn(c, u); };
  const RootScanSample e0 = f(0.0);
  // Already clear (a tangent heading whose miss round-off put just inside A_t): no turn.
  if (e0.value <= 0.0) return {true, c.gamma0, c.theta0, 0, 0, v};
  const int first = locked != 0 ? locked : preferred;
  for (int side : {first, -first}) {
    if (const std::optional<double> u = scanForRoot(f, 0.0, e0, side, kHalfTurnSpan, kMinScanStep_rad, kTangencyScan)) {
      out = {true, wrapAngle(c.gamma0 + HalfAngleTurn::angle(*u)), c.theta0, side, 0, turn.velocity(*u)};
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
  }
  return out;
}

Candidate solveElevation(const Constrained& c, const AvoidanceParams& p, int preferred,
                         int locked) noexcept {
  Candidate out;
  const double speed = c.speed;
  const double gamma0 = c.gamma0;
  const double theta0 = std::clamp(c.theta0, -p.dive_max_rad, p.climb_max_rad);
  const Vec3 u_h = horizontalUnit(gamma0);
  const double ct = std::cos(theta0);
  const double st = std::sin(theta0);
  const HalfAngleTurn turn{Vec3::Zero(), speed * Vec3(ct * u_h.x(), ct * u_h.y(), st),
                           speed * Vec3(-st * u_h.x(), -st * u_h.y(), ct)};
  const auto f = [&](double u) { return turn(c, u); };
  const RootScanSample e0 = f(0.0);
  if (e0.value <= 0.0) {  // clamping into the limits cleared it, or round-off put a tangent miss just inside A_t
    out = {true, gamma0, theta0, 0, signOf(theta0 - c.theta0), turn.base};
    return out;
  }
  const int first = locked != 0 ? locked : preferred;
  for (int side : {first, -first}) {
    const double span = side > 0 ? p.climb_max_rad - theta0 : theta0 + p.dive_max_rad;
    if (const std::optional<double> u =
            scanForRoot(f, 0.0, e0, side, std::tan(0.5 * span), kMinScanStep_rad, kTangencyScan)) {
      out = {true, gamma0, std::clamp(theta0 + HalfAngleTurn::angle(*u), -p.dive_max_rad, p.climb_max_rad), 0, side,
             turn.velocity(*u)};
      if (c.farApproach(out.velocity_mps)) {
        const auto flown = [&](double theta) {
          const Vec3 v = velocityFrom(speed, gamma0, theta);
          const Vec3 dv = speed * Vec3(-std::sin(theta) * u_h.x(), -std::sin(theta) * u_h.y(), std::cos(theta));
          return c.evaluate(v, 0.0, dv, -v);
        };
        out.elevation_rad = std::clamp(polishRoot(flown, out.elevation_rad, kTangencyScan), -p.dive_max_rad, p.climb_max_rad);
        out.velocity_mps = velocityFrom(speed, gamma0, out.elevation_rad);
      }
      return out;
    }
  }
  return out;
}

// Combined mode: each constrained intruder's closed form (minimal rotation of its V_ab onto its alert cone,
// eqs 18a-18b) is a candidate; keep those inside the elevation limits that clear every other constrained
// intruder, then the smallest change of the ownship velocity.
Candidate solveCombined(const Constrained& c, const OwnshipState& own, const AvoidanceParams& p) noexcept {
  Candidate out;
  double best_change = std::numeric_limits<double>::infinity();
  const double theta0 = c.theta0;
  const double gamma0 = c.gamma0;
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
    if (change < best_change) {
      best_change = change;
      const double gamma = headingOf(v.velocity_mps);
      // The command is its angles, flown at the current speed (which the closed form keeps only to round-off).
      out = {true, gamma, theta, signOf(wrapAngle(gamma - gamma0)), signOf(theta - theta0),
             velocityFrom(c.speed, gamma, theta)};
    }
  }
  return out;
}

// Best effort when no allowed manoeuvre clears every constrained intruder: the grid point of the allowed
// angles with the largest smallest predicted miss (ties: the smallest change, found first from the centre).
Candidate bestEffort(const Constrained& c, const AvoidanceParams& p) noexcept {
  const double speed = c.speed;
  const double gamma0 = c.gamma0;
  const double theta_now = c.theta0;
  const double theta0 = std::clamp(theta_now, -p.dive_max_rad, p.climb_max_rad);
  const bool turn = p.mode != ModePolicy::kVertical;
  const bool climb = p.mode != ModePolicy::kHorizontal;
  const int heading_steps = turn ? static_cast<int>(std::ceil(kPi / kBestEffortHeadingStep_rad)) : 0;
  const int up_steps = climb ? static_cast<int>(std::ceil((p.climb_max_rad - theta0) / kBestEffortElevationStep_rad)) : 0;
  const int down_steps = climb ? static_cast<int>(std::ceil((theta0 + p.dive_max_rad) / kBestEffortElevationStep_rad)) : 0;
  Candidate out{false, gamma0, climb ? theta0 : theta_now, 0, 0};
  double best = -1.0;
  // The elevations of the grid and their sines and cosines, once (the limits are below pi/2, so at most
  // 2 * 90 / 5 + 1 rows; no allocation).
  constexpr int kMaxRows = static_cast<int>(kPi / kBestEffortElevationStep_rad) + 3;
  std::array<double, kMaxRows> thetas{}, cos_t{}, sin_t{};
  const int rows = std::min(kMaxRows, up_steps + down_steps + 1);
  for (int v = 0; v < rows; ++v) {
    double theta = theta_now;
    if (climb) {
      theta = v <= up_steps ? std::min(p.climb_max_rad, theta0 + v * kBestEffortElevationStep_rad)
                            : std::max(-p.dive_max_rad, theta0 - (v - up_steps) * kBestEffortElevationStep_rad);
    }
    thetas[static_cast<std::size_t>(v)] = theta;
    cos_t[static_cast<std::size_t>(v)] = speed * std::cos(theta);
    sin_t[static_cast<std::size_t>(v)] = speed * std::sin(theta);
  }
  // Headings 0, +1, -1, +2, -2, ... steps from the current one (nearer first, so ties keep the smaller turn);
  // the last step is +pi only, the same heading as -pi.
  for (int h = 0; h <= 2 * heading_steps - 1 || h == 0; ++h) {
    const int k = h % 2 == 1 ? (h + 1) / 2 : -(h / 2);
    const double gamma = gamma0 + k * kBestEffortHeadingStep_rad;
    const double cg = std::cos(gamma);
    const double sg = std::sin(gamma);
    for (int v = 0; v < rows; ++v) {
      const auto r = static_cast<std::size_t>(v);
      const double theta = thetas[r];
      const double miss = c.minMiss(Vec3(cos_t[r] * cg, cos_t[r] * sg, sin_t[r]), best);
      if (miss > best) {
        best = miss;
        out.heading_rad = wrapAngle(gamma);
        out.elevation_rad = theta;
      }
    }
  }
  // Refine around the best grid point: a pattern search with halving steps (deterministic, a few dozen
  // evaluations), inside the elevation limits.
  double step_h = turn ? kBestEffortHeadingStep_rad / 2.0 : 0.0;
  double step_v = climb ? kBestEffortElevationStep_rad / 2.0 : 0.0;
  while (std::max(step_h, step_v) > kBestEffortRefineTolerance_rad) {
    bool moved = false;
    // The poll's three headings and three elevations about the current point, with their trigonometry,
    // computed again whenever the point moves.
    std::array<double, 3> g{}, cg{}, sg{}, th{}, ct{}, st{};
    const auto centre = [&] {
      for (std::size_t k = 0; k < 3; ++k) {
        const double step = static_cast<double>(k) - 1.0;
        g[k] = out.heading_rad + step * step_h;
        th[k] = climb ? std::clamp(out.elevation_rad + step * step_v, -p.dive_max_rad, p.climb_max_rad) : out.elevation_rad;
        cg[k] = std::cos(g[k]);
        sg[k] = std::sin(g[k]);
        ct[k] = speed * std::cos(th[k]);
        st[k] = speed * std::sin(th[k]);
      }
    };
    centre();
    for (int dh = -1; dh <= 1; ++dh) {
      for (int dv = -1; dv <= 1; ++dv) {
        if ((dh == 0 && dv == 0) || (dh != 0 && !turn) || (dv != 0 && !climb)) continue;
        const auto h = static_cast<std::size_t>(dh + 1);
        const auto v = static_cast<std::size_t>(dv + 1);
        const double miss = c.minMiss(Vec3(ct[v] * cg[h], ct[v] * sg[h], st[v]), best);
        if (miss > best) {
          best = miss;
          out.heading_rad = wrapAngle(g[h]);
          out.elevation_rad = th[v];
          moved = true;
          centre();
        }
      }
    }
    if (!moved) {
      step_h /= 2.0;
      step_v /= 2.0;
    }
  }
  out.side_h = signOf(wrapAngle(out.heading_rad - gamma0));
  out.side_v = signOf(out.elevation_rad - theta_now);
  out.velocity_mps = velocityFrom(speed, out.heading_rad, out.elevation_rad);
  return out;
}

Mode modeOf(const Candidate& k, double gamma0, double theta0) noexcept {
  const bool turned = wrapAngle(k.heading_rad - gamma0) != 0.0;
  const bool climbed = k.elevation_rad != theta0;
  if (turned && climbed) return Mode::kCombined;
  if (turned) return Mode::kHorizontal;
  if (climbed) return Mode::kVertical;
  return Mode::kNone;
}

void checkInputs(const OwnshipState& own, std::span<const IntruderState> intruders, const AvoidanceParams& params,
                 std::span<IntruderAssessment> assessments, std::span<int> priority) {
  constexpr const char* fn = "decide";
  params.validate();
  requireFinite(fn, "own.position_m", own.position_m);
  requireFinite(fn, "own.velocity_mps", own.velocity_mps);
  if (!(own.velocity_mps.squaredNorm() > 0.0))
    detail::throwPrecondition(fn, "own.velocity_mps = " + detail::str(own.velocity_mps) + " has zero speed");
  for (std::size_t i = 0; i < intruders.size(); ++i) {
    if (intruders[i].position_m.allFinite() && intruders[i].velocity_mps.allFinite()) continue;  // no allocation
    const std::string name = "intruders[" + std::to_string(i) + "]";
    requireFinite(fn, (name + ".position_m").c_str(), intruders[i].position_m);
    requireFinite(fn, (name + ".velocity_mps").c_str(), intruders[i].velocity_mps);
  }
  if (assessments.size() < intruders.size() || priority.size() < intruders.size())
    detail::throwPrecondition(fn, "assessments (" + std::to_string(assessments.size()) + ") and priority (" +
                                      std::to_string(priority.size()) + ") must hold " +
                                      std::to_string(intruders.size()) + " intruders");
}

}  // namespace

std::string_view toString(Mode m) noexcept {
  switch (m) {
    case Mode::kNone: return "none";
    case Mode::kHorizontal: return "horizontal";
    case Mode::kVertical: return "vertical";
    case Mode::kCombined: return "combined";
  }
  return "none";
}

std::string_view toString(ModePolicy m) noexcept {
  switch (m) {
    case ModePolicy::kAuto: return "auto";
    case ModePolicy::kHorizontal: return "horizontal";
    case ModePolicy::kVertical: return "vertical";
    case ModePolicy::kCombined: return "combined";
  }
  return "auto";
}

std::string_view toString(Status s) noexcept {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInfeasible: return "infeasible";
    case Status::kInside: return "inside";
  }
  return "ok";
}

void AvoidanceParams::validate() const {
  constexpr const char* fn = "AvoidanceParams";
  if (!std::isfinite(r_safe_m) || !(r_safe_m > 0.0))
    detail::throwPrecondition(fn, "r_safe_m = " + detail::str(r_safe_m) + " must be finite and > 0");
  if (!std::isfinite(c_r) || !(c_r >= 0.0))
    detail::throwPrecondition(fn, "c_r = " + detail::str(c_r) + " must be finite and >= 0");
  if (!std::isfinite(climb_max_rad) || !(climb_max_rad >= 0.0) || !(climb_max_rad < kPi / 2.0))
    detail::throwPrecondition(fn, "climb_max_rad = " + detail::str(climb_max_rad) + " must lie in [0, pi/2)");
  if (!std::isfinite(dive_max_rad) || !(dive_max_rad >= 0.0) || !(dive_max_rad < kPi / 2.0))
    detail::throwPrecondition(fn, "dive_max_rad = " + detail::str(dive_max_rad) + " must lie in [0, pi/2)");
  if (!std::isfinite(tangency_tolerance_m) || !(tangency_tolerance_m >= 0.0) || !(tangency_tolerance_m < r_safe_m))
    detail::throwPrecondition(fn, "tangency_tolerance_m = " + detail::str(tangency_tolerance_m) +
                                      " must be finite, >= 0 and below r_safe_m");
}

IntruderAssessment assessIntruder(const OwnshipState& own, const IntruderState& intruder, double alert_m,
                                  double tolerance_m) noexcept {
  IntruderAssessment a;
  const Vec3 r = intruder.position_m - own.position_m;
  a.range_m = r.norm();
  a.approach = closestApproach(r, intruder.velocity_mps - own.velocity_mps);
  a.r_res_m = alert_m - a.approach.miss_m;
  a.conflict = a.approach.approach == Approach::kClosing && a.r_res_m >= tolerance_m;
  a.inside = a.range_m <= alert_m;
  if (a.range_m > 0.0) {
    a.cone_axis = -r / a.range_m;
    a.cos_delta = a.inside ? 0.0 : std::sqrt((a.range_m - alert_m) * (a.range_m + alert_m)) / a.range_m;
    a.sin_delta = a.inside ? 1.0 : alert_m / a.range_m;
  } else {
    a.sin_delta = 1.0;
  }
  return a;
}

double predictedMinMiss(const Vec3& own_position_m, const Vec3& own_velocity_mps,
                        std::span<const IntruderState> intruders) noexcept {
  double worst = std::numeric_limits<double>::infinity();
  for (const IntruderState& b : intruders) worst = std::min(worst, predictedMiss(own_position_m, own_velocity_mps, b));
  return worst;
}

Decision decide(const OwnshipState& own, std::span<const IntruderState> intruders, const AvoidanceParams& params,
                SideLock lock, std::span<IntruderAssessment> assessments, std::span<int> priority) {
  checkInputs(own, intruders, params, assessments, priority);
  const double alert = params.alertThreshold();
  const std::size_t n = intruders.size();

  // Detection and priority: conflicting by tau ascending, then the other approaching ones by r_res descending.
  std::size_t conflicting = 0;
  std::size_t count = 0;
  int nearest_inside = -1;
  for (std::size_t i = 0; i < n; ++i) {
    assessments[i] = assessIntruder(own, intruders[i], alert, params.tangency_tolerance_m);
    const IntruderAssessment& a = assessments[i];
    if (a.inside && (nearest_inside < 0 || a.range_m < assessments[static_cast<std::size_t>(nearest_inside)].range_m))
      nearest_inside = static_cast<int>(i);
    if (a.conflict) ++conflicting;
    if (a.conflict || (a.approach.approach == Approach::kClosing && a.approach.tau_s > 0.0)) priority[count++] = static_cast<int>(i);
  }
  const auto before = [&](int x, int y) {
    const IntruderAssessment& a = assessments[static_cast<std::size_t>(x)];
    const IntruderAssessment& b = assessments[static_cast<std::size_t>(y)];
    if (a.conflict != b.conflict) return a.conflict;
    if (a.conflict) return a.approach.tau_s < b.approach.tau_s || (a.approach.tau_s == b.approach.tau_s && x < y);
    return a.r_res_m > b.r_res_m || (a.r_res_m == b.r_res_m && x < y);
  };
  std::sort(priority.begin(), priority.begin() + static_cast<std::ptrdiff_t>(count), before);  // in place, no allocation

  Decision d;
  d.priority_count = count;
  d.most_urgent = conflicting > 0 ? priority[0] : -1;
  d.conflict = conflicting > 0 || nearest_inside >= 0;
  const double speed = own.velocity_mps.norm();
  const double gamma0 = headingOf(own.velocity_mps);
  const double theta0 = elevationOf(own.velocity_mps);
  d.command.heading_rad = gamma0;
  d.command.elevation_rad = theta0;
  if (!d.conflict) {
    d.command.predicted_min_miss_m = predictedMinMiss(own.position_m, own.velocity_mps, intruders);
    return d;
  }

  if (nearest_inside >= 0) {
    // Already inside A_t: fly straight away from the nearest intruder, which opens the range fastest
    // (d|R|/dt = R_hat . V_b - R_hat . V_a is largest for V_a along -R_hat), within the allowed angles.
    const auto u = static_cast<std::size_t>(nearest_inside);
    const Vec3 away = own.position_m - intruders[u].position_m;
    const bool turn = params.mode != ModePolicy::kVertical && (away.x() != 0.0 || away.y() != 0.0);
    const bool climb = params.mode != ModePolicy::kHorizontal;
    d.command.heading_rad = turn ? headingOf(away) : gamma0;
    d.command.elevation_rad = climb ? std::clamp(elevationOf(away), -params.dive_max_rad, params.climb_max_rad) : theta0;
    d.command.status = Status::kInside;
    d.command.mode = modeOf({true, d.command.heading_rad, d.command.elevation_rad, 0, 0}, gamma0, theta0);
    d.command.predicted_min_miss_m = assessments[u].range_m;
    d.side.horizontal = signOf(wrapAngle(d.command.heading_rad - gamma0));
    d.side.vertical = signOf(d.command.elevation_rad - theta0);
    if (d.most_urgent < 0) d.most_urgent = nearest_inside;
    return d;
  }

  const std::size_t constrained_count = params.protect_approaching ? count : conflicting;
  const Constrained c{own, intruders, assessments, std::span<const int>(priority.data(), constrained_count), alert,
                      speed, gamma0, theta0};
  const IntruderState& urgent = intruders[static_cast<std::size_t>(d.most_urgent)];
  const IntruderAssessment& urgent_assessment = assessments[static_cast<std::size_t>(d.most_urgent)];

  Candidate k;
  Mode mode = Mode::kNone;
  const bool try_h = params.mode == ModePolicy::kAuto || params.mode == ModePolicy::kHorizontal;
  const bool try_v = params.mode == ModePolicy::kAuto || params.mode == ModePolicy::kVertical;
  const bool try_c = params.mode == ModePolicy::kAuto || params.mode == ModePolicy::kCombined;
  if (try_h) {
    k = solveHeading(c, lock.horizontal != 0 ? lock.horizontal : preferredHeadingSide(own, urgent, urgent_assessment),
                     lock.horizontal);
    mode = Mode::kHorizontal;
  }
  if (!k.feasible && try_v) {
    k = solveElevation(c, params,
                       lock.vertical != 0 ? lock.vertical : preferredElevationSide(own, urgent, urgent_assessment),
                       lock.vertical);
    mode = Mode::kVertical;
  }
  if (!k.feasible && try_c) {
    k = solveCombined(c, own, params);
    mode = Mode::kCombined;
  }
  if (k.feasible) {
    d.command.status = Status::kOk;
  } else {
    // The scans can step over a feasible gap narrower than their step; the grid then may still find a
    // command that clears every constrained intruder (not tangent, but a resolution): that is ok too.
    k = bestEffort(c, params);
    d.command.status = Status::kInfeasible;
    if (c.minMiss(k.velocity_mps) >= alert) {
      // Pull the grid point back along the straight path in (heading, elevation) from the current angles to the
      // first clear point, which is exactly tangent.
      const double theta_start = std::clamp(theta0, -params.dive_max_rad, params.climb_max_rad);
      const double d_gamma = wrapAngle(k.heading_rad - gamma0);
      const double d_theta = k.elevation_rad - theta_start;
      const double rate = speed * std::hypot(d_gamma, d_theta);  // bounds |dV_a / ds|
      const double inv_rate = rate > 0.0 ? 1.0 / rate : 0.0;
      const auto f = [&](double s) {
        const double g = gamma0 + s * d_gamma;
        const double th = theta_start + s * d_theta;
        const double cg = std::cos(g), sg = std::sin(g), ct = std::cos(th), st = std::sin(th);
        const Vec3 dv = speed * (d_gamma * Vec3(-ct * sg, ct * cg, 0.0) + d_theta * Vec3(-st * cg, -st * sg, ct));
        const Vec3 ddv = speed * (d_gamma * d_gamma * Vec3(-ct * cg, -ct * sg, 0.0) +
                                  2.0 * d_gamma * d_theta * Vec3(st * sg, -st * cg, 0.0) +
                                  d_theta * d_theta * Vec3(-ct * cg, -ct * sg, -st));
        return c.evaluate(Vec3(speed * ct * cg, speed * ct * sg, speed * st), inv_rate, dv, ddv);
      };
      const RootScanSample e0 = f(0.0);
      // Already clear at the start of the path (its elevation clamped into the limits); else the clear end when
      // the scan steps over every crossing.
      const double s =
          e0.value <= 0.0 ? 0.0 : scanForRoot(f, 0.0, e0, 1, 1.0, kPathScanStep, kTangencyScan).value_or(1.0);
      k.heading_rad = wrapAngle(gamma0 + s * d_gamma);
      k.elevation_rad = theta_start + s * d_theta;
      k.side_h = signOf(wrapAngle(k.heading_rad - gamma0));
      k.side_v = signOf(k.elevation_rad - theta0);
      k.velocity_mps = velocityFrom(speed, k.heading_rad, k.elevation_rad);
      d.command.status = Status::kOk;
    }
    mode = modeOf(k, gamma0, theta0);
  }
  d.command.heading_rad = k.heading_rad;
  d.command.elevation_rad = k.elevation_rad;
  d.command.mode = mode == Mode::kNone ? modeOf(k, gamma0, theta0) : mode;
  d.command.predicted_min_miss_m = c.minMiss(k.velocity_mps);
  d.side.horizontal = k.side_h;
  d.side.vertical = k.side_v;
  return d;
}

}  // namespace deconflict::core
