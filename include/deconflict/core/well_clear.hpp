#pragma once
/// @file well_clear.hpp
/// Well-clear volumes: the region about an intruder the ownship must stay out of, and when, flying on at constant
/// velocities, it first enters it.
///
/// Conventions: s = P_b - P_a and v = V_b - V_a (geometry.hpp's R_los and V_ab), split into horizontal (x, y) and
/// vertical (z) parts: r = |s_h|, s_z, v_h, v_z. Metres, seconds.
///
/// Volumes:
///   - sphere   (the paper's, the default): |s| <= radius_m.
///   - cylinder: r <= dthr_m and |s_z| <= zthr_m (the shape of an NMAC, 500 ft / 100 ft).
///   - do365    (DO-365's DAA well clear, DAIDALUS's WCV_TAUMOD with a separate HMD): horizontally violated when
///              r <= dmod_m, or when closing (s_h . v_h < 0) with a horizontal miss distance (the distance at the
///              closest point of the relative line) <= hmd_m and a modified tau
///                tau_mod = (dmod^2 - r^2) / (s_h . v_h)
///              in [0, tthr_s]; vertically violated when |s_z| <= zthr_m or the time to co-altitude
///              -s_z / v_z is in [0, tcoa_s] (TCOA 0 in DO-365: the vertical test is then |s_z| <= zthr_m alone).
///              Violated when both are.
///
/// Entry time: the first t in [0, horizon] at which s + v t (with v held) violates the volume, computed in closed
/// form: each test is a quadratic (or linear) inequality in t, so the violation set is a union of at most two
/// intervals intersected with one. No iteration, no allocation.
///
/// Normalised range (ratio): one number per volume, < 1 strictly inside, 1 on the boundary, > 1 outside, so that
/// "how deep" is comparable across volumes as d / r_safe is for the sphere (docs/design.md, well-clear volumes):
///   - sphere:   |s| / radius_m;
///   - cylinder: max(r / dthr_m, |s_z| / zthr_m);
///   - do365:    max(r / D, |s_z| / Z), where D is the horizontal threshold the time test stretches to,
///               D^2 = dmod^2 + tthr max(0, -s_h . v_h) when HMD holds (closing, miss distance <= hmd_m), else
///               dmod^2 (tau_mod <= TTHR is r^2 <= D^2), and Z = max(zthr, |v_z| tcoa) when closing vertically
///               (time to co-altitude <= TCOA is |s_z| <= |v_z| TCOA), else zthr.
/// ratio <= 1 exactly when violated() (to round-off at the boundary).
///
/// Simplifications: constant velocities over the horizon (as DAIDALUS's detectors assume); no sensor-uncertainty
/// mitigation (DAIDALUS's SUM) in the geometry itself.

#include <deconflict/types.hpp>

#include <array>
#include <limits>
#include <optional>
#include <string_view>

namespace deconflict::core {

/// |v_z| below this (m/s) is no vertical relative motion: a micrometre per second, as kMinRelativeSpeedSq is for the
/// relative velocity; the altitude difference then stays as it is for any horizon we fly.
inline constexpr double kMinVerticalSpeed_mps = 1e-6;

/// A closed interval of times [lo, hi], possibly unbounded; empty when lo > hi (the default).
struct TimeInterval {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  bool empty() const noexcept { return !(lo <= hi); }
};

enum class VolumeKind { kSphere, kCylinder, kDo365 };
std::string_view toString(VolumeKind k) noexcept;

struct WellClearVolume {
  VolumeKind kind = VolumeKind::kSphere;
  double radius_m = 556.0;  ///< sphere
  double dthr_m = 0.0;      ///< cylinder: horizontal threshold
  double zthr_m = 0.0;      ///< cylinder and do365: vertical threshold
  double dmod_m = 0.0;      ///< do365: distance modification
  double hmd_m = 0.0;       ///< do365: horizontal miss distance threshold
  double tthr_s = 0.0;      ///< do365: threshold on tau_mod
  double tcoa_s = 0.0;      ///< do365: threshold on the time to co-altitude

  static WellClearVolume sphere(double radius_m);
  static WellClearVolume cylinder(double dthr_m, double zthr_m);
  /// DO-365's DAA well clear, Phase I (en route; DO-365, kept in DO-365A and B): DMOD = HMD = 4000 ft
  /// (0.66 nmi, 1222.32 m), ZTHR 450 ft (137.16 m), TTHR (tau_mod) 35 s, TCOA 0.
  static WellClearVolume do365();
  /// DO-365B's well clear against non-cooperative traffic: DMOD = HMD = 2200 ft (670.56 m), ZTHR 450 ft, TTHR 0,
  /// TCOA 0 (no time test: a cylinder).
  static WellClearVolume do365NonCooperative();
  /// DO-365's NMAC cylinder: 500 ft (152.4 m) horizontally, 100 ft (30.48 m) vertically.
  static WellClearVolume nmac();

