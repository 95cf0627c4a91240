// deconflict sweep [--model FILE] --encounters N --seed S --strategy es,none --threads T --out DIR [--force]
// deconflict sweep --resume DIR [--threads T]
// Monte Carlo over generated encounters (eval::runSweep) written into DIR as it goes (io::SweepDirectory). Under
// mpirun each rank flies a contiguous slice of the indices and rank 0 gathers and writes everything; the outputs
// depend only on the records in index order, so 1 thread, T threads, K ranks and an interrupted-then-resumed sweep
// give the same bytes. SIGINT or SIGTERM stops it with complete lines and a summary of what was done.
#include "commands.hpp"
#include "mpi_ranks.hpp"
#include "stop_signal.hpp"

#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/output_dir.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/io/world.hpp>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace deconflict::app {
namespace {

struct SweepOptions {
  std::string model;
  std::uint64_t encounters = 1000;
  std::uint64_t seed = 1;
  std::string strategy = "es,none";
  int threads = 1;
  std::string out = "out/sweep";
  std::string sensing;  // a preset replacing the model's sensing; empty: the model's
  std::string resume;
  bool force = false;
  // Which options the command line gave (a resumed sweep refuses those that disagree with its directory).
  bool given_model = false, given_encounters = false, given_seed = false, given_strategy = false, given_out = false;
};

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string duration(double s) {
  char buf[32];
  if (s >= 60.0) std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60.0), static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%.1fs", s);
  return buf;
}

// A resumed sweep flies with its directory's settings; an option given on the command line must agree with them.
void requireAgreement(const SweepOptions& o, const eval::SweepSpec& spec) {
  const auto disagree = [&](const std::string& option, const std::string& value, const std::string& recorded) {
    throw std::runtime_error("sweep --resume " + o.resume + ": " + option + " " + value + " disagrees with the sweep's " +
                             recorded + " (options may be left out: the directory has them)");
  };
  if (o.given_encounters && o.encounters != spec.encounters)
    disagree("--encounters", std::to_string(o.encounters), std::to_string(spec.encounters));
  if (o.given_seed && o.seed != spec.seed) disagree("--seed", std::to_string(o.seed), std::to_string(spec.seed));
  if (o.given_strategy && splitList(o.strategy) != spec.strategies) {
    std::string recorded;
    for (const auto& s : spec.strategies) recorded += (recorded.empty() ? "" : ",") + s;
    disagree("--strategy", o.strategy, recorded);
  }
  if (o.given_model && io::encounterModelJson(io::loadEncounterModel(o.model)) != io::encounterModelJson(spec.model))
    disagree("--model", o.model, "model (" + o.resume + "/encounter_model.yaml)");
  if (!o.sensing.empty() && o.sensing != spec.sensing_override)
    disagree("--sensing", o.sensing,
             "sensing (" + (spec.sensing_override.empty() ? "the model's" : spec.sensing_override) + ")");
  if (o.given_out && std::filesystem::weakly_canonical(o.out) != std::filesystem::weakly_canonical(o.resume))
    disagree("--out", o.out, "directory");
}

eval::SweepSpec specOf(const SweepOptions& o) {
  eval::SweepSpec spec;
  spec.model_file = o.model.empty() ? io::findScenarioFile("encounters/default.yaml").string() : o.model;
  if (spec.model_file.empty())
    throw std::runtime_error("scenarios/encounters/default.yaml not found above the current directory or the "
                             "executable; pass --model");
  spec.model = io::loadEncounterModel(spec.model_file);
  if (!o.sensing.empty()) {
    spec.model.sensing = io::sensingPresetOrThrow(o.sensing);
    spec.model.validate();
    spec.sensing_override = o.sensing;
  }
  spec.seed = o.seed;
  spec.encounters = o.encounters;
  spec.strategies = splitList(o.strategy);
  return spec;
}

