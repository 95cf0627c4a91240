#include <deconflict/core/guidance.hpp>

#include <deconflict/bounds.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace deconflict::core {

std::string_view toString(AfterAvoidance a) noexcept {
  return a == AfterAvoidance::kHold ? "hold" : "resume_plan";
}

void GuidanceParams::validate() const {
  avoidance.validate();
  auto positive = [](const char* field, double v) {
    if (!std::isfinite(v) || v <= 0.0)
      detail::throwPrecondition("GuidanceParams", std::string(field) + " = " + detail::str(v) + " must be > 0");
  };
  positive("t_sam_s", t_sam_s);
  positive("turn_rate_max_rad_s", turn_rate_max_rad_s);
  positive("align_heading_tol_rad", align_heading_tol_rad);
  positive("align_elevation_tol_rad", align_elevation_tol_rad);
  positive("recovery_horizon_s", recovery_horizon_s);
  if (!std::isfinite(track_lookahead_s) || track_lookahead_s < 0.0)
    detail::throwPrecondition("GuidanceParams", "track_lookahead_s = " + detail::str(track_lookahead_s) + " must be >= 0");
  requireWithin("GuidanceParams", "t_sam_s", kDurationBound, t_sam_s);
  requireWithin("GuidanceParams", "turn_rate_max_rad_s", kTurnRateBound, turn_rate_max_rad_s);
  requireWithin("GuidanceParams", "recovery_horizon_s", kDurationBound, recovery_horizon_s);
  requireWithin("GuidanceParams", "track_lookahead_s", kDurationBound, track_lookahead_s);
}

Guidance::Guidance(const GuidanceParams& params, const PlannedPath& plan, std::size_t max_intruders)
    : params_(params), plan_(plan), assessments_(max_intruders), priority_(max_intruders), avoided_(max_intruders, 0) {
  params_.validate();
}

GuidanceOutput Guidance::nominal(double t_s, const OwnshipState& own, GuidanceOutput out) noexcept {
  const double plan_t = t_s - plan_offset_s_;
  out.phase = Phase::kNominal;
  out.stage = RecoveryStage::kNone;
  out.plan_time_s = plan_t;
  // A route whose time ran out before its destination was reached (re-timed after a recovery that ended off it): the
  // destination, not the route's extension. One sample's grace: an aircraft on its plan reaches it by then.
  if (plan_t > goalEnd() + params_.t_sam_s) return toDestination(own, out);
  if (params_.track_lookahead_s > 0.0) {
    const Vec3 d = plan_.returnVelocity(plan_t, params_.t_sam_s, own.position_m, 1.0 / params_.track_lookahead_s);
    out.heading_rad = headingOf(d);
    out.elevation_rad = std::clamp(elevationOf(d), -params_.avoidance.dive_max_rad, params_.avoidance.climb_max_rad);
  } else {
    const PlanSample next = plan_.at(plan_t + params_.t_sam_s);
    out.heading_rad = next.heading_rad;
    out.elevation_rad = next.elevation_rad;
  }
  return out;
}

namespace {
// An intruder's place in the episode's memory: its id when it is one of the engine's (0 .. max - 1), so that an
// intruder stays remembered when others come and go from the reports; else its position in the list.
std::size_t avoidedSlot(std::span<const IntruderState> intruders, std::size_t i, std::size_t slots) noexcept {
  const int id = intruders[i].id;
  return id >= 0 && static_cast<std::size_t>(id) < slots ? static_cast<std::size_t>(id) : i;
}
}  // namespace

GuidanceOutput Guidance::update(double t_s, const OwnshipState& own, std::span<const IntruderState> intruders) {
  return update(t_s, own, intruders, own.velocity_mps);
}

