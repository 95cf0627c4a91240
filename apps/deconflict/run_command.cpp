// deconflict run SCENARIO.yaml|FILE.daa [--strategy NAME] [--out DIR]: one scenario, trace and summary written.
#include "commands.hpp"
#include "option_checks.hpp"

#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/daa.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/output_dir.hpp>
#include <deconflict/io/strategy_params.hpp>
#include <deconflict/io/summary.hpp>
#include <deconflict/io/traffic.hpp>
#include <deconflict/report/report.hpp>

#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace deconflict::app {
namespace {

struct RunOptions {
  std::string scenario;
  std::string strategy;
  std::string out;
  std::string integration = "fixed";
  bool report = false;
  io::DaaRunOptions daa;  // for a .daa file: --settings, --r-safe-m, --c-r
  bool force = false;
  bool bands = false;  // --bands: also DIR/bands.csv
  std::vector<std::string> strategy_params;  // --strategy-param, over the file's strategy_params
};

// A value with its unit, or a word for a null one ("recovery start none", not "recovery start - s").
std::string withUnit(const nlohmann::ordered_json& value, const char* unit, const char* null_word = "none") {
  return value.is_null() ? std::string(null_word) : io::tableCell(value, 2) + " " + unit;
}

void run(const RunOptions& o) {
  io::LoadedScenario loaded = io::loadRunFile(o.scenario, o.daa);  // a bad file stops here, nothing written
  eval::overlayStrategyParams(loaded.scenario.strategy_params,
                              io::readStrategyParamOptions(o.strategy_params, "--strategy-param", loaded.scenario));
  for (const std::string& w : loaded.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  // An aircraft: list's one equipped aircraft may name its own strategy; --strategy goes over both.
  std::string own_strategy;
  for (const sim::AircraftSpec& a : loaded.scenario.aircraft)
    if (!a.scripted && own_strategy.empty()) own_strategy = a.strategy;
  const std::string strategy = !o.strategy.empty() ? o.strategy
                               : loaded.scenario.equippedCount() == 1 && !own_strategy.empty() ? own_strategy
                                                                                                : loaded.strategy;
  const std::string out = o.out.empty() ? "out/" + loaded.scenario.name : o.out;
  if (o.bands && loaded.scenario.equippedCount() > 1)
    throw std::runtime_error("--bands: bands are computed for one equipped ownship; this scenario has several");
  io::guardOutputDirectory(out, io::runIdentity(loaded.scenario.name, strategy), o.force);
  const std::optional<sim::IntegrationPolicy> policy =
      o.integration == "sweep" ? std::optional(eval::sweepPolicy(loaded.scenario)) : std::nullopt;
  if (loaded.scenario.equippedCount() > 1) {
    // Several equipped aircraft: the traffic engine, its summary, pairs and trace (docs/swarm.md).
    io::TrafficRunOptions options;
    options.flight.strategy = strategy;
    const eval::TrafficSummary t =
        io::runTraffic(loaded, out, policy ? *policy : loaded.scenario.fixedStepPolicy(), options);
    std::printf("scenario %s: %zu aircraft (%zu equipped), strategy %s\n", loaded.scenario.name.c_str(), t.aircraft,
                t.equipped, strategy.c_str());
    std::printf("  min separation %s m, losses of separation %zu pairs, near collisions %zu, arrived %zu of %zu\n",
                io::tableCell(io::roundedJson(t.min_separation_m), 2).c_str(), t.los_pairs, t.nmac_pairs, t.arrived,
                t.arrived + t.not_arrived);
    std::printf("  wrote %s/summary.json, pairs.csv and trace.csv\n", out.c_str());
    return;
  }
  const io::RunOutputs r = io::runScenario(loaded, strategy, out, policy, o.bands);
  const auto& s = r.summary;
  std::printf("scenario %s, strategy %s (%s)\n", loaded.scenario.name.c_str(), strategy.c_str(),
              s["strategy_provenance"].get<std::string>().c_str());
  std::printf("  integration: %s\n", s["integration"].get<std::string>().c_str());
  std::printf("  r_safe %s m, A_t %s m\n", io::tableCell(s["r_safe_m"], 2).c_str(), io::tableCell(s["alert_threshold_m"], 2).c_str());
  if (loaded.scenario.intruders.empty()) {
    std::printf("  no intruder: the plan flown alone (d_min, t_d_min_s and d_min_intruder null in summary.json)\n");
  } else {
    std::printf("  d_min %s at %s (d_min - r_safe %s), loss of separation: %s\n", withUnit(s["d_min_m"], "m").c_str(),
                withUnit(s["t_d_min_s"], "s").c_str(), withUnit(s["d_min_minus_r_safe_m"], "m").c_str(),
                s["loss_of_separation"].get<bool>() ? "YES" : "no");
    std::printf("  without avoidance: d_min %s\n", withUnit(s["no_avoidance_d_min_m"], "m").c_str());
    // A cylinder or do365: the loss above is against it (its least well-clear ratio below 1), not r_safe.
    if (const auto& w = s["well_clear"]; w.contains("ratio_min")) {
      std::printf("  well clear (%s): least ratio %s at %s, without avoidance %s; NMAC: %s\n",
                  w["volume"].get<std::string>().c_str(), io::tableCell(w["ratio_min"], 3).c_str(),
                  withUnit(w["t_ratio_min_s"], "s").c_str(), io::tableCell(w["no_avoidance_ratio_min"], 3).c_str(),
                  w["nmac"]["nmac"].get<bool>() ? "YES" : "no");
    }
  }
  std::printf("  commands within limits: %s\n", s["commands_within_limits"].get<bool>() ? "yes" : "NO");
  int k = 0;
  for (const auto& e : s["episodes"]) {
    std::printf("  episode %d: start %s, recovery start %s, end %s, avoidance %s, recovery %s, d_min %s\n", ++k,
                withUnit(e["start_s"], "s").c_str(), withUnit(e["recovery_start_s"], "s").c_str(),
                withUnit(e["end_s"], "s", "none (still open at the end)").c_str(),
                withUnit(e["avoidance_duration_s"], "s").c_str(), withUnit(e["recovery_duration_s"], "s").c_str(),
                withUnit(e["d_min_m"], "m").c_str());
  }
  std::printf("  wrote %s/trace.csv and %s/summary.json\n", out.c_str(), out.c_str());
  if (o.bands) std::printf("  wrote %s/bands.csv\n", out.c_str());
  if (o.report) {
    report::ReportOptions options;
    options.title = "deconflict: " + loaded.scenario.name + " (" + strategy + ")";
    report::writeReport({out}, std::filesystem::path(out) / "report.html", options);
    std::printf("  wrote %s/report.html\n", out.c_str());
  }
}

const CommandRegistrar reg{10, [](CLI::App& root) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* sub = root.add_subcommand("run", "Fly one scenario; write DIR/trace.csv and DIR/summary.json");
  sub->add_option("scenario", opts->scenario, "Scenario YAML file, or a DAIDALUS .daa encounter (docs/interop.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--strategy", opts->strategy, "Strategy name (default: the scenario's, else es)");
  sub->add_option("--out", opts->out, "Output directory (default: out/<scenario name>)");
  sub->add_option("--integration", opts->integration,
                  "fixed: RK4 at the scenario's dt_s, every step traced (default); sweep: the sweep's integration "
                  "(a few RK4 steps per t_sam, samples traced), which reproduces a sweep line exactly")
      ->check(CLI::IsMember({"fixed", "sweep"}))
      ->capture_default_str();
  sub->add_flag("--report", opts->report, "Also write DIR/report.html, the interactive report of the run");
  sub->add_flag("--bands", opts->bands,
                "Also write DIR/bands.csv: the track, speed, vertical-speed and altitude bands of every decision, "
                "instantaneous and kinematic (docs/design.md section 4.12)");
  sub->add_flag("--force", opts->force, "Write into DIR even if it holds another run's or sweep's outputs");
  addStrategyParamOption(sub, opts->strategy_params);
  sub->add_option("--r-safe-m", opts->daa.r_safe_m, ".daa only: the safety radius (default 556 m)")
      ->check(nonNegativeNumber(true, kSafetyRadiusBound));
  sub->add_option("--c-r", opts->daa.c_r, ".daa only: the alert threshold's c_r (default 0.01)")
      ->check(nonNegativeNumber(false, kAlertFactorBound));
  sub->add_option("--settings", opts->daa.settings,
                  ".daa only: a YAML of what the file does not hold (avoidance, limits, t_sam_s, dt_s, "
                  "strategy_params), as a scenario names them, or a DAIDALUS .conf (keys that map are read, the "
                  "others listed in a warning); --r-safe-m and --c-r go over it")
      ->check(CLI::ExistingFile);
  sub->add_option("--ownship", opts->daa.ownship, ".daa only: the aircraft that is the ownship (default: the first)");
  sub->add_option("--duration-s", opts->daa.duration_s,
                  ".daa only: fly this long (default: the file's span); past the last record the recorded traffic "
                  "goes on along its last state")
      ->check(nonNegativeNumber(true, kDurationBound));
  sub->add_flag("--replay-ownship", opts->daa.replay_ownship,
                ".daa only: the ownship flies its recorded track whatever the strategy commands (with --strategy "
                "none, d_min is the recorded encounter's)");
  sub->footer("Examples: deconflict run scenarios/paper/case1.yaml --out out/case1 --report\n"
              "          deconflict run scenarios/daa/head_on.daa --r-safe-m 500 --strategy es --out out/head_on");
  sub->callback([opts] { run(*opts); });
}};

}  // namespace
}  // namespace deconflict::app
