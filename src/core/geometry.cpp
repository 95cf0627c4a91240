// Pairwise geometry of the paper (docs/design.md section 4): closest approach, alert threshold, cone margin,
// the closed forms for target relative angles and their conversion into ownship angles.
#include <deconflict/core/geometry.hpp>

#include <boost/math/policies/policy.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace deconflict::core {

namespace {

// acos/asin arguments computed from unit vectors and ratios of speeds carry a few ulps of round-off;
// 1e-12 absorbs that (and the extra error of a small denominator such as |n_h| cos(theta_ab) ~ 1e-4) while
// rejecting any genuinely infeasible geometry, whose argument exceeds 1 by far more.
constexpr double kTrigArgumentTolerance = 1e-12;
// Eq 18's discriminant (V_b.e)^2 - |V_b|^2 + |V_a|^2 is a difference of squared speeds ~1e4 m^2/s^2; round-off
// leaves ~1e-12 relative. A discriminant above -kDiscriminantTolerance * (|V_a|^2 + |V_b|^2) is a tangency.
constexpr double kDiscriminantTolerance = 1e-12;
// Horizontal speed below which a heading is undefined (1 nm/s): the heading closed form divides by it.
constexpr double kMinHorizontalSpeed_mps = 1e-9;
// Below this sine of the angle between V_ab and n, V_ab is taken as exactly along n (head-on) for the
// tie-break of section 3.1; a real sensor never resolves an angle of 1e-12 rad.
constexpr double kCollinearSine = 1e-12;
// Elevation scan of eq 17: 1 deg steps cannot straddle two roots of the smooth un-squared condition in the
// +/-30 deg envelope of a fixed-wing UAV except at a double root (a grazing tangency, which is not a crossing).
constexpr double kElevationScanStep_rad = degToRad(1.0);
constexpr double kRootTolerance_rad = 1e-14;
constexpr std::uintmax_t kMaxRootIterations = 100;

using NoThrowPolicy = boost::math::policies::policy<boost::math::policies::domain_error<boost::math::policies::ignore_error>,
                                                     boost::math::policies::evaluation_error<boost::math::policies::ignore_error>>;

// Clamps a trigonometric argument that exceeds [-1, 1] only by round-off; returns false when it is really outside.
bool clampUnit(double& x) noexcept {
  if (!(std::fabs(x) <= 1.0 + kTrigArgumentTolerance)) return false;  // also rejects NaN
  x = std::clamp(x, -1.0, 1.0);
  return true;
}

bool finite(const Vec3& v) noexcept { return v.allFinite(); }

}  // namespace

double alertThreshold(double r_safe_m, double c_r) {
  if (!std::isfinite(r_safe_m) || !(r_safe_m > 0.0))
    detail::throwPrecondition("alertThreshold", "r_safe_m = " + detail::str(r_safe_m) + " must be finite and > 0");
  if (!std::isfinite(c_r) || !(c_r >= 0.0))
    detail::throwPrecondition("alertThreshold", "c_r = " + detail::str(c_r) + " must be finite and >= 0");
  return r_safe_m * (1.0 + c_r);
}

double crFromEquation31(double tau_k_s, double relative_speed_max_mps, double r_safe_m) {
  constexpr const char* fn = "crFromEquation31";
  if (!std::isfinite(tau_k_s) || !(tau_k_s >= 0.0))
    detail::throwPrecondition(fn, "tau_k_s = " + detail::str(tau_k_s) + " must be finite and >= 0");
  if (!std::isfinite(relative_speed_max_mps) || !(relative_speed_max_mps >= 0.0))
    detail::throwPrecondition(fn, "relative_speed_max_mps = " + detail::str(relative_speed_max_mps) +
                                      " must be finite and >= 0");
  if (!std::isfinite(r_safe_m) || !(r_safe_m > 0.0))
    detail::throwPrecondition(fn, "r_safe_m = " + detail::str(r_safe_m) + " must be finite and > 0");
  // sqrt(x^2 + 1) - 1 written as x^2 / (sqrt(x^2 + 1) + 1): no cancellation for small x.
  const double x = tau_k_s * relative_speed_max_mps / r_safe_m;
  const double x2 = x * x;
  if (!std::isfinite(x2)) return x;  // sqrt(x^2 + 1) - 1 -> |x| for huge x
  return x2 / (std::sqrt(x2 + 1.0) + 1.0);
}

