#pragma once
/// @file es_robust.hpp
/// `es-robust` (provenance: ours; docs/robust.md): ES's way of avoiding (smallest change first, heading before
/// elevation, no speed change unless it must, one-sided episodes, recovery to the plan) with each cause of its
/// losses removed:
///   - intruders are tracked (robust/tracker.hpp) and predicted with their estimated turn or acceleration,
///   - over a set: each plausible model's path plus a tube that grows with look-ahead (robust/prediction.hpp),
///   - the ownship's candidates are flown in the head with the model's turn, climb and speed limits,
///   - the choice is the smallest change clear of every tube over the horizon, resolved to the boundary, with the
///     best worst-case clearance when none is clear (robust/planner.hpp),
///   - recovery is the plan-tracking law, started only when its predicted path is clear of every tube by the
///     hysteresis margin, and abandoned (back to avoidance) only when it is predicted in conflict.
///
/// Phases: nominal (tracking the plan) -> avoiding (a held command) -> recovering (tracking the re-timed plan, taken
/// once it is predicted clear by the hysteresis at two decisions in a row and not closing to a conflict by the
/// next) -> nominal once back on the plan. The side lock is set by the episode's first manoeuvre on each axis.

#include <deconflict/core/right_of_way.hpp>
#include <deconflict/robust/planner.hpp>
#include <deconflict/robust/tracker.hpp>
#include <deconflict/strategies/baselines.hpp>

#include <limits>
#include <vector>
#include <string_view>

namespace deconflict::strategies {

struct EsRobustParams {
  robust::PlannerParams planner;
  robust::TrackerParams tracker;
  robust::TubeParams tube;
  /// Avoidance ends when the plan-tracking path is predicted clear of every tube by this beyond A_t; recovery goes
  /// back to avoidance only when that path is predicted in conflict (margin < 0). The band in between is what
  /// keeps alerting from chattering.
  double hysteresis_m = 10.0;
  double track_lookahead_s = 2.5;      ///< plan-tracking gain 1 / L (ES's nominal flight uses 10 s)
  double on_plan_m = 10.0;             ///< recovery is complete within this of the (re-timed) plan
  double on_plan_heading_rad = degToRad(2.0);
  /// The right-of-way rule (core/right_of_way.hpp): at an episode's decisions before its sides are locked, the
  /// sides it prefers against the nearest intruder shown are the ones the search keeps to (the planner's locked
  /// side, with its fallback to the other heading side). Listed by list() only when not none.
  core::RightOfWay right_of_way = core::RightOfWay::kNone;
  /// In a crowd, the look-ahead is short (docs/swarm.md section 6.2.3): at a decision that shows at least
  /// `crowd_intruders` intruders (0: never), conflicts are detected and resolved over `crowd_horizon_s` instead of
  /// the planner's horizon_s. Each of those intruders reacts to the others within a decision period, so its
  /// predicted tube beyond the time the ownship needs to resolve any geometry is a conflict that will not be there
  /// when it comes; resolving against it keeps the whole crowd avoiding. The default 4 is one more than the
  /// encounters of the sweep's model (1 to 3 intruders), over which the 60 s look-ahead was validated (safety.md).
  int crowd_intruders = 4;
  /// 0: the time to reverse course at the airframe's turn rate at the plan's speed, pi / turnRateMaxAt(V), rounded up
  /// to whole decision periods, plus one decision period (19 s at 50 m/s and 10 deg/s); never above horizon_s.
  double crowd_horizon_s = 0.0;
  /// Deciding later (docs/robust.md section 4, "Deciding later"), in whole decision periods (0: never). Out of
  /// avoidance, when the way back's predicted path is in conflict, the way back is still flown at this decision if,
  /// against this decision's prediction set, flying its command for `defer_periods` decision periods and then a
  /// resolution from there (Planner::solveDeferred) is clear: the decision is taken again at the next sample, with
  /// a report more and a look-ahead shorter. Listed by list() only when not its default.
  int defer_periods = 0;
  /// Reads `strategy_params.es-robust` (SI keys, listed by list()); throws std::invalid_argument naming a bad or
  /// unknown key.
  static EsRobustParams fromContext(const StrategyContext& context);
  ParameterList list() const;
};

/// What the last decision saw and chose, for traces, reports and tests.
struct EsRobustTelemetry {
  /// Margin of the plan-tracking path (the conflict test), when this decision predicted it (NaN otherwise: while
  /// avoiding it is predicted only once the reference itself is clear).
  double return_margin_m = 0.0;
  robust::PlanResult plan;        ///< the search's result during avoidance
  /// Whether this decision deferred the manoeuvre (flew the way back in conflict: EsRobustParams::defer_periods),
  /// and the deferred resolution it relied on (Planner::solveDeferred's result) when the deferral was tried.
  bool deferred = false;
  robust::PlanResult deferred_plan;
};

class EsRobustStrategy final : public Strategy {
 public:
  explicit EsRobustStrategy(const StrategyContext& context);
  std::string_view name() const noexcept override { return "es-robust"; }
  Provenance provenance() const noexcept override { return Provenance::kOurs; }
  ParameterList parameters() const override { return params_.list(); }
  /// One decision; input.t_s must increase from call to call (tracks are kept between calls, keyed by
  /// IntruderState::id; an intruder with id -1 is keyed by its place in the list).
  core::StrategyOutput decide(const core::StrategyInput& input) override;
  /// The plan as the tracking law re-times it (the point abeam the ownship at the last decision; ES re-times only
  /// when a recovery starts): the reference of the path-deviation metric.
  core::PlanSample plannedAt(double t_s) const noexcept override { return plan_.at(t_s - plan_offset_s_); }
  Vec3 plannedPositionAt(double t_s) const noexcept override { return plan_.positionAt(t_s - plan_offset_s_); }

