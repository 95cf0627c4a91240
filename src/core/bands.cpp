// Bands (include/deconflict/core/bands.hpp): the ownship's path for one value of one dimension, the conflict test
// along it, and the edges as the test's own boundary (a scan, then bisection of each change).
#include <deconflict/core/bands.hpp>

#include "root_scan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace deconflict::core {

namespace {

constexpr const char* kValidate = "BandsParams::validate";
constexpr const char* kCompute = "BandsSolver::compute";
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint8_t kRecoveryBit = 1u << kMaxAlertLevels;
// Below this (m) an altitude is the ownship's own: no climb to fly (a micrometre, far below any altimeter).
constexpr double kSameAltitude_m = 1e-6;
// The scan looks this far either side of a closed-form track edge (rad): well above the round-off of the edge's
// closed form (~1e-15 rad) and well below the 1e-6 rad the edges are held to, so an interval between two edges
// narrower than the scan step is still seen, and one narrower than 2e-9 rad is taken as a point.
constexpr double kSeedOffset_rad = 1e-9;
// An upper bound on the closed-form edges of one intruder and one volume (closedFormEdges; about 30 at most).
constexpr std::size_t kCandidatesPerVolume = 64;
// The certified scan's shortest step (rad, m/s or m): next to an edge its radius shrinks with the distance to it,
// and below this it steps uncertified, so an interval narrower than this could go unseen (as one narrower than
// 4 kSeedOffset_rad is a touching point anyway).
constexpr double kCertifiedFloor = kSeedOffset_rad;
// The certified scan's work bound, in fixed scans of the longest dimension (BandsSolver::certifiedFallbacks counts
// the scans that reach it).
constexpr std::size_t kCertifiedBudgetScans = 64;

void requirePositive(const std::string& field, double x, bool infinity_allowed = false) {
  if (!(infinity_allowed && x == kInf)) requireFinite(kValidate, field.c_str(), x);
  if (!(x > 0.0)) detail::throwPrecondition(kValidate, field + " = " + detail::str(x) + " must be > 0");
}

double scanStep(const BandsParams& p, BandDimension dim) noexcept {
  switch (dim) {
    case BandDimension::kHorizontalDirection: return p.step_direction_rad;
    case BandDimension::kHorizontalSpeed: return p.step_speed_mps;
    case BandDimension::kVerticalSpeed: return p.step_vertical_speed_mps;
    case BandDimension::kAltitude: return p.step_altitude_m;
  }
  return p.step_altitude_m;
}

// ---- Closed-form edges (instantaneous manoeuvres) ------------------------------------------------------------------
// For one intruder, one volume and one horizon H, the value x of a dimension conflicts when the sets of
// WellClearVolume::violationTimes (a horizontal one, the union of at most two intervals, and a vertical one; the
// sphere's one 3-D interval) meet each other and the window [0, H]. As x moves, that can only change where an end of
// one set crosses an end of another (or 0, or H), where a set appears or vanishes (a tangency: its quadratic's
// double root), or where a test switches form (the do365 HMD test, the no-relative-motion thresholds). Every such
// value is solved in closed form below and handed to `add`; the solver then takes each interval between two
// consecutive values as one region (its middle's). Extra values are harmless (two intervals of one region merge);
// a missing one would merge two regions, which the brute-force tests look for.
//
// For the track and the horizontal speed only the horizontal relative velocity w = v_b,h - u moves (u the ownship's
// horizontal velocity), and each crossing of a horizontal end with a fixed time T is a conic in w:
//   alpha |w|^2 + beta . w + gamma = 0,
// substituted u = g (cos theta, sin theta) a linear equation in (cos theta, sin theta) (two angles), u = x e a
// quadratic in x. For the vertical speed only w_z = v_b,z - v_z moves and each crossing is linear in it (a quadratic
// for the sphere); for the altitude the level-off point moves and each crossing is linear in the altitude.

// The real roots of a x^2 + b x + c = 0 (a linear equation when a is 0; nothing when a and b are): the stable form.
template <typename Add>
void quadraticRoots(double a, double b, double c, Add&& add) {
  if (a == 0.0) {
    if (b != 0.0) add(-c / b);
    return;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  add(q / a);
  if (q != 0.0) add(c / q);
}

// A conic in w: alpha |w|^2 + beta . w + gamma = 0, beta = (bx, by).
struct Conic {
  double alpha = 0.0, bx = 0.0, by = 0.0, gamma = 0.0;
};
// The conic of the horizontal range at time T being `radius`: |s + w T|^2 = radius^2.
Conic rangeAt(double sx, double sy, double t, double radius_sq) { return {t * t, 2.0 * t * sx, 2.0 * t * sy, sx * sx + sy * sy - radius_sq}; }

// Where the ownship's horizontal velocity u, with w = v_b,h - u, puts w on the conic:
//   alpha |u|^2 - n . u + k = 0,  n = 2 alpha v_b,h + beta,  k = alpha |v_b,h|^2 + beta . v_b,h + gamma.
// Track (|u| = g): n . u = alpha g^2 + k, two angles about the direction of n.
template <typename Add>
void trackOnConic(const Conic& c, double vx, double vy, double g, Add&& add) {
  const double nx = 2.0 * c.alpha * vx + c.bx, ny = 2.0 * c.alpha * vy + c.by;
  const double k = c.alpha * (vx * vx + vy * vy) + c.bx * vx + c.by * vy + c.gamma;
  const double n = std::hypot(nx, ny), rhs = c.alpha * g * g + k;
  if (!(n > 0.0) || !(g > 0.0) || std::abs(rhs) > g * n) return;
  const double toward = std::atan2(ny, nx), half = std::acos(std::clamp(rhs / (g * n), -1.0, 1.0));
  add(toward - half);
  add(toward + half);
}
// Horizontal speed (u = x e): alpha x^2 - (n . e) x + k = 0.
template <typename Add>
void speedOnConic(const Conic& c, double vx, double vy, double ex, double ey, Add&& add) {
  const double nx = 2.0 * c.alpha * vx + c.bx, ny = 2.0 * c.alpha * vy + c.by;
  const double k = c.alpha * (vx * vx + vy * vy) + c.bx * vx + c.by * vy + c.gamma;
  quadraticRoots(c.alpha, -(nx * ex + ny * ey), k, add);
}

// The track angles at which the relative line s + w t is tangent to the circle of `radius` (its miss distance is the
// radius): w along one of the two tangent directions e of the cone about -s, so u = v_b - lambda e with |u| = g, a
// quadratic in lambda. Only when the intruder is outside the circle (inside, the horizontal set holds t = 0
// whatever the track, and no tangency changes anything).
template <typename Add>
void trackTangencies(double sx, double sy, double vx, double vy, double g, double radius, Add&& add) {
  const double d = std::hypot(sx, sy);
  if (!(g > 0.0) || !(d > radius)) return;
  const double half = std::asin(radius / d), base = std::atan2(-sy, -sx);
  for (const double side : {-1.0, 1.0}) {
    const double ex = std::cos(base + side * half), ey = std::sin(base + side * half);
    const double ve = vx * ex + vy * ey, disc = ve * ve - (vx * vx + vy * vy) + g * g;
    if (disc < 0.0) continue;
    for (const double root : {-1.0, 1.0}) {
      const double lambda = ve + root * std::sqrt(disc);
      add(std::atan2(vy - lambda * ey, vx - lambda * ex));
    }
  }
}
// The same for the horizontal speed: (s x w)^2 = radius^2 |w|^2 with w = v_b - x e, a quadratic in x.
template <typename Add>
void speedTangencies(double sx, double sy, double vx, double vy, double ex, double ey, double radius, Add&& add) {
  if (!(std::hypot(sx, sy) > radius)) return;
  const double s0 = sx * vy - sy * vx, se = sx * ey - sy * ex, r2 = radius * radius;
  quadraticRoots(se * se - r2, -2.0 * s0 * se + 2.0 * r2 * (vx * ex + vy * ey), s0 * s0 - r2 * (vx * vx + vy * vy), add);
}

// Whether a dimension's instantaneous edges have a closed form for every volume of the params: all but DO-365's time
// to co-altitude on the altitude's two-piece path, which is left to the scan. (The quartics, the sphere's cone in the
// track and the vanishing of the tau_mod set alone when hmd_m > dmod_m, are solved by internal::trigQuadraticRoots
// and realRootsIn, core/polynomial.hpp.)
bool hasClosedForm(const BandsParams& p, BandDimension dim) noexcept {
  for (int k = 0; k <= p.level_count; ++k) {
    const WellClearVolume& w = k < p.level_count ? p.levels[static_cast<std::size_t>(k)].volume : p.recovery_volume;
    if (w.kind == VolumeKind::kDo365 && w.tcoa_s > 0.0 && dim == BandDimension::kAltitude) return false;
  }
  return true;
}

// The closed-form candidate edges of one intruder for one volume within horizon H (see above), for an instantaneous
// change of `dim`; `vertical_rate` is the rate an altitude is flown to.
template <typename Add>
void closedFormEdges(BandDimension dim, const WellClearVolume& w, const OwnshipState& own, const IntruderState& b,
                     double horizon, double vertical_rate, const std::array<double, 2>& range, Add&& add) {
  const Vec3 s = b.position_m - own.position_m;
  const Vec3& v0 = own.velocity_mps;
  const Vec3 vrel = b.velocity_mps - v0;
  const double sx = s.x(), sy = s.y(), sz = s.z(), vbx = b.velocity_mps.x(), vby = b.velocity_mps.y();
  const double vbz = b.velocity_mps.z();
  const bool finite_horizon = std::isfinite(horizon);
  // The times a moving end may meet: the horizon and the fixed set's ends inside (0, H].
  std::array<double, 8> times{};
  std::size_t nt = 0;
  auto addTime = [&](double t) {
    if (t > 0.0 && t <= horizon && std::isfinite(t) && nt < times.size()) times[nt++] = t;
  };
  if (finite_horizon) addTime(horizon);

  switch (dim) {
    case BandDimension::kHorizontalDirection:
    case BandDimension::kHorizontalSpeed: {
      const double g = std::hypot(v0.x(), v0.y());
      const Vec3 e = horizontalUnit(headingOf(v0));
      auto onConic = [&](const Conic& c) {
        if (dim == BandDimension::kHorizontalDirection) trackOnConic(c, vbx, vby, g, add);
        else speedOnConic(c, vbx, vby, e.x(), e.y(), add);
      };
      auto tangent = [&](double radius) {
        if (dim == BandDimension::kHorizontalDirection) trackTangencies(sx, sy, vbx, vby, g, radius, add);
        else speedTangencies(sx, sy, vbx, vby, e.x(), e.y(), radius, add);
      };
      if (w.kind == VolumeKind::kSphere) {
        // The 3-D interval's tangency (the speed only: in the track a quartic, left to the scan, which these values
        // seed), its entry at H, no relative motion.
        const double wz = vrel.z(), kk = s.squaredNorm() - w.radius_m * w.radius_m;
        const double p0 = sx * vbx + sy * vby + sz * wz;
        if (kk > 0.0 && dim == BandDimension::kHorizontalSpeed) {
          const double qe = sx * e.x() + sy * e.y();
          quadraticRoots(qe * qe - kk, -2.0 * p0 * qe + 2.0 * kk * (vbx * e.x() + vby * e.y()),
                         p0 * p0 - kk * (vbx * vbx + vby * vby + wz * wz), add);
        }
        if (kk > 0.0 && dim == BandDimension::kHorizontalDirection) {
          // The same tangency in the track: s . w = p0 - g (s_x cos + s_y sin) and |w|^2 = |v_b,h|^2 + g^2 + w_z^2
          // - 2 g (v_b,x cos + v_b,y sin), so (s . w)^2 - |w|^2 (|s|^2 - R^2) is a trigonometric quadratic.
          // Its roots refined on the same function as R^2 |w|^2 - |s x w|^2 in long double: no cancellation between
          // two terms of size (|s| |w|)^2, so a root next to a double one (a sliver of a band) is held to ~1e-11 rad.
          const internal::TrigQuadratic ww{vbx * vbx + vby * vby + g * g + wz * wz, -2.0 * g * vbx, -2.0 * g * vby, 0.0, 0.0};
          const long double r2 = static_cast<long double>(w.radius_m) * w.radius_m;
          const auto exact = [&](double theta) {
            const long double wx = vbx - static_cast<long double>(g) * std::cos(static_cast<long double>(theta));
            const long double wy = vby - static_cast<long double>(g) * std::sin(static_cast<long double>(theta));
            const long double wzl = wz, sxl = sx, syl = sy, szl = sz;
            const long double cx = syl * wzl - szl * wy, cy = szl * wx - sxl * wzl, cz = sxl * wy - syl * wx;
            return static_cast<double>(r2 * (wx * wx + wy * wy + wzl * wzl) - (cx * cx + cy * cy + cz * cz));
          };
          internal::trigQuadraticRoots(internal::squareOfTrigLinear(p0, -g * sx, -g * sy) + (-kk) * ww, exact, add);
        }
        if (finite_horizon) onConic(rangeAt(sx, sy, horizon, w.radius_m * w.radius_m - (sz + wz * horizon) * (sz + wz * horizon)));
        onConic({1.0, 0.0, 0.0, wz * wz - kMinRelativeSpeedSq});
        return;
      }
      // The vertical set does not move: its ends are fixed times.
      const WellClearVolume::ViolationTimes sets = w.violationTimes(s, vrel);
      addTime(sets.vertical.lo);
      addTime(sets.vertical.hi);
      const double radius = w.kind == VolumeKind::kCylinder ? w.dthr_m : w.dmod_m;
      tangent(radius);
      if (w.kind == VolumeKind::kDo365) tangent(w.hmd_m);  // the HMD test switches
      onConic({1.0, 0.0, 0.0, -kMinRelativeSpeedSq});       // no relative motion
      for (std::size_t i = 0; i < nt; ++i) {
        const double t = times[i];
        onConic(rangeAt(sx, sy, t, radius * radius));
        if (w.kind == VolumeKind::kDo365) {
          // tau_mod = TTHR at T: r(T)^2 + TTHR s(T) . w = DMOD^2; and the closest approach at T: s(T) . w = 0.
          onConic({t * (t + w.tthr_s), (2.0 * t + w.tthr_s) * sx, (2.0 * t + w.tthr_s) * sy, sx * sx + sy * sy - radius * radius});
          onConic({t, sx, sy, 0.0});
        }
      }
      if (w.kind == VolumeKind::kDo365 && w.tthr_s > 0.0) onConic({0.0, w.tthr_s * sx, w.tthr_s * sy, sx * sx + sy * sy - radius * radius});
      if (w.kind == VolumeKind::kDo365 && w.hmd_m > w.dmod_m && w.tthr_s > 0.0) {
        // With HMD > DMOD the tau_mod set can vanish on its own: where its quadratic's discriminant is 0,
        //   (s . w)^2 + (TTHR^2 / 4) |w|^2 |w|^2 + (DMOD^2 - |s|^2) |w|^2 = 0   (horizontal parts),
        // with s . w and |w|^2 linear in (cos, sin) of the track (a trigonometric quadratic) and, in the speed,
        // linear and quadratic in x (a quartic).
        const double ss = sx * sx + sy * sy, quarter = 0.25 * w.tthr_s * w.tthr_s, left = w.dmod_m * w.dmod_m - ss;
        const double sv0 = sx * vbx + sy * vby, vv0 = vbx * vbx + vby * vby;
        // The same function from w itself, in long double (roots next to a double one, as for the sphere).
        const auto exactAt = [&](long double wx, long double wy) {
          const long double sv = sx * wx + sy * wy, vv = wx * wx + wy * wy;
          return static_cast<double>(sv * sv + static_cast<long double>(quarter) * vv * vv +
                                     (static_cast<long double>(w.dmod_m) * w.dmod_m - (static_cast<long double>(sx) * sx + static_cast<long double>(sy) * sy)) * vv);
        };
        if (dim == BandDimension::kHorizontalDirection) {
          const internal::TrigQuadratic vv{vv0 + g * g, -2.0 * g * vbx, -2.0 * g * vby, 0.0, 0.0};
          internal::trigQuadraticRoots(
              internal::squareOfTrigLinear(sv0, -g * sx, -g * sy) + quarter * internal::squareOfTrigLinear(vv.a0, vv.a1, vv.b1) + left * vv,
              [&](double theta) {
                return exactAt(vbx - static_cast<long double>(g) * std::cos(static_cast<long double>(theta)),
                               vby - static_cast<long double>(g) * std::sin(static_cast<long double>(theta)));
              },
              add);
        } else {
          // In y = x - x_c (x_c the middle of the range, so that the coefficients stay small where the roots are):
          // s . w = a - q y, |w|^2 = m + n y + y^2.
          const double xc = 0.5 * (range[0] + range[1]);
          const double q = sx * e.x() + sy * e.y(), ev = -2.0 * (vbx * e.x() + vby * e.y());
          const double a = sv0 - q * xc, m = vv0 + ev * xc + xc * xc, n = ev + 2.0 * xc;
          const Polynomial quartic{{a * a + quarter * m * m + left * m, -2.0 * a * q + quarter * 2.0 * m * n + left * n,
                                    q * q + quarter * (n * n + 2.0 * m) + left, quarter * 2.0 * n, quarter}, 4};
          realRootsIn(
              quartic, range[0] - xc, range[1] - xc,
              [&](double y) {
                const long double x = static_cast<long double>(xc) + y;
                return exactAt(vbx - x * e.x(), vby - x * e.y());
              },
              [&](double y) { add(xc + y); });
        }
      }
      return;
    }
    case BandDimension::kVerticalSpeed: {
      // x = v_z, the relative w_z = v_b,z - x.
      auto addWz = [&](double wz) { add(vbz - wz); };
      addWz(kMinVerticalSpeed_mps);
      addWz(-kMinVerticalSpeed_mps);
      if (w.kind == VolumeKind::kSphere) {
        const double wx = vrel.x(), wy = vrel.y(), ww = wx * wx + wy * wy, r2 = w.radius_m * w.radius_m;
        const double kk = s.squaredNorm() - r2, p0 = sx * wx + sy * wy;
        if (kk > 0.0) quadraticRoots(sz * sz - kk, 2.0 * p0 * sz, p0 * p0 - kk * ww, addWz);
        if (finite_horizon) {
          const double hx = sx + wx * horizon, hy = sy + wy * horizon, left = r2 - hx * hx - hy * hy;
          if (left >= 0.0) {
            addWz((-sz + std::sqrt(left)) / horizon);
            addWz((-sz - std::sqrt(left)) / horizon);
          }
        }
        if (kMinRelativeSpeedSq - ww >= 0.0) {
          addWz(std::sqrt(kMinRelativeSpeedSq - ww));
          addWz(-std::sqrt(kMinRelativeSpeedSq - ww));
        }
        return;
      }
      // The horizontal sets do not move: their ends are fixed times; the vertical set's ends are linear in 1 / w_z.
      const WellClearVolume::ViolationTimes sets = w.violationTimes(s, vrel);
      for (const TimeInterval& h : sets.horizontal) {
        addTime(h.lo);
        addTime(h.hi);
      }
      for (std::size_t i = 0; i < nt; ++i) {
        addWz((w.zthr_m - sz) / times[i]);
        addWz((-w.zthr_m - sz) / times[i]);
      }
      if (w.kind == VolumeKind::kDo365 && w.tcoa_s > 0.0) {
        // The time-to-co-altitude window's start at T (0 too): -s_z / w_z - TCOA = T; and where it takes over.
        addWz(-sz / w.tcoa_s);
        for (std::size_t i = 0; i < nt; ++i) addWz(-sz / (times[i] + w.tcoa_s));
        addWz(w.zthr_m / w.tcoa_s);
        addWz(-w.zthr_m / w.tcoa_s);
      }
      return;
    }
    case BandDimension::kAltitude: {
      // x = the altitude flown to at vertical_rate (sign of x - z_a), reached at t_r = (x - z_a) / rate, then level.
      const double za = own.position_m.z();
      add(za + kSameAltitude_m);
      add(za - kSameAltitude_m);
      const Vec3 level(vrel.x(), vrel.y(), vbz);
      const WellClearVolume::ViolationTimes sets = w.violationTimes(s, level);
      std::size_t fixed = nt;
      if (w.kind != VolumeKind::kSphere) {
        for (const TimeInterval& h : sets.horizontal) {
          addTime(h.lo);
          addTime(h.hi);
        }
        fixed = nt;
      }
      for (const double rate : {vertical_rate, -vertical_rate}) {
        // The climb: the same path for every x on this side until t_r; it conflicts once t_r passes its entry.
        const Vec3 climb(vrel.x(), vrel.y(), vbz - rate);
        if (const std::optional<double> entry = w.entryTime(s, climb, horizon)) add(za + rate * *entry);
        for (std::size_t i = 0; i < fixed; ++i) add(za + rate * times[i]);  // t_r meets a fixed time
        if (w.kind == VolumeKind::kSphere) {
          // Level at x from t_r: at t_r on the sphere (a quadratic in t_r), at H on it, tangent to it.
          const double wx = vrel.x(), wy = vrel.y(), r2 = w.radius_m * w.radius_m, dz = vbz - rate;
          quadraticRoots(wx * wx + wy * wy + dz * dz, 2.0 * (sx * wx + sy * wy + sz * dz), sx * sx + sy * sy + sz * sz - r2,
                         [&](double tr) { if (tr >= 0.0) add(za + rate * tr); });
          continue;
        }
        // Level at x from t_r: |z_b(t) - x| = ZTHR at t = t_r, z_b(t) = z_a + s_z + v_b,z t with t_r = (x - z_a) / rate.
        const double den = 1.0 - vbz / rate;
        if (den != 0.0) {
          add((za + sz + w.zthr_m) / den - (vbz / rate) * za / den);
          add((za + sz - w.zthr_m) / den - (vbz / rate) * za / den);
        }
      }
      if (w.kind == VolumeKind::kSphere) {
        const double wx = vrel.x(), wy = vrel.y(), ww = wx * wx + wy * wy, r2 = w.radius_m * w.radius_m;
        if (finite_horizon) {
          const double hx = sx + wx * horizon, hy = sy + wy * horizon, left = r2 - hx * hx - hy * hy;
          if (left >= 0.0) {
            add(za + sz + vbz * horizon + std::sqrt(left));
            add(za + sz + vbz * horizon - std::sqrt(left));
          }
        }
        // The level line's miss distance is the radius: y = z_a + s_z - x, y^2 |w_h|^2 - 2 y v_b,z P + c = 0.
        const double bb = ww + vbz * vbz, p0 = sx * wx + sy * wy;
        if (bb >= kMinRelativeSpeedSq) {
          quadraticRoots(ww, -2.0 * vbz * p0, (sx * sx + sy * sy) * bb - p0 * p0 - r2 * bb,
                         [&](double y) { add(za + sz - y); });
        }
        return;
      }
      // Level at x, a fixed time T inside: x = z_b(T) +- ZTHR.
      for (std::size_t i = 0; i < nt; ++i) {
        add(za + sz + vbz * times[i] + w.zthr_m);
        add(za + sz + vbz * times[i] - w.zthr_m);
      }
      return;
    }
  }
}

// One piece of the ownship's path: from t0 for `duration` at constant velocity, starting at p.
struct Segment {
  double t0 = 0.0;
  double duration = 0.0;
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
};

// The changing phase of a kinematic track, speed or vertical-speed change: how long it lasts and its signed rate
// (rad/s or m/s^2). What every chord depends on besides its time is the path's start (BandPathStart).
using Start = BandPathStart;
struct Change {
  double duration = 0.0;
  double rate = 0.0;
};
Change changeOf(const BandsParams& p, BandDimension dim, const Start& st, double value) noexcept {
  switch (dim) {
    case BandDimension::kHorizontalDirection: {
      if (!(st.g0 > 0.0)) return {};
      const double turn = wrapAngle(value - st.h0);
      return {std::abs(turn) / p.turn_rate_rad_s, std::copysign(p.turn_rate_rad_s, turn)};
    }
    case BandDimension::kHorizontalSpeed:
      return {std::abs(value - st.g0) / p.horizontal_accel_mps2, std::copysign(p.horizontal_accel_mps2, value - st.g0)};
    case BandDimension::kVerticalSpeed:
      return {std::abs(value - st.v0.z()) / p.vertical_accel_mps2, std::copysign(p.vertical_accel_mps2, value - st.v0.z())};
    case BandDimension::kAltitude: return {};
  }
  return {};
}
// The chord velocity over [ts, ts + d] of a change at `rate`: the speed and the vertical speed change linearly, the
// track turns at a constant rate (a chord of a turn from heading h over dh is g dt sinc(dh / 2) along h + dh / 2).
Vec3 chordVelocity(BandDimension dim, const Start& st, double rate, double ts, double d) noexcept {
  switch (dim) {
    case BandDimension::kHorizontalDirection: {
      const double dh = rate * d;
      const double mid = st.h0 + rate * ts + 0.5 * dh;
      const double chord = st.g0 * sinc(0.5 * dh);
      return {chord * std::cos(mid), chord * std::sin(mid), st.v0.z()};
    }
    case BandDimension::kHorizontalSpeed: {
      const double g = st.g0 + rate * (ts + 0.5 * d);
      return {g * st.u.x(), g * st.u.y(), st.v0.z()};
    }
    case BandDimension::kVerticalSpeed: return {st.v0.x(), st.v0.y(), st.v0.z() + rate * (ts + 0.5 * d)};
    case BandDimension::kAltitude: break;
  }
  return st.v0;
}

// The ownship's path for one value, as segments handed to `visit` (which returns true to stop), up to `horizon`.
// Kinematic changes are chords of `step` with exact end points (chordVelocity). With `prefixes` (the left/decrease
// and right/increase tables), the full chords a table holds are not flown again: the path starts after them and
// `skipped` is handed the table and how many of its chords were skipped (their conflict bits and margins).
template <typename Visit, typename Skipped>
void forEachSegment(const BandsParams& p, BandDimension dim, Manoeuvre man, const OwnshipState& own, double value,
                    double horizon, const Start& st, Visit&& visit, const std::array<BandChordPrefix, 2>* prefixes,
                    Skipped&& skipped) {
  const Vec3& v0 = own.velocity_mps;
  const double g0 = st.g0;
  Vec3 pos = own.position_m;
  double t = 0.0;
  const double dt = p.kinematic_step_s;
  // The changing phase, chord by chord.
  auto changing = [&](const Change& c) {
    if (prefixes != nullptr) {
      const BandChordPrefix& table = (*prefixes)[c.rate > 0.0 ? 1 : 0];
      std::size_t k = 0;
      while (k + 1 < table.t.size() && table.t[k] < horizon && c.duration - table.t[k] >= dt) ++k;
      if (k > 0) {
        t = table.t[k];
        pos = table.pos[k];
        skipped(table, k);
      }
    }
    while (t < c.duration && t < horizon) {
      const double d = std::min(dt, c.duration - t);
      const Vec3 chord = chordVelocity(dim, st, c.rate, t, d);
      if (visit(Segment{t, d, pos, chord})) return true;
      pos += chord * d;
      t += d;
    }
    return false;
  };
  auto straight = [&](const Vec3& v) { if (t < horizon) visit(Segment{t, kInf, pos, v}); };

  switch (dim) {
    case BandDimension::kHorizontalDirection: {
      const Vec3 v1(g0 * std::cos(value), g0 * std::sin(value), v0.z());
      if (man == Manoeuvre::kKinematic && changing(changeOf(p, dim, st, value))) return;
      straight(v1);
      return;
    }
    case BandDimension::kHorizontalSpeed: {
      const Vec3 v1(value * st.u.x(), value * st.u.y(), v0.z());
      if (man == Manoeuvre::kKinematic && changing(changeOf(p, dim, st, value))) return;
      straight(v1);
      return;
    }
    case BandDimension::kVerticalSpeed: {
      const Vec3 v1(v0.x(), v0.y(), value);
      if (man == Manoeuvre::kKinematic && changing(changeOf(p, dim, st, value))) return;
      straight(v1);
      return;
    }
    case BandDimension::kAltitude: {
      const double dz = value - own.position_m.z();
      const Vec3 level(v0.x(), v0.y(), 0.0);
      if (std::abs(dz) > kSameAltitude_m) {
        // Towards the vertical rate (at vertical_accel when kinematic, at once otherwise), then at the rate; the
        // chord that reaches the altitude is cut there, and the ownship levels off.
        const double w = std::copysign(p.vertical_rate_mps, dz);
        double vz = man == Manoeuvre::kKinematic ? v0.z() : w;
        while (t < horizon) {
          const double left = value - pos.z();
          double d = kInf, vz_next = w;
          if (vz != w) {
            const double need = std::abs(w - vz);
            d = need < p.vertical_accel_mps2 * dt ? need / p.vertical_accel_mps2 : dt;
            vz_next = need < p.vertical_accel_mps2 * dt ? w : vz + std::copysign(p.vertical_accel_mps2 * dt, w - vz);
          }
          const double vz_mean = std::isinf(d) ? w : 0.5 * (vz + vz_next);
          const bool reaches = vz_mean * left > 0.0 && std::abs(vz_mean) * d >= std::abs(left);
          if (reaches) d = left / vz_mean;
          const Vec3 c(v0.x(), v0.y(), vz_mean);
          if (visit(Segment{t, d, pos, c})) return;
          pos += c * d;
          t += d;
          vz = vz_next;
          if (reaches) {
            pos.z() = value;
            break;
          }
        }
      }
      straight(level);
      return;
    }
  }
}

// ---- The certified kinematic scan (docs/design.md section 4.12) ---------------------------------------------------
// Along a kinematic path the edges have no closed form, but where every test is positional (it depends on where the
// ownship is, not on how fast it moves) two facts give a certificate: (1) the ownship's position at any time moves
// at most L |dx| when the value moves by dx within one family of paths (pathLipschitz), and (2) the least distance
// by which a path stays out of a volume, or the depth by which it goes in (positionalMargin), changes by at most the
// displacement. So no bit can change within |margin| / L of a value, and a scan that steps by that radius cannot step
// over a change; the changes it brackets are then bisected on the exact test as the fixed scan's are.

// Whether every volume's test is positional along this dimension's kinematic paths: the sphere's and the cylinder's
// always; DO-365's (with TCOA 0) where the manoeuvre keeps the horizontal velocity (vertical speed, altitude), so
// that its horizontal sets, which do depend on the velocity (tau_mod, HMD), are the same for every value.
bool positionalTests(const BandsParams& p, BandDimension dim) noexcept {
  const bool keeps_horizontal = dim == BandDimension::kVerticalSpeed || dim == BandDimension::kAltitude;
  for (int k = 0; k <= p.level_count; ++k) {
    const WellClearVolume& w = k < p.level_count ? p.levels[static_cast<std::size_t>(k)].volume : p.recovery_volume;
    if (w.kind == VolumeKind::kDo365 && !(keeps_horizontal && w.tcoa_s == 0.0)) return false;
  }
  return true;
}

// L (m per rad, per m/s or per m): how far the ownship's position at any time within `horizon` moves per unit of the
// value, within one family of kinematic paths (the turn the same way round; a climb, a descent, or neither). The
// longer turn (change) ends where the line after the shorter one is at that time plus what the line's new direction
// or speed moves it by: the chords' end points lie on the exact turn, so d(end point)/dx equals the line's velocity
// times d(duration)/dx and cancels, leaving g (t - t_end) per rad of direction (t - t_end per m/s of speed) on the
// line, and on the last, partial chord at most 0.56 g dt (dt / 2): within g (horizon + dt), resp. horizon + dt. An
// altitude moves only the level-off, by itself: 1 m per m.
double pathLipschitz(const BandsParams& p, BandDimension dim, double g0, double horizon) noexcept {
  switch (dim) {
    case BandDimension::kHorizontalDirection: return g0 * (horizon + p.kinematic_step_s);
    case BandDimension::kHorizontalSpeed:
    case BandDimension::kVerticalSpeed: return horizon + p.kinematic_step_s;
    case BandDimension::kAltitude: return 1.0;
  }
  return kInf;
}

// min over t in [lo, hi] (lo finite) of the vertical margin at s_z(t) = s_z + v_z t: |s_z(t)| - ZTHR and, with a
// TCOA (DO-365's time to co-altitude), the least of that and max(sigma s_z(t), -sigma s_z(t) - |v_z| TCOA), sigma the
// sign of v_z, which is <= 0 exactly when s_z(t) .. s_z(t) + v_z TCOA holds 0 (co-altitude within TCOA ahead). Both
// are convex in t (the second a max of two lines, least at s_z(t) = -v_z TCOA / 2), and both move by at most the
// change of s_z(t), plus TCOA times that of v_z.
double verticalMarginOver(double sz, double vz, double lo, double hi, double zthr, double tcoa) noexcept {
  double least = kInf;
  if (vz != 0.0) {
    const double t_co = -sz / vz;
    if (t_co >= lo && t_co <= hi) least = -zthr;
    if (tcoa > 0.0) {
      const double at = sz + vz * std::clamp(t_co - 0.5 * tcoa, lo, hi), sigma = vz > 0.0 ? 1.0 : -1.0;
      least = std::min(least, std::max(sigma * at, -sigma * at - std::abs(vz) * tcoa));
    }
  }
  double ends = std::abs(sz + vz * lo);
  if (std::isfinite(hi)) ends = std::min(ends, std::abs(sz + vz * hi));
  return std::min(least, ends - zthr);
}

// A cylinder's margin (m) along c + v t, t in [0, window] (window finite): min over t of max(|c_h + v_h t| - radius,
// |s_z + v_z t| - zthr), the larger of two convex functions, which is at an end, at either one's own minimum, or
// where they cross: |c_h + v_h t| = +-(s_z + v_z t) + radius - zthr, squared a quadratic in t. Each candidate is
// evaluated, so extra ones are harmless. The margin moves by at most the displacement of the point c + v t (both
// parts are distances less a constant), and along the line by at most max(|v_h|, |v_z|) per second.
double cylinderMargin(double sx, double sy, double vx, double vy, double sz, double vz, double radius, double zthr,
                      double window) noexcept {
  const double vv = vx * vx + vy * vy, sv = sx * vx + sy * vy, ss = sx * sx + sy * sy;
  double least = kInf;
  auto at = [&](double t) {
    if (!(t >= 0.0 && t <= window) || !std::isfinite(t)) return;
    least = std::min(least, std::max(std::hypot(sx + vx * t, sy + vy * t) - radius, std::abs(sz + vz * t) - zthr));
  };
  at(0.0);
  at(window);
  if (vv > 0.0) at(std::clamp(-sv / vv, 0.0, window));
  if (vz != 0.0) at(std::clamp(-sz / vz, 0.0, window));
  for (const double sign : {-1.0, 1.0}) {
    const double alpha = sign * sz + radius - zthr, beta = sign * vz;
    quadraticRoots(vv - beta * beta, 2.0 * (sv - alpha * beta), ss - alpha * alpha, at);
  }
  return least;
}

// The positional margin (m) of one piece of path against one volume: > 0 the least distance by which it stays out
// (a displacement of the ownship by less keeps it out), <= 0 minus the depth it goes in (a displacement by less
// keeps it in). s, v relative (intruder - ownship) at the piece's start, over [0, window]. vertical_only: only
// vertical displacements happen (the horizontal path is the same for every value), so the cylinder's and DO-365's
// horizontal sets are fixed and the margin is the vertical one over them.
// Relative motion below the tests' own thresholds (kMinRelativeSpeedSq, kMinVerticalSpeed_mps) is none here too, so
// that the margin and the test agree on which side of a boundary a path is.
double positionalMargin(const WellClearVolume& w, const Vec3& s, const Vec3& v_in, double window, bool vertical_only) noexcept {
  if (w.kind == VolumeKind::kSphere) {
    const double vv = v_in.squaredNorm();
    const double t = vv >= kMinRelativeSpeedSq ? std::clamp(-s.dot(v_in) / vv, 0.0, window) : 0.0;
    return (s + v_in * t).norm() - w.radius_m;
  }
  const bool horizontal_motion = v_in.x() * v_in.x() + v_in.y() * v_in.y() >= kMinRelativeSpeedSq;
  const Vec3 v(horizontal_motion ? v_in.x() : 0.0, horizontal_motion ? v_in.y() : 0.0,
               std::abs(v_in.z()) >= kMinVerticalSpeed_mps ? v_in.z() : 0.0);
  const double sz = s.z(), vz = v.z();
  if (vertical_only) {
    double least = kInf;
    for (const TimeInterval& h : w.horizontalTimes(s, v_in)) {
      const double lo = std::max(h.lo, 0.0), hi = std::min(h.hi, window);
      if (lo <= hi) least = std::min(least, verticalMarginOver(sz, vz, lo, hi, w.zthr_m, w.kind == VolumeKind::kDo365 ? w.tcoa_s : 0.0));
    }
    return least;
  }
  return cylinderMargin(s.x(), s.y(), v.x(), v.y(), sz, vz, w.dthr_m, w.zthr_m, window);
}

using Margins = std::array<double, kMaxAlertLevels + 1>;
// Calls f(k, intruder, s, v, window) for one piece of path (from t0 for `duration` at v_own from p), every intruder
// and every volume k (levels, then recovery) whose horizon lies beyond t0: s, v relative at the piece's start, the
// window the piece's time within that horizon.
template <typename F>
void forEachPieceTest(const std::array<double, kMaxAlertLevels + 1>& horizons, int levels, double t0, double duration,
                      const Vec3& p, const Vec3& v_own, std::span<const IntruderState> intruders, F&& f) {
  for (const IntruderState& b : intruders) {
    const Vec3 s = b.position_m + b.velocity_mps * t0 - p;
    const Vec3 v = b.velocity_mps - v_own;
    for (int k = 0; k <= levels; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      if (horizons[ks] > t0) f(ks, b, s, v, std::min(duration, horizons[ks] - t0));
    }
  }
}
// Lowers each volume's margin (levels, then recovery) to that of one piece of path against every intruder.
void lowerMargins(const std::array<WellClearVolume, kMaxAlertLevels + 1>& volumes,
                  const std::array<double, kMaxAlertLevels + 1>& horizons, int levels, double t0, double duration,
                  const Vec3& p, const Vec3& v_own, std::span<const IntruderState> intruders, bool vertical_only,
                  Margins& margin) noexcept {
  forEachPieceTest(horizons, levels, t0, duration, p, v_own, intruders,
                   [&](std::size_t k, const IntruderState&, const Vec3& s, const Vec3& v, double window) {
                     margin[k] = std::min(margin[k], positionalMargin(volumes[k], s, v, window, vertical_only));
                   });
}

// ---- The certificate of a kinematic path's tail (the track and the speed against DO-365) ---------------------------
// DO-365's horizontal test depends on the relative velocity (tau_mod, the HMD, closing), so a position that moves
// little can still change its test when its velocity turns: the positional margin above bounds nothing. But the
// path of a value x whose change lasts D(x) is k = floor(D / dt) full chords, which every value of the same cell
// (the same k, the same family) shares and whose bits are therefore fixed there, then a tail of two pieces: the
// last, partial chord (from the fixed t_k and p_k, for d = D - t_k at the chord velocity c) and the line after it
// (from t_k + d at the final velocity V). Within a cell every quantity of the tail is a smooth function of x with
// bounded derivatives (TailRates), and the DO-365 test of a piece is the sign of a margin built from distances
// (tailMargin), so the margin, divided by its bound, moves by at most |dx|: the same certified scan, stopped at
// the cells' ends and where the line's start crosses a horizon (there a piece's window appears or vanishes).

// How fast one piece of a tail moves per unit of the value (rad or m/s), within a cell:
//   lq: its relative positions at a fixed time (the line's: the value's direction or speed over the time since the
//       turn's end, the chord end moving along the line and cancelling; the partial chord's: |dc/dx| over d <= dt);
//   lw: its relative velocity (the line's: g per rad, 1 per m/s; the chord's: |dc/dx| <= g / 2 per rad, since
//       c = g (e^{i phi} - 1) / (i phi) over the turn phi has |dc/dphi| = g |int_0^1 s e^{i phi s} ds| <= g / 2;
//       1 / 2 per m/s, its mean speed moving by half the change);
//   lend: its moving end in time (the chord's end, the line's start: d(t_k + d)/dx = 1 / rate);
//   own_max: a bound of the ownship's speed over the cell (3-D), so that |w| <= |v_b| + own_max.
struct TailRates {
  double lq_const = 0.0, lq_per_s = 0.0, lw = 0.0, lend = 0.0, own_max = 0.0;
  bool line = false;
};
TailRates tailRates(const BandsParams& p, BandDimension dim, const BandPathStart& st, bool line) noexcept {
  const double dt = p.kinematic_step_s, vz = st.v0.z();
  if (dim == BandDimension::kHorizontalDirection) {
    const double g = st.g0;
    return line ? TailRates{0.0, g, g, 1.0 / p.turn_rate_rad_s, std::hypot(g, vz), true}
                : TailRates{0.5 * g * dt, 0.0, 0.5 * g, 1.0 / p.turn_rate_rad_s, std::hypot(g, vz), false};
  }
  if (dim == BandDimension::kVerticalSpeed) {
    const double own = std::hypot(st.g0, std::max(std::abs(vz), p.vertical_speed_max_mps));
    return line ? TailRates{0.0, 1.0, 1.0, 1.0 / p.vertical_accel_mps2, own, true}
                : TailRates{0.5 * dt, 0.0, 0.5, 1.0 / p.vertical_accel_mps2, own, false};
  }
  const double g = std::max(st.g0, p.speed_max_mps);
  return line ? TailRates{0.0, 1.0, 1.0, 1.0 / p.horizontal_accel_mps2, std::hypot(g, vz), true}
              : TailRates{0.5 * dt, 0.0, 0.5, 1.0 / p.horizontal_accel_mps2, std::hypot(g, vz), false};
}

// The margin of one tail piece against one volume in the value's unit (the margin in metres over its bound per
// unit value, so that it moves by at most |dx|), and the reach within which that bound holds. s, v relative at
// the piece's start, over [0, window]; `horizon` the volume's (lq grows with it).
//   positional volumes (sphere, cylinder): the positional margin over lq + |w|max lend (the displacement at a fixed
//   time, and the window's moving end times the speed along the piece);
//   DO-365 (tcoa_s 0): horizontally violated exactly when r <= DMOD, or the line's miss distance <= HMD and
//   r^2 + TTHR s . w <= DMOD^2 (the tau_mod ball |s + TTHR w / 2| <= R, R^2 = DMOD^2 + TTHR^2 |w|^2 / 4, is the
//   tau_mod test's set with the closing condition dropped: where s . w >= 0 it lies inside the DMOD disc). So
//   min(disc, max(hmd, ball)), each a margin in metres over its own bound, the disc's and the ball's as cylinders
//   with ZTHR (the ball's centre and radius move by TTHR |dw| / 2 each: + TTHR lw), the HMD's |s_h x w_h| / |w_h|
//   - HMD, which moves by |ds| + |s| |dw| / |w|: with |w_h| >= |w_h(x)| / 2 over the reach |w_h(x)| / (2 lw),
//   2 lq_ref + 2 |s_h| lw / |w_h| (lq_ref the piece's start, the line's moving at |w| lend).
struct TailMargin {
  double margin = kInf;  ///< in the value's unit
  double reach = kInf;
};
// The least distance (m) from the origin of c + v t over t in [lo, hi] (finite, lo <= hi), horizontal parts.
double leastRange(double cx, double cy, double vx, double vy, double lo, double hi) noexcept {
  const double vv = vx * vx + vy * vy;
  const double t = vv > 0.0 ? std::clamp(-(cx * vx + cy * vy) / vv, lo, hi) : lo;
  return std::hypot(cx + vx * t, cy + vy * t);
}

TailMargin tailMargin(const WellClearVolume& w, const Vec3& s, const Vec3& v_in, double window, double horizon,
                      const TailRates& r, double intruder_speed, bool vertical_speed) noexcept {
  const double wmax = intruder_speed + r.own_max;
  const double lq = r.lq_const + r.lq_per_s * horizon;
  const double l_disc = lq + wmax * r.lend;
  if (vertical_speed) {
    // The vertical speed: the horizontal sets are fixed (the horizontal velocity is kept), and the vertical margin
    // over them, with DO-365's TCOA part, moves by the vertical displacement plus TCOA |dw_z| (verticalMarginOver).
    const double tcoa = w.kind == VolumeKind::kDo365 ? w.tcoa_s : 0.0;
    return {positionalMargin(w, s, v_in, window, true) / (l_disc + tcoa * r.lw), kInf};
  }
  if (w.kind == VolumeKind::kSphere) return {positionalMargin(w, s, v_in, window, false) / l_disc, kInf};
  // The vertical set, the same times for every value (the vertical speed is kept): the window within it.
  const TimeInterval vertical = w.verticalTimes(s, v_in);
  const double lo = std::max(vertical.lo, 0.0), hi = std::min(vertical.hi, window);
  if (!(lo <= hi)) return {kInf, kInf};
  if (w.kind == VolumeKind::kCylinder) return {(leastRange(s.x(), s.y(), v_in.x(), v_in.y(), lo, hi) - w.dthr_m) / l_disc, kInf};
  const double vh = std::hypot(v_in.x(), v_in.y());
  // Near no relative motion the test switches form (the tau_mod part is dropped): no certificate there.
  if (!(vh >= 2.0 * std::sqrt(kMinRelativeSpeedSq))) return {0.0, 0.0};
  const double disc = (leastRange(s.x(), s.y(), v_in.x(), v_in.y(), lo, hi) - w.dmod_m) / l_disc;
  const double half = 0.5 * w.tthr_s;
  const double big_r = std::sqrt(w.dmod_m * w.dmod_m + half * half * vh * vh);
  const double ball = (leastRange(s.x() + half * v_in.x(), s.y() + half * v_in.y(), v_in.x(), v_in.y(), lo, hi) - big_r) /
                      (l_disc + w.tthr_s * r.lw);
  const double sh = std::hypot(s.x(), s.y());
  const double lq_ref = r.line ? wmax * r.lend : 0.0;
  // Over the reach vh / (4 lw): |w_h| >= 3 vh / 4 and |s_h| <= sh + lq_ref vh / (4 lw).
  const double l_hmd = lq_ref + (sh + lq_ref * vh / (4.0 * r.lw)) * r.lw / (0.75 * vh);
  const double hmd = (std::abs(s.x() * v_in.y() - s.y() * v_in.x()) / vh - w.hmd_m) / l_hmd;
  return {std::min(disc, std::max(hmd, ball)), vh / (4.0 * r.lw)};
}

// Whether the altitude's tests are DO-365's with a TCOA (and otherwise positional): its manoeuvres keep the horizontal
// velocity, and every piece of an altitude's path has a velocity that is the same for every value of its family (the
// climb towards the rate, at the rate, level): only the level-off time moves, so the vertical margin with its TCOA
// part (verticalMarginOver) moves by the level-off's displacement plus the speed along a piece times how far its end
// moves, over |v_z| of the piece cut there (certifiedSample).
bool verticalTcoaTests(const BandsParams& p, BandDimension dim) noexcept {
  if (dim != BandDimension::kAltitude) return false;
  bool any = false;
  for (int k = 0; k <= p.level_count; ++k) {
    const WellClearVolume& w = k < p.level_count ? p.levels[static_cast<std::size_t>(k)].volume : p.recovery_volume;
    any = any || (w.kind == VolumeKind::kDo365 && w.tcoa_s > 0.0);
  }
  return any;
}

// Whether the tail's certificate applies to this dimension: the track or the speed with some DO-365 volume (any
// tcoa_s: the vertical speed is kept, so DO-365's vertical set is the same times for every value); the vertical
// speed with a DO-365 volume with a TCOA (whose co-altitude test depends on the vertical speed; the horizontal sets
// are the same times for every value).
bool tailTests(const BandsParams& p, BandDimension dim) noexcept {
  const bool horizontal = dim == BandDimension::kHorizontalDirection || dim == BandDimension::kHorizontalSpeed;
  if (!horizontal && dim != BandDimension::kVerticalSpeed) return false;
  for (int k = 0; k <= p.level_count; ++k) {
    const WellClearVolume& w = k < p.level_count ? p.levels[static_cast<std::size_t>(k)].volume : p.recovery_volume;
    if (w.kind == VolumeKind::kDo365 && (horizontal || w.tcoa_s > 0.0)) return true;
  }
  return false;
}

}  // namespace

std::string_view toString(BandRegion r) noexcept {
  switch (r) {
    case BandRegion::kNone: return "none";
    case BandRegion::kFar: return "far";
    case BandRegion::kMid: return "mid";
    case BandRegion::kNear: return "near";
    case BandRegion::kRecovery: return "recovery";
  }
  return "?";
}

std::string_view toString(BandDimension d) noexcept {
  switch (d) {
    case BandDimension::kHorizontalDirection: return "horizontal_direction";
    case BandDimension::kHorizontalSpeed: return "horizontal_speed";
    case BandDimension::kVerticalSpeed: return "vertical_speed";
    case BandDimension::kAltitude: return "altitude";
  }
  return "?";
}

std::string_view toString(Manoeuvre m) noexcept {
  return m == Manoeuvre::kInstantaneous ? "instantaneous" : "kinematic";
}

BandsParams BandsParams::fromAlerting(const AlertingParams& alerting) {
  BandsParams p;
  p.level_count = alerting.level_count;
  for (int k = 0; k < alerting.level_count; ++k) {
    const AlertLevelSpec& l = alerting.levels[static_cast<std::size_t>(k)];
    p.levels[static_cast<std::size_t>(k)] = {l.volume, l.alerting_time_s};
  }
  p.lookahead_s = alerting.lookahead_s;
  return p;
}

void BandsParams::validate() const {
  if (level_count < 1 || level_count > kMaxAlertLevels)
    detail::throwPrecondition(kValidate, "level_count = " + std::to_string(level_count) + " must be in [1, 3]");
  for (int k = 0; k < level_count; ++k) {
    const BandLevel& l = levels[static_cast<std::size_t>(k)];
    const std::string at = "levels[" + std::to_string(k) + "]";
    try {
      l.volume.validate();
    } catch (const PreconditionError& e) {
      throw PreconditionError(std::string(kValidate) + ": " + at + ".volume: " + e.what());
    }
    requirePositive(at + ".time_s", l.time_s, true);
  }
  requirePositive("lookahead_s", lookahead_s, true);
  try {
    recovery_volume.validate();
  } catch (const PreconditionError& e) {
    throw PreconditionError(std::string(kValidate) + ": recovery_volume: " + e.what());
  }
  for (const auto& [field, x] :
       {std::pair{"speed_min_mps", speed_min_mps}, std::pair{"speed_max_mps", speed_max_mps},
        std::pair{"vertical_speed_max_mps", vertical_speed_max_mps}, std::pair{"vertical_rate_mps", vertical_rate_mps},
        std::pair{"altitude_span_m", altitude_span_m}, std::pair{"turn_rate_rad_s", turn_rate_rad_s},
        std::pair{"horizontal_accel_mps2", horizontal_accel_mps2},
        std::pair{"vertical_accel_mps2", vertical_accel_mps2}, std::pair{"kinematic_step_s", kinematic_step_s},
        std::pair{"step_direction_rad", step_direction_rad}, std::pair{"step_speed_mps", step_speed_mps},
        std::pair{"step_vertical_speed_mps", step_vertical_speed_mps}, std::pair{"step_altitude_m", step_altitude_m},
        std::pair{"edge_tolerance", edge_tolerance}})
    requirePositive(field, x);
  if (!(speed_min_mps < speed_max_mps)) {
    detail::throwPrecondition(kValidate, "speed_min_mps = " + detail::str(speed_min_mps) +
                                             " must be < speed_max_mps = " + detail::str(speed_max_mps));
  }
  const double smallest = std::min({step_direction_rad, step_speed_mps, step_vertical_speed_mps, step_altitude_m});
  if (!(edge_tolerance < smallest)) {
    detail::throwPrecondition(kValidate, "edge_tolerance = " + detail::str(edge_tolerance) +
                                             " must be < the smallest step, " + detail::str(smallest));
  }
}

BandsSolver::BandsSolver(const BandsParams& params, std::size_t max_intruders)
    : params_(params), max_intruders_(max_intruders) {
  params_.validate();
  for (int k = 0; k <= params_.level_count; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    horizons_[ks] = k < params_.level_count ? std::min(params_.levels[ks].time_s, params_.lookahead_s) : params_.lookahead_s;
    volumes_[ks] = k < params_.level_count ? params_.levels[ks].volume : params_.recovery_volume;
    longest_ = std::max(longest_, horizons_[ks]);
  }
  for (const BandDimension dim : kBandDimensions) {
    const auto d = static_cast<std::size_t>(dim);
    closed_form_[d] = params_.closed_form_edges && hasClosedForm(params_, dim);
    // The certificate's radius is the margin over g (horizon + dt): an unlimited lookahead gives none.
    tail_[d] = tailTests(params_, dim);
    vertical_tcoa_[d] = verticalTcoaTests(params_, dim);
    certified_[d] = params_.closed_form_edges && std::isfinite(longest_) &&
                    (positionalTests(params_, dim) || tail_[d] || vertical_tcoa_[d]);
  }
  auto volumeOf = [&](int k) -> const WellClearVolume& {
    return k < params_.level_count ? params_.levels[static_cast<std::size_t>(k)].volume : params_.recovery_volume;
  };
  for (int k = 0; k <= params_.level_count; ++k) {
    int twin = k;
    for (int j = 0; j < k && twin == k; ++j)
      if (volumeOf(j).sameHorizontalTest(volumeOf(k))) twin = horizontal_twin_[static_cast<std::size_t>(j)];
    horizontal_twin_[static_cast<std::size_t>(k)] = twin;
  }
  // The chord tables: the longest change of any dimension (a half turn; the speed or vertical-speed range end to
  // end), chord by chord; a longer one (an ownship outside its speed range) shares as many chords as fit.
  const double longest_change = std::max({kPi / params_.turn_rate_rad_s,
                                          (params_.speed_max_mps - params_.speed_min_mps) / params_.horizontal_accel_mps2,
                                          2.0 * params_.vertical_speed_max_mps / params_.vertical_accel_mps2});
  const auto chords = static_cast<std::size_t>(std::ceil(longest_change / params_.kinematic_step_s)) + 2;
  for (BandChordPrefix& table : prefixes_) {
    table.t.reserve(chords);
    table.pos.reserve(chords);
    table.bits.reserve(chords);
    table.margins.reserve(chords);
  }
  // The certified scan's breaks: the cells' ends either way, each horizon either way, the family changes, the ends.
  breaks_.reserve(4 * chords + 2 * static_cast<std::size_t>(params_.level_count + 1) * (1 + 4 * max_intruders) + 8);
  std::size_t points = 0;
  for (const BandDimension dim : kBandDimensions) {
    const std::array<double, 2> r = range(dim, OwnshipState{});
    const double step = scanStep(params_, dim);
    points = std::max(points, static_cast<std::size_t>(std::ceil((r[1] - r[0]) / step)) + 1);
  }
  // The closed-form edges: per intruder and volume (levels and recovery) at most kCandidatesPerVolume, each seeding
  // the scan twice where the scan is kept.
  const std::size_t seeds = max_intruders * static_cast<std::size_t>(params_.level_count + 1) * 2 * kCandidatesPerVolume;
  points_.reserve(points + seeds);
  // The certified scan's samples: as many as 64 fixed scans of the longest dimension (a margin that stays small
  // over a long range makes many; docs/design.md section 4.12).
  certified_budget_ = kCertifiedBudgetScans * points;
  masks_.reserve(points + seeds);
  // Every scan interval holds at most one change per bit (level_count levels and recovery), plus the two ends.
  const std::size_t edges = (points + seeds) * static_cast<std::size_t>(params_.level_count + 1) + 2;
  edges_.reserve(edges);
  bands_.reserve(edges);
  interval_masks_.reserve(edges);
}

std::array<double, 2> BandsSolver::range(BandDimension dim, const OwnshipState& own) const noexcept {
  switch (dim) {
    case BandDimension::kHorizontalDirection: return {-kPi, kPi};
    case BandDimension::kHorizontalSpeed: return {params_.speed_min_mps, params_.speed_max_mps};
    case BandDimension::kVerticalSpeed: return {-params_.vertical_speed_max_mps, params_.vertical_speed_max_mps};
    case BandDimension::kAltitude:
      return {own.position_m.z() - params_.altitude_span_m, own.position_m.z() + params_.altitude_span_m};
  }
  return {0.0, 0.0};
}

std::uint8_t BandsSolver::segmentBits(double t0, double duration, const Vec3& p, const Vec3& v_own,
                                      std::span<const IntruderState> intruders, std::uint8_t known) const noexcept {
  const int levels = params_.level_count;
  std::uint8_t mask = known;
  for (const IntruderState& b : intruders) {
    const Vec3 s = b.position_m + b.velocity_mps * t0 - p;
    const Vec3 v = b.velocity_mps - v_own;
    // The horizontal sets, each computed once for the volumes that share it (DO-365B's three levels do), and only
    // when a vertical set meets its window.
    std::array<std::array<TimeInterval, 2>, kMaxAlertLevels + 1> horizontal;
    std::array<bool, kMaxAlertLevels + 1> have{};
    for (int k = 0; k <= levels; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      const std::uint8_t bit = k < levels ? static_cast<std::uint8_t>(1u << k) : kRecoveryBit;
      const double h = horizons_[ks];
      if ((mask & bit) || h <= t0) continue;
      const WellClearVolume& w = k < levels ? params_.levels[ks].volume : params_.recovery_volume;
      const double window = std::min(duration, h - t0);
      const TimeInterval vertical = w.verticalTimes(s, v);
      if (!(std::max(vertical.lo, 0.0) <= std::min(vertical.hi, window))) continue;
      const auto twin = static_cast<std::size_t>(horizontal_twin_[ks]);
      if (!have[twin]) {
        horizontal[twin] = w.horizontalTimes(s, v);
        have[twin] = true;
      }
      if (WellClearVolume::firstEntry({horizontal[twin], vertical}, window)) mask |= bit;
    }
  }
  return mask;
}

std::uint8_t BandsSolver::conflictMask(BandDimension dim, Manoeuvre man, const OwnshipState& own,
                                       std::span<const IntruderState> intruders, double value, const BandPathStart& start,
                                       const std::array<BandChordPrefix, 2>* prefixes) const noexcept {
  const std::uint8_t all = static_cast<std::uint8_t>(((1u << params_.level_count) - 1u) | kRecoveryBit);
  std::uint8_t mask = 0;
  forEachSegment(
      params_, dim, man, own, value, longest_, start,
      [&](const Segment& seg) {
        mask = segmentBits(seg.t0, seg.duration, seg.p, seg.v, intruders, mask);
        return mask == all;
      },
      prefixes, [&](const BandChordPrefix& table, std::size_t k) { mask |= table.bits[k]; });
  return mask;
}

void BandsSolver::buildPrefixes(BandDimension dim, const OwnshipState& own, const BandPathStart& st,
                                std::span<const IntruderState> intruders) {
  const double dt = params_.kinematic_step_s;
  for (int side = 0; side < 2; ++side) {
    BandChordPrefix& table = prefixes_[static_cast<std::size_t>(side)];
    table.clear();
    // The longest change this way: the half turn, or to the end of the speed or vertical-speed range.
    const double sign = side == 1 ? 1.0 : -1.0;
    Change c;
    switch (dim) {
      case BandDimension::kHorizontalDirection:
        if (st.g0 > 0.0) c = {kPi / params_.turn_rate_rad_s, sign * params_.turn_rate_rad_s};
        break;
      case BandDimension::kHorizontalSpeed:
        c = changeOf(params_, dim, st, side == 1 ? params_.speed_max_mps : params_.speed_min_mps);
        break;
      case BandDimension::kVerticalSpeed:
        c = changeOf(params_, dim, st, sign * params_.vertical_speed_max_mps);
        break;
      case BandDimension::kAltitude: break;
    }
    if (c.rate * sign <= 0.0) c = {};  // the range lies the other way
    double t = 0.0;
    Vec3 pos = own.position_m;
    std::uint8_t bits = 0;
    Margins margins;
    margins.fill(kInf);
    const bool margins_wanted = certified_[static_cast<std::size_t>(dim)] && !tail_[static_cast<std::size_t>(dim)];
    table.t.push_back(t);
    table.pos.push_back(pos);
    table.bits.push_back(bits);
    table.margins.push_back(margins);
    // Full chords only (a last, shorter one belongs to one value), as many as the tables were sized for.
    while (t < c.duration && t < longest_ && c.duration - t >= dt && table.t.size() < table.t.capacity()) {
      const Vec3 chord = chordVelocity(dim, st, c.rate, t, dt);
      bits = segmentBits(t, dt, pos, chord, intruders, bits);
      if (margins_wanted) {
        lowerMargins(volumes_, horizons_, params_.level_count, t, dt, pos, chord, intruders,
                     dim == BandDimension::kVerticalSpeed, margins);
      }
      pos += chord * dt;
      t += dt;
      table.t.push_back(t);
      table.pos.push_back(pos);
      table.bits.push_back(bits);
      table.margins.push_back(margins);
    }
  }
}

BandCertificate BandsSolver::certifiedSample(BandDimension dim, Manoeuvre man, const OwnshipState& own,
                                             std::span<const IntruderState> intruders, double value,
                                             const BandPathStart& start) const noexcept {
  const int levels = params_.level_count;
  BandCertificate out;
  out.margin.fill(kInf);
  out.reach.fill(kInf);
  std::uint8_t mask = 0, fixed = 0;
  if (tail_[static_cast<std::size_t>(dim)]) {
    // The shared full chords' bits are fixed over the cell; the tail's margins bound the rest.
    forEachSegment(
        params_, dim, Manoeuvre::kKinematic, own, value, longest_, start,
        [&](const Segment& seg) {
          mask = segmentBits(seg.t0, seg.duration, seg.p, seg.v, intruders, mask);
          const TailRates rates = tailRates(params_, dim, start, std::isinf(seg.duration));
          forEachPieceTest(horizons_, levels, seg.t0, seg.duration, seg.p, seg.v, intruders,
                           [&](std::size_t k, const IntruderState& b, const Vec3& s, const Vec3& v, double window) {
                             const TailMargin m = tailMargin(volumes_[k], s, v, window, horizons_[k], rates, b.velocity_mps.norm(),
                                                             dim == BandDimension::kVerticalSpeed);
                             out.margin[k] = std::min(out.margin[k], m.margin);
                             out.reach[k] = std::min(out.reach[k], m.reach);
                           });
          return false;
        },
        &prefixes_, [&](const BandChordPrefix& table, std::size_t k) { fixed |= table.bits[k]; });
  } else if (vertical_tcoa_[static_cast<std::size_t>(dim)]) {
    // The altitude with a TCOA (verticalTcoaTests): per piece its vertical margin over its own bound, 1 m per m for
    // the level flight (the level-off moves it by the change) plus, for the piece the level-off cuts and the level
    // flight after it, the speed along the piece times 1 / |v_z| of the cut piece (how far their shared end moves
    // per m); a piece flown whole before the cut does not move (its bits are fixed here, between two breaks).
    double cut_vz = kInf;
    std::size_t pieces = 0, cut = 0;
    auto none = [](const BandChordPrefix&, std::size_t) {};
    forEachSegment(
        params_, dim, man, own, value, longest_, start,
        [&](const Segment& seg) {
          if (std::isfinite(seg.duration)) {
            cut_vz = std::abs(seg.v.z());
            cut = pieces;
          }
          ++pieces;
          return false;
        },
        nullptr, none);
    std::size_t i = 0;
    forEachSegment(
        params_, dim, man, own, value, longest_, start,
        [&](const Segment& seg) {
          mask = segmentBits(seg.t0, seg.duration, seg.p, seg.v, intruders, mask);
          const bool level = !std::isfinite(seg.duration), moving_end = level || i == cut;
          ++i;
          forEachPieceTest(horizons_, levels, seg.t0, seg.duration, seg.p, seg.v, intruders,
                           [&](std::size_t k, const IntruderState&, const Vec3& s, const Vec3& v, double window) {
                             const double m = positionalMargin(volumes_[k], s, v, window, true);
                             const double along = volumes_[k].kind == VolumeKind::kSphere ? v.norm() : std::abs(v.z());
                             const double l = (level ? 1.0 : 0.0) + (moving_end && std::isfinite(cut_vz) ? along / cut_vz : 0.0);
                             out.margin[k] = std::min(out.margin[k], l > 0.0 ? m / l : (m <= 0.0 ? -kInf : kInf));
                           });
          return false;
        },
        nullptr, none);
  } else {
    Margins margin;
    margin.fill(kInf);
    const bool vertical_only = dim == BandDimension::kVerticalSpeed || dim == BandDimension::kAltitude;
    const bool shared_chords = dim != BandDimension::kAltitude;  // compute() has built the tables
    forEachSegment(
        params_, dim, man, own, value, longest_, start,
        [&](const Segment& seg) {
          mask = segmentBits(seg.t0, seg.duration, seg.p, seg.v, intruders, mask);
          lowerMargins(volumes_, horizons_, levels, seg.t0, seg.duration, seg.p, seg.v, intruders, vertical_only, margin);
          return false;
        },
        shared_chords ? &prefixes_ : nullptr,
        [&](const BandChordPrefix& table, std::size_t k) {
          mask |= table.bits[k];
          for (std::size_t j = 0; j < margin.size(); ++j) margin[j] = std::min(margin[j], table.margins[k][j]);
        });
    for (int k = 0; k <= levels; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      // A bit depends on the path up to its own horizon only.
      const double lipschitz = pathLipschitz(params_, dim, start.g0, horizons_[ks]);
      out.margin[ks] = lipschitz > 0.0 ? margin[ks] / lipschitz : (margin[ks] <= 0.0 ? -kInf : kInf);
    }
  }
  out.mask = static_cast<std::uint8_t>(mask | fixed);
  out.radius = kInf;
  for (int k = 0; k <= levels; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const std::uint8_t bit = k < levels ? static_cast<std::uint8_t>(1u << k) : kRecoveryBit;
    if (fixed & bit) {
      out.margin[ks] = -kInf;
      out.reach[ks] = kInf;
      continue;
    }
    const double m = out.margin[ks];
    // The exact test and the margin disagree only by round-off at a boundary: no certificate there.
    if (((mask & bit) != 0) != (m <= 0.0)) out.radius = 0.0;
    out.radius = std::min(out.radius, std::min(std::abs(m), out.reach[ks]));
  }
  return out;
}

bool BandsSolver::certifiedBreaks(BandDimension dim, Manoeuvre man, const OwnshipState& own,
                                  std::span<const IntruderState> intruders, const BandPathStart& start) {
  const std::array<double, 2> r = range(dim, own);
  breaks_.clear();
  auto add = [&](double x) {
    if (dim == BandDimension::kHorizontalDirection) x = wrapAngle(x);
    if (x > r[0] && x < r[1] && breaks_.size() + 2 < breaks_.capacity()) breaks_.push_back(x);
  };
  // The values at which the family of paths changes (the turn the other way round; a climb, no climb, a descent):
  // the path jumps there.
  if (dim == BandDimension::kHorizontalDirection) add(start.h0 + kPi);
  if (dim == BandDimension::kAltitude) {
    for (const double dz : {-kSameAltitude_m, kSameAltitude_m}) add(own.position_m.z() + dz);
  }
  if (tail_[static_cast<std::size_t>(dim)]) {
    // The cells' ends (a whole number of chords), the values whose change ends at a horizon, and no change.
    const bool track = dim == BandDimension::kHorizontalDirection, vertical = dim == BandDimension::kVerticalSpeed;
    const double x0 = track ? start.h0 : vertical ? start.v0.z() : start.g0;
    const double rate = track ? params_.turn_rate_rad_s : vertical ? params_.vertical_accel_mps2 : params_.horizontal_accel_mps2;
    const double span = track ? kPi : std::max(std::abs(r[1] - x0), std::abs(x0 - r[0]));
    add(x0);
    for (const double sign : {-1.0, 1.0}) {
      for (std::size_t k = 1; static_cast<double>(k) * rate * params_.kinematic_step_s < span; ++k) {
        if (breaks_.size() + 2 >= breaks_.capacity()) return false;
        add(x0 + sign * static_cast<double>(k) * rate * params_.kinematic_step_s);
      }
      // The times at which a piece's window can appear or vanish: each horizon, and each end of a cylinder's or a
      // DO-365 volume's vertical set (the vertical speed: horizontal sets), the same times for every value.
      auto addTime = [&](double t) {
        if (t > 0.0 && t * rate < span) add(x0 + sign * t * rate);
      };
      for (int k = 0; k <= params_.level_count; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        addTime(horizons_[ks]);
        if (volumes_[ks].kind == VolumeKind::kSphere) continue;
        for (const IntruderState& b : intruders) {
          const Vec3 s0 = b.position_m - own.position_m, v0 = b.velocity_mps - own.velocity_mps;
          if (breaks_.size() + 6 >= breaks_.capacity()) return false;
          if (vertical) {
            for (const TimeInterval& h : volumes_[ks].horizontalTimes(s0, v0)) {
              addTime(h.lo);
              addTime(h.hi);
            }
          } else {
            const TimeInterval v = volumes_[ks].verticalTimes(s0, v0);
            addTime(v.lo);
            addTime(v.hi);
          }
        }
      }
    }
  }
  if (vertical_tcoa_[static_cast<std::size_t>(dim)]) {
    // The altitudes at which the level-off moves to another piece of the climb (the pieces' starts) or meets a
    // time at which a piece's window appears or vanishes (each horizon, each end of a horizontal set, the same
    // times for every value): on each side the climb to the range's end, piece by piece.
    for (const double target : {r[0], r[1]}) {
      std::array<Segment, 64> pieces{};
      std::size_t np = 0;
      bool fits = true;
      forEachSegment(
          params_, dim, man, own, target, longest_, start,
          [&](const Segment& seg) {
            if (np == pieces.size()) fits = false;
            else pieces[np++] = seg;
            return !fits;
          },
          nullptr, [](const BandChordPrefix&, std::size_t) {});
      if (!fits) return false;
      auto altitudeAt = [&](double t) {
        for (std::size_t i = 0; i < np; ++i) {
          const Segment& seg = pieces[i];
          if (t >= seg.t0 && t <= seg.t0 + seg.duration && std::isfinite(seg.duration)) add(seg.p.z() + seg.v.z() * (t - seg.t0));
        }
      };
      for (std::size_t i = 1; i < np; ++i) add(pieces[i].p.z());
      for (int k = 0; k <= params_.level_count; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        altitudeAt(horizons_[ks]);
        if (volumes_[ks].kind == VolumeKind::kSphere) continue;
        for (const IntruderState& b : intruders) {
          if (breaks_.size() + 8 >= breaks_.capacity()) return false;
          for (const TimeInterval& h : volumes_[ks].horizontalTimes(b.position_m - own.position_m, b.velocity_mps - own.velocity_mps)) {
            altitudeAt(h.lo);
            altitudeAt(h.hi);
          }
        }
      }
    }
  }
  breaks_.push_back(r[0]);
  breaks_.push_back(r[1]);
  std::sort(breaks_.begin(), breaks_.end());
  breaks_.erase(std::unique(breaks_.begin(), breaks_.end()), breaks_.end());
  return true;
}

bool BandsSolver::certifiedScan(BandDimension dim, Manoeuvre man, const OwnshipState& own,
                                std::span<const IntruderState> intruders, const BandPathStart& start) {
  if (!certifiedBreaks(dim, man, own, intruders, start)) return false;
  points_.clear();
  masks_.clear();
  // Only the samples either side of a change of the mask are kept: compute() bisects between consecutive points
  // whose masks differ, and between two samples of the same mask with none different between them there is
  // nothing to bisect. So the points kept are at most two per change (bounded by the edges, not by the samples,
  // which a margin that stays small over a long range makes many), and the edges are those of every sample kept.
  bool last_kept = false;
  double last_x = 0.0;
  std::uint8_t last_mask = 0;
  auto record = [&](double x, std::uint8_t m) {
    if (points_.size() + 2 >= points_.capacity()) return false;
    if (points_.empty() || m != masks_.back()) {
      if (!points_.empty() && !last_kept) {
        points_.push_back(last_x);
        masks_.push_back(last_mask);
      }
      points_.push_back(x);
      masks_.push_back(m);
      last_kept = true;
    } else {
      last_kept = false;
    }
    last_x = x;
    last_mask = m;
    return true;
  };
  std::size_t samples = 0;
  // Each piece between two breaks on its own: the next piece starts just after its break.
  for (std::size_t i = 0; i + 1 < breaks_.size(); ++i) {
    double x = i == 0 ? breaks_[0] : std::min(breaks_[i] + kCertifiedFloor, breaks_[i + 1]);
    BandCertificate e = certifiedSample(dim, man, own, intruders, x, start);
    if (!record(x, e.mask)) return false;
    while (x < breaks_[i + 1]) {
      // The work is bounded: past the budget the dimension takes the fixed scan (counted in certifiedFallbacks).
      if (++samples > certified_budget_) return false;
      x = std::min(breaks_[i + 1], x + std::max(e.radius, kCertifiedFloor));
      e = certifiedSample(dim, man, own, intruders, x, start);
      if (!record(x, e.mask)) return false;
    }
  }
  if (!last_kept) {
    points_.push_back(last_x);
    masks_.push_back(last_mask);
  }
  return true;
}

namespace {
BandRegion regionOfMask(std::uint8_t mask, int levels) noexcept {
  for (int k = levels - 1; k >= 0; --k) {
    if (mask & (1u << k)) {
      const int from_top = levels - 1 - k;
      return from_top == 0 ? BandRegion::kNear : from_top == 1 ? BandRegion::kMid : BandRegion::kFar;
    }
  }
  return BandRegion::kNone;
}

void checkInput(const OwnshipState& own, std::span<const IntruderState> intruders, std::size_t max_intruders) {
  requireFinite(kCompute, "own.position_m", own.position_m);
  requireFinite(kCompute, "own.velocity_mps", own.velocity_mps);
  if (intruders.size() > max_intruders) {
    detail::throwPrecondition(kCompute, std::to_string(intruders.size()) + " intruders exceed the " +
                                            std::to_string(max_intruders) + " the solver was sized for");
  }
  for (std::size_t i = 0; i < intruders.size(); ++i) {
    const std::string at = "intruders[" + std::to_string(i) + "]";
    if (!intruders[i].position_m.allFinite()) requireFinite(kCompute, (at + ".position_m").c_str(), intruders[i].position_m);
    if (!intruders[i].velocity_mps.allFinite()) requireFinite(kCompute, (at + ".velocity_mps").c_str(), intruders[i].velocity_mps);
  }
}
}  // namespace

BandRegion BandsSolver::regionOf(BandDimension dim, Manoeuvre man, const OwnshipState& own,
                                 std::span<const IntruderState> intruders, double value) const {
  checkInput(own, intruders, max_intruders_);
  requireFinite("BandsSolver::regionOf", "value", value);
  return regionOfMask(conflictMask(dim, man, own, intruders, value, BandPathStart(own.velocity_mps), nullptr), params_.level_count);
}

BandList BandsSolver::compute(BandDimension dim, Manoeuvre man, const OwnshipState& own,
                              std::span<const IntruderState> intruders) {
  checkInput(own, intruders, max_intruders_);
  const std::array<double, 2> r = range(dim, own);
  const double step = scanStep(params_, dim);
  const auto n = static_cast<std::size_t>(std::ceil((r[1] - r[0]) / step));
  auto at = [&](std::size_t i) { return i == n ? r[1] : r[0] + (r[1] - r[0]) * static_cast<double>(i) / static_cast<double>(n); };
  const bool shared_chords = man == Manoeuvre::kKinematic && dim != BandDimension::kAltitude;
  const BandPathStart start(own.velocity_mps);
  if (shared_chords) buildPrefixes(dim, own, start, intruders);
  auto mask = [&](double x) { return conflictMask(dim, man, own, intruders, x, start, shared_chords ? &prefixes_ : nullptr); };

  // Every closed-form edge of every intruder and volume, handed to `add` (closedFormEdges).
  auto forEachClosedFormEdge = [&](auto&& add) {
    for (const IntruderState& b : intruders) {
      for (int k = 0; k <= params_.level_count; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        const WellClearVolume& w = k < params_.level_count ? params_.levels[ks].volume : params_.recovery_volume;
        const double horizon = k < params_.level_count ? std::min(params_.levels[ks].time_s, params_.lookahead_s) : params_.lookahead_s;
        closedFormEdges(dim, w, own, b, horizon, params_.vertical_rate_mps, r, [&](double x) {
          if (dim == BandDimension::kHorizontalDirection) x = wrapAngle(x);
          if (x > r[0] && x < r[1]) add(x);
        });
      }
    }
  };

  edges_.clear();
  edges_.push_back(r[0]);
  if (man == Manoeuvre::kInstantaneous && closed_form_[static_cast<std::size_t>(dim)]) {
    // Closed form: the edges are the candidates; each interval between two takes its middle's region below.
    forEachClosedFormEdge([&](double x) { edges_.push_back(x); });
  } else {
    // The scan, then each change of each bit refined to the test's boundary. The scan's points: for a kinematic
    // manoeuvre whose tests are positional the certified scan's; otherwise the grid, and for an instantaneous
    // manoeuvre the values either side of each closed-form edge there is, so that an interval between two of them
    // is seen however narrow.
    // (An instantaneous altitude without a closed form, against DO-365 with a TCOA, takes the certified scan too.)
    const auto d = static_cast<std::size_t>(dim);
    const bool wanted = (man == Manoeuvre::kKinematic || vertical_tcoa_[d]) && certified_[d];
    const bool certified = wanted && certifiedScan(dim, man, own, intruders, start);
    // A certified scan that could not be done (its breaks outgrew their buffer, or its samples the budget) is
    // counted, never silent.
    if (wanted && !certified) ++certified_fallbacks_;
    if (!certified) {
      points_.clear();
      for (std::size_t i = 0; i <= n; ++i) points_.push_back(at(i));
      if (man == Manoeuvre::kInstantaneous) {
        forEachClosedFormEdge([&](double x) {
          for (const double side : {-1.0, 1.0})
            if (x + side * kSeedOffset_rad > r[0] && x + side * kSeedOffset_rad < r[1]) points_.push_back(x + side * kSeedOffset_rad);
        });
        std::sort(points_.begin(), points_.end());
      }
      masks_.clear();
      for (const double x : points_) masks_.push_back(mask(x));
    }
    for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
      const std::uint8_t changed = masks_[i] ^ masks_[i + 1];
      for (std::uint8_t bit = 1; bit != 0 && bit <= kRecoveryBit; bit = static_cast<std::uint8_t>(bit << 1)) {
        if (!(changed & bit)) continue;
        double lo = points_[i], hi = points_[i + 1];
        const bool lo_set = (masks_[i] & bit) != 0;
        while (hi - lo > params_.edge_tolerance) {
          const double mid = 0.5 * (lo + hi);
          if (mid <= lo || mid >= hi) break;  // no double between them
          if (((mask(mid) & bit) != 0) == lo_set) lo = mid; else hi = mid;
        }
        edges_.push_back(0.5 * (lo + hi));
      }
    }
  }
  edges_.push_back(r[1]);
  std::sort(edges_.begin(), edges_.end());