GuidanceOutput Guidance::update(double t_s, const OwnshipState& own, std::span<const IntruderState> intruders,
                                const Vec3& air_velocity_mps) {
  requireFinite("Guidance::update", "t_s", t_s);
  requireWithin("Guidance::update", "t_s", kTimeBound, t_s);
  if (intruders.size() > assessments_.size())
    detail::throwPrecondition("Guidance::update", std::to_string(intruders.size()) + " intruders exceed max_intruders = " +
                                                      std::to_string(assessments_.size()));
  const AvoidanceParams& ap = params_.avoidance;
  // Sampled every t_sam along a course through its destination, a route's aircraft is within V t_sam of it at some
  // sample; from then on the route goes on along its last leg (PlannedPath::route).
  if (plan_.isRoute() && !destination_reached_ &&
      (plan_.routeEnd() - own.position_m).norm() <= own.velocity_mps.norm() * params_.t_sam_s)
    destination_reached_ = true;
  Decision d = decide(own, intruders, ap, lock_, assessments_, priority_);
  if (right_of_way_ != RightOfWay::kNone && d.conflict && d.most_urgent >= 0 && (lock_.horizontal == 0 || lock_.vertical == 0)) {
    // The rule's sides against the most urgent intruder, where the episode has not locked one yet.
    const IntruderState& b = intruders[static_cast<std::size_t>(d.most_urgent)];
    const PreferredSides rule = rightOfWaySides(right_of_way_, own.position_m, own.velocity_mps, own_number_, b.position_m,
                                                b.velocity_mps, trafficNumberOf(own_number_, b.id));
    const SideLock ruled{lock_.horizontal != 0 ? lock_.horizontal : rule.horizontal,
                         lock_.vertical != 0 ? lock_.vertical : rule.vertical};
    if (ruled.horizontal != lock_.horizontal || ruled.vertical != lock_.vertical)
      d = decide(own, intruders, ap, ruled, assessments_, priority_);
  }
  priority_count_ = d.priority_count;

  GuidanceOutput out;
  out.conflict = d.conflict;
  out.most_urgent = d.most_urgent;
  out.plan_time_s = t_s - plan_offset_s_;
  // Holding keeps the airframe's own heading and elevation: under wind the ground track is not what it flies.
  const double heading = headingOf(air_velocity_mps);
  const double elevation = elevationOf(air_velocity_mps);

  if (d.conflict) {
    if (phase_ == Phase::kNominal) {  // a new episode
      std::fill(avoided_.begin(), avoided_.end(), 0);
      lock_ = {};
      previous_relative_speed_ = -1.0;
    }
    if (lock_.horizontal == 0) lock_.horizontal = d.side.horizontal;
    if (lock_.vertical == 0) lock_.vertical = d.side.vertical;
    for (std::size_t i = 0; i < intruders.size(); ++i)
      if (assessments_[i].conflict || assessments_[i].inside) avoided_[avoidedSlot(intruders, i, avoided_.size())] = 1;
    phase_ = Phase::kAvoiding;
    stage_ = RecoveryStage::kNone;
    out.phase = phase_;
    out.heading_rad = d.command.heading_rad;
    out.elevation_rad = d.command.elevation_rad;
    out.mode = d.command.mode;
    out.status = d.command.status;
    out.predicted_min_miss_m = d.command.predicted_min_miss_m;
    if (d.most_urgent >= 0) {
      const auto u = static_cast<std::size_t>(d.most_urgent);
      const IntruderAssessment& a = assessments_[u];
      const Vec3 r_los = intruders[u].position_m - own.position_m;
      const Vec3 v_ab = intruders[u].velocity_mps - own.velocity_mps;
      const Vec3 v_ab_new =
          intruders[u].velocity_mps - velocityFrom(own.velocity_mps.norm(), out.heading_rad, out.elevation_rad);
      const double alert = ap.alertThreshold();
      const bool outward = a.inside || coneMargin(r_los, v_ab_new, alert) <= coneMargin(r_los, v_ab, alert);
      out.diagnostics = successDiagnostics(a.approach.tau_s, v_ab.norm(), previous_relative_speed_, a.approach.miss_m,
                                           alert, params_.t_sam_s, outward);
      previous_relative_speed_ = v_ab.norm();
    }
    return out;
  }

  if (phase_ == Phase::kAvoiding) {
    bool still_approaching = false;
    for (std::size_t i = 0; i < intruders.size(); ++i)
      if (avoided_[avoidedSlot(intruders, i, avoided_.size())] && assessments_[i].approach.approach == Approach::kClosing)
        still_approaching = true;
    if (still_approaching) {
      out.phase = phase_;
      out.holding = true;
      if (params_.after_avoidance == AfterAvoidance::kHold) {
        out.heading_rad = heading;  // wings level: no heading change
        out.elevation_rad = elevation;
      } else {
        out.heading_rad = wrapAngle(heading + plan_.headingRate() * params_.t_sam_s);
        out.elevation_rad = plan_.at(out.plan_time_s).elevation_rad;
      }
      return out;
    }
    // Every avoided intruder is past its closest approach: recovery starts, aiming first at OP_a(k).
    phase_ = Phase::kRecovering;
    stage_ = RecoveryStage::kBypass;
    recovery_start_plan_s_ = t_s - plan_offset_s_;
    bypass_goal_ = plan_.at(std::min(recovery_start_plan_s_, goalEnd())).position_m;
    goal_index_ = -1;
  }

  if (phase_ == Phase::kRecovering) return recover(t_s, own, intruders, out);
  return nominal(t_s, own, out);
}

