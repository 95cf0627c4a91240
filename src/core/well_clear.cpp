// Well-clear volumes (include/deconflict/core/well_clear.hpp): the violation tests and the closed-form entry time.
#include <deconflict/core/well_clear.hpp>

#include <deconflict/core/geometry.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace deconflict::core {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFoot = 0.3048;
constexpr double kNauticalMile = 1852.0;
constexpr double kMinVerticalSpeed = kMinVerticalSpeed_mps;

using Interval = TimeInterval;
constexpr Interval kAlways{-kInf, kInf};
constexpr Interval kNever{};

// {t : a t^2 + b t + c <= 0} for a >= 0 (a convex quadratic; a below kMinRelativeSpeedSq is no relative motion: the
// value stays c). Roots by the stable formula: no cancellation between b and the root of the discriminant.
Interval quadraticBelowZero(double a, double b, double c) noexcept {
  if (a < kMinRelativeSpeedSq) return c <= 0.0 ? kAlways : kNever;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kNever;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) return {0.0, 0.0};  // b = c = 0: a double root at 0
  const double t1 = q / a, t2 = c / q;
  return {std::min(t1, t2), std::max(t1, t2)};
}

Interval intersect(const Interval& x, const Interval& y) noexcept { return {std::max(x.lo, y.lo), std::min(x.hi, y.hi)}; }

// The horizontal violation set: at most two intervals.
std::array<Interval, 2> horizontalSet(const WellClearVolume& w, const Vec3& s, const Vec3& v) noexcept {
  const double sx = s.x(), sy = s.y(), vx = v.x(), vy = v.y();
  const double vv = vx * vx + vy * vy, sv = sx * vx + sy * vy, ss = sx * sx + sy * sy;
  switch (w.kind) {
    case VolumeKind::kSphere: return {kNever, kNever};  // not horizontal/vertical (entryTime handles it)
    case VolumeKind::kCylinder: return {quadraticBelowZero(vv, 2.0 * sv, ss - w.dthr_m * w.dthr_m), kNever};
    case VolumeKind::kDo365: {
      const double dmod2 = w.dmod_m * w.dmod_m;
      const Interval inside = quadraticBelowZero(vv, 2.0 * sv, ss - dmod2);
      if (vv < kMinRelativeSpeedSq) return {inside, kNever};
      // The miss distance of the relative line, then the closing part of it (t <= t_cpa) where tau_mod <= TTHR:
      // dmod^2 - r(t)^2 >= TTHR (s_h(t) . v_h), a convex quadratic <= 0 after the sign change.
      const double t_cpa = -sv / vv;
      const double hmd = std::hypot(sx + t_cpa * vx, sy + t_cpa * vy);
      if (hmd > w.hmd_m) return {inside, kNever};
      Interval tau = quadraticBelowZero(vv, 2.0 * sv + w.tthr_s * vv, ss + w.tthr_s * sv - dmod2);
      tau.hi = std::min(tau.hi, t_cpa);
      return {inside, tau};
    }
  }
  return {kNever, kNever};
}

Interval verticalSet(const WellClearVolume& w, const Vec3& s, const Vec3& v) noexcept {
  const double sz = s.z(), vz = v.z();
  if (std::abs(vz) < kMinVerticalSpeed) return std::abs(sz) <= w.zthr_m ? kAlways : kNever;
  // |s_z + v_z t| <= ZTHR around the co-altitude time, and before it the TCOA window.
  const double t_co = -sz / vz;
  const double half = w.zthr_m / std::abs(vz);
  const double before = w.kind == VolumeKind::kDo365 ? std::max(half, w.tcoa_s) : half;
  return {t_co - before, t_co + half};
}

