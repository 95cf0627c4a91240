#pragma once
/// @file bounds.hpp
/// The largest finite values the library accepts (docs/design.md section 5.8): one place for each bound, used by
/// the library's checks (core::decide, the validate() functions), the scenario and encounter-model readers and the
/// decision services. A value past its bound is not a UAV encounter; refused, it cannot overflow into a closest
/// approach at tau = 0, an infinite miss or a NaN further down.
///
/// Why these values: every product the code forms from them stays far from overflow and far above round-off. With
/// |P| <= 1e7 m and |V| <= 1e3 m/s, ranges are below 2e7 m (an ulp of 4e-9 m, well under the 1e-6 m tangency),
/// |V_ab|^2 below 4e6 m^2/s^2 and tau |V| below 1e12 m.

#include <deconflict/types.hpp>

#include <cmath>
#include <string>

namespace deconflict {

/// A bound on the magnitude of a quantity: |x| (a number) or |v| (a vector) must be at most `max`.
struct Bound {
  double max;
  const char* quantity;  ///< what is bounded, as messages name it
  const char* unit;      ///< SI unit of `max`
};

/// A speed, |V| of any UAV and every speed limit: 1000 m/s is three times the speed of sound; no fixed-wing UAV
/// flies a tenth of it.
inline constexpr Bound kSpeedBound{1000.0, "speed", "m/s"};
/// A position's distance from the origin of the local frame: 1e7 m (10,000 km, a quarter of the Earth's
/// circumference) is past where a flat local frame means anything.
inline constexpr Bound kPositionBound{1e7, "distance from the origin", "m"};
/// The safety radius r_safe: 1e5 m (100 km), beyond any separation standard (manned en-route separation is
/// 5 NM, 9.3 km).
inline constexpr Bound kSafetyRadiusBound{1e5, "r_safe", "m"};
/// The alert factor c_r (A_t = r_safe (1 + c_r)): 10, an alert sphere eleven times the safety sphere.
inline constexpr Bound kAlertFactorBound{10.0, "c_r", ""};
/// A duration or time constant (run length, step, decision period, acceleration period, horizons, lags): 1e6 s,
/// eleven and a half days of flight.
inline constexpr Bound kDurationBound{1e6, "duration", "s"};
/// An absolute time stamp (a decision-service line's t_s, a record's t_s): 1e10 s, so that Unix times (1.7e9 s in
/// 2024) fit, with a resolution of 2e-6 s.
inline constexpr Bound kTimeBound{1e10, "time", "s"};
/// An acceleration (of an intruder's motion, a speed-change limit, a random-jerk knot): 100 m/s^2, about 10 g,
/// more than any airframe sustains.
inline constexpr Bound kAccelerationBound{100.0, "acceleration", "m/s^2"};
/// A turn rate (a planned or intruder heading rate): 2 pi rad/s, a full turn every second.
inline constexpr Bound kTurnRateBound{2.0 * kPi, "turn rate", "rad/s"};

/// A traffic density (the swarm's flows): 1e6 aircraft per km^3, one in every 10-m cube, wingtip to wingtip.
inline constexpr Bound kDensityBound{1e6, "density", "per km^3"};

/// True when |x| <= b.max (false for NaN).
inline bool within(const Bound& b, double x) noexcept { return std::abs(x) <= b.max; }
/// True when |v| <= b.max (false for a non-finite or overflowing v).
inline bool within(const Bound& b, const Vec3& v) noexcept { return v.norm() <= b.max; }

/// "speed 1e+300 m/s exceeds the bound 1000 m/s": what is wrong with a magnitude past `b` (the same text in every
/// message of the library, the readers and the services).
inline std::string beyond(const Bound& b, double value) {
  const std::string unit = *b.unit ? std::string(" ") + b.unit : std::string();
  return std::string(b.quantity) + " " + detail::shortest(value) + unit + " exceeds the bound " + detail::shortest(b.max) +
         unit;
}
/// The magnitude of `v` for messages, without the overflow of v.norm() (1e300 m/s reads as 1e300, not inf).
inline double magnitude(const Vec3& v) noexcept { return std::hypot(v.x(), v.y(), v.z()); }

/// Throws PreconditionError "<function>: <field> = <x>: <beyond>" unless within(b, x).
inline void requireWithin(const char* function, const char* field, const Bound& b, double x) {
  if (!within(b, x)) detail::throwPrecondition(function, std::string(field) + " = " + detail::shortest(x) + ": " + beyond(b, std::abs(x)));
}
/// Throws PreconditionError "<function>: <field> = (x, y, z): <beyond>" unless within(b, v).
inline void requireWithin(const char* function, const char* field, const Bound& b, const Vec3& v) {
  if (!within(b, v)) detail::throwPrecondition(function, std::string(field) + " = " + detail::shortest(v) + ": " + beyond(b, magnitude(v)));
}

}  // namespace deconflict
