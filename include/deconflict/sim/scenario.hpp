#pragma once
/// @file scenario.hpp
/// A scenario in SI units: the ownship and its plan, the intruders' true motion, the avoidance, guidance and model
/// parameters, and per-strategy parameter overrides. Built by io from YAML, by the encounter generator, or by code.

#include <deconflict/core/alerting.hpp>
#include <deconflict/core/guidance.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/recorded.hpp>
#include <deconflict/sim/engine.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace deconflict::sim {

/// A strategy parameter's value: a number (SI), a count, a flag or a word (a choice such as right_of_way's).
using ParameterValue = std::variant<double, int, bool, std::string>;
/// Per-strategy parameter overrides: strategy name -> key -> value (a scenario's `strategy_params` block: numbers
/// as double, true / false as bool, any other word as a string).
using StrategyParams = std::map<std::string, std::map<std::string, ParameterValue>>;

struct OwnshipSpec {
  std::string id = "a";
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  double heading_rate_rad_s = 0.0;  ///< planned heading rate (the plan is the nominal motion)
  /// A recorded plan (e.g. the ownship's path in a .daa file), in scenario time from 0, over the ground. Empty: the
  /// plan is the helix of the fields above. Not empty: position_m is its first record's, velocity_mps its first
  /// record's less the wind's constant part (the air velocity that flies it; the record's itself in still air),
  /// and heading_rate_rad_s stays 0.
  std::vector<TimedState> recorded_plan;
  /// With a recorded plan: the ownship flies the recording itself (its state is the recorded curve at every node,
  /// whatever the pilot commands), so that the flight's distances are the recorded encounter's.
  bool replay_recorded = false;
  /// A waypoint route (core::PlannedPath::route) from position_m at route_speed_mps (0: |velocity_mps|) instead of
  /// the helix; empty: the helix. heading_rate_rad_s stays 0 with a route.
  std::vector<Vec3> waypoints_m;
  double route_speed_mps = 0.0;
  core::PlannedPath plan() const {
    if (!recorded_plan.empty()) return core::PlannedPath(recorded_plan);
    if (!waypoints_m.empty()) {
      return core::PlannedPath::route(position_m, waypoints_m,
                                      route_speed_mps > 0.0 ? route_speed_mps : velocity_mps.norm());
    }
    return core::PlannedPath(position_m, velocity_mps, heading_rate_rad_s);
  }
};

/// One aircraft of a scenario's `aircraft:` list (docs/swarm.md section 3): equipped, it flies a strategy along its own
/// plan with the scenario's sensing; scripted, it follows a true motion as an intruder does.
struct AircraftSpec {
  std::string id;
  bool scripted = false;
  // Equipped: the start state and the plan.
  OwnshipSpec own;                 ///< its start state and plan (helix or waypoint route); own.id == id
  double arrival_radius_m = 200.0; ///< arrived when within this of its route's last waypoint
  std::string strategy;            ///< empty: the scenario's; "none": flies its plan unmoved
  model::FixedWingLimits limits;   ///< the scenario's limits with this aircraft's overrides
  // Scripted: its true motion.
  model::IntruderMotion motion;
  core::PlannedPath plan() const { return own.plan(); }
};

/// How a scenario with several equipped aircraft finds the neighbours each decides about (sim::Traffic).
struct TrafficSettings {
  double conflict_range_m = 0.0;  ///< with perfect sensing; 0: every aircraft
  std::size_t max_neighbours = 0; ///< 0: no cap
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
  /// Strategy parameters by strategy name, then key, from the scenario's `strategy_params` block.
  StrategyParams strategy_params;
  /// What the ownship's strategy sees (default: perfect sensing) and the wind everyone flies in (default: still
  /// air); their noise and gusts are drawn from streams keyed by `seed`.
  Sensing sensing;
  Wind wind;
  /// The alert monitor's levels (sim::AlertObserver; DO-365B's by default). It observes every flight and steers none.
  core::AlertingParams alerting = core::AlertingParams::do365b();
  /// The volume a loss of separation is counted against (`well_clear:`, core/well_clear.hpp): by default the sphere,
  /// whose radius is always guidance.avoidance.r_safe_m (its radius_m here is not read: separationVolume()).
  core::WellClearVolume well_clear;
  /// The near mid-air collision cylinder (`well_clear: nmac:`), DO-365's 500 ft / 100 ft by default. With the sphere
  /// the sweep's near collision stays d_min < r_collision_fraction r_safe (the bytes of every existing sweep).
  core::WellClearVolume nmac = core::WellClearVolume::nmac();
  /// well_clear, with the sphere's radius r_safe.
  core::WellClearVolume separationVolume() const;
  /// The `aircraft:` list, when the scenario was given as one (empty for `ownship:` + `intruders:`). Then
  /// `ownship` is its first equipped aircraft and `intruders` its scripted ones, so that a list with one equipped
  /// aircraft is the single-ownship flight it always was.
  std::vector<AircraftSpec> aircraft;
  TrafficSettings traffic;
  /// Equipped aircraft of the `aircraft:` list (1 for an ownship: + intruders: scenario).
  std::size_t equippedCount() const noexcept;
  /// Throws PreconditionError naming the field on any invalid value (dt dividing t_sam, etc.).
  void validate() const;
  /// Number of integration steps per sample, t_sam / dt (validated to be a whole number).
  int stepsPerSample() const;
  long totalSteps() const;
  /// The wind field of this scenario (sim::windField of `wind`, `seed` and the duration); calm by default.
  model::WindField windField() const;
  /// The flight of this scenario from t = 0 in `wind` (null: still air; its intruders and sensing are referenced,
  /// not copied).
  Flight flight(const model::WindField* wind = nullptr) const;
  /// `run`'s integration: RK4 at dt_s, every step observed.
  IntegrationPolicy fixedStepPolicy() const { return IntegrationPolicy::fixedStep(dt_s, stepsPerSample()); }
};

}  // namespace deconflict::sim
