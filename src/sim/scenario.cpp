#include <deconflict/sim/scenario.hpp>

#include <deconflict/bounds.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace deconflict::sim {

namespace {

constexpr const char* kFn = "Scenario::validate";

// t_sam must be a whole number of steps; 1e-9 relative absorbs the decimal round-off of values such as
// 1 / 0.01 (off by ~1e-16) and is far below any meaningful mismatch (a step of 1e-9 t_sam).
constexpr double kWholeStepsTolerance = 1e-9;
// Largest step count we accept: beyond it long arithmetic and the step * dt time base lose meaning.
constexpr double kMaxSteps = 1e12;

[[noreturn]] void fail(const std::string& field, double value, const std::string& rule) {
  detail::throwPrecondition(kFn, field + " = " + detail::str(value) + " " + rule);
}

void requirePositive(const char* field, double value) {
  requireFinite(kFn, field, value);
  if (!(value > 0.0)) fail(field, value, "must be > 0");
}

// Re-throws a nested validation error with the field path in front, so the message says which part failed.
template <class F>
void withPrefix(const std::string& prefix, F&& check) {
  try {
    check();
  } catch (const PreconditionError& e) {
    throw PreconditionError(std::string(kFn) + ": " + prefix + ": " + e.what());
  }
}

}  // namespace

void Scenario::validate() const {
  requirePositive("duration_s", duration_s);
  requirePositive("dt_s", dt_s);
  requirePositive("t_sam_s", t_sam_s);
  requireWithin(kFn, "duration_s", kDurationBound, duration_s);
  requireWithin(kFn, "t_sam_s", kDurationBound, t_sam_s);
  const double ratio = t_sam_s / dt_s;
  if (ratio < 1.0 - kWholeStepsTolerance ||
      std::abs(std::round(ratio) * dt_s - t_sam_s) > kWholeStepsTolerance * t_sam_s) {
    fail("t_sam_s", t_sam_s, "must be a whole multiple (>= 1) of dt_s = " + detail::str(dt_s));
  }
  if (!(duration_s / dt_s < kMaxSteps)) fail("duration_s", duration_s, "over 1e12 steps of dt_s");
  if (std::llround(duration_s / dt_s) < 1) fail("duration_s", duration_s, "must be at least one step dt_s");

  withPrefix("guidance", [&] { guidance.validate(); });
  if (std::abs(guidance.t_sam_s - t_sam_s) > kWholeStepsTolerance * t_sam_s) {
    fail("guidance.t_sam_s", guidance.t_sam_s, "must equal t_sam_s = " + detail::str(t_sam_s));
  }
  withPrefix("limits", [&] { limits.validate(); });

  if (ownship.id.empty()) detail::throwPrecondition(kFn, "ownship.id is empty");
  requireFinite(kFn, "ownship.position_m", ownship.position_m);
  requireFinite(kFn, "ownship.velocity_mps", ownship.velocity_mps);
  requireFinite(kFn, "ownship.heading_rate_rad_s", ownship.heading_rate_rad_s);
  requireWithin(kFn, "ownship.position_m", kPositionBound, ownship.position_m);
  requireWithin(kFn, "ownship.velocity_mps", kSpeedBound, ownship.velocity_mps);
  requireWithin(kFn, "ownship.heading_rate_rad_s", kTurnRateBound, ownship.heading_rate_rad_s);
  const double speed = ownship.velocity_mps.norm();
  if (!(speed > 0.0)) fail("|ownship.velocity_mps|", speed, "must be > 0");
  if (std::hypot(ownship.velocity_mps.x(), ownship.velocity_mps.y()) == 0.0) {
    detail::throwPrecondition(kFn, "ownship.velocity_mps = " + detail::str(ownship.velocity_mps) +
                                       " is vertical; a fixed wing needs horizontal speed");
  }
  // The model clips speed commands to the envelope, so a speed outside it would be changed silently.
  if (speed < limits.speed_min_mps || speed > limits.speed_max_mps) {
    fail("|ownship.velocity_mps|", speed,
         "must be within [limits.speed_min_mps, limits.speed_max_mps] = [" + detail::str(limits.speed_min_mps) + ", " +
             detail::str(limits.speed_max_mps) + "]");
  }

  if (!ownship.recorded_plan.empty()) {
    withPrefix("ownship.recorded_plan", [&] { (void)ownship.plan(); });
    const TimedState& first = ownship.recorded_plan.front();
    if (first.t_s != 0.0) fail("ownship.recorded_plan[0].t_s", first.t_s, "must be 0 (the scenario's start)");
    // The model flies through the air: its start velocity is the record's over the ground less the wind.
    const Vec3 air_velocity = first.velocity_mps - wind.velocity_mps;
    if (ownship.position_m != first.position_m || ownship.velocity_mps != air_velocity) {
      detail::throwPrecondition(kFn, "ownship.position_m = " + detail::str(ownship.position_m) +
                                         " and velocity_mps = " + detail::str(ownship.velocity_mps) +
                                         " must equal ownship.recorded_plan[0]'s " + detail::str(first.position_m) +
                                         " and " + detail::str(first.velocity_mps) + " less the wind " +
                                         detail::str(wind.velocity_mps));
    }
    if (ownship.heading_rate_rad_s != 0.0)
      fail("ownship.heading_rate_rad_s", ownship.heading_rate_rad_s, "must be 0 with a recorded plan");
  } else if (ownship.replay_recorded) {
    detail::throwPrecondition(kFn, "ownship.replay_recorded needs a recorded plan (ownship.recorded_plan is empty)");
  }

  for (std::size_t i = 0; i < intruders.size(); ++i) {
    const IntruderSpec& b = intruders[i];
    const std::string where = "intruders[" + std::to_string(i) + "] (id '" + b.id + "')";
    if (b.id.empty()) detail::throwPrecondition(kFn, "intruders[" + std::to_string(i) + "].id is empty");
    if (b.id == ownship.id) detail::throwPrecondition(kFn, where + ": id is the ownship's id");
    for (std::size_t j = 0; j < i; ++j) {
      if (intruders[j].id == b.id) {
        detail::throwPrecondition(kFn, where + ": id is not unique (also intruders[" + std::to_string(j) + "])");
      }
    }
    withPrefix(where + ".motion", [&] { b.motion.validate(); });
    for (std::size_t k = 0; k < b.present_s.size(); ++k) {
      const auto& w = b.present_s[k];
      const std::string at = where + ".present_s[" + std::to_string(k) + "]";
      if (std::isnan(w[0]) || std::isnan(w[1]) || !(w[0] <= w[1]) || std::isinf(w[0]))
        detail::throwPrecondition(kFn, at + " = [" + detail::str(w[0]) + ", " + detail::str(w[1]) +
                                           "] must be an interval from <= to, from finite");
      if (k > 0 && !(w[0] > b.present_s[k - 1][1]))
        fail(at + "[0]", w[0], "must be after the previous interval's end " + detail::str(b.present_s[k - 1][1]));
    }
    if (!b.record_uncertainty.empty()) {
      if (b.record_uncertainty.size() != b.motion.records.size()) {
        detail::throwPrecondition(kFn, where + ".record_uncertainty has " +
                                           std::to_string(b.record_uncertainty.size()) + " entries for " +
                                           std::to_string(b.motion.records.size()) + " records");
      }
      for (std::size_t k = 0; k < b.record_uncertainty.size(); ++k) {
        const ReportUncertainty& u = b.record_uncertainty[k];
        const std::string at = where + ".record_uncertainty[" + std::to_string(k) + "]";
        for (const double sigma : {u.position_east_m, u.position_north_m, u.position_up_m, u.velocity_east_mps,
                                   u.velocity_north_mps, u.velocity_up_mps}) {
          if (!(sigma >= 0.0 && std::isfinite(sigma))) fail(at + " (a standard deviation)", sigma, "must be finite and >= 0");
        }
        for (const double cross : {u.position_east_north_m, u.velocity_east_north_mps})
          if (!std::isfinite(cross)) fail(at + " (an east-north term)", cross, "must be finite");
      }
    }
  }
  for (std::size_t i = 0; i < aircraft.size(); ++i) {
    const AircraftSpec& a = aircraft[i];
    const std::string where = "aircraft[" + std::to_string(i) + "]";
    if (a.scripted) {
      withPrefix(where + ".motion", [&] { a.motion.validate(); });
      continue;
    }
    withPrefix(where + ".limits", [&] { a.limits.validate(); });
    withPrefix(where, [&] { (void)a.plan(); });
    if (!(a.arrival_radius_m > 0.0 && std::isfinite(a.arrival_radius_m))) {
      fail(where + ".arrival_radius_m", a.arrival_radius_m, "must be finite and > 0");
    }
  }
  if (!(traffic.conflict_range_m >= 0.0 && std::isfinite(traffic.conflict_range_m))) {
    fail("traffic.conflict_range_m", traffic.conflict_range_m, "must be finite and >= 0");
  }
  withPrefix("sensing", [&] { sensing.validate(t_sam_s); });
  withPrefix("wind", [&] { wind.validate(); });
  withPrefix("alerting", [&] { alerting.validate(); });
  withPrefix("well_clear", [&] { separationVolume().validate(); });
  if (nmac.kind != core::VolumeKind::kCylinder) {
    detail::throwPrecondition("Scenario::validate", "well_clear.nmac: must be a cylinder, not " + std::string(core::toString(nmac.kind)));
  }
  withPrefix("well_clear.nmac", [&] { nmac.validate(); });
}

