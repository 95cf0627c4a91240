// deconflict sweep [--model FILE] --encounters N --seed S --strategy es,none --threads T --out DIR [--force]
// deconflict sweep --resume DIR [--threads T]
// Monte Carlo over generated encounters (eval::runSweep) written into DIR as it goes (io::SweepDirectory). Under
// mpirun each rank flies a contiguous slice of the indices and rank 0 gathers and writes everything; the outputs
// depend only on the records in index order, so 1 thread, T threads, K ranks and an interrupted-then-resumed sweep
// give the same bytes. SIGINT or SIGTERM stops it with complete lines and a summary of what was done.
#include "commands.hpp"
#include "option_checks.hpp"
#include "progress_line.hpp"
#include "stop_signal.hpp"
#include "sweep_ranks.hpp"

#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/io/world.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace deconflict::app {
namespace {

struct Options {
  io::SweepOptions sweep;
  int threads = 1;
};

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void sweep(const Options& o) {
  Ranks ranks;
  const auto t0 = Clock::now();
  const std::filesystem::path dir = o.sweep.resume.empty() ? o.sweep.out : o.sweep.resume;
  io::OpenedSweep opened;  // every rank flies with the same settings; rank 0 writes
  ranks.together([&] { opened = io::openSweep(o.sweep, ranks.rank() == 0); });
  // Rank 0 counts its own slice; under MPI the line says so.
  ProgressLine line(ranks.size() > 1 ? "rank 0 of " + std::to_string(ranks.size()) : std::string());
  const eval::SweepProgress progress = [&](std::uint64_t n, std::uint64_t total) { line(n, total); };
  const StopOnSignal stop;
  flySweep(ranks, opened, o.threads, ranks.rank() == 0 ? progress : eval::SweepProgress(), stop.flag());
  if (ranks.rank() != 0) return;
  const auto summary = opened.files->writeSummary();
  const eval::SweepSpec& spec = opened.spec;
  const double wall = secondsSince(t0);
  const bool complete = summary["complete"].get<bool>();

  // An interrupted sweep says so first: its rates are those of the encounters done, not of the sweep asked for.
  if (complete) {
    std::printf("sweep: %llu encounters, seed %llu, model %s\n", static_cast<unsigned long long>(spec.encounters),
                static_cast<unsigned long long>(spec.seed), spec.model_file.c_str());
  } else {
    std::printf("sweep: INTERRUPTED after %s of %llu encounters (the rates below are of the %s done), seed %llu, "
                "model %s\n",
                summary["encounters_done"].dump().c_str(), static_cast<unsigned long long>(spec.encounters),
                summary["encounters_done"].dump().c_str(), static_cast<unsigned long long>(spec.seed),
                spec.model_file.c_str());
  }
  if (const std::string world = io::worldNote(summary); !world.empty()) std::printf("  %s\n", world.c_str());
  std::printf("  %-12s %-12s %-28s %-28s\n", "strategy", "provenance", "loss of separation [95%]", "near collision [95%]");
  for (const auto& s : summary["per_strategy"]) {
    std::printf("  %-12s %-12s %-28s %-28s\n", s["strategy"].get<std::string>().c_str(),
                s["provenance"].get<std::string>().c_str(), io::percentCell(s["loss_of_separation"], "%").c_str(),
                io::percentCell(s["near_collision"], "%").c_str());
  }
  std::printf("  wall time %s with %d thread(s) x %d rank(s); wrote %s/{encounters.jsonl,summary.json,summary.md}\n",
              durationText(wall).c_str(), o.threads, ranks.size(), dir.string().c_str());
  if (!complete) {
    const int signal = StopOnSignal::received();
    throw ExitStatus(128 + (signal != 0 ? signal : SIGINT),
                     std::string("sweep interrupted by ") + (signal == SIGTERM ? "SIGTERM" : "SIGINT") + " after " +
                         summary["encounters_done"].dump() + " of " + summary["encounters"].dump() +
                         " encounters; `deconflict sweep --resume " + dir.string() + "` finishes it");
  }
}

const CommandRegistrar reg{60, [](CLI::App& root) {
  auto opts = std::make_shared<Options>();
  io::SweepOptions& o = opts->sweep;
  CLI::App* sub = root.add_subcommand("sweep", "Monte Carlo over generated encounters; write DIR/encounters.jsonl, "
                                               "DIR/summary.json and DIR/summary.md");
  sub->add_option("--model", o.model, "Encounter-model YAML (default: scenarios/encounters/default.yaml)")
      ->check(CLI::ExistingFile);
  sub->add_option("--encounters", o.encounters, "Number of encounters (indices 0..N-1)")
      ->check(wholeNumber(1))
      ->capture_default_str();
  sub->add_option("--seed", o.seed, "Seed of the encounter stream")->check(wholeNumber())->capture_default_str();
  sub->add_option("--strategy", o.strategy, "Comma-separated strategy names, each once; none is flown beside them "
                                           "when not named (the reference of the induced losses)")
      ->capture_default_str();
  sub->add_option("--threads", opts->threads, "Worker threads (TBB)")->check(threadCount())->capture_default_str();
  sub->add_option("--out", o.out, "Output directory")->capture_default_str();
  sub->add_option("--sensing", o.sensing,
                  "Sensing preset replacing the model's sensing: block (perfect, adsb-good, adsb-poor, radar)");
  sub->add_option("--equipage", o.equipage,
                  "Who flies the strategy: own (the ownship alone, default), all (every intruder too, its plan its "
                  "scripted motion), own,all (all, with own flown on the same encounters for the table of both)")
      ->check(CLI::IsMember({"own", "all", "own,all"}))
      ->capture_default_str();
  sub->add_option("--right-of-way", o.right_of_way,
                  "Right-of-way rule of es and es-robust (docs/swarm.md): none, rules-of-the-air or id; not given: "
                  "their default")
      ->check(CLI::IsMember({"none", "rules-of-the-air", "id"}));
  addStrategyParamOption(sub, o.strategy_params);
  sub->add_option("--resume", o.resume,
                  "Finish the interrupted sweep in DIR with its own settings (other options may be left out; given, "
                  "they must agree)")
      ->check(CLI::ExistingDirectory);
  sub->add_flag("--force", o.force, "Write into DIR even if it holds another run's or sweep's outputs");
  sub->footer("Example: deconflict sweep --model scenarios/encounters/default.yaml --encounters 1000 --seed 1 "
              "--strategy es,none,clairvoyant --threads 2 --out out/sweep\n"
              "Under MPI: mpirun -np 2 deconflict sweep ... splits the indices across ranks; same bytes.\n"
              "Ctrl-C (SIGINT) or SIGTERM stops it with complete lines and a summary marked incomplete; "
              "deconflict sweep --resume out/sweep finishes it with the bytes of an uninterrupted sweep.");
  sub->callback([opts, sub] {
    opts->sweep.given_model = sub->count("--model") > 0;
    opts->sweep.given_encounters = sub->count("--encounters") > 0;
    opts->sweep.given_seed = sub->count("--seed") > 0;
    opts->sweep.given_strategy = sub->count("--strategy") > 0;
    opts->sweep.given_out = sub->count("--out") > 0;
    opts->sweep.given_equipage = sub->count("--equipage") > 0;
    sweep(*opts);
  });
}};

}  // namespace
}  // namespace deconflict::app
