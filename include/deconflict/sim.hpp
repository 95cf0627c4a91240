#pragma once
/// @file sim.hpp
/// Scenarios and what a flight of one measures: the observers of the flight engine (engine.hpp) for traces,
/// episodes, limits and manoeuvre cost, and `simulate`, which flies a scenario with all of them. No I/O: traces go
/// to a sink.

#include <deconflict/avoidance.hpp>
#include <deconflict/engine.hpp>
#include <deconflict/guidance.hpp>
#include <deconflict/model.hpp>
#include <deconflict/strategy.hpp>

#include <array>
#include <map>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace deconflict::sim {

struct OwnshipSpec {
  std::string id = "a";
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  double heading_rate_rad_s = 0.0;  ///< planned heading rate (the plan is the nominal motion)
  /// A recorded plan (e.g. the ownship's path in a .daa file), in scenario time from 0. Empty: the plan is the
  /// helix of the fields above. Not empty: position_m and velocity_mps are its first record's (the start state)
  /// and heading_rate_rad_s stays 0.
  std::vector<TimedState> recorded_plan;
  core::PlannedPath plan() const {
    return recorded_plan.empty() ? core::PlannedPath(position_m, velocity_mps, heading_rate_rad_s)
                                 : core::PlannedPath(recorded_plan);
  }
};

/// A scenario in SI units. Built by io from YAML, or by code.
struct Scenario {
  std::string name;
  double duration_s = 100.0;
  double dt_s = 0.01;
  double t_sam_s = 1.0;
  std::uint64_t seed = 0;
  core::GuidanceParams guidance;   ///< ES parameters (avoidance, after_avoidance, recovery)
  model::FixedWingLimits limits;
  OwnshipSpec ownship;
  std::vector<IntruderSpec> intruders;
  /// Baseline parameters by strategy name, then key (SI values), from the scenario's `strategy_params` block.
  std::map<std::string, std::map<std::string, double>> strategy_params;
  /// Throws PreconditionError naming the field on any invalid value (dt dividing t_sam, etc.).
  void validate() const;
  /// Number of integration steps per sample, t_sam / dt (validated to be a whole number).
  int stepsPerSample() const;
  long totalSteps() const;
  /// The flight of this scenario from t = 0 (its intruders are referenced, not copied).
  Flight flight() const;
  /// `run`'s integration: RK4 at dt_s, every step observed.
  IntegrationPolicy fixedStepPolicy() const { return IntegrationPolicy::fixedStep(dt_s, stepsPerSample()); }
};

/// One row of the trace: a UAV at one dt sample.
struct TraceRow {
  double t_s = 0.0;
  int uav = 0;                  ///< 0 = ownship, 1.. = intruders in scenario order
  Vec3 position_m;
  Vec3 velocity_mps;
  double heading_rad = 0.0;
  double elevation_rad = 0.0;
  double bank_rad = 0.0;
  double distance_m = 0.0;      ///< intruders: distance to the ownship; ownship: to the nearest intruder
  // ownship only (zeros for intruders)
  core::Phase phase = core::Phase::kNominal;
  core::RecoveryStage stage = core::RecoveryStage::kNone;
  core::Mode mode = core::Mode::kNone;
  core::Status status = core::Status::kOk;
  model::CommandRecord command;
  Vec3 planned_position_m;      ///< where the plan (as re-timed) puts the ownship
};

class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void write(const TraceRow& row) = 0;
};

/// An avoidance episode: from the first avoidance sample to the end of recovery (or of the run).
struct Episode {
  double start_s = 0.0;
  double recovery_start_s = -1.0;  ///< -1: recovery never started
  double end_s = -1.0;             ///< -1: recovery never completed
  double d_min_m = 0.0;            ///< from the end of the previous episode (or 0) to this one's end
  double t_d_min_s = 0.0;
  std::array<int, 4> mode_counts{};  ///< avoidance samples per core::Mode (none, horizontal, vertical, combined)
  int infeasible_samples = 0;
  int inside_samples = 0;
  bool completed() const { return end_s >= 0.0; }
  double avoidanceDuration() const { return recovery_start_s >= 0 ? recovery_start_s - start_s : -1.0; }
  double recoveryDuration() const { return end_s >= 0 && recovery_start_s >= 0 ? end_s - recovery_start_s : -1.0; }
};