void requirePositive(const char* field, double x) {
  requireFinite("WellClearVolume::validate", field, x);
  if (!(x > 0.0)) detail::throwPrecondition("WellClearVolume::validate", std::string(field) + " = " + detail::str(x) + " must be > 0");
}
void requireNonNegative(const char* field, double x) {
  requireFinite("WellClearVolume::validate", field, x);
  if (!(x >= 0.0)) detail::throwPrecondition("WellClearVolume::validate", std::string(field) + " = " + detail::str(x) + " must be >= 0");
}

}  // namespace

std::string_view toString(VolumeKind k) noexcept {
  switch (k) {
    case VolumeKind::kSphere: return "sphere";
    case VolumeKind::kCylinder: return "cylinder";
    case VolumeKind::kDo365: return "do365";
  }
  return "?";
}

WellClearVolume WellClearVolume::sphere(double radius_m) {
  WellClearVolume w;
  w.kind = VolumeKind::kSphere;
  w.radius_m = radius_m;
  return w;
}

WellClearVolume WellClearVolume::cylinder(double dthr_m, double zthr_m) {
  WellClearVolume w;
  w.kind = VolumeKind::kCylinder;
  w.dthr_m = dthr_m;
  w.zthr_m = zthr_m;
  return w;
}

WellClearVolume WellClearVolume::do365() {
  WellClearVolume w;
  w.kind = VolumeKind::kDo365;
  w.dmod_m = w.hmd_m = 0.66 * kNauticalMile;
  w.zthr_m = 450.0 * kFoot;
  w.tthr_s = 35.0;
  w.tcoa_s = 0.0;
  return w;
}

WellClearVolume WellClearVolume::do365NonCooperative() {
  WellClearVolume w = do365();
  w.dmod_m = w.hmd_m = 2200.0 * kFoot;
  w.tthr_s = 0.0;
  return w;
}

WellClearVolume WellClearVolume::nmac() { return cylinder(500.0 * kFoot, 100.0 * kFoot); }

void WellClearVolume::validate() const {
  switch (kind) {
    case VolumeKind::kSphere: requirePositive("radius_m", radius_m); return;
    case VolumeKind::kCylinder:
      requirePositive("dthr_m", dthr_m);
      requirePositive("zthr_m", zthr_m);
      return;
    case VolumeKind::kDo365:
      requirePositive("dmod_m", dmod_m);
      requirePositive("hmd_m", hmd_m);
      requirePositive("zthr_m", zthr_m);
      requireNonNegative("tthr_s", tthr_s);
      requireNonNegative("tcoa_s", tcoa_s);
      return;
  }
}

bool WellClearVolume::violated(const Vec3& s, const Vec3& v) const noexcept {
  switch (kind) {
    case VolumeKind::kSphere: return s.squaredNorm() <= radius_m * radius_m;
    case VolumeKind::kCylinder: return std::hypot(s.x(), s.y()) <= dthr_m && std::abs(s.z()) <= zthr_m;
    case VolumeKind::kDo365: {
      const double r = std::hypot(s.x(), s.y());
      const double sv = s.x() * v.x() + s.y() * v.y();
      bool horizontal = r <= dmod_m;
      if (!horizontal && sv < 0.0) {
        const double vv = v.x() * v.x() + v.y() * v.y();
        const double t_cpa = -sv / vv;
        const double hmd = std::hypot(s.x() + t_cpa * v.x(), s.y() + t_cpa * v.y());
        const double tau_mod = (dmod_m * dmod_m - r * r) / sv;
        horizontal = hmd <= hmd_m && tau_mod >= 0.0 && tau_mod <= tthr_s;
      }
      const bool vertical = std::abs(s.z()) <= zthr_m ||
                            (v.z() != 0.0 && s.z() * v.z() <= 0.0 && -s.z() / v.z() <= tcoa_s);
      return horizontal && vertical;
    }
  }
  return false;
}

std::array<TimeInterval, 2> WellClearVolume::horizontalTimes(const Vec3& s, const Vec3& v) const noexcept {
  if (kind == VolumeKind::kSphere)
    return {quadraticBelowZero(v.squaredNorm(), 2.0 * s.dot(v), s.squaredNorm() - radius_m * radius_m), kNever};
  return horizontalSet(*this, s, v);
}