core::WellClearVolume Scenario::separationVolume() const {
  if (well_clear.kind == core::VolumeKind::kSphere) return core::WellClearVolume::sphere(guidance.avoidance.r_safe_m);
  return well_clear;
}

model::WindField Scenario::windField() const { return sim::windField(wind, seed, duration_s); }

int Scenario::stepsPerSample() const { return static_cast<int>(std::lround(t_sam_s / dt_s)); }

long Scenario::totalSteps() const { return std::lround(duration_s / dt_s); }

std::size_t Scenario::equippedCount() const noexcept {
  if (aircraft.empty()) return 1;
  return static_cast<std::size_t>(
      std::count_if(aircraft.begin(), aircraft.end(), [](const AircraftSpec& a) { return !a.scripted; }));
}

Flight Scenario::flight(const model::WindField* wind_field) const {
  Flight f;
  f.own.position_m = ownship.position_m;
  f.own.speed_mps = ownship.velocity_mps.norm();
  f.own.heading_rad = headingOf(ownship.velocity_mps);
  f.own.elevation_rad = elevationOf(ownship.velocity_mps);
  f.own.bank_rad = 0.0;  // wings level at the start
  f.limits = limits;
  f.t_sam_s = t_sam_s;
  f.t0_s = 0.0;
  f.duration_s = duration_s;
  f.intruders = intruders;
  f.wind = wind_field;
  f.sensing = &sensing;
  f.seed = seed;
  if (ownship.replay_recorded) f.own_replay = ownship.recorded_plan;
  return f;
}

}  // namespace deconflict::sim