GuidanceOutput Guidance::recover(double t_s, const OwnshipState& own, std::span<const IntruderState> intruders,
                                 GuidanceOutput out) {
  const AvoidanceParams& ap = params_.avoidance;
  out.phase = Phase::kRecovering;
  const double speed = own.velocity_mps.norm();

  if (stage_ == RecoveryStage::kBypass) {
    if (const auto cmd = bypassCommand(own, bypass_goal_, intruders, ap.r_safe_m, ap.climb_max_rad, ap.dive_max_rad)) {
      out.stage = stage_;
      out.heading_rad = cmd->heading_rad;
      out.elevation_rad = cmd->elevation_rad;
      return out;
    }
    stage_ = RecoveryStage::kApproach;
    goal_index_ = -1;
  }

  if (stage_ == RecoveryStage::kApproach) {
    if (goal_index_ >= 0 && (plan_.at(goal_plan_s_).position_m - own.position_m).dot(own.velocity_mps) <= 0.0)
      goal_index_ = -1;  // the goal fell behind: select again
    const double end = goalEnd();
    if (goal_index_ < 0) {
      // The grid's points up to the horizon, and on a route up to its destination (none when recovery starts past it).
      const double span_s = std::min(params_.recovery_horizon_s, end - recovery_start_plan_s_);
      const int count = span_s >= 0.0 ? static_cast<int>(std::floor(span_s / params_.t_sam_s)) + 1 : 0;
      goal_index_ = count > 0 ? selectApproachGoal(own, plan_, recovery_start_plan_s_, params_.t_sam_s, count,
                                                   params_.turn_rate_max_rad_s, ap.climb_max_rad, ap.dive_max_rad)
                              : -1;
      goal_plan_s_ = recovery_start_plan_s_ + goal_index_ * params_.t_sam_s;
    }
    if (goal_index_ < 0 && std::isfinite(end)) return toDestination(own, out);
    if (goal_index_ < 0) {
      // No planned point is ahead and reachable within the horizon: steer at the plan one sample ahead and
      // select again next sample.
      const Vec3 d = plan_.at(t_s - plan_offset_s_ + params_.t_sam_s).position_m - own.position_m;
      out.stage = stage_;
      out.heading_rad = headingOf(d);
      out.elevation_rad = std::clamp(elevationOf(d), -ap.dive_max_rad, ap.climb_max_rad);
      return out;
    }
    const Vec3 d = plan_.at(goal_plan_s_).position_m - own.position_m;
    const double arrival_s = d.norm() / speed;
    if (arrival_s >= params_.t_sam_s) {
      out.stage = stage_;
      out.heading_rad = headingOf(d);
      out.elevation_rad = std::clamp(elevationOf(d), -ap.dive_max_rad, ap.climb_max_rad);
      return out;
    }
    stage_ = RecoveryStage::kAlign;
    arrival_s_ = t_s + arrival_s;
  }

  // Stage 3: align with the planned heading and elevation at the goal.
  const PlanSample goal = plan_.at(goal_plan_s_);
  const double heading_error = std::abs(wrapAngle(headingOf(own.velocity_mps) - goal.heading_rad));
  const double elevation_error = std::abs(elevationOf(own.velocity_mps) - goal.elevation_rad);
  if (heading_error <= params_.align_heading_tol_rad && elevation_error <= params_.align_elevation_tol_rad) {
    // Recovered: fly the plan again, re-timed so that the goal's plan time falls on the arrival there.
    plan_offset_s_ = arrival_s_ - goal_plan_s_;
    phase_ = Phase::kNominal;
    stage_ = RecoveryStage::kNone;
    lock_ = {};
    GuidanceOutput n = nominal(t_s, own, out);
    return n;
  }
  out.stage = stage_;
  out.heading_rad = goal.heading_rad;
  out.elevation_rad = goal.elevation_rad;
  return out;
}

double Guidance::goalEnd() const noexcept {
  return plan_.isRoute() && !destination_reached_ ? plan_.routeDuration() : std::numeric_limits<double>::infinity();
}

GuidanceOutput Guidance::toDestination(const OwnshipState& own, GuidanceOutput out) noexcept {
  // Straight at the destination: a turn at it at the maximum rate passes within its depth inside the turn circle of
  // it. Once it lies deeper than one decision's flight (V t_sam, where it counts as reached) inside the circle (a
  // pursuit of it would orbit it), straight on until it is out of the circle; then the turn at it (a decision's
  // turn moves the circle by up to V t_sam, so without the hysteresis the two would alternate and orbit it).
  const AvoidanceParams& ap = params_.avoidance;
  const Vec3 d = plan_.routeEnd() - own.position_m;
  const double depth = turnCircleDepth(own, plan_.routeEnd(), params_.turn_rate_max_rad_s);
  if (depth > own.velocity_mps.norm() * params_.t_sam_s) leaving_turn_circle_ = true;
  if (!(depth > 0.0)) leaving_turn_circle_ = false;
  const Vec3& course = leaving_turn_circle_ ? own.velocity_mps : d;
  out.stage = stage_;
  out.heading_rad = headingOf(course);
  out.elevation_rad = std::clamp(elevationOf(course), -ap.dive_max_rad, ap.climb_max_rad);
  return out;
}

}  // namespace deconflict::core