  const EsRobustParams& params() const noexcept { return params_; }
  const robust::Tracker& tracker() const noexcept { return tracker_; }
  /// The planner; its horizon() is the look-ahead of the last decision (the crowd's when it showed a crowd).
  /// Its predictions live in the thread's workspace (robust::Planner::Workspace::kThread): read them after a decide()
  /// on the same thread, before another es-robust instance decides there.
  const robust::Planner& planner() const noexcept { return planner_; }
  const EsRobustTelemetry& telemetry() const noexcept { return telemetry_; }

 private:
  core::StrategyOutput track(const robust::TrackingCommand& c, core::StrategyOutput out) const noexcept;
  // The wind of this decision: the context's estimate when it gives one (not zero), else the mean of ground minus
  // air velocity over the decisions so far (a constant wind; gusts and navigation noise average out), used once it
  // stands out of the navigation noise.
  Vec3 windOf(const core::StrategyInput& input) noexcept;
  // A route's destination is flown to, not past: on the route's last leg (the abeam point at plan_t_s on it), until
  // the aircraft has come within one decision's flight of the destination, the way back is the direct course to it
  // (into course_mps, ground velocity at the plan's speed; true), except while the destination lies inside the
  // turn circle on its side (still air), where the route's law flies on until it is out. False: the route's law.
  // Without this an aircraft that passes its destination while avoiding takes its way back along the route's
  // extension past the last waypoint and never arrives (docs/swarm.md section 6.2.2).
  bool directCourse(const Vec3& position_m, const Vec3& velocity_mps, double plan_t_s, Vec3& course_mps) noexcept;

  EsRobustParams params_;
  core::PlannedPath plan_;
  model::FixedWingLimits limits_;
  double t_sam_s_;
  std::size_t max_intruders_;
  std::vector<core::IntruderState> numbered_;  // the reports with an id for each intruder that has none
  robust::Tracker tracker_;
  robust::Planner planner_;
  double crowd_horizon_s_ = 0.0;  // the planner's look-ahead at a decision showing a crowd (EsRobustParams::crowd_intruders)
  core::Phase phase_ = core::Phase::kNominal;
  core::SideLock lock_;
  // The way back's margin at the last avoiding decision (NaN: not predicted there).
  double way_back_margin_before_ = std::numeric_limits<double>::quiet_NaN();
  bool deferred_before_ = false;  // the last decision deferred (telemetry_.deferred_plan is its resolution)
  bool destination_reached_ = false;  // directCourse: within one decision's flight of the route's destination
  int own_number_ = 0;          // StrategyContext::aircraft_number, the right-of-way rule's identity
  double plan_offset_s_ = 0.0;  // plan time = t - offset: the tracking law's re-timing at the last decision
  double law_plan_t_s_ = std::numeric_limits<double>::quiet_NaN();  // the tracking law's last plan time
  double law_t_s_ = 0.0;                                             // and the time it was taken at
  Vec3 wind_given_mps_ = Vec3::Zero();  // StrategyContext::wind_estimate_mps
  Vec3 wind_sum_mps_ = Vec3::Zero();    // sum of ground - air velocity over the decisions that had both
  long wind_samples_ = 0;
  Vec3 wind_mps_ = Vec3::Zero();        // the wind of the last decision
  EsRobustTelemetry telemetry_;
};

}  // namespace deconflict::strategies
