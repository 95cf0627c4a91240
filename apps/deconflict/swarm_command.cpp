// deconflict swarm WORKLOAD [--agents N] [--strategy S] [--seed K] [--out DIR] [...]: a generated swarm written as an
// aircraft: scenario (DIR/scenario.yaml, flyable again with `run`) and flown: DIR/summary.json, pairs.csv, trace.csv.
#include "commands.hpp"
#include "option_checks.hpp"

#include <deconflict/eval/workloads.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/traffic.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace deconflict::app {
namespace {

struct SwarmOptions {
  std::string workload;
  std::string strategy = "es-robust";
  std::string out;
  eval::WorkloadParams params;
  int threads = 1;
  std::size_t trace_max_aircraft = 1000;
  bool force = false;
  std::vector<std::string> strategy_params;  // --strategy-param
};

void swarm(const SwarmOptions& o) {
  const std::string out =
      o.out.empty() ? "out/swarm-" + o.workload + "-" + std::to_string(o.params.agents) : o.out;
  io::TrafficRunOptions options;
  options.force = o.force;
  options.tool = "deconflict swarm";
  options.flight.threads = o.threads;
  options.flight.trace_max_aircraft = o.trace_max_aircraft;
  options.strategy_params = o.strategy_params;
  const eval::TrafficSummary s = io::runSwarm(o.workload, o.params, o.strategy, out, options).summary;
  std::printf("swarm %s: %zu aircraft, strategy %s, seed %llu\n", o.workload.c_str(), s.aircraft, s.strategy.c_str(),
              static_cast<unsigned long long>(o.params.seed));
  std::printf("  min separation %s m (r_safe %s m); losses of separation %zu pairs, near collisions %zu\n",
              io::tableCell(io::roundedJson(s.min_separation_m), 1).c_str(), io::tableCell(s.r_safe_m, 1).c_str(),
              s.los_pairs, s.nmac_pairs);
  std::printf("  arrived %zu, not arrived %zu; %s flight hours, %s losses per flight hour\n", s.arrived,
              s.not_arrived, io::tableCell(s.flight_hours, 3).c_str(), io::tableCell(s.los_per_flight_hour, 3).c_str());
  std::printf("  %zu decisions, p50 %s us, p99 %s us; %s s of flight in %s s wall\n", s.decisions,
              io::tableCell(s.agent_decision_p50_us, 2).c_str(), io::tableCell(s.agent_decision_p99_us, 2).c_str(),
              io::tableCell(s.simulated_s, 0).c_str(), io::tableCell(s.wall_s, 2).c_str());
  std::printf("  wrote %s/scenario.yaml, summary.json, pairs.csv, arrivals.csv and trace.csv\n", out.c_str());
}

const CommandRegistrar reg{75, [](CLI::App& root) {
  auto o = std::make_shared<SwarmOptions>();
  CLI::App* sub = root.add_subcommand(
      "swarm", "Fly a generated swarm (circle, sphere, flows, corridor, merge); write DIR/scenario.yaml, summary.json, "
               "pairs.csv and trace.csv");
  sub->add_option("workload", o->workload, "circle, sphere, flows, corridor or merge (docs/swarm.md)")
      ->required()
      ->check(CLI::IsMember({"circle", "sphere", "flows", "corridor", "merge"}));
  sub->add_option("--agents", o->params.agents, "Number of aircraft")->check(CLI::Range(2, 1 << 30))->capture_default_str();
  sub->add_option("--strategy", o->strategy, "Strategy every aircraft flies")->capture_default_str();
  sub->add_option("--seed", o->params.seed, "Seed of the workload's random draws and of the sensing")
      ->check(wholeNumber())
      ->capture_default_str();
  sub->add_option("--out", o->out, "Output directory (default: out/swarm-WORKLOAD-N)");
  sub->add_option("--speed-mps", o->params.speed_mps, "Cruise speed")->check(nonNegativeNumber(true, kSpeedBound))->capture_default_str();
  sub->add_option("--altitude-m", o->params.altitude_m, "Altitude (flows, corridor: the band's floor)")
      ->check(finiteNumber(kPositionBound))
      ->capture_default_str();
  sub->add_option("--r-safe-m", o->params.r_safe_m, "Safety radius")->check(nonNegativeNumber(true, kSafetyRadiusBound))->capture_default_str();
  sub->add_option("--radius-m", o->params.radius_m, "circle, sphere, merge: the radius (0: 4 r_safe between neighbours, >= 2 km)")
      ->check(nonNegativeNumber(false, kPositionBound))->capture_default_str();
  sub->add_option("--density-per-km3", o->params.density_per_km3, "flows: aircraft per km^3")
      ->check(nonNegativeNumber(true, kDensityBound))->capture_default_str();
  sub->add_option("--band-m", o->params.band_m, "flows, corridor: depth of the altitude band")
      ->check(nonNegativeNumber(true, kPositionBound))->capture_default_str();
  sub->add_option("--length-m", o->params.length_m, "corridor: its length")->check(nonNegativeNumber(true, kPositionBound))->capture_default_str();
  sub->add_option("--width-m", o->params.width_m, "corridor: its width")->check(nonNegativeNumber(false, kPositionBound))->capture_default_str();
  sub->add_option("--flows", o->params.flows, "merge: number of converging streams")->check(CLI::Range(2, 360))->capture_default_str();
  sub->add_option("--duration-s", o->params.duration_s, "Time limit (0: the workload's, 1.3 x the longest straight-line time + 60 s; flows 600 s)")
      ->check(nonNegativeNumber(false, kDurationBound))->capture_default_str();
  sub->add_option("--conflict-range-m", o->params.conflict_range_m, "Neighbours each aircraft decides about (perfect sensing)")
      ->check(nonNegativeNumber(false, kPositionBound))->capture_default_str();
  sub->add_option("--max-neighbours", o->params.max_neighbours, "At most this many, the nearest (0: no cap)")
      ->check(wholeNumber())
      ->capture_default_str();
  sub->add_option("--right-of-way", o->params.right_of_way,
                  "Right-of-way rule of the strategy (es, es-robust; docs/swarm.md): none, rules-of-the-air or id")
      ->check(CLI::IsMember({"none", "rules-of-the-air", "id"}));
  addStrategyParamOption(sub, o->strategy_params);
  sub->add_option("--threads", o->threads, "Threads over aircraft within a sample (same bytes for any)")
      ->check(threadCount())->capture_default_str();
  sub->add_option("--trace-max-aircraft", o->trace_max_aircraft, "Trace at most this many aircraft (every k-th)")
      ->check(wholeNumber())
      ->capture_default_str();
  sub->add_flag("--force", o->force, "Write into DIR even if it holds another run's outputs");
  sub->footer("Example: deconflict swarm circle --agents 16 --strategy es-robust --out out/circle16");
  sub->callback([o] { swarm(*o); });
}};

}  // namespace
}  // namespace deconflict::app
