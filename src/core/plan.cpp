#include <deconflict/core/plan.hpp>

#include <deconflict/bounds.hpp>

#include <algorithm>
#include <cmath>

#include <string>
#include <utility>

namespace deconflict::core {

Vec3 turnedHorizontally(const Vec3& v, double angle) noexcept {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

namespace {

// HelixStep's coefficients and step with internal linkage, so that sampleHelix's loop has them inline (the library
// is built -fPIC: a call to the public apply() stays a call, and the state then goes through memory at every node).
struct Helix {
  double ch, sh, c, s, k, dt;
};

Helix helixOf(double w, double dt) noexcept {
  const double half = 0.5 * w * dt;
  Helix h;
  h.ch = std::cos(half);
  h.sh = std::sin(half);
  h.c = h.ch * h.ch - h.sh * h.sh;
  h.s = 2.0 * h.sh * h.ch;
  h.k = dt * sinc(half);
  h.dt = dt;
  return h;
}

// p += Vec3(...), v = Vec3(...) in that order, each result built in registers and stored whole (a temporary built
// in memory a coordinate at a time and read back as a pair stalls the store forwarding).
inline void stepHelix(const Helix& h, Vec3& p, Vec3& v) noexcept {
  const double vx = v.x(), vy = v.y(), vz = v.z();
  const Vec3 p1(p.x() + h.k * (h.ch * vx - h.sh * vy), p.y() + h.k * (h.sh * vx + h.ch * vy), p.z() + h.dt * vz);
  p = p1;
  v = Vec3(h.c * vx - h.s * vy, h.s * vx + h.c * vy, vz);
}

}  // namespace

HelixStep::HelixStep(double w, double dt) noexcept {
  const Helix h = helixOf(w, dt);
  ch_ = h.ch;
  sh_ = h.sh;
  c_ = h.c;
  s_ = h.s;
  k_ = h.k;
  dt_ = h.dt;
}

void HelixStep::apply(Vec3& p, Vec3& v) const noexcept { stepHelix({ch_, sh_, c_, s_, k_, dt_}, p, v); }

Vec3 helixDisplacement(const Vec3& v, double w, double dt) noexcept {
  Vec3 p = Vec3::Zero(), u = v;
  HelixStep(w, dt).apply(p, u);
  return p;
}

void sampleHelix(const Vec3& p0, const Vec3& v0, double w, double ds, std::span<Vec3> positions,
                 std::span<Vec3> velocities) noexcept {
  const std::size_t n = std::min(positions.size(), velocities.size());
  if (n == 0) return;
  const Helix h = helixOf(w, ds);  // HelixStep(w, ds), inline
  Vec3 p = p0, v = v0;
  positions[0] = p;
  velocities[0] = v;
  for (std::size_t j = 1; j < n; ++j) {
    stepHelix(h, p, v);
    positions[j] = p;
    velocities[j] = v;
  }
}

PlannedPath::PlannedPath(const Vec3& position_m, const Vec3& velocity_mps, double heading_rate_rad_s) {
  requireFinite("PlannedPath", "position_m", position_m);
  requireFinite("PlannedPath", "velocity_mps", velocity_mps);
  requireFinite("PlannedPath", "heading_rate_rad_s", heading_rate_rad_s);
  requireWithin("PlannedPath", "position_m", kPositionBound, position_m);
  requireWithin("PlannedPath", "velocity_mps", kSpeedBound, velocity_mps);
  requireWithin("PlannedPath", "heading_rate_rad_s", kTurnRateBound, heading_rate_rad_s);
  if (velocity_mps.norm() <= 0.0)
    detail::throwPrecondition("PlannedPath", "velocity_mps = " + detail::str(velocity_mps) + " must be nonzero");
  p0_ = position_m;
  speed_ = velocity_mps.norm();
  heading0_ = headingOf(velocity_mps);
  elevation_ = elevationOf(velocity_mps);
  heading_rate_ = heading_rate_rad_s;
  horizontal_speed_ = speed_ * std::cos(elevation_);
  vertical_speed_ = speed_ * std::sin(elevation_);
  // What at() computes for a line at any t: its mid-sample heading is heading0_ + 0.5 * 0 * t (heading0_ != 0).
  const double mid_heading = heading0_ + 0.0;
  cos_heading0_ = std::cos(mid_heading);
  sin_heading0_ = std::sin(mid_heading);
  wrapped_heading0_ = wrapAngle(heading0_ + 0.0);
  velocity0_ = velocityFrom(speed_, wrapped_heading0_, elevation_);
  if (heading_rate_ != 0.0) {
    // The helix's axis: P_h(t) - C = rho (sin psi(t), -cos psi(t)) with rho = V_h / w, the signed turn radius.
    turn_radius_ = horizontal_speed_ / heading_rate_;
    centre_ = {p0_.x() - turn_radius_ * std::sin(heading0_), p0_.y() + turn_radius_ * std::cos(heading0_)};
  }
}

PlannedPath::PlannedPath(std::vector<TimedState> records) {
  validateRecords("PlannedPath", "records", records);
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (records[k].velocity_mps.norm() <= 0.0) {
      detail::throwPrecondition("PlannedPath", "records[" + std::to_string(k) + "].velocity_mps = " +
                                                   detail::str(records[k].velocity_mps) + " must be nonzero");
    }
  }
  records_ = std::make_shared<const std::vector<TimedState>>(std::move(records));
  const TimedState& first = records_->front();
  p0_ = first.position_m;
  speed_ = first.velocity_mps.norm();
  heading0_ = headingOf(first.velocity_mps);
  elevation_ = elevationOf(first.velocity_mps);
  heading_rate_ = headingRateAt(first.t_s);
}

PlannedPath PlannedPath::route(const Vec3& start_m, std::vector<Vec3> waypoints_m, double speed_mps) {
  constexpr const char* kFn = "PlannedPath::route";
  requireFinite(kFn, "start_m", start_m);
  requireWithin(kFn, "start_m", kPositionBound, start_m);
  requireFinite(kFn, "speed_mps", speed_mps);
  requireWithin(kFn, "speed_mps", kSpeedBound, speed_mps);
  if (!(speed_mps > 0.0)) detail::throwPrecondition(kFn, "speed_mps = " + detail::str(speed_mps) + " must be > 0");
  if (waypoints_m.empty()) detail::throwPrecondition(kFn, "waypoints_m is empty; at least one waypoint is needed");
  auto r = std::make_shared<Route>();
  r->points.reserve(waypoints_m.size() + 1);
  r->points.push_back(start_m);
  r->t_s.push_back(0.0);
  for (std::size_t k = 0; k < waypoints_m.size(); ++k) {
    const std::string field = "waypoints_m[" + std::to_string(k) + "]";
    const Vec3& w = waypoints_m[k];
    requireFinite(kFn, field.c_str(), w);
    requireWithin(kFn, field.c_str(), kPositionBound, w);
    const Vec3 leg = w - r->points.back();
    if (!(leg.norm() > 0.0)) {
      detail::throwPrecondition(kFn, field + " = " + detail::str(w) + " repeats the point before it");
    }
    r->velocity.push_back(leg / leg.norm() * speed_mps);
    r->t_s.push_back(r->t_s.back() + leg.norm() / speed_mps);
    r->points.push_back(w);
  }
  PlannedPath p(start_m, r->velocity.front(), 0.0);
  p.route_ = std::move(r);
  return p;
}

Vec3 PlannedPath::routeEnd() const noexcept { return route_ ? route_->points.back() : at(0.0).position_m; }
double PlannedPath::routeDuration() const noexcept { return route_ ? route_->t_s.back() : 0.0; }

PlanSample PlannedPath::routeAt(double t_s) const noexcept {
  const Route& r = *route_;
  // The leg flown at t: the last one starting at or before t (the first before the start, the last past the end).
  const auto after = std::upper_bound(r.t_s.begin() + 1, r.t_s.end() - 1, t_s);
  const auto leg = static_cast<std::size_t>(after - r.t_s.begin()) - 1;
  PlanSample s;
  s.velocity_mps = r.velocity[leg];
  s.position_m = r.points[leg] + s.velocity_mps * (t_s - r.t_s[leg]);
  s.heading_rad = headingOf(s.velocity_mps);
  s.elevation_rad = elevationOf(s.velocity_mps);
  return s;
}

PlanSample PlannedPath::at(double t_s) const noexcept {
  if (route_) return routeAt(t_s);
  if (records_) {
    const RecordedSample r = recordedAt(*records_, t_s);
    PlanSample s;
    s.position_m = r.position_m;
    s.velocity_mps = r.velocity_mps;
    s.heading_rad = headingOf(r.velocity_mps);
    s.elevation_rad = elevationOf(r.velocity_mps);
    return s;
  }
  PlanSample s;
  s.position_m = positionAt(t_s);
  s.elevation_rad = elevation_;
  if (heading_rate_ == 0.0 && heading0_ != 0.0) {
    s.heading_rad = wrapped_heading0_;
    s.velocity_mps = velocity0_;
    return s;
  }
  s.heading_rad = wrapAngle(heading0_ + heading_rate_ * t_s);
  // velocityFrom(speed_, heading, elevation_) with its elevation's products from the constructor: the same bits.
  s.velocity_mps = Vec3(horizontal_speed_ * std::cos(s.heading_rad), horizontal_speed_ * std::sin(s.heading_rad),
                        vertical_speed_);
  return s;
}

double PlannedPath::elevationAt(double t_s) const noexcept {
  if (route_ || records_) return at(t_s).elevation_rad;
  return elevation_;
}

Vec3 PlannedPath::positionAt(double t_s) const noexcept {
  if (route_) return routeAt(t_s).position_m;
  if (records_) return recordedAt(*records_, t_s).position_m;
  const double v_h = horizontal_speed_;
  if (heading_rate_ == 0.0 && heading0_ != 0.0) {
    // A line: the formulas below with their trigonometry from the constructor, the same bits (a heading of +/-0
    // is left to them: heading0_ + 0.5 * 0 * t is -0 or +0 with the sign of t there).
    return p0_ + Vec3(v_h * t_s * cos_heading0_, v_h * t_s * sin_heading0_, vertical_speed_ * t_s);
  }
  const double half_turn = 0.5 * heading_rate_ * t_s;
  // Chord of the helix: 2 sin(w t / 2) / w -> t as w -> 0, written so that it stays exact for a line.
  const double chord = heading_rate_ == 0.0 ? t_s : 2.0 * std::sin(half_turn) / heading_rate_;
  const double mid_heading = heading0_ + half_turn;
  return p0_ + Vec3(v_h * chord * std::cos(mid_heading), v_h * chord * std::sin(mid_heading), vertical_speed_ * t_s);
}

void PlannedPath::sample(double t0_s, double ds_s, std::span<Vec3> positions, std::span<Vec3> velocities) const noexcept {
  const std::size_t n = std::min(positions.size(), velocities.size());
  if (n == 0) return;
  if (records_ || route_) {
    for (std::size_t k = 0; k < n; ++k) {
      const PlanSample s = at(t0_s + static_cast<double>(k) * ds_s);
      positions[k] = s.position_m;
      velocities[k] = s.velocity_mps;
    }
    return;
  }
  const PlanSample first = at(t0_s);
  sampleHelix(first.position_m, first.velocity_mps, heading_rate_, ds_s, positions.first(n), velocities.first(n));
}

double PlannedPath::abeamStep(const PlanSample& g, const Vec3& position_m) noexcept {
  return (g.position_m - position_m).dot(g.velocity_mps) / g.velocity_mps.squaredNorm();
}

double PlannedPath::abeamTime(const Vec3& position_m, double t_guess_s, int steps) const noexcept {
  if (steps <= 0) return t_guess_s;
  if (records_) {
    double t = t_guess_s;
    for (int k = 0; k < steps; ++k) {
      const double step = abeamStep(at(t), position_m);
      t -= step;
      if (!(std::abs(step) >= 1e-9)) break;
    }
    return t;
  }
  // A line: (P(t) - p) . V is linear in t, so one step is the answer.
  if (heading_rate_ == 0.0) return t_guess_s - abeamStep(at(t_guess_s), position_m);
  // A helix. With D = C - p_h (axis minus the point, horizontally) and psi = psi0 + w t, the radius is orthogonal
  // to the velocity, so f(t) = (P(t) - p) . V(t) = V_h D . (cos psi, sin psi) + V_z (z(t) - p_z): one sincos per
  // evaluation, and f'(t) = V_h w D . (-sin psi, cos psi) + V_z^2 in closed form. f' = |V|^2 + (P - p) . A is at
  // least |V|^2 outside the turn and falls to 0 at a point a turn radius inside it, where the nearest point of the
  // path stops being one point: there the step falls back to the Gauss-Newton slope |V|^2.
  const double w = heading_rate_, v_h = horizontal_speed_, v_z = vertical_speed_;
  const double dx = centre_.x() - position_m.x(), dy = centre_.y() - position_m.y();
  const double speed2 = speed_ * speed_;
  // Newton's next error is at most |f'' / 2 f'| step^2 <= |w| (|D| / |rho|) step^2 where f' >= |V|^2 / 2.
  const double newton_gain = std::abs(w) * std::sqrt(dx * dx + dy * dy) / std::abs(turn_radius_);
  double t = t_guess_s;
  for (int k = 0; k < steps; ++k) {
    const double psi = heading0_ + w * t;
    const double c = std::cos(psi), s = std::sin(psi);
    const double f = v_h * (dx * c + dy * s) + v_z * (p0_.z() + v_z * t - position_m.z());
    const double slope = v_h * w * (dy * c - dx * s) + v_z * v_z;
    const bool newton = slope >= 0.5 * speed2;
    const double step = f / (newton ? slope : speed2);
    t -= step;
    if (!(std::abs(step) >= 1e-9) || (newton && newton_gain * step * step < 1e-10)) break;
  }
  return t;
}

double PlannedPath::headingRateAt(double t_s) const noexcept {
  if (!records_) return heading_rate_;
  return recordedAt(*records_, t_s).headingRate();
}

Vec3 PlannedPath::returnVelocity(double t_s, double t_sam_s, const Vec3& position_m, double gain_1_s) const noexcept {
  return returnVelocity(at(t_s), at(t_s + t_sam_s), position_m, gain_1_s);
}

Vec3 PlannedPath::returnVelocity(const PlanSample& here, const PlanSample& ahead, const Vec3& position_m,
                                 double gain_1_s) noexcept {
  return ahead.velocity_mps + gain_1_s * (here.position_m - position_m);
}

}  // namespace deconflict::core
