// The outputs of a traffic flight and the aircraft: file of a workload (include/deconflict/io/traffic.hpp).
#include <deconflict/io/traffic.hpp>

#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/output_dir.hpp>
#include <deconflict/io/strategy_params.hpp>

#include <cstdio>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

namespace deconflict::io {

namespace {

using ojson = nlohmann::ordered_json;

ojson kindJson(const eval::PairKindSummary& p) {
  return {{"min_separation_m", roundedJson(p.min_separation_m)}, {"los_pairs", p.los_pairs},
          {"nmac_pairs", p.nmac_pairs}};
}

std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

std::string vec(const Vec3& v) {
  return "[" + fixed(v.x(), 6) + ", " + fixed(v.y(), 6) + ", " + fixed(v.z(), 6) + "]";
}

// trace.csv, fixed decimals (times 3, positions 3, velocities 4) so that the same flight gives the same bytes.
class TraceCsv final : public eval::TrafficTraceSink {
 public:
  TraceCsv(const std::filesystem::path& path, const std::vector<sim::AircraftSpec>& list, const sim::Scenario& s)
      : f_(path), list_(list), s_(s) {
    if (!f_) throw std::runtime_error("cannot write " + path.string());
    f_ << "t_s,aircraft,id,equipped,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,phase,neighbours\n";
  }
  void write(const eval::TrafficTraceRow& r) override {
    const std::string& id = list_.empty() ? (r.aircraft == 0 ? s_.ownship.id : s_.intruders[static_cast<std::size_t>(r.aircraft - 1)].id)
                                          : list_[static_cast<std::size_t>(r.aircraft)].id;
    const std::string phase = r.equipped ? std::string(core::toString(r.phase)) : std::string();
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.3f,%d,", r.t_s, r.aircraft);
    f_ << buf << id;
    std::snprintf(buf, sizeof buf, ",%d,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,", r.equipped ? 1 : 0, r.position_m.x(),
                  r.position_m.y(), r.position_m.z(), r.velocity_mps.x(), r.velocity_mps.y(), r.velocity_mps.z());
    f_ << buf << phase << ',' << r.neighbours << '\n';
  }

 private:
  std::ofstream f_;
  const std::vector<sim::AircraftSpec>& list_;
  const sim::Scenario& s_;
};

// Passes every row to both sinks.
class Tee final : public eval::TrafficTraceSink {
 public:
  Tee(eval::TrafficTraceSink& a, eval::TrafficTraceSink* b) : a_(a), b_(b) {}
  void write(const eval::TrafficTraceRow& r) override {
    a_.write(r);
    if (b_ != nullptr) b_->write(r);
  }

