// deconflict degrade --model FILE --encounters N --seed S --strategy a,b --levels perfect,adsb-good,... [--wind-mps W
// --gust-sigma-mps H --gust-sigma-v-mps V --gust-tau-s T --t-phi-s P --t-theta-s Q] --threads T --out DIR
// The same encounters at each sensing level (eval::runDegrade); DIR/degrade.json, degrade.md and degrade.html.
#include "commands.hpp"
#include "option_checks.hpp"
#include "progress_line.hpp"
#include "stop_signal.hpp"

#include <deconflict/eval/degrade.hpp>
#include <deconflict/eval/sweep_summary.hpp>
#include <deconflict/io/degrade.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/output_dir.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/io/world.hpp>
#include <deconflict/report/report.hpp>

#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::app {
namespace {

struct DegradeOptions {
  std::string model;
  std::uint64_t encounters = 1000;
  std::uint64_t seed = 1;
  std::string strategies = "es,es-robust,mvp,clairvoyant";
  std::string levels = "perfect,adsb-good,adsb-poor,radar";
  std::vector<std::string> strategy_params;  // --strategy-param
  std::optional<double> wind_mps, gust_sigma_h_mps, gust_sigma_v_mps, gust_tau_s, t_phi_s, t_theta_s;
  int threads = 1;
  std::string out = "out/degrade";
  bool force = false;
  bool resume = false;
};

void degrade(const DegradeOptions& o) {
  eval::DegradeSpec spec;
  spec.model_file = io::encounterModelFileOrDefault(o.model);
  spec.model = io::loadEncounterModel(spec.model_file);
  spec.seed = o.seed;
  spec.encounters = o.encounters;
  spec.strategies = eval::withReference(io::nameList(o.strategies, "--strategy"));  // none beside them, as in every sweep
  // Every level is a sensing preset; the wind and lag options, when given, replace the model's at every level.
  sim::Wind wind = spec.model.wind;
  if (o.wind_mps) wind.velocity_mps = Vec3(*o.wind_mps, 0.0, 0.0);  // toward +x; the ownship heading is uniform
  if (o.gust_sigma_h_mps) wind.gust_sigma_h_mps = *o.gust_sigma_h_mps;
  if (o.gust_sigma_v_mps) wind.gust_sigma_v_mps = *o.gust_sigma_v_mps;
  if (o.gust_tau_s) wind.gust_correlation_s = *o.gust_tau_s;
  model::FixedWingLimits limits = spec.model.limits;
  if (o.t_phi_s) limits.t_phi_s = *o.t_phi_s;
  if (o.t_theta_s) limits.t_theta_s = *o.t_theta_s;
  for (const std::string& name : io::nameList(o.levels, "--levels"))
    spec.levels.push_back({name, io::sensingPresetOrThrow(name), wind, limits});
  // Bad names and parameters fail before the directory is looked at (runDegrade checks the levels and the sweep
  // again); the parameters are checked against the first level's encounters.
  eval::SweepSpec names;
  names.model = eval::levelModel(spec, 0);
  names.seed = spec.seed;
  names.encounters = spec.encounters;
  names.strategies = spec.strategies;
  spec.strategy_params = names.strategy_params = io::sweepStrategyParams(names, o.strategy_params, "--strategy-param", "--right-of-way");
  eval::checkSweepSpec(names);
  eval::DegradeResult done;
  if (o.resume) done = io::readDegradeProgress(o.out, spec);  // the levels an interrupted run finished
  else io::guardOutputDirectory(o.out, io::toolIdentity("deconflict degrade"), o.force);
  ProgressLine line;  // started afresh as each level ends: each level's own rate and ETA
  const auto progress = [&](std::size_t level, std::uint64_t done, std::uint64_t total) {
    line(done, total, "level " + spec.levels[level].name + ":");
    if (done == total) line = ProgressLine();
  };
  const StopOnSignal stop;
  const eval::DegradeResult result = eval::runDegrade(spec, o.threads, progress, stop.flag(), std::move(done));
  const auto json = io::writeDegrade(spec, result, o.out);
  std::fputs(io::degradeMarkdown(json).c_str(), stdout);
  if (result.levels_done == spec.levels.size()) {
    report::writeDegradeReport(json, std::filesystem::path(o.out) / "degrade.html");
    std::printf("\nwrote %s/{degrade.json,degrade.md,degrade.html}\n", o.out.c_str());
    return;
  }
  // Interrupted: the levels done are written (marked incomplete); the page waits for the whole table.
  std::printf("\nwrote %s/{degrade.json,degrade.md} of the %zu levels done, marked incomplete\n", o.out.c_str(),
              result.levels_done);
  const int signal = StopOnSignal::received();
  throw ExitStatus(128 + (signal != 0 ? signal : SIGINT),
                   std::string("degrade interrupted by ") + (signal == SIGTERM ? "SIGTERM" : "SIGINT") + " after " +
                       std::to_string(result.levels_done) + " of " + std::to_string(spec.levels.size()) +
                       " levels; the same command with --resume flies the others");
}

const CommandRegistrar reg{62, [](CLI::App& root) {
  auto opts = std::make_shared<DegradeOptions>();
  CLI::App* sub = root.add_subcommand("degrade", "The same encounters at each sensing level: loss-of-separation rate "
                                                 "per strategy and level; DIR/degrade.json, .md and .html");
  sub->add_option("--model", opts->model, "Encounter-model YAML (default: scenarios/encounters/default.yaml)")
      ->check(CLI::ExistingFile);
  sub->add_option("--encounters", opts->encounters, "Encounters per level (indices 0..N-1)")
      ->check(wholeNumber(1))
      ->capture_default_str();
  sub->add_option("--seed", opts->seed, "Seed of the encounter stream")->check(wholeNumber())->capture_default_str();
  sub->add_option("--strategy", opts->strategies, "Comma-separated strategy names, each once; none is flown beside "
                                                "them when not named (the reference of the induced losses)")
      ->capture_default_str();
  sub->add_option("--levels", opts->levels,
                  "Comma-separated sensing presets, each once (perfect, adsb-good, adsb-poor, radar)")
      ->capture_default_str();
  sub->add_option("--wind-mps", opts->wind_mps, "Constant wind speed at every level, toward +x (default: the model's)")
      ->check(finiteNumber(kSpeedBound));
  sub->add_option("--gust-sigma-mps", opts->gust_sigma_h_mps, "Horizontal gust sigma, m/s (Gauss-Markov)")
      ->check(nonNegativeNumber(false, kSpeedBound));
  sub->add_option("--gust-sigma-v-mps", opts->gust_sigma_v_mps, "Vertical gust sigma, m/s")
      ->check(nonNegativeNumber(false, kSpeedBound));
  sub->add_option("--gust-tau-s", opts->gust_tau_s, "Gust correlation time, s")
      ->check(nonNegativeNumber(true, kDurationBound));
  sub->add_option("--t-phi-s", opts->t_phi_s, "Bank time constant T_phi, s (default: the model's limits)")
      ->check(nonNegativeNumber(false, kDurationBound));
  sub->add_option("--t-theta-s", opts->t_theta_s, "Elevation time constant T_theta, s")
      ->check(nonNegativeNumber(false, kDurationBound));
  addStrategyParamOption(sub, opts->strategy_params);
  sub->add_option("--threads", opts->threads, "Worker threads (TBB)")->check(threadCount())->capture_default_str();
  sub->add_option("--out", opts->out, "Output directory")->capture_default_str();
  sub->add_flag("--force", opts->force, "Write into DIR even if it holds another run's, sweep's or command's outputs");
  sub->add_flag("--resume", opts->resume,
                "Finish the degrade interrupted in DIR (given the same options): its levels done are kept, the others "
                "flown")
      ->excludes("--force");
  sub->footer("Example: deconflict degrade --encounters 10000 --seed 1 --strategy es,es-robust,mvp,clairvoyant "
              "--levels perfect,adsb-good,adsb-poor,radar --threads 2 --out out/degrade\n"
              "With wind and lag: ... --levels adsb-good,adsb-poor --wind-mps 5 --gust-sigma-mps 1.5 "
              "--gust-sigma-v-mps 1 --gust-tau-s 5 --t-phi-s 0.5\n"
              "Ctrl-C (SIGINT) or SIGTERM stops it with the levels done written, marked incomplete; the same command "
              "with --resume flies the others (the same bytes as an uninterrupted run).");
  sub->callback([opts] { degrade(*opts); });
}};

}  // namespace
}  // namespace deconflict::app