void sweep(const SweepOptions& o) {
  Ranks ranks;
  const auto t0 = Clock::now();
  const std::filesystem::path dir = o.resume.empty() ? o.out : o.resume;
  eval::SweepSpec spec;
  std::uint64_t done = 0;                // encounters already in the directory (a resumed sweep's)
  std::optional<io::SweepDirectory> files;  // rank 0's
  std::string error;
  try {
    if (!o.resume.empty()) {
      io::SweepCheckpoint checkpoint = io::SweepDirectory::read(dir);  // every rank flies with the same settings
      requireAgreement(o, checkpoint.spec);
      spec = std::move(checkpoint.spec);
      done = checkpoint.done;
      if (ranks.rank() == 0) files = io::SweepDirectory::resume(dir);
    } else {
      spec = specOf(o);
      eval::checkSweepSpec(spec);  // a bad strategy name fails before the directory is touched
      if (ranks.rank() == 0) {
        io::guardOutputDirectory(dir, io::sweepIdentity(io::sweepSettingsJson(spec)), o.force);
        files = io::SweepDirectory::create(spec, dir);
      }
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (ranks.anyFailed(!error.empty())) throw std::runtime_error(error.empty() ? "another rank failed" : error);

  const StopOnSignal stop;
  const std::uint64_t first = done + ranks.first(spec.encounters - done);
  const std::uint64_t last = done + ranks.last(spec.encounters - done);
  eval::SweepSlice slice;
  try {
    const bool show = ranks.rank() == 0 && isatty(STDERR_FILENO);
    auto progress = [&](std::uint64_t n, std::uint64_t total) {
      const double rate = static_cast<double>(n) / secondsSince(t0);
      std::fprintf(stderr, "\r  %llu/%llu encounters (rank 0), %.0f/s, ETA %s   ", static_cast<unsigned long long>(n),
                   static_cast<unsigned long long>(total), rate,
                   duration(static_cast<double>(total - n) / rate).c_str());
      if (n == total) std::fprintf(stderr, "\n");
    };
    eval::SweepControl control{.stop = stop.flag(), .commit = {}};
    // One process writes each block as it is done; ranks gather at the end, and rank 0 writes then.
    if (ranks.size() == 1) {
      control.commit = [&](std::uint64_t, std::uint64_t to, std::span<const eval::SweepRecord> records,
                           const std::string& text) { files->append(to, records, text); };
    }
    slice = eval::runSweep(spec, first, last, o.threads, io::encounterJsonLines(spec),
                           show ? eval::SweepProgress(progress) : eval::SweepProgress(), control);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (ranks.anyFailed(!error.empty())) throw std::runtime_error(error.empty() ? "another rank failed" : error);

  if (ranks.size() > 1) {
    // Each rank flew a prefix of its slice (all of it unless stopped); what is written is the part of their
    // concatenation that is a prefix of the whole range: after a rank that stopped early, the later ranks' work is
    // dropped (and flown again on resume).
    const std::vector<std::uint64_t> extents =
        ranks.gather(std::vector<std::uint64_t>{first, first + slice.done, last, slice.text.size()});
    const std::vector<eval::SweepRecord> records = ranks.gather(slice.records);
    const std::string text = ranks.gather(slice.text);
    if (ranks.rank() == 0) {
      std::uint64_t to = done;
      std::size_t n_records = 0, n_text = 0;
      for (std::size_t r = 0; r + 3 < extents.size(); r += 4) {
        if (extents[r] != to) break;
        to = extents[r + 1];
        n_records += (extents[r + 1] - extents[r]) * spec.strategies.size();
        n_text += extents[r + 3];
        if (extents[r + 1] != extents[r + 2]) break;
      }
      files->append(to, std::span<const eval::SweepRecord>(records).first(n_records), text.substr(0, n_text));
    }
  }
  if (ranks.rank() != 0) return;
  const auto summary = files->writeSummary();
  const double wall = secondsSince(t0);

  std::printf("sweep: %llu encounters, seed %llu, model %s\n", static_cast<unsigned long long>(spec.encounters),
              static_cast<unsigned long long>(spec.seed), spec.model_file.c_str());
  if (const std::string world = io::worldNote(summary); !world.empty()) std::printf("  %s\n", world.c_str());
  std::printf("  %-12s %-12s %-28s %-28s\n", "strategy", "provenance", "loss of separation [95%]", "near collision [95%]");
  for (const auto& s : summary["per_strategy"]) {
    std::printf("  %-12s %-12s %-28s %-28s\n", s["strategy"].get<std::string>().c_str(),
                s["provenance"].get<std::string>().c_str(), io::percentCell(s["loss_of_separation"], "%").c_str(),
                io::percentCell(s["near_collision"], "%").c_str());
  }
  std::printf("  wall time %s (%.2f s) with %d thread(s) x %d rank(s); wrote %s/{encounters.jsonl,summary.json,summary.md}\n",
              duration(wall).c_str(), wall, o.threads, ranks.size(), dir.string().c_str());
  if (!summary["complete"].get<bool>()) {
    const int signal = StopOnSignal::received();
    throw ExitStatus(128 + (signal != 0 ? signal : SIGINT),
                     std::string("sweep interrupted by ") + (signal == SIGTERM ? "SIGTERM" : "SIGINT") + " after " +
                         summary["encounters_done"].dump() + " of " + summary["encounters"].dump() +
                         " encounters; `deconflict sweep --resume " + dir.string() + "` finishes it");
  }
}

const CommandRegistrar reg{60, [](CLI::App& root) {
  auto opts = std::make_shared<SweepOptions>();
  CLI::App* sub = root.add_subcommand("sweep", "Monte Carlo over generated encounters; write DIR/encounters.jsonl, "
                                               "DIR/summary.json and DIR/summary.md");
  sub->add_option("--model", opts->model, "Encounter-model YAML (default: scenarios/encounters/default.yaml)")
      ->check(CLI::ExistingFile);
  sub->add_option("--encounters", opts->encounters, "Number of encounters (indices 0..N-1)")->capture_default_str();
  sub->add_option("--seed", opts->seed, "Seed of the encounter stream")->capture_default_str();
  sub->add_option("--strategy", opts->strategy, "Comma-separated strategy names")->capture_default_str();
  sub->add_option("--threads", opts->threads, "Worker threads (TBB)")->capture_default_str();
  sub->add_option("--out", opts->out, "Output directory")->capture_default_str();
  sub->add_option("--sensing", opts->sensing,
                  "Sensing preset replacing the model's sensing: block (perfect, adsb-good, adsb-poor, radar)");
  sub->add_option("--resume", opts->resume,
                  "Finish the interrupted sweep in DIR with its own settings (other options may be left out; given, "
                  "they must agree)")
      ->check(CLI::ExistingDirectory);
  sub->add_flag("--force", opts->force, "Write into DIR even if it holds another run's or sweep's outputs");
  sub->footer("Example: deconflict sweep --model scenarios/encounters/default.yaml --encounters 1000 --seed 1 "
              "--strategy es,none,clairvoyant --threads 2 --out out/sweep\n"
              "Under MPI: mpirun -np 2 deconflict sweep ... splits the indices across ranks; same bytes.\n"
              "Ctrl-C (SIGINT) or SIGTERM stops it with complete lines and a summary marked incomplete; "
              "deconflict sweep --resume out/sweep finishes it with the bytes of an uninterrupted sweep.");
  sub->callback([opts, sub] {
    opts->given_model = sub->count("--model") > 0;
    opts->given_encounters = sub->count("--encounters") > 0;
    opts->given_seed = sub->count("--seed") > 0;
    opts->given_strategy = sub->count("--strategy") > 0;
    opts->given_out = sub->count("--out") > 0;
    sweep(*opts);
  });
}};

}  // namespace
}  // namespace deconflict::app
