// deconflict replay DIR --encounter I [--strategy S] [--out OUT]: rebuilds encounter I of a sweep from (seed, index),
// writes it as a scenario YAML that `deconflict run` loads, re-flies it with the sweep's integration (d_min must
// match the sweep's record exactly; an `--equipage all` encounter is flown again with every aircraft equipped, its
// line the sweep's byte for byte) and flies it once more with the standard simulator (trace.csv, summary.json);
// with --report, writes that run's report.html beside them (linked from the sweep's page).
#include "commands.hpp"
#include "option_checks.hpp"

#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/output_dir.hpp>
#include <deconflict/io/summary.hpp>
#include <deconflict/io/sweep_replay.hpp>
#include <deconflict/io/world.hpp>
#include <deconflict/report/report.hpp>
#include <deconflict/strategies/registry.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace deconflict::app {
namespace {

struct ReplayOptions {
  std::string dir;
  std::uint64_t encounter = 0;
  std::string strategy;
  std::string out;
  bool force = false;
  bool report = false;
};

nlohmann::ordered_json readJson(const std::filesystem::path& p) {
  std::ifstream f(p);
  if (!f) throw std::runtime_error("cannot open " + p.string() + " (is it a sweep output directory?)");
  return nlohmann::ordered_json::parse(f);
}

void replay(const ReplayOptions& o) {
  const std::filesystem::path dir(o.dir);
  io::requireOutputsOf(dir, "deconflict sweep", "replay", io::kReplayWants);
  const auto summary = readJson(dir / "summary.json");
  // The sweep's model (its sensing preset in place of the file's, with --sensing) and its strategy parameters
  // (--right-of-way, the model's strategy_params, --strategy-param's over them): the YAML flies as the sweep flew.
  const eval::SweepSpec spec = io::sweepSpecOfDirectory(dir);
  const std::uint64_t seed = spec.seed;
  const std::string strategy =
      o.strategy.empty() ? summary["strategies"][0].get<std::string>() : o.strategy;
  const std::filesystem::path out =
      o.out.empty() ? dir / ("replay-" + std::to_string(o.encounter) + "-" + strategy) : std::filesystem::path(o.out);
  const encounters::Encounter e = eval::generateSweepEncounter(spec, o.encounter);
  try {
    (void)strategies::makeStrategy(strategy, e.scenario);  // a bad name stops here, before anything is written
  } catch (const std::invalid_argument& bad) {
    throw std::invalid_argument(std::string("--strategy: ") + bad.what());
  }
  io::guardOutputDirectory(out, io::runIdentity(e.scenario.name, strategy), o.force);
  io::createDirectories(out);
  const std::filesystem::path yaml = out / "encounter.yaml";
  io::writeText(yaml, io::encounterScenarioYaml(e, strategy));
  // Re-fly from the file, as `run` would load it, with the sweep's integration.
  const io::LoadedScenario loaded = io::loadScenario(yaml);
  const auto from_file = strategies::makeStrategy(strategy, loaded.scenario);
  const eval::Outcome replayed = eval::flyEncounter(loaded.scenario, *from_file);
  const auto generated = strategies::makeStrategy(strategy, e.scenario);
  const eval::Outcome direct = eval::flyEncounter(e.scenario, *generated);

  std::printf("encounter %llu of seed %llu, strategy %s: wrote %s\n", static_cast<unsigned long long>(o.encounter),
              static_cast<unsigned long long>(seed), strategy.c_str(), yaml.string().c_str());
  const bool every_aircraft = summary.contains("equipage");  // --equipage all: the YAML's flight is the ownship's alone
  std::printf("  d_min %.9f m at %.6f s (sweep integration, from the YAML%s)\n", replayed.d_min_m, replayed.t_d_min_s,
              every_aircraft ? ", the ownship alone equipped" : "");
  bool exact = replayed.d_min_m == direct.d_min_m;
  const std::string line = io::sweepLineOf(dir, o.encounter, strategy);
  if (!line.empty() && !every_aircraft) {
    const double recorded = nlohmann::ordered_json::parse(line)["d_min_m"].get<double>();
    const double rounded = io::round6(replayed.d_min_m);  // as the sweep wrote it
    std::printf("  sweep record: d_min %.6f m -> %s\n", recorded, rounded == recorded ? "reproduced exactly" : "DIFFERS");
    exact = exact && rounded == recorded;
  }
  if (!line.empty() && every_aircraft) {
    // Flown again as the sweep flew it, every aircraft equipped (io::replaySweepLine): its line, byte for byte.
    const io::SweepLineReplay all = io::replaySweepLine(dir, o.encounter, strategy);
    std::printf("  every aircraft equipped (equipage %s): d_min %.6f m, %u of %u equipped pairs lost -> line %s\n",
                summary["equipage"].get<std::string>().c_str(), io::round6(all.record.outcome.d_min_m),
                all.record.equipped_pair_losses, all.record.equipped_pairs,
                all.reproduced() ? "reproduced byte for byte" : "DIFFERS");
    exact = exact && all.reproduced();
  }
  if (line.empty()) {
    std::printf("  (no record of this encounter and strategy in %s)\n", (dir / "encounters.jsonl").string().c_str());
  }
  // The standard simulator (RK4 at the YAML's dt, distances sampled every dt): trace and summary for the report.
  const io::RunOutputs run = io::runScenario(loaded, strategy, out);
  std::printf("  deconflict run (RK4 dt %.3g s, sampled d_min): d_min %.6f m; wrote %s/trace.csv and summary.json\n",
              loaded.scenario.dt_s, run.flown.run.metrics.d_min_m, out.string().c_str());
  if (o.report) {
    report::ReportOptions options;
    options.title = "deconflict replay: encounter " + std::to_string(o.encounter) + " of " + o.dir + ", " + strategy;
    report::writeReport({out}, out / "report.html", options);
    std::printf("  wrote %s\n", (out / "report.html").string().c_str());
  }
  if (!exact) throw std::runtime_error("the replay did not reproduce the sweep's record");
}

const CommandRegistrar reg{61, [](CLI::App& root) {
  auto opts = std::make_shared<ReplayOptions>();
  CLI::App* sub = root.add_subcommand("replay", "Rebuild one encounter of a sweep as a scenario YAML and fly it");
  sub->add_option("dir", opts->dir, "Sweep output directory")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--encounter", opts->encounter, "Encounter index")->required()->check(wholeNumber());
  sub->add_option("--strategy", opts->strategy, "Strategy (default: the sweep's first)");
  sub->add_option("--out", opts->out, "Output directory (default: DIR/replay-<index>-<strategy>)");
  sub->add_flag("--force", opts->force, "Write into the output directory even if it holds another run's outputs");
  sub->add_flag("--report", opts->report, "Also write the flight's report.html into the output directory (the sweep's "
                                          "page links it)");
  sub->footer("Example: deconflict replay out/sweep --encounter 17 --strategy es; then deconflict run "
              "out/sweep/replay-17-es/encounter.yaml");
  sub->callback([opts] { replay(*opts); });
}};

}  // namespace
}  // namespace deconflict::app
