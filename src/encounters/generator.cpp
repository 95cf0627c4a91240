// The encounter generator (docs/encounters.md): closest approaches placed on the ownship's plan, motions run back
// to t = 0. Every draw comes from one counter-based stream per (seed, index), in a fixed order.
#include <deconflict/encounters/generator.hpp>

#include <deconflict/bounds.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace deconflict::encounters {

namespace {

constexpr const char* kFn = "EncounterModel::validate";

// Redraw budget: a model whose constraints reject almost everything is a configuration error, reported as such
// rather than looping forever. With the default model under 2 % of draws are rejected.
constexpr int kMaxAttempts = 1000;
// Below this horizontal relative speed the horizontal miss direction is ill-defined: redraw.
constexpr double kMinHorizontalRelativeSpeed = 1.0;

// A uniform draw on the model's range [lo, hi].
double draw(CounterRng& rng, const Range& r) noexcept { return rng.uniform(r.lo, r.hi); }

[[noreturn]] void fail(const std::string& field, double value, const std::string& rule) {
  detail::throwPrecondition(kFn, field + " = " + detail::str(value) + " " + rule);
}

void checkRange(const char* field, const Range& r, double lo, double hi) {
  requireFinite(kFn, field, r.lo);
  requireFinite(kFn, field, r.hi);
  if (!(r.lo <= r.hi)) fail(std::string(field) + ".lo", r.lo, "must be <= hi = " + detail::str(r.hi));
  if (r.lo < lo) fail(std::string(field) + ".lo", r.lo, "must be >= " + detail::str(lo));
  if (r.hi > hi) fail(std::string(field) + ".hi", r.hi, "must be <= " + detail::str(hi));
}

void checkProbability(const char* field, double p) {
  requireFinite(kFn, field, p);
  if (!(p >= 0.0 && p <= 1.0)) fail(field, p, "must be in [0, 1]");
}

void checkPositive(const char* field, double x) {
  requireFinite(kFn, field, x);
  if (!(x > 0.0)) fail(field, x, "must be > 0");
}

// A positive duration within kDurationBound.
void checkDuration(const char* field, double x) {
  checkPositive(field, x);
  requireWithin(kFn, field, kDurationBound, x);
}

}  // namespace

std::string_view toString(MotionType m) noexcept {
  switch (m) {
    case MotionType::kNone: return "none";
    case MotionType::kConstantAcceleration: return "constant_acceleration";
    case MotionType::kPaper: return "paper";
    case MotionType::kConstantTurn: return "constant_turn";
    case MotionType::kRandomJerk: return "random_jerk";
  }
  return "none";
}

bool parseMotionType(std::string_view s, MotionType& out) noexcept {
  for (std::size_t i = 0; i < kMotionTypeCount; ++i) {
    const auto m = static_cast<MotionType>(i);
    if (toString(m) == s) {
      out = m;
      return true;
    }
  }
  return false;
}