 private:
  eval::TrafficTraceSink& a_;
  eval::TrafficTraceSink* b_;
};

}  // namespace

ojson trafficSummaryJson(const LoadedScenario& loaded, const eval::TrafficSummary& s, const std::string& tool) {
  ojson j;
  j["tool"] = tool;
  j["scenario"] = loaded.scenario.name;
  j["strategy"] = s.strategy;
  j["aircraft"] = s.aircraft;
  j["equipped"] = s.equipped;
  j["scripted"] = s.scripted;
  j["r_safe_m"] = roundedJson(s.r_safe_m);
  j["min_separation_m"] = roundedJson(s.min_separation_m);
  j["los_pairs"] = s.los_pairs;
  j["nmac_pairs"] = s.nmac_pairs;
  j["pairs"] = {{"equipped_equipped", kindJson(s.by_kind[0])},
                {"equipped_scripted", kindJson(s.by_kind[1])},
                {"scripted_scripted", kindJson(s.by_kind[2])}};
  j["arrived"] = s.arrived;
  j["not_arrived"] = s.not_arrived;
  j["without_destination"] = s.without_destination;
  j["flight_hours"] = roundedJson(s.flight_hours);
  j["los_per_flight_hour"] = roundedJson(s.los_per_flight_hour);
  j["mean_extra_distance_m"] = s.arrived > 0 ? roundedJson(s.mean_extra_distance_m) : ojson(nullptr);
  j["mean_extra_time_s"] = s.arrived > 0 ? roundedJson(s.mean_extra_time_s) : ojson(nullptr);
  j["last_arrival_s"] = s.arrived > 0 ? roundedJson(s.last_arrival_s) : ojson(nullptr);
  j["max_arrival_ratio"] = s.arrived > 0 ? roundedJson(s.max_arrival_ratio) : ojson(nullptr);
  j["decisions"] = s.decisions;
  j["wall_s"] = roundedJson(s.wall_s);
  j["agent_decision_us"] = {{"p50", roundedJson(s.agent_decision_p50_us)}, {"p99", roundedJson(s.agent_decision_p99_us)}};
  j["simulated_s"] = roundedJson(s.simulated_s);
  j["sim_s_per_wall_s"] = s.wall_s > 0.0 ? roundedJson(s.simulated_s / s.wall_s) : ojson(nullptr);
  j["integration"] = s.integration;
  j["conflict_range_m"] = roundedJson(loaded.scenario.traffic.conflict_range_m);
  j["max_neighbours"] = loaded.scenario.traffic.max_neighbours;
  j["seed"] = loaded.scenario.seed;
  // The strategies' parameters over their defaults (the file's, a command line's over them); absent: none.
  if (!loaded.scenario.strategy_params.empty()) j["strategy_params"] = strategyParamsJson(loaded.scenario.strategy_params);
  ojson not_arrived = ojson::array();
  for (const eval::AircraftOutcome& o : s.outcomes)
    if (o.has_destination && !o.arrived) not_arrived.push_back(o.id);
  j["not_arrived_ids"] = not_arrived;
  return j;
}

std::string trafficPairsCsv(const eval::TrafficSummary& s) {
  std::string out = "a,b,kind,d_min_m,t_d_min_s,first_s,nmac\n";
  for (const eval::TrafficLoss& l : s.losses) {
    out += l.a + "," + l.b + "," + sim::toString(l.kind) + "," + fixed(round6(l.d_min_m), 3) + "," +
           fixed(round6(l.t_d_min_s), 3) + "," + fixed(round6(l.first_s), 3) + "," + (l.nmac ? "1" : "0") + "\n";
  }
  return out;
}

std::string aircraftScenarioYaml(const sim::Scenario& s, const std::string& strategy, const std::string& description) {
  const auto& a0 = s.guidance.avoidance;
  std::string y = "name: " + s.name + "\n";
  if (!description.empty()) y += "description: \"" + description + "\"\n";
  y += "duration_s: " + fixed(s.duration_s, 6) + "\ndt_s: " + fixed(s.dt_s, 6) + "\nt_sam_s: " + fixed(s.t_sam_s, 6) +
       "\nseed: " + std::to_string(s.seed) + "\nstrategy: " + strategy + "\navoidance:\n  r_safe_m: " +
       fixed(a0.r_safe_m, 6) + "\n  c_r: " + fixed(a0.c_r, 6) + "\ntraffic:\n  conflict_range_m: " +
       fixed(s.traffic.conflict_range_m, 6) + "\n  max_neighbours: " + std::to_string(s.traffic.max_neighbours) + "\n";
  y += strategyParamsYaml(s.strategy_params);
  y += "aircraft:\n";
  for (const sim::AircraftSpec& a : s.aircraft) {
    y += "  - id: " + a.id + "\n";
    if (a.scripted) {
      y += "    scripted: true\n    position_m: " + vec(a.motion.position_m) + "\n    velocity_mps: " +
           vec(a.motion.velocity_mps) + "\n";
      continue;
    }
    y += "    position_m: " + vec(a.own.position_m) + "\n    velocity_mps: " + vec(a.own.velocity_mps) + "\n";
    if (!a.own.waypoints_m.empty()) {
      y += "    waypoints_m: [";
      for (std::size_t k = 0; k < a.own.waypoints_m.size(); ++k) y += (k ? ", " : "") + vec(a.own.waypoints_m[k]);
      y += "]\n";
      if (a.own.route_speed_mps > 0.0) y += "    speed_mps: " + fixed(a.own.route_speed_mps, 6) + "\n";
      y += "    arrival_radius_m: " + fixed(a.arrival_radius_m, 6) + "\n";
    }
    if (!a.strategy.empty()) y += "    strategy: " + a.strategy + "\n";
  }
  return y;
}

std::string trafficArrivalsCsv(const eval::TrafficSummary& s) {
  std::string out = "id,equipped,has_destination,arrived,arrival_s,route_s,arrival_ratio,flight_s,flown_m,extra_distance_m,"
                    "extra_time_s\n";
  for (const eval::AircraftOutcome& o : s.outcomes) {
    const bool timed = o.arrived && o.route_s > 0.0;
    out += o.id + "," + (o.equipped ? "1," : "0,") + (o.has_destination ? "1," : "0,") + (o.arrived ? "1," : "0,") +
           (o.arrived ? fixed(round6(o.arrival_s), 3) : std::string()) + "," +
           (o.has_destination ? fixed(round6(o.route_s), 3) : std::string()) + "," +
           (timed ? fixed(round6(o.arrival_s / o.route_s), 4) : std::string()) + "," +
           (o.equipped ? fixed(round6(o.flight_s), 3) : std::string()) + "," + fixed(round6(o.flown_m), 1) +
           "," + (o.arrived ? fixed(round6(o.extra_distance_m), 1) : std::string()) + "," +
           (o.arrived ? fixed(round6(o.extra_time_s), 3) : std::string()) + "\n";
  }
  return out;
}

ojson workloadJson(std::string_view workload, const eval::WorkloadParams& p) {
  return {{"name", std::string(workload)}, {"agents", p.agents}, {"seed", p.seed}, {"speed_mps", roundedJson(p.speed_mps)},
          {"altitude_m", roundedJson(p.altitude_m)}, {"radius_m", roundedJson(p.radius_m)},
          {"density_per_km3", roundedJson(p.density_per_km3)}, {"band_m", roundedJson(p.band_m)},
          {"length_m", roundedJson(p.length_m)}, {"width_m", roundedJson(p.width_m)}, {"flows", p.flows},
          {"duration_s", roundedJson(p.duration_s)}};
}

eval::TrafficSummary runTraffic(const LoadedScenario& loaded, const std::filesystem::path& out_dir,
                                const sim::IntegrationPolicy& policy, TrafficRunOptions options) {
  createDirectories(out_dir);
  std::optional<TraceCsv> trace;
  trace.emplace(out_dir / "trace.csv", loaded.scenario.aircraft, loaded.scenario);
  Tee tee(*trace, options.flight.sink);
  options.flight.sink = &tee;
  const eval::TrafficSummary s = eval::flyScenarioTraffic(loaded.scenario, options.flight, policy);
  trace.reset();
  ojson summary = trafficSummaryJson(loaded, s, options.tool);
  if (!options.workload.is_null()) summary["workload"] = options.workload;
  writeText(out_dir / "summary.json", dumpJson(summary));
  writeText(out_dir / "pairs.csv", trafficPairsCsv(s));
  writeText(out_dir / "arrivals.csv", trafficArrivalsCsv(s));
  return s;
}

}  // namespace deconflict::io

