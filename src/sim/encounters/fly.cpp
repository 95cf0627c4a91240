// The sweep's flight of one encounter: the two-phase sample loop of sim::simulate (decide from one snapshot,
// then move), integrated with a few RK4 steps per sample and a continuous-time closest approach between samples.
#include <deconflict/encounters.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace deconflict::encounters {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Regula falsi with the Illinois modification converges superlinearly on the smooth range rate; 60 iterations
// is far beyond what 1e-6 s needs and only bounds a pathological case.
constexpr int kMaxRootIterations = 60;

struct RangeRate {
  double distance;
  double rate_times_distance;  // R . V_rel: its sign is the sign of the range rate
};

RangeRate rangeRate(const Vec3& own_p, const Vec3& own_v, const Vec3& b_p, const Vec3& b_v) noexcept {
  const Vec3 r = b_p - own_p;
  return {r.norm(), r.dot(b_v - own_v)};
}

}  // namespace

Outcome fly(const sim::Scenario& scenario, core::Strategy& strategy, const FlyOptions& options) {
  constexpr const char* kFn = "encounters::fly";
  scenario.validate();
  const std::size_t n = scenario.intruders.size();
  if (n > kMaxIntruders) {
    detail::throwPrecondition(kFn, "intruders = " + std::to_string(n) + " exceeds kMaxIntruders = " +
                                       std::to_string(kMaxIntruders));
  }
  const model::FixedWingLimits& lim = scenario.limits;
  if (lim.t_phi_s != 0.0 || lim.t_theta_s != 0.0) {
    detail::throwPrecondition(kFn, "limits.t_phi_s / t_theta_s must be 0 (the ideal response); got " +
                                       detail::str(lim.t_phi_s) + ", " + detail::str(lim.t_theta_s));
  }
  if (options.steps_per_sample < 1) detail::throwPrecondition(kFn, "options.steps_per_sample must be >= 1");
  const double t_sam = scenario.t_sam_s;
  const double samples_real = scenario.duration_s / t_sam;
  const long samples = std::lround(samples_real);
  if (samples < 1 || std::abs(samples_real - static_cast<double>(samples)) > 1e-9 * samples_real) {
    detail::throwPrecondition(kFn, "duration_s = " + detail::str(scenario.duration_s) +
                                       " must be a whole multiple of t_sam_s = " + detail::str(t_sam));
  }
  const double h = t_sam / options.steps_per_sample;

  model::FixedWingState initial;
  initial.position_m = scenario.ownship.position_m;
  initial.speed_mps = scenario.ownship.velocity_mps.norm();
  initial.heading_rad = headingOf(scenario.ownship.velocity_mps);
  initial.elevation_rad = elevationOf(scenario.ownship.velocity_mps);
  model::FixedWing own(lim, t_sam, initial);
  const core::PlannedPath plan = scenario.ownship.plan();

  std::vector<core::IntruderState> now(n), next(n);
  std::vector<core::Phase> phases(static_cast<std::size_t>(samples), core::Phase::kNominal);

  Outcome o;
  o.d_min_m = kInfinity;
  o.intruder_d_min_m.fill(kInfinity);
  std::array<double, kMaxIntruders> t_min{};

  auto consider = [&](std::size_t i, double t, double d) noexcept {
    if (d < o.intruder_d_min_m[i]) {
      o.intruder_d_min_m[i] = d;
      t_min[i] = t;
    }
  };

  for (std::size_t i = 0; i < n; ++i) scenario.intruders[i].motion.stateAt(0.0, now[i].position_m, now[i].velocity_mps);

  for (long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * t_sam;
    const model::FixedWingState a = own.state();  // a copy: `own` moves on below
    const Vec3 a_v = a.velocity();
    for (std::size_t i = 0; i < n; ++i) consider(i, t, (now[i].position_m - a.position_m).norm());
    if (k == samples) {
      // Along-track lag behind the original (not re-timed) plan at the end.
      const core::PlanSample end = plan.at(t);
      o.extra_distance_m = (end.position_m - a.position_m).dot(end.velocity_mps.normalized());
      break;
    }

    // Phase one: decide from the snapshot.
    core::StrategyInput input;
    input.t_s = t;
    input.own.position_m = a.position_m;
    input.own.velocity_mps = a_v;
    input.bank_rad = a.bank_rad;
    input.intruders = std::span<const core::IntruderState>(now.data(), n);  // `now` swaps buffers every sample
    const core::StrategyOutput out = strategy.decide(input);
    const model::CommandRecord c = own.setCommand(out.heading_rad, out.elevation_rad, out.speed_mps);

    phases[static_cast<std::size_t>(k)] = out.phase;
    if (o.first_alert_s < 0.0 && (out.conflict || out.phase != core::Phase::kNominal)) o.first_alert_s = t;
    if (out.phase == core::Phase::kAvoiding) {
      ++o.mode_counts[static_cast<std::size_t>(out.mode)];
      if (out.status == core::Status::kInfeasible) ++o.infeasible_samples;
      if (out.status == core::Status::kInside) ++o.inside_samples;
    }
    if (out.phase != core::Phase::kNominal) o.time_off_plan_s += t_sam;
    o.max_path_deviation_m = std::max(o.max_path_deviation_m, (a.position_m - strategy.plannedAt(t).position_m).norm());
    o.turn_effort_deg += radToDeg(std::abs(c.turn_rate_applied_rad_s - plan.headingRate()) * t_sam);
    o.elevation_effort_deg_s += radToDeg(std::abs(c.elevation_applied_rad - plan.at(t).elevation_rad) * t_sam);

    // Phase two: move to the next sample.
    const model::FixedWing start = own;
    for (int j = 0; j < options.steps_per_sample; ++j) own.step(h);
    const double t_next = static_cast<double>(k + 1) * t_sam;
    for (std::size_t i = 0; i < n; ++i) scenario.intruders[i].motion.stateAt(t_next, next[i].position_m, next[i].velocity_mps);

    // A closest approach inside the sample: the range rate changes sign from closing to opening.
    const model::FixedWingState& e = own.state();
    const Vec3 e_v = e.velocity();
    for (std::size_t i = 0; i < n; ++i) {
      double u0 = 0.0, u1 = t_sam;
      double g0 = rangeRate(a.position_m, a_v, now[i].position_m, now[i].velocity_mps).rate_times_distance;
      double g1 = rangeRate(e.position_m, e_v, next[i].position_m, next[i].velocity_mps).rate_times_distance;
      if (!(g0 < 0.0 && g1 > 0.0)) continue;
      const model::IntruderMotion& motion = scenario.intruders[i].motion;
      double best_d = kInfinity, best_u = 0.0;
      int side = 0;
      for (int it = 0; it < kMaxRootIterations && u1 - u0 > options.time_tolerance_s; ++it) {
        double u = (u0 * g1 - u1 * g0) / (g1 - g0);
        if (!(u > u0 && u < u1)) u = 0.5 * (u0 + u1);
        const model::FixedWing w = model::flownAhead(start, h, u);
        Vec3 bp, bv;
        motion.stateAt(t + u, bp, bv);
        const RangeRate r = rangeRate(w.state().position_m, w.state().velocity(), bp, bv);
        if (r.distance < best_d) {
          best_d = r.distance;
          best_u = u;
        }
        if (r.rate_times_distance < 0.0) {
          u0 = u;
          g0 = r.rate_times_distance;
          if (side == -1) g1 *= 0.5;  // Illinois: halve the stale end
          side = -1;
        } else if (r.rate_times_distance > 0.0) {
          u1 = u;
          g1 = r.rate_times_distance;
          if (side == 1) g0 *= 0.5;
          side = 1;
        } else {
          break;
        }
      }
      consider(i, t + best_u, best_d);
    }
    std::swap(now, next);
  }

  for (std::size_t i = 0; i < n; ++i) {
    if (o.intruder_d_min_m[i] < o.d_min_m) {
      o.d_min_m = o.intruder_d_min_m[i];
      o.t_d_min_s = t_min[i];
      o.d_min_intruder = static_cast<int>(i);
    }
  }
  o.loss_of_separation = o.d_min_m < scenario.guidance.avoidance.r_safe_m;
  const long at = std::min(samples - 1, static_cast<long>(std::floor(o.t_d_min_s / t_sam)));
  o.phase_at_d_min = phases[static_cast<std::size_t>(std::max(0L, at))];
  return o;
}

}  // namespace deconflict::encounters