  /// Throws PreconditionError naming the field unless the thresholds of the kind are finite and > 0 (tthr_s and
  /// tcoa_s >= 0, hmd_m > 0).
  void validate() const;
  /// Whether s, with relative velocity v, violates the volume now (v matters for do365's time tests). Inputs
  /// finite (not checked: a hot path).
  bool violated(const Vec3& s_m, const Vec3& v_mps) const noexcept;
  /// The first t in [0, horizon_s] (horizon_s may be +infinity) at which s + v t violates the volume; nullopt when
  /// it does not within the horizon. 0 when violated now. Inputs finite except the horizon (not checked).
  std::optional<double> entryTime(const Vec3& s_m, const Vec3& v_mps, double horizon_s) const noexcept;
  /// The sets entryTime intersects with [0, horizon]: s + v t violates the volume exactly when t lies in `vertical`
  /// and in horizontal[0] or horizontal[1] (the sphere: its one set in horizontal[0], `vertical` every time). Times
  /// unbounded. The bands' closed-form edges are where these ends meet each other, 0 or the horizon.
  struct ViolationTimes {
    std::array<TimeInterval, 2> horizontal;
    TimeInterval vertical;
  };
  ViolationTimes violationTimes(const Vec3& s_m, const Vec3& v_mps) const noexcept;
  /// Its two parts on their own (volumes with the same horizontal thresholds share the first), and the first time
  /// in [0, horizon_s] in both, as entryTime gives it: entryTime(s, v, T) = firstEntry(violationTimes(s, v), T).
  std::array<TimeInterval, 2> horizontalTimes(const Vec3& s_m, const Vec3& v_mps) const noexcept;
  TimeInterval verticalTimes(const Vec3& s_m, const Vec3& v_mps) const noexcept;
  static std::optional<double> firstEntry(const ViolationTimes& sets, double horizon_s) noexcept;
  /// Whether two volumes' horizontal parts are the same test (kind and horizontal thresholds).
  bool sameHorizontalTest(const WellClearVolume& other) const noexcept;
  /// The thresholds the ratio divides by (above): for a cylinder dthr and zthr; for do365 D and Z, which depend on
  /// the relative velocity; for the sphere its radius twice. One formula for the ratio and es-robust's tube test.
  struct Thresholds {
    double horizontal_m = 0.0;
    double vertical_m = 0.0;
  };
  Thresholds thresholds(const Vec3& s_m, const Vec3& v_mps) const noexcept;
  /// thresholds(s, v).vertical_m alone, without the horizontal part's work (es-robust prunes on it first).
  double verticalThreshold(const Vec3& s_m, const Vec3& v_mps) const noexcept;
  /// do365's thresholds with its two switches given rather than tested: `time_test` (closing with the miss distance
  /// <= hmd_m: D^2 = dmod^2 + tthr max(0, -s_h . v_h), else dmod) and `closing_vertically` (s_z v_z <= 0: Z =
  /// max(zthr, |v_z| tcoa), else zthr). thresholds() is this with the switches as s and v set them; es-robust's
  /// test between nodes sets them from where it found them to switch (robust/planner.cpp).
  Thresholds do365Thresholds(const Vec3& s_m, const Vec3& v_mps, bool time_test, bool closing_vertically) const noexcept;
  /// The normalised range of s with relative velocity v (above). Inputs finite (not checked: a hot path).
  double ratio(const Vec3& s_m, const Vec3& v_mps) const noexcept;
  /// The same volume with its distances (radius, dthr, zthr, dmod, hmd) times `factor` (> 0) and its times kept:
  /// the alert volume of a strategy that alerts at A_t = (1 + c_r) r_safe.
  WellClearVolume scaled(double factor) const noexcept;
  /// The least ratio along s + v t, t in [0, duration_s], and where: the least of the ratio at candidate times in
  /// closed form (the ends, the horizontal and vertical closest approaches, the 3-D one for the sphere, the times
  /// the horizontal and vertical parts of a cylinder's ratio cross, and the middle of every violation interval
  /// of entryTime's sets). Exact for the sphere and the cylinder; for do365 the least at those times, an upper
  /// bound of the minimum that is < 1 whenever the segment passes strictly inside. No allocation.
  struct RatioMinimum {
    double ratio = 0.0;
    double t_s = 0.0;
  };
  RatioMinimum minimumRatio(const Vec3& s_m, const Vec3& v_mps, double duration_s) const noexcept;
  bool operator==(const WellClearVolume&) const = default;
};

}  // namespace deconflict::core