TimeInterval WellClearVolume::verticalTimes(const Vec3& s, const Vec3& v) const noexcept {
  return kind == VolumeKind::kSphere ? kAlways : verticalSet(*this, s, v);
}

WellClearVolume::ViolationTimes WellClearVolume::violationTimes(const Vec3& s, const Vec3& v) const noexcept {
  return {horizontalTimes(s, v), verticalTimes(s, v)};
}

std::optional<double> WellClearVolume::firstEntry(const ViolationTimes& sets, double horizon_s) noexcept {
  const Interval vertical = intersect(sets.vertical, Interval{0.0, horizon_s});
  if (vertical.empty()) return std::nullopt;
  std::optional<double> first;
  for (const Interval& h : sets.horizontal) {
    const Interval in = intersect(h, vertical);
    if (!in.empty() && (!first || in.lo < *first)) first = in.lo;
  }
  return first;
}

std::optional<double> WellClearVolume::entryTime(const Vec3& s, const Vec3& v, double horizon_s) const noexcept {
  // The vertical set first: when it misses the window, the horizontal one is not needed.
  const TimeInterval vertical = verticalTimes(s, v);
  if (intersect(vertical, Interval{0.0, horizon_s}).empty()) return std::nullopt;
  return firstEntry({horizontalTimes(s, v), vertical}, horizon_s);
}

bool WellClearVolume::sameHorizontalTest(const WellClearVolume& o) const noexcept {
  if (kind != o.kind) return false;
  switch (kind) {
    case VolumeKind::kSphere: return false;  // one 3-D test: no horizontal part to share
    case VolumeKind::kCylinder: return dthr_m == o.dthr_m;
    case VolumeKind::kDo365: return dmod_m == o.dmod_m && hmd_m == o.hmd_m && tthr_s == o.tthr_s;
  }
  return false;
}

namespace {

// do365's Z: max(ZTHR, |v_z| TCOA) when closing vertically, else ZTHR.
double do365Vertical(const WellClearVolume& w, double vz, bool closing_vertically) noexcept {
  return closing_vertically ? std::max(w.zthr_m, std::abs(vz) * w.tcoa_s) : w.zthr_m;
}

// do365's thresholds (do365Thresholds) from s_h . v_h, which thresholds() has already.
WellClearVolume::Thresholds do365ThresholdsOf(const WellClearVolume& w, double sv, double vz, bool time_test,
                                              bool closing_vertically) noexcept {
  double d2 = w.dmod_m * w.dmod_m;
  if (time_test) d2 += w.tthr_s * std::max(0.0, -sv);
  return {std::sqrt(d2), do365Vertical(w, vz, closing_vertically)};
}

}  // namespace

WellClearVolume::Thresholds WellClearVolume::thresholds(const Vec3& s, const Vec3& v) const noexcept {
  switch (kind) {
    case VolumeKind::kSphere: return {radius_m, radius_m};
    case VolumeKind::kCylinder: return {dthr_m, zthr_m};
    case VolumeKind::kDo365: {
      const double sv = s.x() * v.x() + s.y() * v.y();
      bool time_test = false;
      if (sv < 0.0) {  // closing (so v_h is not zero): the time test holds with HMD, and stretches DMOD
        // The miss distance against HMD compared squared (es-robust's node margins call this: a hot path).
        const double vv = v.x() * v.x() + v.y() * v.y();
        const double t_cpa = -sv / vv;
        const double mx = s.x() + t_cpa * v.x(), my = s.y() + t_cpa * v.y();
        time_test = mx * mx + my * my <= hmd_m * hmd_m;
      }
      return do365ThresholdsOf(*this, sv, v.z(), time_test, s.z() * v.z() <= 0.0);
    }
  }
  return {0.0, 0.0};
}

