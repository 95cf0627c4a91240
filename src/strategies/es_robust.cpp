// es-robust (include/deconflict/strategies/es_robust.hpp): the phase logic around the tracker and the planner.
#include <deconflict/strategies/es_robust.hpp>

#include "baseline_common.hpp"

#include <algorithm>
#include <cmath>

namespace deconflict::strategies {

namespace {
// Newton steps for the plan time abeam a position: exact for a line in one, a helix needs two or three.
constexpr int kNearestPlanTimeSteps = 4;
}  // namespace

EsRobustParams EsRobustParams::fromContext(const StrategyContext& context) {
  EsRobustParams p;
  p.track_lookahead_s = context.guidance.track_lookahead_s > 0.0 ? context.guidance.track_lookahead_s : p.track_lookahead_s;
  detail::ParamReader r(context, "es-robust");
  r.readPositive("horizon_s", p.planner.horizon_s);
  r.readNonNegative("model_weight_min", p.planner.model_weight_min);
  r.readPositive("heading_step_rad", p.planner.heading_step_rad);
  r.readPositive("elevation_step_rad", p.planner.elevation_step_rad);
  r.readNonNegative("combined_elevation_weight", p.planner.combined_elevation_weight);
  r.readWholeNonNegative("tracker_window", p.tracker.window);
  r.readPositive("tracker_max_age_s", p.tracker.max_age_s);
  r.readPositive("tracker_drop_after_s", p.tracker.drop_after_s);
  r.readNonNegative("tracker_position_sigma_m", p.tracker.position_sigma_m);
  r.readNonNegative("tracker_velocity_sigma_mps", p.tracker.velocity_sigma_mps);
  r.readPositive("tracker_sigma_floor_mps", p.tracker.sigma_floor_mps);
  r.readNonNegative("tube_horizontal_acceleration_mps2", p.tube.horizontal_acceleration_mps2);
  r.readNonNegative("tube_vertical_acceleration_mps2", p.tube.vertical_acceleration_mps2);
  r.readNonNegative("tube_horizontal_velocity_mps", p.tube.horizontal_velocity_mps);
  r.readNonNegative("tube_vertical_velocity_mps", p.tube.vertical_velocity_mps);
  r.readNonNegative("tube_sigma_scale", p.tube.sigma_scale);
  r.readNonNegative("hysteresis_m", p.hysteresis_m);
  r.readPositive("track_lookahead_s", p.track_lookahead_s);
  r.readPositive("on_plan_m", p.on_plan_m);
  r.readPositive("on_plan_heading_rad", p.on_plan_heading_rad);
  r.finish();
  try {
    p.planner.validate();
    p.tracker.validate();
    p.tube.validate();
  } catch (const PreconditionError& e) {
    throw std::invalid_argument(std::string("strategy_params.es-robust: ") + e.what());
  }
  return p;
}

ParameterList EsRobustParams::list() const {
  return {{"horizon_s", planner.horizon_s},
          {"model_weight_min", planner.model_weight_min},
          {"heading_step_rad", planner.heading_step_rad},
          {"elevation_step_rad", planner.elevation_step_rad},
          {"combined_elevation_weight", planner.combined_elevation_weight},
          {"tracker_window", tracker.window},
          {"tracker_max_age_s", tracker.max_age_s},
          {"tracker_drop_after_s", tracker.drop_after_s},
          {"tracker_position_sigma_m", tracker.position_sigma_m},
          {"tracker_velocity_sigma_mps", tracker.velocity_sigma_mps},
          {"tracker_sigma_floor_mps", tracker.sigma_floor_mps},
          {"tube_horizontal_acceleration_mps2", tube.horizontal_acceleration_mps2},
          {"tube_vertical_acceleration_mps2", tube.vertical_acceleration_mps2},
          {"tube_horizontal_velocity_mps", tube.horizontal_velocity_mps},
          {"tube_vertical_velocity_mps", tube.vertical_velocity_mps},
          {"tube_sigma_scale", tube.sigma_scale},
          {"hysteresis_m", hysteresis_m},
          {"track_lookahead_s", track_lookahead_s},
          {"on_plan_m", on_plan_m},
          {"on_plan_heading_rad", on_plan_heading_rad}};
}

EsRobustStrategy::EsRobustStrategy(const StrategyContext& context)
    : params_(EsRobustParams::fromContext(context)),
      plan_(context.plan),
      limits_(context.limits),
      t_sam_s_(context.guidance.t_sam_s),
      max_intruders_(std::max<std::size_t>(1, context.max_intruders)),
      tracker_(params_.tracker, max_intruders_),
      planner_(params_.planner, params_.tube, context.limits, context.guidance.t_sam_s,
               context.guidance.avoidance.alertThreshold(), max_intruders_) {
  limits_.validate();
}

double EsRobustStrategy::nearestPlanTime(const Vec3& p, double guess_s) const noexcept {
  // Newton on (P_plan(t) - p) . V_plan(t) = 0, whose derivative is |V_plan|^2 plus a curvature term dropped here;
  // each step is bounded so a far-off position cannot send it round the helix.
  double t = guess_s;
  const double bound = planner_.nodes() * t_sam_s_;
  for (int i = 0; i < kNearestPlanTimeSteps; ++i) {
    const core::PlanSample s = plan_.at(t);
    const double step = -(s.position_m - p).dot(s.velocity_mps) / s.velocity_mps.squaredNorm();
    t += std::clamp(step, -bound, bound);
  }
  return t;
}

core::StrategyOutput EsRobustStrategy::track(double plan_t_s, const core::StrategyInput& input,
                                             core::StrategyOutput out) const noexcept {
  const Vec3 d = plan_.returnVelocity(plan_t_s, t_sam_s_, input.own.position_m, 1.0 / params_.track_lookahead_s);
  out.heading_rad = headingOf(d);
  out.elevation_rad = std::clamp(elevationOf(d), -limits_.dive_max_rad, limits_.climb_max_rad);
  out.speed_mps = plan_.speed();
  out.plan_time_s = plan_t_s;
  return out;
}

core::StrategyOutput EsRobustStrategy::decide(const core::StrategyInput& input) {
  detail::checkInput("EsRobustStrategy::decide", input, max_intruders_);
  tracker_.update(input.t_s, input.intruders);
  planner_.predict(tracker_.estimates());
  const robust::OwnshipKinematics start = robust::kinematicsOf(input.own.position_m, input.own.velocity_mps, input.bank_rad);

  core::StrategyOutput out;
  const double t = input.t_s;

  // The plan timing: kept in nominal flight; re-timed to the point abeam the ownship while avoiding (for the way
  // back) and recovering, so that the tracking law pulls sideways onto the path instead of chasing a point the
  // detour left behind.
  const double plan_t = phase_ == core::Phase::kNominal ? t - plan_offset_s_
                                                        : nearestPlanTime(input.own.position_m, t - plan_offset_s_);
  telemetry_.return_margin_m = planner_.trackMargin(start, plan_, plan_t, params_.track_lookahead_s);
  // Nominal or recovering: the conflict test is the tracking law's predicted path. Avoiding: that path is the way
  // back, taken once it is clear by the hysteresis margin.
  const double needed = phase_ == core::Phase::kAvoiding ? params_.hysteresis_m : 0.0;
  if (telemetry_.return_margin_m >= needed) {
    if (phase_ != core::Phase::kNominal) {
      plan_offset_s_ = t - plan_t;
      const core::PlanSample here = plan_.at(plan_t);
      const bool back = (here.position_m - input.own.position_m).norm() < params_.on_plan_m &&
                        std::abs(wrapAngle(here.heading_rad - headingOf(input.own.velocity_mps))) < params_.on_plan_heading_rad;
      phase_ = back ? core::Phase::kNominal : core::Phase::kRecovering;
    }
    out.phase = phase_;
    return track(plan_t, input, out);
  }
  if (phase_ == core::Phase::kNominal) lock_ = {};  // a new episode
  phase_ = core::Phase::kAvoiding;

  // Avoiding: the smallest clear change on the episode's sides.
  const core::StrategyOutput way_back = track(plan_t, input, out);
  const robust::PlanResult r =
      planner_.solve(start, {way_back.heading_rad, way_back.elevation_rad, input.own.velocity_mps.norm()}, lock_);
  telemetry_.plan = r;
  if (r.side_horizontal != 0 && (lock_.horizontal == 0 || r.status == core::Status::kOk)) lock_.horizontal = r.side_horizontal;
  if (r.side_vertical != 0 && (lock_.vertical == 0 || r.status == core::Status::kOk)) lock_.vertical = r.side_vertical;
  out.heading_rad = r.command.heading_rad;
  out.elevation_rad = r.command.elevation_rad;
  out.speed_mps = r.command.speed_mps;
  out.phase = core::Phase::kAvoiding;
  out.mode = r.mode;
  out.status = r.status;
  out.conflict = true;
  out.plan_time_s = t - plan_offset_s_;
  return out;
}

}  // namespace deconflict::strategies