void EncounterModel::validate() const {
  checkDuration("duration_s", duration_s);
  checkDuration("t_sam_s", t_sam_s);
  const double samples = duration_s / t_sam_s;
  if (std::abs(samples - std::round(samples)) > 1e-9 * samples) {
    fail("duration_s", duration_s, "must be a whole multiple of t_sam_s = " + detail::str(t_sam_s));
  }
  checkRange("r_safe_m", r_safe_m, 1e-3, kSafetyRadiusBound.max);
  checkRange("c_r", c_r, 0.0, kAlertFactorBound.max);
  checkProbability("r_collision_fraction", r_collision_fraction);
  limits.validate();
  checkRange("own_speed_mps", own_speed_mps, limits.speed_min_mps, limits.speed_max_mps);  // inside the model limits
  checkProbability("own_turn_probability", own_turn_probability);
  checkRange("own_turn_rate_rad_s", own_turn_rate_rad_s, 0.0, limits.turn_rate_max_rad_s);
  checkProbability("own_climb_probability", own_climb_probability);
  checkRange("own_climb_rad", own_climb_rad, -limits.dive_max_rad, limits.climb_max_rad);
  if (intruder_count_weights.empty() || intruder_count_weights.size() > kMaxIntruders) {
    fail("intruder_count_weights (size)", static_cast<double>(intruder_count_weights.size()),
         "must be in [1, " + std::to_string(kMaxIntruders) + "]");
  }
  double total = 0.0;
  for (double w : intruder_count_weights) {
    requireFinite(kFn, "intruder_count_weights[]", w);
    if (w < 0.0) fail("intruder_count_weights[]", w, "must be >= 0");
    total += w;
  }
  if (!(total > 0.0)) fail("sum of intruder_count_weights", total, "must be > 0");
  checkRange("t_ca_s", t_ca_s, t_sam_s, duration_s);
  checkRange("horizontal_miss_fraction", horizontal_miss_fraction, 0.0, 10.0);
  checkRange("vertical_miss_fraction", vertical_miss_fraction, -10.0, 10.0);
  requireFinite(kFn, "miss_min_fraction", miss_min_fraction);
  if (!(miss_min_fraction >= 0.0 && miss_min_fraction < 10.0)) fail("miss_min_fraction", miss_min_fraction, "must be in [0, 10)");
  requireFinite(kFn, "miss_max_fraction", miss_max_fraction);
  if (!(miss_max_fraction > miss_min_fraction && miss_max_fraction <= 10.0)) {
    fail("miss_max_fraction", miss_max_fraction, "must be in (miss_min_fraction = " + detail::str(miss_min_fraction) + ", 10]");
  }
  requireFinite(kFn, "plan_clearance_min_fraction", plan_clearance_min_fraction);
  if (!(plan_clearance_min_fraction >= 0.0 && plan_clearance_min_fraction <= 10.0)) {
    fail("plan_clearance_min_fraction", plan_clearance_min_fraction, "must be in [0, 10]");
  }
  checkRange("intruder_speed_mps", intruder_speed_mps, 1.0, kSpeedBound.max);
  checkRange("encounter_angle_rad", encounter_angle_rad, -kPi, kPi);
  checkRange("intruder_climb_rad", intruder_climb_rad, -degToRad(60.0), degToRad(60.0));
  requireFinite(kFn, "min_initial_range_factor", min_initial_range_factor);
  if (!(min_initial_range_factor >= 1.0)) fail("min_initial_range_factor", min_initial_range_factor, "must be >= 1");
  total = 0.0;
  for (double w : motion_weights) {
    requireFinite(kFn, "motion_weights[]", w);
    if (w < 0.0) fail("motion_weights[]", w, "must be >= 0");
    total += w;
  }
  if (!(total > 0.0)) fail("sum of motion_weights", total, "must be > 0");
  checkRange("along_acceleration_mps2", along_acceleration_mps2, -20.0, 20.0);
  checkRange("paper_amplitude_mps2", paper_amplitude_mps2, 0.0, 20.0);
  checkProbability("paper_vertical_fraction", paper_vertical_fraction);
  checkDuration("paper_period_s", paper_period_s);
  checkRange("turn_rate_rad_s", turn_rate_rad_s, 0.0, degToRad(30.0));
  checkDuration("jerk_knot_interval_s", jerk_knot_interval_s);
  requireFinite(kFn, "jerk_acceleration_max_mps2", jerk_acceleration_max_mps2);
  if (!(jerk_acceleration_max_mps2 >= 0.0)) fail("jerk_acceleration_max_mps2", jerk_acceleration_max_mps2, "must be >= 0");
  requireWithin(kFn, "jerk_acceleration_max_mps2", kAccelerationBound, jerk_acceleration_max_mps2);
  checkProbability("jerk_vertical_fraction", jerk_vertical_fraction);
  checkRange("intruder_speed_limits_mps", intruder_speed_limits_mps, 0.0, kSpeedBound.max);
  if (intruder_speed_mps.lo < intruder_speed_limits_mps.lo || intruder_speed_mps.hi > intruder_speed_limits_mps.hi) {
    fail("intruder_speed_mps.hi", intruder_speed_mps.hi, "must lie inside intruder_speed_limits_mps");
  }
  sensing.validate(t_sam_s);
  wind.validate();
}

