#pragma once
/// @file guidance.hpp
/// The per-UAV ES guidance state machine of Table 4: nominal -> avoiding (-> holding) -> recovering -> nominal,
/// with the episode side lock and the after_avoidance option. Called once per t_sam from one snapshot.

#include <deconflict/core/avoidance.hpp>
#include <deconflict/core/diagnostics.hpp>
#include <deconflict/core/plan.hpp>
#include <deconflict/core/recovery.hpp>
#include <deconflict/core/right_of_way.hpp>
#include <deconflict/core/strategy_io.hpp>

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace deconflict::core {

/// What the UAV does between the end of avoidance and the start of recovery (tau still >= 0, no conflict).
enum class AfterAvoidance {
  kHold,        ///< Hold heading, wings level, keep elevation (default; the choice that saves paper case 7).
  kResumePlan,  ///< Resume the planned turn rate and elevation.
};

std::string_view toString(AfterAvoidance a) noexcept;

struct GuidanceParams {
  AvoidanceParams avoidance;
  AfterAvoidance after_avoidance = AfterAvoidance::kHold;
  double t_sam_s = 1.0;
  double turn_rate_max_rad_s = degToRad(10.0);  ///< For the reachability test of recovery stage 2.
  double align_heading_tol_rad = degToRad(2.0);  ///< Stage 3 is done within these of the planned angles.
  double align_elevation_tol_rad = degToRad(1.0);
  double recovery_horizon_s = 600.0;  ///< How far along the plan stage 2 looks for a goal point.
  /// Plan tracking in nominal flight (not in the paper, whose recovery ends aligned but possibly beside the
  /// plan): steer along PlannedPath::returnVelocity with gain 1 / L, i.e. along L V_plan + (P_plan - P). On the
  /// plan it is exactly the planned direction; off it the error decays with a time constant of about L. 0 flies
  /// the planned angles open loop, as the paper does.
  double track_lookahead_s = 10.0;
  void validate() const;
};

struct GuidanceOutput {
  double heading_rad = 0.0;     ///< Desired heading gamma_a*.
  double elevation_rad = 0.0;   ///< Desired elevation theta_a*.
  Phase phase = Phase::kNominal;  ///< Holding counts as avoiding (avoidance time runs to recovery start).
  bool holding = false;          ///< Avoiding, no longer manoeuvring: an avoided intruder is still closing.
  RecoveryStage stage = RecoveryStage::kNone;
  Mode mode = Mode::kNone;      ///< Mode of the avoidance command (none outside avoidance).
  Status status = Status::kOk;
  bool conflict = false;
  int most_urgent = -1;
  double plan_time_s = 0.0;     ///< Plan time used for this sample (the plan is re-timed after recovery).
  double predicted_min_miss_m = 0.0;
  SuccessDiagnostics diagnostics;  ///< For the most urgent intruder, during avoidance.
};

class Guidance {
 public:
  /// Buffers for up to `max_intruders` are allocated here, never in update(). Throws on bad params.
  Guidance(const GuidanceParams& params, const PlannedPath& plan, std::size_t max_intruders);

  /// One decision at time t_s from a snapshot. Throws PreconditionError on non-finite input or more
  /// intruders than max_intruders.
  GuidanceOutput update(double t_s, const OwnshipState& own, std::span<const IntruderState> intruders);
  /// The same, with the airframe's velocity through the air (core::StrategyInput::airVelocity): holding keeps its
  /// heading and elevation (wings level), which under wind differ from those of the ground velocity. The decision's
  /// geometry stays in the ground frame.
  GuidanceOutput update(double t_s, const OwnshipState& own, std::span<const IntruderState> intruders,
                        const Vec3& air_velocity_mps);

  /// The right-of-way rule (right_of_way.hpp) and this aircraft's number in the traffic: at an episode's first
  /// conflict, the sides the rule prefers against the most urgent intruder are the ones tried first (the decision
  /// is taken again with them when they differ from its own). kNone (the default): the paper's ES.
  void setRightOfWay(RightOfWay rule, int own_number) noexcept {
    right_of_way_ = rule;
    own_number_ = own_number;
  }
  const GuidanceParams& params() const noexcept { return params_; }
  const PlannedPath& plan() const noexcept { return plan_; }
  /// Planned position the UAV should be at, at simulation time t_s (with the current re-timing).
  PlanSample plannedAt(double t_s) const noexcept { return plan_.at(t_s - plan_offset_s_); }
  /// plannedAt(t_s).position_m, the same bits (PlannedPath::positionAt).
  Vec3 plannedPositionAt(double t_s) const noexcept { return plan_.positionAt(t_s - plan_offset_s_); }
  /// The last decision's per-intruder assessments and priority order.
  std::span<const IntruderAssessment> assessments() const noexcept { return assessments_; }
  std::span<const int> priority() const noexcept { return {priority_.data(), priority_count_}; }

 private:
  GuidanceOutput nominal(double t_s, const OwnshipState& own, GuidanceOutput out) noexcept;
  GuidanceOutput recover(double t_s, const OwnshipState& own, std::span<const IntruderState> intruders,
                         GuidanceOutput out);
  // The last plan time recovery may aim at: a route's destination until it is reached (the route's extension past
  // its last waypoint is no goal), else unbounded.
  double goalEnd() const noexcept;
  // Recovery's way to a route's destination when no point of the route is ahead and reachable.
  GuidanceOutput toDestination(const OwnshipState& own, GuidanceOutput out) noexcept;

  GuidanceParams params_;
  PlannedPath plan_;
  std::vector<IntruderAssessment> assessments_;
  std::vector<int> priority_;
  std::size_t priority_count_ = 0;
  std::vector<char> avoided_;       // intruders avoided in the current episode, by avoidedSlot
  Phase phase_ = Phase::kNominal;
  RecoveryStage stage_ = RecoveryStage::kNone;
  SideLock lock_;
  RightOfWay right_of_way_ = RightOfWay::kNone;
  int own_number_ = 0;
  double plan_offset_s_ = 0.0;      // plan time = t - plan_offset
  Vec3 bypass_goal_ = Vec3::Zero(); // OP_a(k) at recovery start
  double recovery_start_plan_s_ = 0.0;
  int goal_index_ = -1;             // stage 2 goal: plan time recovery_start_plan + index * t_sam
  double goal_plan_s_ = 0.0;
  double arrival_s_ = 0.0;          // estimated sim time at the stage-2 goal
  double previous_relative_speed_ = -1.0;
  bool destination_reached_ = false;  // a route: once within one decision's flight (V t_sam) of its last waypoint
  bool leaving_turn_circle_ = false;  // toDestination: flying straight on until the destination is out of the circle
};

}  // namespace deconflict::core
