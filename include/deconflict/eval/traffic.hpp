#pragma once
/// @file traffic.hpp
/// A scenario with several equipped aircraft flown through the traffic engine (sim/traffic.hpp), and what it adds up
/// to (docs/swarm.md section 4): separation per kind of pair, losses and near collisions, arrivals, flight hours,
/// extra distance and time against the plans, decisions and their cost. Rendering is io's (io/traffic.hpp).

#include <deconflict/sim/scenario.hpp>
#include <deconflict/sim/traffic.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace deconflict::eval {

/// One aircraft at one traced sample.
struct TrafficTraceRow {
  double t_s = 0.0;
  int aircraft = 0;              ///< its place in the scenario's aircraft: list
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();  ///< over the ground
  bool equipped = false;
  core::ReportedPhase phase = core::ReportedPhase::kNominal;  ///< equipped only
  int neighbours = 0;            ///< how many it decided about (equipped only)
};

class TrafficTraceSink {
 public:
  virtual ~TrafficTraceSink() = default;
  virtual void write(const TrafficTraceRow& row) = 0;
};

struct TrafficFlightOptions {
  std::string strategy = "es";  ///< for aircraft without their own
  int threads = 0;              ///< sim::Traffic::threads
  /// Trace rows at every `trace_every_samples`-th sample (and the final node) for at most `trace_max_aircraft`
  /// aircraft (every k-th of the list, k = ceil(N / max)): the decimation that keeps a large swarm's trace readable.
  std::size_t trace_every_samples = 1;
  std::size_t trace_max_aircraft = 1000;
  TrafficTraceSink* sink = nullptr;   ///< null: no trace
  /// Pairs are measured to this range (>= r_safe; 0: 2 r_safe), the minimum separation reported when below it.
  double pair_range_m = 0.0;
};

struct PairKindSummary {
  double min_separation_m = std::numeric_limits<double>::infinity();  ///< +infinity: none within the pair range
  std::size_t los_pairs = 0;   ///< pairs whose separation fell below r_safe
  std::size_t nmac_pairs = 0;  ///< below 0.1 r_safe
};

struct AircraftOutcome {
  std::string id;
  bool equipped = false;
  bool has_destination = false;  ///< a waypoint route
  bool arrived = false;
  double arrival_s = -1.0;
  double flown_m = 0.0;          ///< along its observed nodes, to arrival or the end
  double extra_distance_m = 0.0; ///< arrived: flown minus the route's length
  double extra_time_s = 0.0;     ///< arrived: arrival minus the route's duration
  double route_s = 0.0;          ///< a route: its duration at its speed (the straight-line time), else 0
  double flight_s = 0.0;         ///< equipped: time flown, to arrival or the end (its share of flight_hours)
  double d_min_m = std::numeric_limits<double>::infinity();  ///< to any other aircraft, within the pair range
};

struct TrafficLoss {
  std::string a, b;  ///< ids
  sim::PairKind kind = sim::PairKind::kEquippedEquipped;
  double d_min_m = 0.0, t_d_min_s = 0.0, first_s = 0.0;
  bool nmac = false;
};

struct TrafficSummary {
  std::string strategy;
  std::size_t aircraft = 0, equipped = 0, scripted = 0;
  double r_safe_m = 0.0;
  std::array<PairKindSummary, 3> by_kind{};  ///< by sim::PairKind
  /// Over the pairs with an equipped aircraft (equipped-equipped and equipped-scripted).
  double min_separation_m = std::numeric_limits<double>::infinity();
  std::size_t los_pairs = 0, nmac_pairs = 0;
  std::size_t arrived = 0, not_arrived = 0, without_destination = 0;
  double flight_hours = 0.0;         ///< equipped aircraft, to arrival or the end
  double los_per_flight_hour = 0.0;  ///< los_pairs / flight_hours
  double mean_extra_distance_m = 0.0, mean_extra_time_s = 0.0;  ///< over the arrived aircraft
  double last_arrival_s = 0.0;       ///< the latest arrival (0: none arrived)
  /// The largest arrival time over the route's own duration (the straight-line time at the route's speed), over the
  /// arrived aircraft: the finish-time figure of the symmetric workloads. 0: none arrived.
  double max_arrival_ratio = 0.0;
  std::size_t decisions = 0;
  double wall_s = 0.0;
  double agent_decision_p50_us = 0.0, agent_decision_p99_us = 0.0;  ///< per decision, to 9 % (log bins)
  double simulated_s = 0.0;
  std::string integration;
  std::vector<TrafficLoss> losses;   ///< every losing pair, by aircraft order
  std::vector<AircraftOutcome> outcomes;
};

/// Flies every aircraft of `scenario` (its aircraft: list; an ownship: + intruders: scenario as one equipped aircraft
/// and scripted intruders) with one strategy instance each, under `policy`. Throws PreconditionError on an invalid
/// scenario, std::invalid_argument on a strategy that cannot be built (clairvoyant with several equipped aircraft),
/// and whatever a strategy throws.
TrafficSummary flyScenarioTraffic(const sim::Scenario& scenario, const TrafficFlightOptions& options,
                                  const sim::IntegrationPolicy& policy);

}  // namespace deconflict::eval
