#pragma once
/// @file recorded.hpp
/// Recorded motion: timed (position, velocity) records, such as the states of an encounter file, and the one
/// curve that follows them, shared by the recorded intruder motion (model::IntruderMotion) and the recorded
/// ownship plan (core::PlannedPath).
///
/// Between two records the position is the cubic Hermite polynomial whose end values are the two recorded
/// positions and whose end slopes are the two recorded velocities: position and velocity are continuous
/// everywhere and equal the records exactly at the record times; the acceleration is piecewise linear (it may
/// jump at a record). Before the first record and after the last the motion goes on at the end record's
/// velocity (constant-velocity extrapolation, zero acceleration).

#include <deconflict/bounds.hpp>
#include <deconflict/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>

namespace deconflict {

/// One recorded state.
struct TimedState {
  double t_s = 0.0;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
};

/// The recorded curve at one time.
struct RecordedSample {
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  Vec3 acceleration_mps2 = Vec3::Zero();
  /// Heading rate d/dt atan2(v_y, v_x) = (v_x a_y - v_y a_x) / v_h^2; 0 without horizontal speed.
  double headingRate() const noexcept { return deconflict::headingRate(velocity_mps, acceleration_mps2); }
};

/// Throws PreconditionError from `function` naming `field[k]` unless there is at least one record, every value
/// is finite and the times increase strictly.
inline void validateRecords(const char* function, const std::string& field, std::span<const TimedState> records) {
  if (records.empty()) detail::throwPrecondition(function, field + " is empty; at least one record is needed");
  for (std::size_t k = 0; k < records.size(); ++k) {
    const std::string at = field + "[" + std::to_string(k) + "]";
    const TimedState& r = records[k];
    if (!std::isfinite(r.t_s)) detail::throwPrecondition(function, at + ".t_s = " + detail::str(r.t_s) + " is not finite");
    requireFinite(function, (at + ".position_m").c_str(), r.position_m);
    requireFinite(function, (at + ".velocity_mps").c_str(), r.velocity_mps);
    requireWithin(function, (at + ".t_s").c_str(), kTimeBound, r.t_s);
    requireWithin(function, (at + ".position_m").c_str(), kPositionBound, r.position_m);
    requireWithin(function, (at + ".velocity_mps").c_str(), kSpeedBound, r.velocity_mps);
    if (k > 0 && !(r.t_s > records[k - 1].t_s)) {
      detail::throwPrecondition(function, at + ".t_s = " + detail::str(r.t_s) + " must be > " + field + "[" +
                                              std::to_string(k - 1) + "].t_s = " + detail::str(records[k - 1].t_s));
    }
  }
}

/// The recorded curve at time t (see the file comment). Records as validateRecords accepts; an empty span gives
/// zeros. No allocation: a binary search for the segment, then the cubic.
inline RecordedSample recordedAt(std::span<const TimedState> records, double t_s) noexcept {
  RecordedSample out;
  if (records.empty()) return out;
  const TimedState& first = records.front();
  const TimedState& last = records.back();
  if (records.size() == 1 || t_s < first.t_s || t_s > last.t_s) {
    const TimedState& end = t_s < first.t_s ? first : last;
    out.position_m = end.position_m + end.velocity_mps * (t_s - end.t_s);
    out.velocity_mps = end.velocity_mps;
    return out;
  }
  // The first record after t, so that t lies in [a.t_s, b.t_s) and a record time gives s = 0 exactly; the last
  // record time falls in the last segment, at s = 1, which is exact too.
  auto after = std::upper_bound(records.begin(), records.end(), t_s,
                                [](double t, const TimedState& r) { return t < r.t_s; });
  if (after == records.end()) --after;
  const TimedState& b = *after;
  const TimedState& a = *(after - 1);
  const double h = b.t_s - a.t_s;
  const double s = (t_s - a.t_s) / h;
  const double s2 = s * s;
  const double s3 = s2 * s;
  // Hermite basis, grouped so that s = 0 returns a's position and velocity bit for bit, and s = 1 b's: every
  // other term is then multiplied by an exact zero.
  const Vec3 chord = b.position_m - a.position_m;
  out.position_m = (2.0 * s3 - 3.0 * s2 + 1.0) * a.position_m + (3.0 * s2 - 2.0 * s3) * b.position_m +
                   h * ((s3 - 2.0 * s2 + s) * a.velocity_mps + (s3 - s2) * b.velocity_mps);
  out.velocity_mps = ((6.0 * s - 6.0 * s2) / h) * chord + (3.0 * s2 - 4.0 * s + 1.0) * a.velocity_mps +
                     (3.0 * s2 - 2.0 * s) * b.velocity_mps;
  out.acceleration_mps2 = ((6.0 - 12.0 * s) / (h * h)) * chord + ((6.0 * s - 4.0) / h) * a.velocity_mps +
                          ((6.0 * s - 2.0) / h) * b.velocity_mps;
  return out;
}

}  // namespace deconflict