double coneMargin(const Vec3& r_los_m, const Vec3& v_ab_mps, double alert_m) noexcept {
  const double r2 = r_los_m.squaredNorm();
  if (r2 == 0.0) return 1.0;  // at the centre of the sphere every relative velocity counts as conflicting
  const double r = std::sqrt(r2);
  // |R| cos(delta) = sqrt(|R|^2 - A_t^2); inside the sphere delta is taken as 90 deg (every closing V_ab conflicts).
  const double cos_delta = std::sqrt(std::max(0.0, r2 - alert_m * alert_m)) / r;
  const double v2 = v_ab_mps.squaredNorm();
  if (v2 < kMinRelativeSpeedSq) return -cos_delta;
  const double cos_psi = -r_los_m.dot(v_ab_mps) / (r * std::sqrt(v2));
  return cos_psi - cos_delta;
}

AngleBranches relativeHeadingTargets(const Vec3& r_los_m, const Vec3& v_ab_mps, double alert_m) noexcept {
  AngleBranches out;
  const double r = r_los_m.norm();
  if (!(r > alert_m) || !std::isfinite(r) || !finite(v_ab_mps)) return out;  // inside: no tangent exists
  const Vec3 n = -r_los_m / r;
  const double cos_delta = std::sqrt(r * r - alert_m * alert_m) / r;
  const double n_h = std::hypot(n.x(), n.y());
  const double theta_ab = elevationOf(v_ab_mps);
  const double denominator = n_h * std::cos(theta_ab);
  if (!(denominator > 0.0)) return out;  // vertical line of sight or vertical V_ab: heading has no effect
  double arg = (cos_delta - n.z() * std::sin(theta_ab)) / denominator;
  if (!clampUnit(arg)) return out;
  const double gamma_n = std::atan2(n.y(), n.x());
  const double half_width = std::acos(arg);
  out.feasible = true;
  out.plus_rad = wrapAngle(gamma_n + half_width);
  out.minus_rad = wrapAngle(gamma_n - half_width);
  return out;
}

AngleBranches relativeElevationTargets(const Vec3& r_los_m, const Vec3& v_ab_mps, double alert_m) noexcept {
  AngleBranches out;
  const double r = r_los_m.norm();
  if (!(r > alert_m) || !std::isfinite(r) || !finite(v_ab_mps)) return out;
  const Vec3 n = -r_los_m / r;
  const double cos_delta = std::sqrt(r * r - alert_m * alert_m) / r;
  const Vec3 u = horizontalUnit(headingOf(v_ab_mps));
  const double p = n.x() * u.x() + n.y() * u.y();
  const double q = n.z();
  const double rho = std::hypot(p, q);
  if (!(rho > 0.0)) return out;  // n orthogonal to the vertical plane of V_ab: elevation has no effect
  double arg = cos_delta / rho;
  if (!clampUnit(arg)) return out;
  const double centre = std::atan2(q, p);
  const double half_width = std::acos(arg);
  out.feasible = true;
  out.plus_rad = wrapAngle(centre + half_width);
  out.minus_rad = wrapAngle(centre - half_width);
  return out;
}

