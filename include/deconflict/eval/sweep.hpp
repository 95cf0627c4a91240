#pragma once
/// @file sweep.hpp
/// The Monte Carlo sweep (docs/encounters.md, docs/safety.md): an encounter flown the sweep's way, one encounter
/// flown with every strategy of a sweep, and the driver over a range of encounter indices, on threads (TBB) when
/// the library is built with DECONFLICT_TBB, else serially. The records are plain data; their file formats
/// (JSON lines, summary.json) are io's.

#include <deconflict/core/strategy_io.hpp>
#include <deconflict/encounters/generator.hpp>
#include <deconflict/sim/engine.hpp>
#include <deconflict/sim/pilot.hpp>
#include <deconflict/sim/scenario.hpp>
#include <deconflict/sim/simulate.hpp>
#include <deconflict/strategies/strategy.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace deconflict::eval {

/// Outcome of one encounter flown with one strategy. Plain data (copied between MPI ranks as bytes).
struct Outcome {
  double d_min_m = 0.0;           ///< continuous-time minimum over the run of the nearest-intruder distance
  double t_d_min_s = 0.0;
  int d_min_intruder = -1;
  bool loss_of_separation = false;  ///< d_min < r_safe (sphere); a well-clear ratio below 1 (cylinder, do365)
  /// The volume losses are counted against and the least normalised range against it (d_min / r_safe for the
  /// sphere; sim::RunMetrics::well_clear_ratio), with whether the NMAC cylinder was entered.
  core::VolumeKind volume = core::VolumeKind::kSphere;
  double well_clear_ratio = 0.0;
  bool nmac = false;
  std::array<bool, encounters::kMaxIntruders> intruder_loss{};  ///< a loss against intruder i
  core::ReportedPhase phase_at_d_min = core::ReportedPhase::kNominal;  ///< of the decision in force at t_d_min
  sim::FlightCost cost;
  std::array<double, encounters::kMaxIntruders> intruder_d_min_m{};  ///< per intruder (scenario order)
};

/// The sweep's integration: sim::IntegrationPolicy::perSample (2 RK4 steps per sample, more with a lagged
/// response), the samples observed, closest approaches in continuous time.
sim::IntegrationPolicy sweepPolicy(const sim::Scenario& scenario);

/// Flies a scenario with a pilot (sim::simulate) under `policy`, by default the sweep's (the scenario's dt_s is
/// then not used), and reduces the metrics to an Outcome. Deterministic; allocates only a little per call. Throws
/// PreconditionError on an invalid scenario or more than encounters::kMaxIntruders intruders.
Outcome flyEncounter(const sim::Scenario& scenario, sim::Pilot& pilot);
Outcome flyEncounter(const sim::Scenario& scenario, sim::Pilot& pilot, const sim::IntegrationPolicy& policy);
/// The same in the scenario's wind field built once by the caller (scenario.windField()).
Outcome flyEncounter(const sim::Scenario& scenario, sim::Pilot& pilot, const sim::IntegrationPolicy& policy,
                     const model::WindField& wind);

/// The Outcome of a flight's metrics (at most encounters::kMaxIntruders intruders are kept).
Outcome outcomeOf(const sim::RunMetrics& metrics);

/// One encounter flown with one strategy: what the summary needs. Plain data.
struct SweepRecord {
  std::uint64_t index = 0;
  std::uint32_t strategy = 0;   ///< position in the sweep's strategy list
  std::uint32_t intruders = 0;
  std::array<std::uint8_t, encounters::kMaxIntruders> motion{};  ///< encounters::MotionType per intruder
  double r_safe_m = 0.0;
  Outcome outcome;
};

/// Builds, for one encounter's scenario, a strategy the registry does not know (one written in Python, through the
/// bindings).
using StrategyMaker = std::function<std::unique_ptr<strategies::Strategy>(const sim::Scenario& scenario)>;

/// What a sweep flies: encounters 0 .. encounters - 1 of the stream `seed` of `model`, each with every strategy.
struct SweepSpec {
  std::string model_file;  ///< as given (written into the summary)
  encounters::EncounterModel model;
  std::uint64_t seed = 0;
  std::uint64_t encounters = 0;
  std::vector<std::string> strategies;
  /// Strategies of `strategies` that the registry does not know, by their name there; flown, measured and
  /// summarised like the registry's. With threads > 1 a maker, and the strategies it builds, are called on several
  /// threads at once.
  std::map<std::string, StrategyMaker, std::less<>> makers;
  /// The sensing preset that replaced the model file's `sensing:` (`sweep --sensing`); empty: the model's own.
  std::string sensing_override;
};

/// Strategy `k` of the spec built for `scenario`: by its maker when it has one, else by strategies::makeStrategy.
std::unique_ptr<strategies::Strategy> makeSweepStrategy(const SweepSpec& spec, std::size_t k,
                                                        const sim::Scenario& scenario);

/// Throws std::invalid_argument unless the spec names at least one strategy, every one known (built for encounter
/// 0, so a bad name or parameter fails before anything is flown), and at least one encounter.
void checkSweepSpec(const SweepSpec& spec);

/// Generates encounter `index` and flies it with every strategy of the spec, appending one record per strategy in
/// the spec's order. Returns the encounter.
encounters::Encounter sweepEncounter(const SweepSpec& spec, std::uint64_t index, std::vector<SweepRecord>& records);

/// Text kept per encounter beside its records (io's JSON lines): appends to `out`. Called on worker threads, one
/// encounter at a time per call; must not touch shared state.
using EncounterText =
    std::function<void(const encounters::Encounter& encounter, std::span<const SweepRecord> records, std::string& out)>;
/// Progress after each block of encounters: done of total, in index order. Called on the calling thread.
using SweepProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;
/// Each block of encounters once flown, on the calling thread: encounters [from, to), their records in (index,
/// strategy) order and their text in index order. What a sweep writes as it goes (io::SweepDirectory).
using SweepCommit = std::function<void(std::uint64_t from, std::uint64_t to, std::span<const SweepRecord> records,
                                       const std::string& text)>;

/// The records of a range of encounters in (index, strategy) order, and their text in index order.
struct SweepSlice {
  std::vector<SweepRecord> records;
  std::string text;        ///< empty when a commit took it block by block
  std::uint64_t done = 0;  ///< encounters [first, first + done) flown; below last - first only when stopped
};

/// How a sweep is driven besides its range. `stop`, when set (by a signal handler, say), stops the sweep: no
/// encounter starts after it, those in flight finish, and the slice ends at the first encounter not flown, so
/// that it is always a whole prefix of the range. `commit` receives each block as it is done.
struct SweepControl {
  const std::atomic<bool>* stop = nullptr;
  SweepCommit commit;
};

/// Flies encounters [first, last) of the spec on up to `threads` threads (TBB; serially when the library is built
/// without it, or with threads = 1). The result depends only on the spec and the range, never on the thread count,
/// nor on when a stop came (it only decides how long a prefix is flown). `text` and `progress` may be empty. Throws
/// std::invalid_argument on a bad spec (checkSweepSpec), and PreconditionError unless threads >= 1 and first <= last.
SweepSlice runSweep(const SweepSpec& spec, std::uint64_t first, std::uint64_t last, int threads,
                    const EncounterText& text = {}, const SweepProgress& progress = {},
                    const SweepControl& control = {});

}  // namespace deconflict::eval
