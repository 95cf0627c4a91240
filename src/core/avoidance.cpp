// One ES decision (Table 1, section V) with exact tangency in 3-D (DESIGN.md 3.1-3.3).
//
// Every mode is solved in the ownship's own angle, jointly over the constrained intruders: the joint margin
// F(x) = max_i coneMargin(R_i, V_b,i - V_a(x), A_t) is positive while some constrained intruder would pass
// inside A_t and zero at exact tangency. Heading mode scans x = heading from the current one on the chosen
// side, elevation mode scans x = elevation inside the limits; the first sign change is refined with toms748,
// and the clear end of the final bracket is returned. The closed forms of geometry.hpp pick the side (the
// smaller change of the most urgent intruder's relative angle) and give the combined mode's candidates.
// This replaces eqs 35-36's "largest turning angle" proxy, which is exact only for one intruder in the plane.
#include <deconflict/avoidance.hpp>

#include <boost/math/policies/policy.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace deconflict::core {

namespace {

// Heading scan step. A feasible gap between two intruders' conflict arcs narrower than this can be stepped
// over; the result is then a larger (still exact) turn, never a wrong one.
constexpr double kHeadingScanStep_rad = degToRad(2.0);
constexpr double kElevationScanStep_rad = degToRad(1.0);
// Angle tolerance of the refined root: 1e-13 rad moves a relative path by < 1e-9 m at 10 km.
constexpr double kAngleTolerance_rad = 1e-13;
constexpr std::uintmax_t kMaxRootIterations = 200;
// Best-effort grid when nothing is feasible (DESIGN 3.2: maximise the miss distance).
constexpr double kBestEffortHeadingStep_rad = degToRad(2.0);
constexpr double kBestEffortElevationStep_rad = degToRad(2.5);
// Scan step along the path from the current angles to a clear grid point, as a fraction of the path.
constexpr double kPathScanStep = 0.02;
// A combined candidate counts as clearing another intruder when its margin is at most this (cosine units):
// cone margins of exactly tangent candidates are ~1e-16; a real conflict has a margin orders larger.
constexpr double kMarginTolerance = 1e-12;

using NoThrowPolicy = boost::math::policies::policy<boost::math::policies::domain_error<boost::math::policies::ignore_error>,
                                                     boost::math::policies::evaluation_error<boost::math::policies::ignore_error>>;

// The constrained intruders of one decision: the first `count` entries of the priority order.
struct Constrained {
  const OwnshipState& own;
  std::span<const IntruderState> intruders;
  std::span<const int> order;
  double alert_m;

  // Joint margin of an ownship velocity: > 0 while some constrained intruder passes inside A_t.
  double margin(const Vec3& v_a) const noexcept {
    double worst = -std::numeric_limits<double>::infinity();
    for (int i : order) {
      const IntruderState& b = intruders[static_cast<std::size_t>(i)];
      worst = std::max(worst, coneMargin(b.position_m - own.position_m, b.velocity_mps - v_a, alert_m));
    }
    return worst;
  }

