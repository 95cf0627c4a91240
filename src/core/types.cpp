#include <deconflict/types.hpp>

namespace deconflict {

double wrapAngle(double a) noexcept {
  if (a > -kPi && a <= kPi) return a;  // the common case, without the cost of remainder()
  if (!std::isfinite(a)) return a;
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;            // map -pi to +pi
  return w;
}

double headingOf(const Vec3& v) noexcept {
  if (v.x() == 0.0 && v.y() == 0.0) return 0.0;
  return std::atan2(v.y(), v.x());
}

double elevationOf(const Vec3& v) noexcept {
  // sqrt rather than hypot: within an ulp, a third of the cost, and no overflow below 1e154 m/s.
  const double h = std::sqrt(v.x() * v.x() + v.y() * v.y());
  if (h == 0.0 && v.z() == 0.0) return 0.0;
  return std::atan2(v.z(), h);
}

Vec3 velocityFrom(double speed, double heading, double elevation) noexcept {
  const double c = std::cos(elevation);
  return {speed * c * std::cos(heading), speed * c * std::sin(heading), speed * std::sin(elevation)};
}

namespace detail {
void throwPrecondition(const char* function, const std::string& what) {
  throw PreconditionError(std::string(function) + ": " + what);
}
}  // namespace detail

}  // namespace deconflict
