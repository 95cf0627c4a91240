#pragma once
/// @file simulate.hpp
/// What a flight of a scenario measures: the observers of the flight engine (engine.hpp) for traces, episodes,
/// limits and manoeuvre cost, and `simulate`, which flies a scenario with all of them. No I/O: traces go to a sink.

#include <deconflict/core/strategy_io.hpp>
#include <deconflict/sim/alert_observer.hpp>
#include <deconflict/sim/engine.hpp>
#include <deconflict/sim/scenario.hpp>
#include <deconflict/sim/volume_observer.hpp>

#include <array>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace deconflict::sim {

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
  core::ReportedPhase phase = core::ReportedPhase::kNominal;
  core::RecoveryStage stage = core::RecoveryStage::kNone;
  core::Mode mode = core::Mode::kNone;
  core::Status status = core::Status::kOk;
  model::CommandRecord command;
  Vec3 planned_position_m;      ///< where the plan (as re-timed) puts the ownship
  /// The alert level in force (sim::AlertObserver): the overall level on the ownship's row, the intruder's own on
  /// its row.
  int alert_level = 0;
};

/// What the strategy saw of one UAV at one decision, when the flight's sensing is not perfect: the ownship's
/// navigation estimate (uav 0) or an intruder's report (uav 1..).
struct ReportRow {
  double t_s = 0.0;             ///< the decision's time
  int uav = 0;                  ///< 0 = ownship, 1.. = intruders in scenario order
  bool seen = false;            ///< an intruder was reported (the ownship always is)
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  double report_time_s = 0.0;   ///< the time the report describes (the decision's for the ownship)
};

class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void write(const TraceRow& row) = 0;
  /// Reports, one row per UAV per decision, only when the flight's sensing is not perfect. By default dropped.
  virtual void writeReport(const ReportRow&) {}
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
  /// From the original plan's path, timing ignored (the distance to its point abeam the ownship): the same yardstick
  /// for every strategy, whatever it re-times its plan to.
  double max_plan_offset_m = 0.0;
  double time_off_plan_s = 0.0;       ///< decisions in a non-nominal phase, times t_sam
  double extra_distance_m = 0.0;      ///< along-track lag behind the original plan at the end of the flight
  double turn_effort_deg = 0.0;       ///< sum over decisions of |applied turn rate - planned rate| * t_sam
  double elevation_effort_deg_s = 0.0;  ///< sum over decisions of |applied elevation - planned| * t_sam
};

struct RunMetrics {
  double d_min_m = 0.0;             ///< continuous-time minimum of the distance to the nearest intruder
  double t_d_min_s = 0.0;
  int d_min_intruder = -1;
  core::ReportedPhase phase_at_d_min = core::ReportedPhase::kNominal;
  /// d_min < r_safe with the sphere; with a cylinder or do365, a least well-clear ratio below 1.
  bool loss_of_separation = false;
  /// Against the scenario's well-clear volume (VolumeObserver): the least normalised range (d_min / r_safe with the
  /// sphere), its time and per intruder; +infinity without intruders.
  core::VolumeKind volume = core::VolumeKind::kSphere;
  double well_clear_ratio = std::numeric_limits<double>::infinity();
  double t_well_clear_ratio_s = 0.0;
  std::vector<double> intruder_well_clear_ratio;
  std::vector<char> intruder_loss;  ///< a loss of separation against intruder i (as loss_of_separation)
  /// Against the NMAC cylinder: the least ratio, and whether it is below 1.
  double nmac_ratio = std::numeric_limits<double>::infinity();
  bool nmac = false;
  std::vector<double> intruder_d_min_m;  ///< per intruder (scenario order)
  std::vector<double> intruder_t_d_min_s;  ///< when each intruder's minimum occurs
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
  /// The first decision at or above alert level 1, 2, 3 (index level - 1); -1: never (sim::AlertObserver).
  std::array<double, core::kMaxAlertLevels> first_alert_level_s{-1.0, -1.0, -1.0};
};

struct RunResult {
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
  double abeam_t_s_ = 0.0, last_node_t_s_ = 0.0;  // the plan time abeam the ownship at the last node
  bool first_node_ = true;
};

/// Trace rows of every observed node to a sink: the ownship (with the decision in force), then each intruder; and,
/// when the pilot saw reports rather than the truth, what it saw at each decision (ReportRow).
class TraceObserver final : public Observer {
 public:
  /// `alerts`, when given, puts the alert levels in force into the rows.
  TraceObserver(TraceSink& sink, std::span<const IntruderSpec> intruders, const AlertObserver* alerts = nullptr)
      : sink_(sink), intruders_(intruders), alerts_(alerts) {}
  void onDecision(const DecisionView& d) override;
  void onNode(const NodeView& node) override;

 private:
  TraceSink& sink_;
  std::span<const IntruderSpec> intruders_;
  const AlertObserver* alerts_;
};

/// The observers every flight of a scenario's ownship is measured by (separation, episodes, limits, cost, alerts,
/// in that order) and the RunMetrics they add up to: `simulate`'s, and those of an ownship flown among other
/// equipped aircraft (eval's reciprocal sweep), whose Observer events see every other aircraft as an intruder in
/// scenario order. Holds references: `metrics` must outlive it.
class OwnshipObservers {
 public:
  OwnshipObservers(const Scenario& scenario, const Flight& flight, RunMetrics& metrics);
  OwnshipObservers(const OwnshipObservers&) = delete;
  OwnshipObservers& operator=(const OwnshipObservers&) = delete;
  std::span<Observer* const> list() const noexcept { return {list_.data(), observers_}; }
  const AlertObserver& alerts() const noexcept { return alerts_; }
  /// After the flight: the distances and alerts into the metrics (episodes, limits and cost are there already).
  void finish();

 private:
  RunMetrics& metrics_;
  double r_safe_m_;
  std::size_t intruders_;
  SeparationObserver separation_;
  EpisodeObserver episodes_;
  LimitsObserver limits_;
  CostObserver cost_;
  AlertObserver alerts_;
  core::WellClearVolume volume_;
  VolumeObserver volumes_;
  std::array<Observer*, 6> list_;
  std::size_t observers_;  // the volume observer only for a cylinder or do365: the sphere's figures are d_min's
};

/// Flies the scenario with the pilot (a strategy) under `policy` (by default `run`'s, RK4 at dt_s with every step
/// observed), with every observer above and then `extra` (the caller's own, e.g. a strategy's track log); `sink` may
/// be null. Deterministic. Throws PreconditionError on an invalid scenario.
RunResult simulate(const Scenario& scenario, Pilot& pilot, TraceSink* sink = nullptr);
RunResult simulate(const Scenario& scenario, Pilot& pilot, TraceSink* sink, const IntegrationPolicy& policy,
                   std::span<Observer* const> extra = {});
/// The same in a wind field built once by the caller (scenario.windField(), shared by the flights of several
/// strategies of one encounter).
RunResult simulate(const Scenario& scenario, Pilot& pilot, TraceSink* sink, const IntegrationPolicy& policy,
                   const model::WindField& wind, std::span<Observer* const> extra = {});

}  // namespace deconflict::sim