  // Smallest predicted miss (current range for receding ones) over the constrained intruders.
  double minMiss(const Vec3& v_a) const noexcept {
    double worst = std::numeric_limits<double>::infinity();
    for (int i : order) {
      const IntruderState& b = intruders[static_cast<std::size_t>(i)];
      const Vec3 r = b.position_m - own.position_m;
      const ClosestApproach ca = closestApproach(r, b.velocity_mps - v_a);
      worst = std::min(worst, ca.approach == Approach::kClosing ? ca.miss_m : r.norm());
    }
    return worst;
  }
};

// Scans x0 + side * t for t in (0, span] in steps of `step` until F <= 0, then refines the crossing.
// Returns true with the clear end of the final bracket in `x`.
template <class F>
bool firstClear(const F& f, double x0, int side, double span, double step, double& x) noexcept {
  if (!(span > 0.0)) return false;
  const int steps = std::max(1, static_cast<int>(std::ceil(span / step)));
  double t_prev = 0.0;
  double f_prev = f(x0);
  for (int k = 1; k <= steps; ++k) {
    const double t = k == steps ? span : span * k / steps;
    const double x_t = x0 + side * t;
    const double f_t = f(x_t);
    if (f_t <= 0.0) {
      if (f_t == 0.0 || !(f_prev > 0.0)) {
        x = x_t;
        return true;
      }
      const auto g = [&](double s) { return f(x0 + side * s); };
      std::uintmax_t iterations = kMaxRootIterations;
      const auto tol = [](double a, double b) { return std::fabs(b - a) <= kAngleTolerance_rad; };
      const auto bracket = boost::math::tools::toms748_solve(g, t_prev, t, f_prev, f_t, tol, iterations, NoThrowPolicy());
      // Take the end on the clear side (F <= 0); the far end t is clear by construction.
      const double clear_t = g(bracket.first) <= 0.0 ? bracket.first : (g(bracket.second) <= 0.0 ? bracket.second : t);
      x = x0 + side * clear_t;
      return true;
    }
    t_prev = t;
    f_prev = f_t;
  }
  return false;
}

int signOf(double x) noexcept { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }

struct Candidate {
  bool feasible = false;
  double heading_rad = 0.0;
  double elevation_rad = 0.0;
  int side_h = 0;
  int side_v = 0;
};

// Side of the ownship heading change that follows the most urgent intruder's smaller relative-heading change
// (section 3.1). Exactly tied (head-on) it is the right turn (-1).
int preferredHeadingSide(const OwnshipState& own, const IntruderState& b, double alert_m) noexcept {
  const Vec3 r = b.position_m - own.position_m;
  const Vec3 v_ab = b.velocity_mps - own.velocity_mps;
  const AngleBranches t = relativeHeadingTargets(r, v_ab, alert_m);
  if (!t.feasible) return -1;
  const double gamma_ab = headingOf(v_ab);
  const double d_plus = std::fabs(wrapAngle(t.plus_rad - gamma_ab));
  const double d_minus = std::fabs(wrapAngle(t.minus_rad - gamma_ab));
  const double target = d_plus < d_minus ? t.plus_rad : t.minus_rad;
  if (d_plus == d_minus) return -1;
  const AngleSolution s = ownshipHeadingForRelativeHeading(own.velocity_mps, b.velocity_mps, target);
  if (!s.feasible) return -1;
  const int side = signOf(wrapAngle(s.angle_rad - headingOf(own.velocity_mps)));
  return side == 0 ? -1 : side;
}

// Side of the ownship elevation change for the most urgent intruder's smaller relative-elevation change.
// With no usable closed form: up when the intruder is below, else down (away from it).
int preferredElevationSide(const OwnshipState& own, const IntruderState& b, const AvoidanceParams& p,
                           double alert_m) noexcept {
  const Vec3 r = b.position_m - own.position_m;
  const Vec3 v_ab = b.velocity_mps - own.velocity_mps;
  const int away = r.z() > 0.0 ? -1 : 1;
  const AngleBranches t = relativeElevationTargets(r, v_ab, alert_m);
  if (!t.feasible) return away;
  const double theta_ab = elevationOf(v_ab);
  const double d_plus = std::fabs(t.plus_rad - theta_ab);
  const double d_minus = std::fabs(t.minus_rad - theta_ab);
  const double first = d_plus <= d_minus ? t.plus_rad : t.minus_rad;
  const double second = d_plus <= d_minus ? t.minus_rad : t.plus_rad;
  const double theta_a = elevationOf(own.velocity_mps);
  for (double target : {first, second}) {
    const AngleSolution s =
        ownshipElevationForRelativeElevation(own.velocity_mps, b.velocity_mps, target, p.climb_max_rad, p.dive_max_rad);
    if (s.feasible && s.angle_rad != theta_a) return signOf(s.angle_rad - theta_a);
  }
  return away;
}

Candidate solveHeading(const Constrained& c, const OwnshipState& own, int preferred, int locked) noexcept {
  Candidate out;
  const double speed = own.velocity_mps.norm();
  const double gamma0 = headingOf(own.velocity_mps);
  const double theta0 = elevationOf(own.velocity_mps);
  if (!(speed * std::cos(theta0) > 1e-9)) return out;  // a vertical ownship cannot turn its velocity by heading
  const auto f = [&](double gamma) { return c.margin(velocityFrom(speed, gamma, theta0)); };
  const int first = locked != 0 ? locked : preferred;
  for (int side : {first, -first}) {
    double gamma = 0.0;
    if (firstClear(f, gamma0, side, kPi, kHeadingScanStep_rad, gamma)) {
      out = {true, wrapAngle(gamma), theta0, side, 0};
      return out;
    }
  }
  return out;
}

Candidate solveElevation(const Constrained& c, const OwnshipState& own, const AvoidanceParams& p, int preferred,
                         int locked) noexcept {
  Candidate out;
  const double speed = own.velocity_mps.norm();
  const double gamma0 = headingOf(own.velocity_mps);
  const double theta0 = std::clamp(elevationOf(own.velocity_mps), -p.dive_max_rad, p.climb_max_rad);
  const auto f = [&](double theta) { return c.margin(velocityFrom(speed, gamma0, theta)); };
  if (f(theta0) <= 0.0) {  // only when the current elevation was outside the limits and clamping clears it
    out = {true, gamma0, theta0, 0, signOf(theta0 - elevationOf(own.velocity_mps))};
    return out;
  }
  const int first = locked != 0 ? locked : preferred;
  for (int side : {first, -first}) {
    const double span = side > 0 ? p.climb_max_rad - theta0 : theta0 + p.dive_max_rad;
    double theta = 0.0;
    if (firstClear(f, theta0, side, span, kElevationScanStep_rad, theta)) {
      out = {true, gamma0, theta, 0, side};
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
  const double theta0 = elevationOf(own.velocity_mps);
  const double gamma0 = headingOf(own.velocity_mps);
  for (int i : c.order) {
    const IntruderState& b = c.intruders[static_cast<std::size_t>(i)];
    const Vec3 r = b.position_m - own.position_m;
    const Vec3 e = minimalTangentDirection(r, b.velocity_mps - own.velocity_mps, own.velocity_mps, c.alert_m);
    const VelocitySolution v = ownshipVelocityForRelativeDirection(own.velocity_mps, b.velocity_mps, e);
    if (!v.feasible) continue;
    const double theta = elevationOf(v.velocity_mps);
    if (theta > p.climb_max_rad || theta < -p.dive_max_rad) continue;
    if (c.margin(v.velocity_mps) > kMarginTolerance) continue;
    const double change = (v.velocity_mps - own.velocity_mps).squaredNorm();
    if (change < best_change) {
      best_change = change;
      const double gamma = headingOf(v.velocity_mps);
      out = {true, gamma, theta, signOf(wrapAngle(gamma - gamma0)), signOf(theta - theta0)};
    }
  }
  return out;
}

// Best effort when no allowed manoeuvre clears every constrained intruder: the grid point of the allowed
// angles with the largest smallest predicted miss (ties: the smallest change, found first from the centre).
Candidate bestEffort(const Constrained& c, const OwnshipState& own, const AvoidanceParams& p) noexcept {
  const double speed = own.velocity_mps.norm();
  const double gamma0 = headingOf(own.velocity_mps);
  const double theta_now = elevationOf(own.velocity_mps);
  const double theta0 = std::clamp(theta_now, -p.dive_max_rad, p.climb_max_rad);
  const bool turn = p.mode != ModePolicy::kVertical;
  const bool climb = p.mode != ModePolicy::kHorizontal;
  const int heading_steps = turn ? static_cast<int>(std::ceil(kPi / kBestEffortHeadingStep_rad)) : 0;
  const int up_steps = climb ? static_cast<int>(std::ceil((p.climb_max_rad - theta0) / kBestEffortElevationStep_rad)) : 0;
  const int down_steps = climb ? static_cast<int>(std::ceil((theta0 + p.dive_max_rad) / kBestEffortElevationStep_rad)) : 0;
  Candidate out{false, gamma0, climb ? theta0 : theta_now, 0, 0};
  double best = -1.0;
  // Headings 0, +1, -1, +2, -2, ... steps from the current one (nearer first, so ties keep the smaller turn);
  // the last step is +pi only, the same heading as -pi.
  for (int h = 0; h <= 2 * heading_steps - 1 || h == 0; ++h) {
    const int k = h % 2 == 1 ? (h + 1) / 2 : -(h / 2);
    const double gamma = gamma0 + k * kBestEffortHeadingStep_rad;
    for (int v = 0; v <= up_steps + down_steps; ++v) {
      double theta = theta_now;
      if (climb) {
        theta = v <= up_steps ? std::min(p.climb_max_rad, theta0 + v * kBestEffortElevationStep_rad)
                              : std::max(-p.dive_max_rad, theta0 - (v - up_steps) * kBestEffortElevationStep_rad);
      }
      const double miss = c.minMiss(velocityFrom(speed, gamma, theta));
      if (miss > best) {
        best = miss;
        out.heading_rad = wrapAngle(gamma);
        out.elevation_rad = theta;
      }
    }
  }
  out.side_h = signOf(wrapAngle(out.heading_rad - gamma0));
  out.side_v = signOf(out.elevation_rad - theta_now);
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
}

IntruderAssessment assessIntruder(const OwnshipState& own, const IntruderState& intruder, double alert_m) noexcept {
  IntruderAssessment a;
  const Vec3 r = intruder.position_m - own.position_m;
  a.range_m = r.norm();
  a.approach = closestApproach(r, intruder.velocity_mps - own.velocity_mps);
  a.r_res_m = alert_m - a.approach.miss_m;
  a.conflict = a.approach.approach == Approach::kClosing && a.r_res_m >= 0.0;
  a.inside = a.range_m <= alert_m;
  return a;
}

double predictedMinMiss(const Vec3& own_position_m, const Vec3& own_velocity_mps,
                        std::span<const IntruderState> intruders) noexcept {
  double worst = std::numeric_limits<double>::infinity();
  for (const IntruderState& b : intruders) {
    const Vec3 r = b.position_m - own_position_m;
    const ClosestApproach ca = closestApproach(r, b.velocity_mps - own_velocity_mps);
    worst = std::min(worst, ca.approach == Approach::kClosing ? ca.miss_m : r.norm());
  }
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
    assessments[i] = assessIntruder(own, intruders[i], alert);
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
  d.command.predicted_min_miss_m = predictedMinMiss(own.position_m, own.velocity_mps, intruders);
  if (!d.conflict) return d;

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
  const Constrained c{own, intruders, std::span<const int>(priority.data(), constrained_count), alert};
  const IntruderState& urgent = intruders[static_cast<std::size_t>(d.most_urgent)];

  Candidate k;
  Mode mode = Mode::kNone;
  const bool try_h = params.mode == ModePolicy::kAuto || params.mode == ModePolicy::kHorizontal;
  const bool try_v = params.mode == ModePolicy::kAuto || params.mode == ModePolicy::kVertical;
  const bool try_c = params.mode == ModePolicy::kAuto || params.mode == ModePolicy::kCombined;
  if (try_h) {
    k = solveHeading(c, own, lock.horizontal != 0 ? lock.horizontal : preferredHeadingSide(own, urgent, alert),
                     lock.horizontal);
    mode = Mode::kHorizontal;
  }
  if (!k.feasible && try_v) {
    k = solveElevation(c, own, params,
                       lock.vertical != 0 ? lock.vertical : preferredElevationSide(own, urgent, params, alert),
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
    k = bestEffort(c, own, params);
    d.command.status = Status::kInfeasible;
    if (c.minMiss(velocityFrom(speed, k.heading_rad, k.elevation_rad)) >= alert) {
      // Pull the grid point back along the straight path in (heading, elevation) from the current angles to the
      // first clear point, which is exactly tangent.
      const double theta_start = std::clamp(theta0, -params.dive_max_rad, params.climb_max_rad);
      const double d_gamma = wrapAngle(k.heading_rad - gamma0);
      const double d_theta = k.elevation_rad - theta_start;
      const auto f = [&](double s) {
        return c.margin(velocityFrom(speed, gamma0 + s * d_gamma, theta_start + s * d_theta));
      };
      double s = 1.0;
      if (f(0.0) <= 0.0) {
        s = 0.0;
      } else if (!firstClear(f, 0.0, 1, 1.0, kPathScanStep, s)) {
        s = 1.0;
      }
      k.heading_rad = wrapAngle(gamma0 + s * d_gamma);
      k.elevation_rad = theta_start + s * d_theta;
      k.side_h = signOf(wrapAngle(k.heading_rad - gamma0));
      k.side_v = signOf(k.elevation_rad - theta0);
      d.command.status = Status::kOk;
    }
    mode = modeOf(k, gamma0, theta0);
  }
  d.command.heading_rad = k.heading_rad;
  d.command.elevation_rad = k.elevation_rad;
  d.command.mode = mode == Mode::kNone ? modeOf(k, gamma0, theta0) : mode;
  d.command.predicted_min_miss_m = c.minMiss(velocityFrom(speed, k.heading_rad, k.elevation_rad));
  d.side.horizontal = k.side_h;
  d.side.vertical = k.side_v;
  return d;
}

}  // namespace deconflict::core