  // Each interval between two edges takes the mask of its middle; recovery only when every value is near.
  bands_.clear();
  interval_masks_.clear();
  bool all_near = true;
  double carry = edges_.front();  // the lower end of the next band (a point-like interval joins its neighbour)
  for (std::size_t j = 0; j + 1 < edges_.size(); ++j) {
    const double lo = carry, hi = edges_[j + 1];
    // An interval no wider than the scan's look either side of a closed-form edge is a touching point (a line
    // exactly tangent to a threshold), not a range anyone can fly: it joins the band before it (or after it).
    if (!(hi - lo > 4.0 * kSeedOffset_rad)) {
      if (!bands_.empty()) bands_.back().upper = hi; else continue;
      carry = hi;
      continue;
    }
    carry = hi;
    const std::uint8_t m = mask(0.5 * (lo + hi));
    const BandRegion region = regionOfMask(m, params_.level_count);
    all_near = all_near && region == BandRegion::kNear;
    bands_.push_back({lo, hi, region});
    interval_masks_.push_back(m);
  }
  std::size_t out = 0;
  for (std::size_t j = 0; j < bands_.size(); ++j) {
    Band b = bands_[j];
    if (all_near && !(interval_masks_[j] & kRecoveryBit)) b.region = BandRegion::kRecovery;
    if (out > 0 && bands_[out - 1].region == b.region) {
      bands_[out - 1].upper = b.upper;
    } else {
      bands_[out++] = b;
    }
  }
  bands_.resize(out);
  return {bands_.data(), bands_.size()};
}

std::optional<BandCertificate> BandsSolver::certificate(BandDimension dim, const OwnshipState& own,
                                                        std::span<const IntruderState> intruders, double value) {
  checkInput(own, intruders, max_intruders_);
  requireFinite("BandsSolver::certificate", "value", value);
  if (!certified_[static_cast<std::size_t>(dim)]) return std::nullopt;
  const BandPathStart start(own.velocity_mps);
  if (dim != BandDimension::kAltitude) buildPrefixes(dim, own, start, intruders);
  if (!certifiedBreaks(dim, Manoeuvre::kKinematic, own, intruders, start)) return std::nullopt;
  BandCertificate c = certifiedSample(dim, Manoeuvre::kKinematic, own, intruders, value, start);
  const auto next = std::upper_bound(breaks_.begin(), breaks_.end(), value);
  const double to_break = next == breaks_.end() ? 0.0 : *next - value;
  for (double& reach : c.reach) reach = std::min(reach, to_break);
  c.radius = std::min(c.radius, to_break);
  return c;
}

}  // namespace deconflict::core
