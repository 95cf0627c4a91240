// deconflict sweep [--model FILE] --encounters N --seed S --strategy es,none --threads T --out DIR
// Monte Carlo over generated encounters (eval::runSweep). Under mpirun each rank flies a contiguous slice of the
// indices and rank 0 gathers and writes everything; the outputs depend only on the records in index order, so
// 1 thread, T threads and K ranks give the same bytes.
#include "commands.hpp"
#include "mpi_ranks.hpp"

#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/io/world.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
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

std::string percent(const nlohmann::ordered_json& r) {
  if (r["rate"].is_null()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f%% [%.2f, %.2f]", 100.0 * r["rate"].get<double>(),
                100.0 * r["wilson95"][0].get<double>(), 100.0 * r["wilson95"][1].get<double>());
  return buf;
}

void sweep(const SweepOptions& o) {
  Ranks ranks;
  const auto t0 = Clock::now();
  eval::SweepSpec spec;
  eval::SweepSlice slice;
  std::string error;
  try {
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
    const std::uint64_t first = ranks.first(o.encounters), last = ranks.last(o.encounters);
    const bool show = ranks.rank() == 0 && isatty(STDERR_FILENO);
    auto progress = [&](std::uint64_t done, std::uint64_t total) {
      const double rate = static_cast<double>(done) / secondsSince(t0);
      std::fprintf(stderr, "\r  %llu/%llu encounters (rank 0), %.0f/s, ETA %s   ",
                   static_cast<unsigned long long>(done), static_cast<unsigned long long>(total), rate,
                   duration(static_cast<double>(total - done) / rate).c_str());
      if (done == total) std::fprintf(stderr, "\n");
    };
    slice = eval::runSweep(spec, first, last, o.threads, io::encounterJsonLines(spec),
                           show ? eval::SweepProgress(progress) : eval::SweepProgress());
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (ranks.anyFailed(!error.empty())) throw std::runtime_error(error.empty() ? "another rank failed" : error);

  const std::vector<eval::SweepRecord> records = ranks.gather(slice.records);
  const std::string jsonl = ranks.gather(slice.text);
  if (ranks.rank() != 0) return;
  const auto summary = io::writeSweep(spec, records, jsonl, o.out);
  const double wall = secondsSince(t0);

  std::printf("sweep: %llu encounters, seed %llu, model %s\n", static_cast<unsigned long long>(o.encounters),
              static_cast<unsigned long long>(o.seed), spec.model_file.c_str());
  if (const std::string world = io::worldNote(summary); !world.empty()) std::printf("  %s\n", world.c_str());
  std::printf("  %-12s %-12s %-28s %-28s\n", "strategy", "provenance", "loss of separation [95%]", "near collision [95%]");
  for (const auto& s : summary["per_strategy"]) {
    std::printf("  %-12s %-12s %-28s %-28s\n", s["strategy"].get<std::string>().c_str(),
                s["provenance"].get<std::string>().c_str(), percent(s["loss_of_separation"]).c_str(),
                percent(s["near_collision"]).c_str());
  }
  std::printf("  wall time %s (%.2f s) with %d thread(s) x %d rank(s); wrote %s/{encounters.jsonl,summary.json,summary.md}\n",
              duration(wall).c_str(), wall, o.threads, ranks.size(), o.out.c_str());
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
  sub->footer("Example: deconflict sweep --model scenarios/encounters/default.yaml --encounters 1000 --seed 1 "
              "--strategy es,none,clairvoyant --threads 2 --out out/sweep\n"
              "Under MPI: mpirun -np 2 deconflict sweep ... splits the indices across ranks; same bytes.");
  sub->callback([opts] { sweep(*opts); });
}};

}  // namespace
}  // namespace deconflict::app
