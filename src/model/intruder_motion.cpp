#include <deconflict/model/intruder_motion.hpp>

#include <deconflict/bounds.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace deconflict::model {

void IntruderMotion::validate() const {
  constexpr const char* kFn = "IntruderMotion::validate";
  if (!records.empty()) {
    validateRecords(kFn, "records", records);
    // A recorded motion ignores the closed-form fields, so one that was set would be lost without a word.
    const IntruderMotion closed_form;
    const auto unchanged = [&](const char* field, bool same) {
      if (!same) detail::throwPrecondition(kFn, std::string(field) + " must keep its default when records are given");
    };
    unchanged("position_m", position_m == closed_form.position_m);
    unchanged("velocity_mps", velocity_mps == closed_form.velocity_mps);
    unchanged("heading_rate_rad_s", heading_rate_rad_s == closed_form.heading_rate_rad_s);
    unchanged("acceleration_mps2", acceleration_mps2 == closed_form.acceleration_mps2);
    unchanged("acceleration_period_s", acceleration_period_s == closed_form.acceleration_period_s);
    unchanged("acceleration_knots_mps2", acceleration_knots_mps2.empty());
    unchanged("acceleration_knot_interval_s", acceleration_knot_interval_s == closed_form.acceleration_knot_interval_s);
    return;
  }
  requireFinite(kFn, "position_m", position_m);
  requireFinite(kFn, "velocity_mps", velocity_mps);
  requireFinite(kFn, "heading_rate_rad_s", heading_rate_rad_s);
  requireFinite(kFn, "acceleration_mps2", acceleration_mps2);
  requireFinite(kFn, "acceleration_period_s", acceleration_period_s);
  if (!(acceleration_period_s > 0.0)) {
    detail::throwPrecondition(kFn, "acceleration_period_s = " + detail::str(acceleration_period_s) + " must be > 0");
  }
  for (const Vec3& a : acceleration_knots_mps2) requireFinite(kFn, "acceleration_knots_mps2[]", a);
  requireFinite(kFn, "acceleration_knot_interval_s", acceleration_knot_interval_s);
  if (!(acceleration_knot_interval_s > 0.0)) {
    detail::throwPrecondition(kFn, "acceleration_knot_interval_s = " + detail::str(acceleration_knot_interval_s) +
                                       " must be > 0");
  }
  requireWithin(kFn, "position_m", kPositionBound, position_m);
  requireWithin(kFn, "velocity_mps", kSpeedBound, velocity_mps);
  requireWithin(kFn, "heading_rate_rad_s", kTurnRateBound, heading_rate_rad_s);
  requireWithin(kFn, "acceleration_mps2", kAccelerationBound, acceleration_mps2);
  requireWithin(kFn, "acceleration_period_s", kDurationBound, acceleration_period_s);
  for (const Vec3& a : acceleration_knots_mps2) requireWithin(kFn, "acceleration_knots_mps2[]", kAccelerationBound, a);
  requireWithin(kFn, "acceleration_knot_interval_s", kDurationBound, acceleration_knot_interval_s);
}

namespace {

// The piecewise-linear acceleration profile integrated once (velocity) and twice (position) from rest at t = 0,
// segment by segment in closed form: over a segment of length h with a going linearly from a0 to a1,
// dv = a0 s + (a1 - a0) s^2 / (2 h), dp = v s + a0 s^2 / 2 + (a1 - a0) s^3 / (6 h).
void addKnotProfile(const std::vector<Vec3>& knots, double h, double t, Vec3& p, Vec3& v) noexcept {
  if (knots.empty() || !(t > 0.0)) return;
  Vec3 dv = Vec3::Zero();
  Vec3 dp = Vec3::Zero();
  double t0 = 0.0;
  for (std::size_t k = 0; k < knots.size(); ++k) {
    const Vec3& a0 = knots[k];
    const bool last = k + 1 == knots.size();
    const double s = last ? t - t0 : std::min(h, t - t0);
    const Vec3 slope = last ? Vec3::Zero() : Vec3((knots[k + 1] - a0) / h);
    dp += dv * s + a0 * (0.5 * s * s) + slope * (s * s * s / 6.0);
    dv += a0 * s + slope * (0.5 * s * s);
    t0 += h;
    if (last || t <= t0) break;
  }
  p += dp;
  v += dv;
}

Vec3 knotAcceleration(const std::vector<Vec3>& knots, double h, double t) noexcept {
  if (knots.empty() || t < 0.0) return Vec3::Zero();
  const double x = t / h;
  const std::size_t k = static_cast<std::size_t>(x);
  if (k + 1 >= knots.size()) return knots.back();
  const double f = x - static_cast<double>(k);
  return knots[k] + f * (knots[k + 1] - knots[k]);
}

}  // namespace

void IntruderMotion::stateAt(double t_s, Vec3& position_m_out, Vec3& velocity_mps_out) const noexcept {
  if (!records.empty()) {
    const RecordedSample r = recordedAt(records, t_s);
    position_m_out = r.position_m;
    velocity_mps_out = r.velocity_mps;
    return;
  }
  // Base motion: horizontal speed s turning at w about the vertical, constant v_z. With gamma(t) = gamma0 + w t,
  // the horizontal displacement (s/w)(sin gamma - sin gamma0, cos gamma0 - cos gamma) equals
  // s t sinc(w t / 2) (cos, sin)(gamma0 + w t / 2): one formula, free of 0/0, for the helix and the line.
  const double s = std::hypot(velocity_mps.x(), velocity_mps.y());
  const double gamma0 = headingOf(velocity_mps);
  const double half = 0.5 * heading_rate_rad_s * t_s;
  const double chord = s * t_s * sinc(half);
  const double mid = gamma0 + half;
  const double gamma = gamma0 + heading_rate_rad_s * t_s;
  position_m_out = position_m + Vec3(chord * std::cos(mid), chord * std::sin(mid), velocity_mps.z() * t_s);
  velocity_mps_out = Vec3(s * std::cos(gamma), s * std::sin(gamma), velocity_mps.z());

  // Oscillating acceleration a0 cos(omega t), starting from rest: v += a0 sin(omega t) / omega,
  // p += a0 (1 - cos(omega t)) / omega^2, with 1 - cos x written 2 sin^2(x/2) to keep its digits near t = 0.
  const double omega = 2.0 * kPi / acceleration_period_s;
  const double x = omega * t_s;
  const double sh = std::sin(0.5 * x);
  velocity_mps_out += acceleration_mps2 * (std::sin(x) / omega);
  position_m_out += acceleration_mps2 * (2.0 * sh * sh / (omega * omega));
  addKnotProfile(acceleration_knots_mps2, acceleration_knot_interval_s, t_s, position_m_out, velocity_mps_out);
}

Vec3 IntruderMotion::accelerationAt(double t_s) const noexcept {
  if (!records.empty()) return recordedAt(records, t_s).acceleration_mps2;
  const double s = std::hypot(velocity_mps.x(), velocity_mps.y());
  const double gamma = headingOf(velocity_mps) + heading_rate_rad_s * t_s;
  const double omega = 2.0 * kPi / acceleration_period_s;
  // Centripetal part of the turn, w times the base horizontal velocity rotated by +90 degrees.
  const Vec3 turn(-heading_rate_rad_s * s * std::sin(gamma), heading_rate_rad_s * s * std::cos(gamma), 0.0);
  return turn + acceleration_mps2 * std::cos(omega * t_s) +
         knotAcceleration(acceleration_knots_mps2, acceleration_knot_interval_s, t_s);
}

}  // namespace deconflict::model