namespace deconflict::io {

SwarmRun runSwarm(std::string_view workload, const eval::WorkloadParams& params, const std::string& strategy,
                  const std::filesystem::path& out_dir, TrafficRunOptions options) {
  sim::Scenario generated = eval::makeWorkload(workload, params);
  if (!params.right_of_way.empty()) generated.strategy_params[strategy]["right_of_way"] = params.right_of_way;
  if (!options.strategy_params.empty()) {
    const sim::StrategyParams given =
        readStrategyParamOptions(options.strategy_params, options.strategy_params_option, generated);
    refuseRightOfWayConflict(given, params.right_of_way, options.strategy_params_option, options.right_of_way_option);
    eval::overlayStrategyParams(generated.strategy_params, given);
  }
  // The file is the scenario: what is flown is read back from it, so that `run DIR/scenario.yaml` flies the same.
  const std::string yaml = aircraftScenarioYaml(generated, strategy,
                                                "deconflict swarm " + std::string(workload) + " --agents " +
                                                    std::to_string(params.agents) + " --seed " +
                                                    std::to_string(params.seed));
  SwarmRun r;
  if (!out_dir.empty()) {
    guardOutputDirectory(out_dir, runIdentity(generated.name, strategy), options.force, options.force_option);
  }
  if (out_dir.empty()) {
    r.loaded = loadScenarioText(yaml, std::string(workload) + ".yaml");
  } else {
    createDirectories(out_dir);
    writeText(out_dir / "scenario.yaml", yaml);
    r.loaded = loadScenario(out_dir / "scenario.yaml");
  }
  options.flight.strategy = r.loaded.strategy;
  options.workload = workloadJson(workload, params);
  const sim::IntegrationPolicy policy = eval::sweepPolicy(r.loaded.scenario);
  r.summary = out_dir.empty() ? eval::flyScenarioTraffic(r.loaded.scenario, options.flight, policy)
                              : runTraffic(r.loaded, out_dir, policy, options);
  r.summary_json = trafficSummaryJson(r.loaded, r.summary, options.tool);
  r.summary_json["workload"] = options.workload;
  return r;
}

}  // namespace deconflict::io