double WellClearVolume::verticalThreshold(const Vec3& s, const Vec3& v) const noexcept {
  switch (kind) {
    case VolumeKind::kSphere: return radius_m;
    case VolumeKind::kCylinder: return zthr_m;
    case VolumeKind::kDo365: return do365Vertical(*this, v.z(), s.z() * v.z() <= 0.0);
  }
  return 0.0;
}

WellClearVolume::Thresholds WellClearVolume::do365Thresholds(const Vec3& s, const Vec3& v, bool time_test,
                                                             bool closing_vertically) const noexcept {
  return do365ThresholdsOf(*this, s.x() * v.x() + s.y() * v.y(), v.z(), time_test, closing_vertically);
}

double WellClearVolume::ratio(const Vec3& s, const Vec3& v) const noexcept {
  if (kind == VolumeKind::kSphere) return s.norm() / radius_m;
  const Thresholds t = thresholds(s, v);
  return std::max(std::hypot(s.x(), s.y()) / t.horizontal_m, std::abs(s.z()) / t.vertical_m);
}

WellClearVolume WellClearVolume::scaled(double factor) const noexcept {
  WellClearVolume w = *this;
  w.radius_m *= factor;
  w.dthr_m *= factor;
  w.zthr_m *= factor;
  w.dmod_m *= factor;
  w.hmd_m *= factor;
  return w;
}

WellClearVolume::RatioMinimum WellClearVolume::minimumRatio(const Vec3& s, const Vec3& v, double duration_s) const noexcept {
  RatioMinimum best{ratio(s, v), 0.0};
  const auto consider = [&](double t) {
    if (!(t > 0.0 && t <= duration_s)) return;  // 0 is the start, already in; NaN and out of range dropped
    const double q = ratio(s + v * t, v);
    if (q < best.ratio) best = {q, t};
  };
  consider(duration_s);
  const double vv = v.x() * v.x() + v.y() * v.y(), sv = s.x() * v.x() + s.y() * v.y();
  if (vv >= kMinRelativeSpeedSq) consider(-sv / vv);                    // horizontal closest approach
  if (std::abs(v.z()) >= kMinVerticalSpeed) consider(-s.z() / v.z());  // co-altitude
  switch (kind) {
    case VolumeKind::kSphere:
      if (v.squaredNorm() >= kMinRelativeSpeedSq) consider(-s.dot(v) / v.squaredNorm());
      break;
    case VolumeKind::kCylinder: {
      // The minimum of the larger of two convex functions is at one's minimum or where they cross:
      // r(t)^2 zthr^2 = s_z(t)^2 dthr^2, a quadratic in t.
      const double z2 = zthr_m * zthr_m, d2 = dthr_m * dthr_m;
      const double a = vv * z2 - v.z() * v.z() * d2;
      const double b = 2.0 * (sv * z2 - s.z() * v.z() * d2);
      const double c = (s.x() * s.x() + s.y() * s.y()) * z2 - s.z() * s.z() * d2;
      if (std::abs(a) > 0.0) {
        const double disc = b * b - 4.0 * a * c;
        if (disc >= 0.0) {
          const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
          if (q != 0.0) consider(c / q);
          consider(q / a);
        }
      } else if (b != 0.0) {
        consider(-c / b);
      }
      break;
    }
    case VolumeKind::kDo365: {
      // Inside a violation interval the ratio is <= 1: its middle makes the minimum < 1 whenever the segment passes
      // strictly inside, whatever the shape of the ratio between the candidates.
      const Interval vertical = intersect(verticalSet(*this, s, v), Interval{0.0, duration_s});
      if (vertical.empty()) break;
      for (const Interval& h : horizontalSet(*this, s, v)) {
        const Interval in = intersect(h, vertical);
        if (!in.empty()) consider(0.5 * (in.lo + in.hi));
      }
      break;
    }
  }
  return best;
}

}  // namespace deconflict::core