AngleSolution ownshipHeadingForRelativeHeading(const Vec3& v_a_mps, const Vec3& v_b_mps,
                                               double relative_heading_rad) noexcept {
  AngleSolution out;
  if (!finite(v_a_mps) || !finite(v_b_mps) || !std::isfinite(relative_heading_rad)) return out;
  const double c_a = std::hypot(v_a_mps.x(), v_a_mps.y());
  const double c_b = std::hypot(v_b_mps.x(), v_b_mps.y());
  if (!(c_a > kMinHorizontalSpeed_mps)) return out;  // heading of a vertical ownship does not move V_ab
  const double gamma_a = headingOf(v_a_mps);
  const double d_b = headingOf(v_b_mps) - relative_heading_rad;
  double s = c_b / c_a * std::sin(d_b);
  if (!clampUnit(s)) return out;
  const double a = std::asin(s);
  const double along_b = c_b * std::cos(d_b);
  const double along_a = c_a * std::sqrt(std::max(0.0, 1.0 - s * s));  // c_a |cos(asin s)|
  // Branch gamma_ab* + asin(s): cos(gamma_a* - gamma_ab*) = +sqrt(1 - s^2); branch + pi - asin(s): the opposite.
  const double candidates[2] = {wrapAngle(relative_heading_rad + a), wrapAngle(relative_heading_rad + kPi - a)};
  const double closing[2] = {along_b - along_a, along_b + along_a};
  for (int i = 0; i < 2; ++i) {
    if (!(closing[i] > 0.0)) continue;
    if (!out.feasible ||
        std::fabs(wrapAngle(candidates[i] - gamma_a)) < std::fabs(wrapAngle(out.angle_rad - gamma_a))) {
      out.feasible = true;
      out.angle_rad = candidates[i];
      out.closing_speed_mps = closing[i];
    }
  }
  return out;
}

AngleSolution ownshipElevationForRelativeElevation(const Vec3& v_a_mps, const Vec3& v_b_mps,
                                                   double relative_elevation_rad, double climb_max_rad,
                                                   double dive_max_rad) noexcept {
  AngleSolution out;
  if (!finite(v_a_mps) || !finite(v_b_mps) || !std::isfinite(relative_elevation_rad) ||
      !std::isfinite(climb_max_rad) || !std::isfinite(dive_max_rad))
    return out;
  const double lo = std::max(-dive_max_rad, -kPi / 2.0);
  const double hi = std::min(climb_max_rad, kPi / 2.0);
  if (lo > hi || std::fabs(relative_elevation_rad) > kPi / 2.0) return out;  // no elevation lies there
  const double speed = v_a_mps.norm();
  if (!(speed > 0.0)) return out;
  const Vec3 u = horizontalUnit(headingOf(v_a_mps));
  const double theta_a = elevationOf(v_a_mps);
  const double ct = std::cos(relative_elevation_rad);
  const double st = std::sin(relative_elevation_rad);
  const auto relative = [&](double theta) -> Vec3 {
    return v_b_mps - speed * Vec3(std::cos(theta) * u.x(), std::cos(theta) * u.y(), std::sin(theta));
  };
  // Un-squared condition: |W| sin(elev(W) - theta_ab*) = W_z cos(theta_ab*) - |W_h| sin(theta_ab*) = 0.
  const auto condition = [&](double theta) {
    const Vec3 w = relative(theta);
    return w.z() * ct - std::hypot(w.x(), w.y()) * st;
  };
  const auto accept = [&](double theta) {
    const Vec3 w = relative(theta);
    if (w.squaredNorm() < kMinRelativeSpeedSq) return;  // W = 0 satisfies the condition but has no elevation
    // A root with W vertical and opposite to the target (theta_ab* = +/-pi/2) is spurious.
    if (std::fabs(elevationOf(w) - relative_elevation_rad) > 1e-6) return;
    if (!out.feasible || std::fabs(theta - theta_a) < std::fabs(out.angle_rad - theta_a)) {
      out.feasible = true;
      out.angle_rad = theta;
      out.closing_speed_mps = w.norm();
    }
  };
  const int steps = std::max(1, static_cast<int>(std::ceil((hi - lo) / kElevationScanStep_rad)));
  double x0 = lo;
  double f0 = condition(x0);
  if (f0 == 0.0) accept(x0);
  for (int k = 1; k <= steps; ++k) {
    const double x1 = k == steps ? hi : lo + (hi - lo) * k / steps;
    const double f1 = condition(x1);
    if (f1 == 0.0) {
      accept(x1);
    } else if (f0 != 0.0 && (f0 < 0.0) != (f1 < 0.0)) {
      std::uintmax_t iterations = kMaxRootIterations;
      const auto tol = [](double a, double b) { return std::fabs(b - a) <= kRootTolerance_rad; };
      const auto bracket =
          boost::math::tools::toms748_solve(condition, x0, x1, f0, f1, tol, iterations, NoThrowPolicy());
      accept(0.5 * (bracket.first + bracket.second));
    }
    x0 = x1;
    f0 = f1;
  }
  return out;
}

