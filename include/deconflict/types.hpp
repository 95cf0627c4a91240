#pragma once
/// @file types.hpp
/// Vocabulary shared by every layer: vectors, angles, and the precondition check.
///
/// Frame: local Cartesian, right-handed, z up. SI inside: metres, seconds, radians.
/// Heading gamma = atan2(v_y, v_x), counter-clockwise from +x; elevation theta = atan2(v_z, |v_h|).

#include <Eigen/Core>

#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace deconflict {

using Vec3 = Eigen::Vector3d;

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kGravity = 9.80665;  ///< m/s^2, standard gravity used by eq 46d and eq 50.

/// Degrees to radians and back; used only at the edges (files, tables) and for readable defaults.
constexpr double degToRad(double deg) { return deg * kPi / 180.0; }
constexpr double radToDeg(double rad) { return rad * 180.0 / kPi; }

/// Heading rate d/dt atan2(v_y, v_x) = (v_x a_y - v_y a_x) / v_h^2 of velocity v under acceleration a; 0 without
/// horizontal speed.
inline double headingRate(const Vec3& v, const Vec3& a) noexcept {
  const double h2 = v.x() * v.x() + v.y() * v.y();
  return h2 > 0.0 ? (v.x() * a.y() - v.y() * a.x()) / h2 : 0.0;
}

/// sin(u) / u, the chord factor of a turn. Below |u| = 1e-4 the series to u^4 is exact in double precision (the next
/// term, u^6 / 5040, is under 1e-27) and avoids the 0/0 of a straight line.
inline double sinc(double u) noexcept {
  if (std::abs(u) < 1e-4) {
    const double u2 = u * u;
    return 1.0 - u2 / 6.0 + u2 * u2 / 120.0;
  }
  return std::sin(u) / u;
}

/// Wraps an angle to (-pi, pi]. The one helper for every wrap in the code base.
double wrapAngle(double angle_rad) noexcept;

/// Heading of a vector, atan2(v_y, v_x); 0 for a purely vertical or zero vector.
double headingOf(const Vec3& v) noexcept;
/// Elevation of a vector, atan2(v_z, |v_h|); 0 for a zero vector.
double elevationOf(const Vec3& v) noexcept;
/// Velocity vector of a given speed, heading and elevation.
Vec3 velocityFrom(double speed_mps, double heading_rad, double elevation_rad) noexcept;
/// Horizontal unit vector of a heading.
inline Vec3 horizontalUnit(double heading_rad) noexcept {
  return {std::cos(heading_rad), std::sin(heading_rad), 0.0};
}

/// Thrown when a public function receives input that breaks its preconditions (NaN, infinity, zero speed,
/// a negative radius). The message names the argument and its value.
class PreconditionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {
[[noreturn]] void throwPrecondition(const char* function, const std::string& what);
inline std::string str(const Vec3& v) {
  std::ostringstream s;
  s.precision(17);
  s << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return s.str();
}
inline std::string str(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}
/// The shortest text that reads back to the same double (1e+300, not 1.0000000000000001e+300).
inline std::string shortest(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}
inline std::string shortest(const Vec3& v) {
  return '(' + shortest(v.x()) + ", " + shortest(v.y()) + ", " + shortest(v.z()) + ')';
}
}  // namespace detail

/// Throws PreconditionError naming `name` unless every component of `v` is finite.
inline void requireFinite(const char* function, const char* name, const Vec3& v) {
  if (!v.allFinite()) detail::throwPrecondition(function, std::string(name) + " = " + detail::str(v) + " is not finite");
}
inline void requireFinite(const char* function, const char* name, double x) {
  if (!std::isfinite(x)) detail::throwPrecondition(function, std::string(name) + " = " + detail::str(x) + " is not finite");
}

}  // namespace deconflict
