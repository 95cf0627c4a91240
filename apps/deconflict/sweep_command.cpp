// deconflict sweep --model FILE --encounters N --seed S --strategy es,none --threads T --out DIR
// Monte Carlo over generated encounters. Threads through TBB; under mpirun the encounter indices are split into
// contiguous slices across ranks and gathered on rank 0, which writes everything. The outputs depend only on
// the records in index order, so 1 thread, T threads and K ranks give the same bytes.
#include "commands.hpp"

#include <deconflict/encounter_model.hpp>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#if DECONFLICT_HAVE_MPI
#include <mpi.h>
#endif

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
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
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

#if DECONFLICT_HAVE_MPI
// Under mpirun (OpenMPI, or any PMI launcher) the rank environment is set; started by hand the binary never
// touches MPI, so it runs on machines and in containers where MPI singleton start-up would fail or hang.
bool launchedByMpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}
#endif

class Ranks {
 public:
  Ranks() {
#if DECONFLICT_HAVE_MPI
    if (launchedByMpi()) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
      active_ = true;
    }
#endif
  }
  ~Ranks() {
#if DECONFLICT_HAVE_MPI
    if (active_) MPI_Finalize();
#endif
  }
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Concatenates every rank's bytes on rank 0, in rank order. Other ranks get an empty string.
  std::string gather(const std::string& mine) const {
    if (!active_ || size_ == 1) return mine;
#if DECONFLICT_HAVE_MPI
    // Sizes first, then the bytes in chunks below INT_MAX (MPI counts are int).
    const unsigned long long n = mine.size();
    std::vector<unsigned long long> sizes(static_cast<std::size_t>(size_));
    MPI_Gather(&n, 1, MPI_UNSIGNED_LONG_LONG, sizes.data(), 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    constexpr std::size_t kChunk = 1u << 30;
    if (rank_ != 0) {
      for (std::size_t off = 0; off < mine.size(); off += kChunk) {
        const int len = static_cast<int>(std::min(kChunk, mine.size() - off));
        MPI_Send(mine.data() + off, len, MPI_CHAR, 0, 7, MPI_COMM_WORLD);
      }
      return {};
    }
    std::string all = mine;
    for (int r = 1; r < size_; ++r) {
      std::string part(sizes[static_cast<std::size_t>(r)], '\0');
      for (std::size_t off = 0; off < part.size(); off += kChunk) {
        const int len = static_cast<int>(std::min(kChunk, part.size() - off));
        MPI_Recv(part.data() + off, len, MPI_CHAR, r, 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      }
      all += part;
    }
    return all;
#else
    return mine;
#endif
  }

  /// Every rank learns whether any rank failed (so none waits forever in a gather).
  bool anyFailed(bool failed) const {
#if DECONFLICT_HAVE_MPI
    if (active_ && size_ > 1) {
      int mine = failed ? 1 : 0, any = 0;
      MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      return any != 0;
    }
#endif
    return failed;
  }

 private:
  int rank_ = 0;
  int size_ = 1;
  bool active_ = false;
};

std::string recordBytes(const std::vector<io::SweepRecord>& records) {
  std::string b(records.size() * sizeof(io::SweepRecord), '\0');
  if (!records.empty()) std::memcpy(b.data(), records.data(), b.size());
  return b;
}

std::vector<io::SweepRecord> recordsFrom(const std::string& b) {
  std::vector<io::SweepRecord> r(b.size() / sizeof(io::SweepRecord));
  if (!r.empty()) std::memcpy(r.data(), b.data(), r.size() * sizeof(io::SweepRecord));
  return r;
}


std::string duration(double s) {
  char buf[32];
  if (s >= 60.0) {
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60.0), static_cast<int>(s) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  }
  return buf;
}