namespace {

// Speed stays inside the limits at t = 0, at the end and every 5 s between (accelerating kinds only).
bool speedInside(const model::IntruderMotion& m, double duration_s, const Range& limits) {
  for (double t = 0.0;; t = std::min(t + 5.0, duration_s)) {
    Vec3 p, v;
    m.stateAt(t, p, v);
    const double s = v.norm();
    if (s < limits.lo || s > limits.hi) return false;
    if (t >= duration_s) return true;
  }
}

// The smallest distance between an intruder's true path and the ownship's plan, at t = 0, every dt and at the end.
double closestToPlan(const model::IntruderMotion& m, const core::PlannedPath& plan, double duration_s, double dt_s) {
  double closest = std::numeric_limits<double>::infinity();
  for (double t = 0.0;; t = std::min(t + dt_s, duration_s)) {
    Vec3 p, v;
    m.stateAt(t, p, v);
    closest = std::min(closest, (p - plan.at(t).position_m).norm());
    if (t >= duration_s) return closest;
  }
}

// The true motion of one intruder with state (p_ca, v_ca) at t_ca, run back to t = 0.
model::IntruderMotion buildMotion(const EncounterModel& model, CounterRng& rng, MotionType type, const Vec3& p_ca,
                                  const Vec3& v_ca, double t_ca, double& parameter) {
  model::IntruderMotion m;
  m.velocity_mps = v_ca;
  parameter = 0.0;
  switch (type) {
    case MotionType::kNone:
      break;
    case MotionType::kConstantAcceleration: {
      const double a = draw(rng, model.along_acceleration_mps2);
      parameter = a;
      m.acceleration_knots_mps2.push_back(a * v_ca.normalized());
      break;
    }
    case MotionType::kPaper: {
      const double amp = draw(rng, model.paper_amplitude_mps2);
      const double dir = rng.uniform(-kPi, kPi);
      const double vz = model.paper_vertical_fraction * amp * rng.uniform(-1.0, 1.0);
      parameter = amp;
      m.acceleration_mps2 = Vec3(amp * std::cos(dir), amp * std::sin(dir), vz);
      m.acceleration_period_s = model.paper_period_s;
      break;
    }
    case MotionType::kConstantTurn: {
      const double w = rng.sign() * draw(rng, model.turn_rate_rad_s);
      parameter = w;
      m.heading_rate_rad_s = w;
      // The helix reaches heading gamma_ca at t_ca: start t_ca * w earlier.
      const double s_h = std::hypot(v_ca.x(), v_ca.y());
      const double gamma0 = headingOf(v_ca) - w * t_ca;
      m.velocity_mps = Vec3(s_h * std::cos(gamma0), s_h * std::sin(gamma0), v_ca.z());
      break;
    }
    case MotionType::kRandomJerk: {
      parameter = model.jerk_acceleration_max_mps2;
      const int knots = static_cast<int>(std::ceil(model.duration_s / model.jerk_knot_interval_s)) + 1;
      m.acceleration_knot_interval_s = model.jerk_knot_interval_s;
      for (int k = 0; k < knots; ++k) {
        // Uniform in the horizontal disc: radius max * sqrt(u).
        const double r = model.jerk_acceleration_max_mps2 * std::sqrt(rng.uniform());
        const double dir = rng.uniform(-kPi, kPi);
        const double az = model.jerk_vertical_fraction * model.jerk_acceleration_max_mps2 * rng.uniform(-1.0, 1.0);
        m.acceleration_knots_mps2.emplace_back(r * std::cos(dir), r * std::sin(dir), az);
      }
      break;
    }
  }
  // Every added term is additive in velocity and position (the turn keeps the speed and was set above), so one
  // evaluation from the origin gives the offsets that put the intruder at (p_ca, v_ca) at t_ca.
  Vec3 p, v;
  if (type != MotionType::kConstantTurn) {
    m.stateAt(t_ca, p, v);
    m.velocity_mps = v_ca - (v - v_ca);
  }
  m.position_m = Vec3::Zero();
  m.stateAt(t_ca, p, v);
  m.position_m = p_ca - p;
  return m;
}

}  // namespace