/// What a flight's manoeuvre cost and its decisions add up to, over the observed nodes and the decisions.
struct FlightCost {
  double first_alert_s = -1.0;        ///< first decision with a conflict or a non-nominal phase; -1: never
  std::array<int, 4> mode_counts{};   ///< avoidance samples per core::Mode
  int infeasible_samples = 0;
  int inside_samples = 0;
  double max_path_deviation_m = 0.0;  ///< from the strategy's (re-timed) plan, at the observed nodes
  double time_off_plan_s = 0.0;       ///< decisions in a non-nominal phase, times t_sam
  double extra_distance_m = 0.0;      ///< along-track lag behind the original plan at the end of the flight
  double turn_effort_deg = 0.0;       ///< sum over decisions of |applied turn rate - planned rate| * t_sam
  double elevation_effort_deg_s = 0.0;  ///< sum over decisions of |applied elevation - planned| * t_sam
};

struct RunMetrics {
  double d_min_m = 0.0;             ///< continuous-time minimum of the distance to the nearest intruder
  double t_d_min_s = 0.0;
  int d_min_intruder = -1;
  core::Phase phase_at_d_min = core::Phase::kNominal;
  bool loss_of_separation = false;  ///< d_min < r_safe
  std::vector<double> intruder_d_min_m;  ///< per intruder (scenario order)
  std::vector<Episode> episodes;
  // maxima of |command| over the run, radians
  double bank_requested_max_rad = 0.0, bank_applied_max_rad = 0.0;
  double elevation_requested_max_rad = 0.0, elevation_applied_max_rad = 0.0;
  double turn_rate_requested_max_rad_s = 0.0, turn_rate_applied_max_rad_s = 0.0;
  double turn_rate_flown_max_rad_s = 0.0;   ///< of the actual heading, from eq 46d
  double speed_min_mps = 0.0, speed_max_mps = 0.0;
  bool commands_within_limits = true;       ///< applied commands and flown rates inside every limit
  FlightCost cost;
  int decisions = 0;
};

struct RunResult {
  std::string strategy;
  std::string integration;  ///< IntegrationPolicy::describe()
  RunMetrics metrics;
};

// ---- observers of the flight engine -----------------------------------------------------------------------------

/// Episodes from the strategy's phase telemetry and the distances: an episode opens at an avoidance decision and
/// closes at the first nominal decision after it. Its d_min covers the window from the previous episode's end
/// (or the start) to its own end (or the flight's end), in continuous time.
class EpisodeObserver final : public Observer {
 public:
  explicit EpisodeObserver(std::vector<Episode>& episodes) : episodes_(episodes) {}
  void onDecision(const DecisionView& d) override;
  void onNode(const NodeView& node) override;
  void onApproach(const ApproachView& a) override;

 private:
  void distance(double t_s, double d_m) noexcept;
  void closeWindow(Episode& e) const noexcept;
  std::vector<Episode>& episodes_;
  bool open_ = false;
  core::Phase previous_ = core::Phase::kNominal;
  double window_d_ = std::numeric_limits<double>::infinity();
  double window_t_ = 0.0;
  double last_d_ = std::numeric_limits<double>::infinity();
  double last_t_ = 0.0;
};

/// Maxima of the commands, the flown rates and speeds, and whether all stayed inside the model's limits.
class LimitsObserver final : public Observer {
 public:
  LimitsObserver(RunMetrics& metrics, const model::FixedWingLimits& limits, double initial_speed_mps,
                 double initial_elevation_rad);
  void onDecision(const DecisionView& d) override;
  void onNode(const NodeView& node) override;

 private:
  RunMetrics& m_;
  model::FixedWingLimits limits_;
  double previous_elevation_rad_;
  double previous_t_ = 0.0;
  bool first_ = true;
};

/// The manoeuvre's cost against the original plan (FlightCost).
class CostObserver final : public Observer {
 public:
  CostObserver(FlightCost& cost, const core::PlannedPath& plan, double t_sam_s)
      : cost_(cost), plan_(plan), t_sam_s_(t_sam_s) {}
  void onDecision(const DecisionView& d) override;
  void onNode(const NodeView& node) override;

 private:
  FlightCost& cost_;
  core::PlannedPath plan_;
  double t_sam_s_;
};

/// Trace rows of every observed node to a sink: the ownship (with the decision in force), then each intruder.
class TraceObserver final : public Observer {
 public:
  TraceObserver(TraceSink& sink, std::span<const IntruderSpec> intruders) : sink_(sink), intruders_(intruders) {}
  void onNode(const NodeView& node) override;

 private:
  TraceSink& sink_;
  std::span<const IntruderSpec> intruders_;
};

/// Flies the scenario with the strategy under `policy` (by default `run`'s, RK4 at dt_s with every step observed),
/// with every observer above; `sink` may be null. Deterministic. Throws PreconditionError on an invalid scenario.
RunResult simulate(const Scenario& scenario, core::Strategy& strategy, TraceSink* sink = nullptr);
RunResult simulate(const Scenario& scenario, core::Strategy& strategy, TraceSink* sink, const IntegrationPolicy& policy);

}  // namespace deconflict::sim
