#pragma once
/// @file sim.hpp
/// Fixed-step world: every sample all guided UAVs decide from one snapshot, then everything moves. Time is
/// step count times dt, never accumulated. Distances are sampled every dt. No I/O: traces go to a sink.

#include <deconflict/avoidance.hpp>
#include <deconflict/guidance.hpp>
#include <deconflict/model.hpp>
#include <deconflict/strategy.hpp>

#include <array>
#include <map>
#include <cstdint>
#include <string>
#include <vector>

namespace deconflict::sim {

struct IntruderSpec {
  std::string id;
  model::IntruderMotion motion;
};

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

struct RunMetrics {
  double d_min_m = 0.0;
  double t_d_min_s = 0.0;
  int d_min_intruder = -1;
  bool loss_of_separation = false;  ///< d_min < r_safe
  std::vector<Episode> episodes;
  // maxima of |command| over the run, radians
  double bank_requested_max_rad = 0.0, bank_applied_max_rad = 0.0;
  double elevation_requested_max_rad = 0.0, elevation_applied_max_rad = 0.0;
  double turn_rate_requested_max_rad_s = 0.0, turn_rate_applied_max_rad_s = 0.0;
  double turn_rate_flown_max_rad_s = 0.0;   ///< of the actual heading, from eq 46d
  double speed_min_mps = 0.0, speed_max_mps = 0.0;
  bool commands_within_limits = true;       ///< applied commands and flown rates inside every limit
  double max_path_deviation_m = 0.0;        ///< distance from the (re-timed) planned position
  int decisions = 0;
};

struct RunResult {
  std::string strategy;
  RunMetrics metrics;
};

/// Flies the scenario with the strategy. `sink` may be null. Deterministic.
RunResult simulate(const Scenario& scenario, core::Strategy& strategy, TraceSink* sink = nullptr);

}  // namespace deconflict::sim
