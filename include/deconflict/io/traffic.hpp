#pragma once
/// @file traffic.hpp
/// The outputs of a traffic flight (`run` of an aircraft: file with several equipped aircraft, `swarm`): DIR/summary.json,
/// DIR/pairs.csv (every pair that lost separation) and DIR/trace.csv (the decimated per-aircraft trace); and the
/// aircraft: scenario file of a generated workload (docs/swarm.md section 5).

#include <deconflict/eval/traffic.hpp>
#include <deconflict/eval/workloads.hpp>
#include <deconflict/io/scenario.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace deconflict::io {

/// summary.json of a traffic flight: the tool, scenario and strategy (the run's identity), every figure of
/// eval::TrafficSummary (null where nothing was within the pair range), per kind of pair, and the settings.
nlohmann::ordered_json trafficSummaryJson(const LoadedScenario& loaded, const eval::TrafficSummary& s,
                                          const std::string& tool);
/// pairs.csv: a,b,kind,d_min_m,t_d_min_s,first_s,nmac, one line per losing pair, by the time it first lost.
std::string trafficPairsCsv(const eval::TrafficSummary& s);
/// arrivals.csv: id,equipped,has_destination,arrived,arrival_s,route_s,arrival_ratio,flight_s,flown_m,extra_distance_m,
/// extra_time_s, one line per aircraft in the scenario's order (empty cells where a figure does not apply: no arrival,
/// no route).
std::string trafficArrivalsCsv(const eval::TrafficSummary& s);
/// summary.json's "workload" of a generated swarm: its name and every parameter (the report's density axis).
nlohmann::ordered_json workloadJson(std::string_view workload, const eval::WorkloadParams& params);
/// An aircraft: scenario file that loadScenario reads back into the same scenario (numbers to 9 significant
/// decimals of a metre, second or metre per second).
std::string aircraftScenarioYaml(const sim::Scenario& s, const std::string& strategy, const std::string& description);

struct TrafficRunOptions {
  eval::TrafficFlightOptions flight;  ///< its sink, if any, gets the trace rows too
  std::string tool = "deconflict run";
  /// Written into summary.json as "workload" when not null (runSwarm: workloadJson).
  nlohmann::ordered_json workload;
  /// runSwarm: write into a directory holding another run's outputs (guardOutputDirectory), and how the front end
  /// spells that.
  bool force = false;
  std::string force_option = "--force";
  /// runSwarm: `--strategy-param` texts over the workload's parameters (io::readStrategyParamOptions, checked against
  /// the generated scenario), and how the front end spells that option and the right-of-way one.
  std::vector<std::string> strategy_params;
  std::string strategy_params_option = "--strategy-param";
  std::string right_of_way_option = "--right-of-way";
};

/// Flies the scenario's traffic and writes summary.json, pairs.csv, arrivals.csv and trace.csv into `out_dir` (created). Returns
/// the summary.
eval::TrafficSummary runTraffic(const LoadedScenario& loaded, const std::filesystem::path& out_dir,
                                const sim::IntegrationPolicy& policy, TrafficRunOptions options);

struct SwarmRun {
  LoadedScenario loaded;          ///< the scenario as read back from its file
  eval::TrafficSummary summary;
  nlohmann::ordered_json summary_json;
};
/// `deconflict swarm` and Python's deconflict.swarm: the workload built (eval::makeWorkload), written as an aircraft:
/// file (DIR/scenario.yaml when `out_dir` is not empty), read back and flown under the sweep's integration, every
/// aircraft with `strategy`; with `out_dir`, runTraffic's files too, after guardOutputDirectory (options.force).
/// Throws std::invalid_argument on a bad workload, std::runtime_error from the guard (nothing written), ScenarioError
/// if the file does not read back (a bug).
SwarmRun runSwarm(std::string_view workload, const eval::WorkloadParams& params, const std::string& strategy,
                  const std::filesystem::path& out_dir, TrafficRunOptions options);

}  // namespace deconflict::io