Encounter generateEncounter(const EncounterModel& model, std::uint64_t seed, std::uint64_t index) {
  model.validate();
  CounterRng rng(seed, index);
  Encounter e;
  e.seed = seed;
  e.index = index;
  sim::Scenario& s = e.scenario;
  // std::string::append rather than operator+ on a literal: GCC 12 raises a false -Wrestrict on the latter.
  s.name.append("enc-").append(std::to_string(seed)).append("-").append(std::to_string(index));
  s.duration_s = model.duration_s;
  s.dt_s = 0.01;  // for `deconflict run` on a replayed encounter; the sweep's own integration is eval::sweepPolicy
  s.t_sam_s = model.t_sam_s;
  s.seed = rng.key();
  s.limits = model.limits;
  s.sensing = model.sensing;
  s.wind = model.wind;
  s.well_clear = model.well_clear;
  s.nmac = model.nmac;
  s.alerting = model.alerting;
  s.strategy_params = model.strategy_params;
  s.guidance.t_sam_s = model.t_sam_s;
  s.guidance.avoidance.lookahead_s = model.lookahead_s;
  s.guidance.avoidance.r_safe_m = draw(rng, model.r_safe_m);
  s.guidance.avoidance.c_r = draw(rng, model.c_r);
  s.guidance.avoidance.climb_max_rad = s.limits.climb_max_rad;
  s.guidance.avoidance.dive_max_rad = s.limits.dive_max_rad;
  s.guidance.turn_rate_max_rad_s = s.limits.turn_rate_max_rad_s;
  const double r_safe = s.guidance.avoidance.r_safe_m;
  const double alert = s.guidance.avoidance.alertThreshold();

  // Ownship: at the origin, on its plan.
  const double speed = draw(rng, model.own_speed_mps);
  const double heading = rng.uniform(-kPi, kPi);
  const bool turns = rng.uniform() < model.own_turn_probability;
  const double turn_sign = rng.sign();
  const double turn_rate = draw(rng, model.own_turn_rate_rad_s);
  const bool climbs = rng.uniform() < model.own_climb_probability;
  const double climb = draw(rng, model.own_climb_rad);
  // The ownship keeps OwnshipSpec's default id "a" (assigning the literal trips GCC 12's false -Wrestrict).
  s.ownship.position_m = Vec3::Zero();
  s.ownship.velocity_mps = velocityFrom(speed, heading, climbs ? climb : 0.0);
  s.ownship.heading_rate_rad_s = turns ? turn_sign * turn_rate : 0.0;
  const core::PlannedPath plan = s.ownship.plan();

  const std::size_t count =
      1 + rng.pick(model.intruder_count_weights.data(), model.intruder_count_weights.size());
  for (std::size_t i = 0; i < count; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kMaxAttempts && !placed; ++attempt) {
      IntruderDraw d;
      d.motion = static_cast<MotionType>(rng.pick(model.motion_weights.data(), kMotionTypeCount));
      d.t_ca_s = draw(rng, model.t_ca_s);
      d.horizontal_miss_m = rng.sign() * r_safe * draw(rng, model.horizontal_miss_fraction);
      d.vertical_miss_m = r_safe * draw(rng, model.vertical_miss_fraction);
      d.speed_mps = draw(rng, model.intruder_speed_mps);
      d.encounter_angle_rad = draw(rng, model.encounter_angle_rad);
      d.climb_rad = draw(rng, model.intruder_climb_rad);

      const core::PlanSample own = plan.at(d.t_ca_s);
      const Vec3 v_b = velocityFrom(d.speed_mps, wrapAngle(own.heading_rad + d.encounter_angle_rad), d.climb_rad);
      const Vec3 v_rel = v_b - own.velocity_mps;
      const double v_rel_h = std::hypot(v_rel.x(), v_rel.y());
      if (v_rel_h < kMinHorizontalRelativeSpeed) continue;
      // Miss vector orthogonal to the relative velocity: horizontal miss along the left normal of the horizontal
      // relative velocity, the vertical miss, and the along-track term that cancels the vertical one's dot product.
      const Vec3 u_h(v_rel.x() / v_rel_h, v_rel.y() / v_rel_h, 0.0);
      const Vec3 n_h(-u_h.y(), u_h.x(), 0.0);
      const double along = -d.vertical_miss_m * v_rel.z() / v_rel_h;
      const Vec3 miss = d.horizontal_miss_m * n_h + d.vertical_miss_m * Vec3::UnitZ() + along * u_h;
      d.miss_m = miss.norm();
      if (!(d.miss_m < model.miss_max_fraction * r_safe && d.miss_m >= model.miss_min_fraction * r_safe)) continue;

      model::IntruderMotion m =
          buildMotion(model, rng, d.motion, own.position_m + miss, v_b, d.t_ca_s, d.motion_parameter);
      Vec3 p0, v0;
      m.stateAt(0.0, p0, v0);
      if (!((p0 - s.ownship.position_m).norm() >= model.min_initial_range_factor * alert)) continue;
      if (d.motion != MotionType::kNone && d.motion != MotionType::kConstantTurn &&
          !speedInside(m, model.duration_s, model.intruder_speed_limits_mps)) {
        continue;
      }
      if (model.plan_clearance_min_fraction > 0.0 &&
          closestToPlan(m, plan, model.duration_s, 0.1 * model.t_sam_s) < model.plan_clearance_min_fraction * r_safe) {
        continue;
      }
      sim::IntruderSpec spec;
      spec.id.append("b").append(std::to_string(i + 1));
      spec.motion = std::move(m);
      s.intruders.push_back(std::move(spec));
      e.draws.push_back(d);
      placed = true;
    }
    if (!placed) {
      detail::throwPrecondition("generateEncounter", "encounter " + std::to_string(index) + ": no intruder " +
                                                         std::to_string(i + 1) + " satisfies the model's constraints in " +
                                                         std::to_string(kMaxAttempts) + " draws");
    }
  }
  return e;
}

}  // namespace deconflict::encounters