void sweep(const SweepOptions& o) {
  static_assert(std::is_trivially_copyable_v<io::SweepRecord>, "records travel between ranks as bytes");
  Ranks ranks;
  const auto t0 = std::chrono::steady_clock::now();
  bool failed = false;
  std::string error;
  std::vector<io::SweepRecord> records;
  std::string jsonl;
  io::SweepSpec spec;
  try {
    spec.model_file = o.model;
    spec.model = io::loadEncounterModel(o.model);
    spec.seed = o.seed;
    spec.encounters = o.encounters;
    spec.strategies = splitList(o.strategy);
    if (spec.strategies.empty()) throw std::invalid_argument("--strategy: no strategy named");
    if (o.encounters < 1) throw std::invalid_argument("--encounters must be >= 1");
    if (o.threads < 1) throw std::invalid_argument("--threads must be >= 1, got " + std::to_string(o.threads));
    {
      // Unknown names fail here, before any encounter is flown.
      const encounters::Encounter e = encounters::generateEncounter(spec.model, spec.seed, 0);
      for (const auto& s : spec.strategies) (void)io::makeSweepStrategy(s, e.scenario);
    }

    const std::uint64_t n = o.encounters;
    const auto r = static_cast<std::uint64_t>(ranks.rank());
    const auto k = static_cast<std::uint64_t>(ranks.size());
    const std::uint64_t first = n / k * r + std::min(r, n % k);
    const std::uint64_t last = first + n / k + (r < n % k ? 1 : 0);

    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(o.threads));
    const bool progress = ranks.rank() == 0 && isatty(STDERR_FILENO);
    constexpr std::uint64_t kChunk = 1024;  // encounters between progress reports; results kept in index order
    std::vector<std::vector<io::SweepRecord>> slot_records(kChunk);
    std::vector<std::string> slot_jsonl(kChunk);
    for (std::uint64_t c0 = first; c0 < last; c0 += kChunk) {
      const std::uint64_t c1 = std::min(last, c0 + kChunk);
      tbb::parallel_for(tbb::blocked_range<std::uint64_t>(c0, c1, 4), [&](const tbb::blocked_range<std::uint64_t>& br) {
        for (std::uint64_t i = br.begin(); i != br.end(); ++i) {
          auto& rec = slot_records[i - c0];
          auto& js = slot_jsonl[i - c0];
          rec.clear();
          js.clear();
          io::sweepEncounter(spec.model, spec.seed, i, spec.strategies, rec, js);
        }
      });
      for (std::uint64_t i = c0; i < c1; ++i) {
        records.insert(records.end(), slot_records[i - c0].begin(), slot_records[i - c0].end());
        jsonl += slot_jsonl[i - c0];
      }
      if (progress) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double done = static_cast<double>(c1 - first);
        const double rate = done / el;
        std::fprintf(stderr, "\r  %llu/%llu encounters (rank 0), %.0f/s, ETA %s   ", static_cast<unsigned long long>(c1 - first),
                     static_cast<unsigned long long>(last - first), rate,
                     duration(static_cast<double>(last - c1) / rate).c_str());
      }
    }
    if (progress) std::fprintf(stderr, "\n");
  } catch (const std::exception& e) {
    failed = true;
    error = e.what();
  }
  if (ranks.anyFailed(failed)) {
    if (failed) throw std::runtime_error(error);
    throw std::runtime_error("another rank failed");
  }

  const std::string all_records = ranks.gather(recordBytes(records));
  const std::string all_jsonl = ranks.gather(jsonl);
  if (ranks.rank() != 0) return;
  const std::vector<io::SweepRecord> all = recordsFrom(all_records);
  const auto summary = io::sweepSummaryJson(spec, all);
  const std::filesystem::path out(o.out);
  std::filesystem::create_directories(out);
  io::writeText(out / "encounters.jsonl", all_jsonl);
  io::writeText(out / "summary.json", io::dumpJson(summary));
  io::writeText(out / "summary.md", io::sweepSummaryMarkdown(summary));
  std::filesystem::copy_file(o.model, out / "encounter_model.yaml", std::filesystem::copy_options::overwrite_existing);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::printf("sweep: %llu encounters, seed %llu, model %s\n", static_cast<unsigned long long>(o.encounters),
              static_cast<unsigned long long>(o.seed), o.model.c_str());
  std::printf("  %-12s %-12s %-28s %-28s\n", "strategy", "provenance", "loss of separation [95%]", "near collision [95%]");
  for (const auto& s : summary["per_strategy"]) {
    auto pct = [](const nlohmann::ordered_json& r) {
      char buf[64];
      if (r["rate"].is_null()) return std::string("-");
      std::snprintf(buf, sizeof buf, "%.2f%% [%.2f, %.2f]", 100.0 * r["rate"].get<double>(),
                    100.0 * r["wilson95"][0].get<double>(), 100.0 * r["wilson95"][1].get<double>());
      return std::string(buf);
    };
    std::printf("  %-12s %-12s %-28s %-28s\n", s["strategy"].get<std::string>().c_str(),
                s["provenance"].get<std::string>().c_str(), pct(s["loss_of_separation"]).c_str(),
                pct(s["near_collision"]).c_str());
  }
  std::printf("  wall time %s (%.2f s) with %d thread(s) x %d rank(s); wrote %s/{encounters.jsonl,summary.json,summary.md}\n",
              duration(wall).c_str(), wall, o.threads, ranks.size(), o.out.c_str());
}

const CommandRegistrar reg{60, [](CLI::App& root) {
  auto opts = std::make_shared<SweepOptions>();
  CLI::App* sub = root.add_subcommand("sweep", "Monte Carlo over generated encounters; write DIR/encounters.jsonl, "
                                               "DIR/summary.json and DIR/summary.md");
  sub->add_option("--model", opts->model, "Encounter-model YAML (e.g. scenarios/encounters/default.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--encounters", opts->encounters, "Number of encounters (indices 0..N-1)")->capture_default_str();
  sub->add_option("--seed", opts->seed, "Seed of the encounter stream")->capture_default_str();
  sub->add_option("--strategy", opts->strategy, "Comma-separated strategy names")->capture_default_str();
  sub->add_option("--threads", opts->threads, "Worker threads (TBB)")->capture_default_str();
  sub->add_option("--out", opts->out, "Output directory")->capture_default_str();
  sub->footer("Example: deconflict sweep --model scenarios/encounters/default.yaml --encounters 1000 --seed 1 "
              "--strategy es,none,clairvoyant --threads 2 --out out/sweep\n"
              "Under MPI: mpirun -np 2 deconflict sweep ... splits the indices across ranks; same bytes.");
  sub->callback([opts] { sweep(*opts); });
}};

}  // namespace
}  // namespace deconflict::app