Vec3 minimalTangentDirection(const Vec3& r_los_m, const Vec3& v_ab_mps, const Vec3& v_a_mps,
                             double alert_m) noexcept {
  const double r = r_los_m.norm();
  if (!(r > 0.0)) {
    // At the centre no direction is preferred; keep the current relative direction (or +x without one).
    const double v = v_ab_mps.norm();
    return v > 0.0 ? Vec3(v_ab_mps / v) : Vec3::UnitX();
  }
  const Vec3 n = -r_los_m / r;
  if (!(r > alert_m)) return -n;  // inside: no tangent; the receding direction is the nearest escape
  const double sin_delta = alert_m / r;
  const double cos_delta = std::sqrt(std::max(0.0, 1.0 - sin_delta * sin_delta));
  Vec3 w = v_ab_mps - v_ab_mps.dot(n) * n;
  const double v = v_ab_mps.norm();
  if (!(w.norm() > kCollinearSine * v) || !(v > 0.0)) {
    // Exactly head-on (or no relative motion): V_ab must swing to the ownship's left so that V_a = V_b - k e
    // swings to its right (the right-turn tie-break of section 3.1). Project that onto the plane normal to n;
    // when it is along n (n horizontal and abeam), fall back to +x, then +y.
    const double gamma_a = headingOf(v_a_mps);
    const Vec3 fallbacks[3] = {Vec3(-std::sin(gamma_a), std::cos(gamma_a), 0.0), Vec3::UnitX(), Vec3::UnitY()};
    for (const Vec3& f : fallbacks) {
      w = f - f.dot(n) * n;
      if (w.norm() > 1e-6) break;
    }
  }
  // w is a difference of nearly equal vectors when V_ab lies near the axis: its round-off along n, eps |V_ab|, is
  // then a large part of it, and tilts e off the cone by up to sin(delta) eps / sin(psi). A second projection takes
  // it out ("twice is enough"; docs/reliability.md finding 9).
  w -= w.dot(n) * n;
  w.normalize();
  return cos_delta * n + sin_delta * w;
}

VelocitySolution ownshipVelocityForRelativeDirection(const Vec3& v_a_mps, const Vec3& v_b_mps,
                                                     const Vec3& direction) noexcept {
  VelocitySolution out;
  if (!finite(v_a_mps) || !finite(v_b_mps) || !finite(direction)) return out;
  const double norm = direction.norm();
  if (!(norm > 0.0)) return out;
  const Vec3 e = direction / norm;
  const double be = v_b_mps.dot(e);
  const double va2 = v_a_mps.squaredNorm();
  const double vb2 = v_b_mps.squaredNorm();
  double disc = be * be - vb2 + va2;
  if (disc < 0.0) {
    if (disc < -kDiscriminantTolerance * (va2 + vb2)) return out;  // the speed circle misses the ray
    disc = 0.0;
  }
  const double root = std::sqrt(disc);
  const double ks[2] = {be + root, be - root};
  double best = std::numeric_limits<double>::infinity();
  for (double k : ks) {
    if (!(k > 0.0)) continue;
    const Vec3 candidate = v_b_mps - k * e;
    const double change = (candidate - v_a_mps).squaredNorm();
    if (change < best) {
      best = change;
      out.feasible = true;
      out.velocity_mps = candidate;
    }
  }
  return out;
}

}  // namespace deconflict::core
