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

/// Who flies the strategy in a sweep's encounters (`sweep --equipage`): the ownship alone against scripted intruders
/// (`own`, the sweep as it always was), or every aircraft of the encounter (`all`): each intruder flies its own
/// instance of the same strategy, its plan being its scripted motion (reciprocalIntruders), with the same sensing of
/// the others, so that two equipped aircraft meet as ACAS X is judged, equipped against equipped.
enum class Equipage : std::uint8_t { kOwn = 0, kAll = 1 };
const char* toString(Equipage e) noexcept;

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
  Outcome outcome;  ///< the ownship's, under the sweep's equipage
  /// Equipage::kAll: the pairs of equipped aircraft (every pair of the encounter, (n + 1) n / 2), those whose
  /// separation fell below r_safe, and those below the model's near-collision fraction of it. 0 with kOwn.
  std::uint32_t equipped_pairs = 0, equipped_pair_losses = 0, equipped_pair_near_collisions = 0;
  /// SweepSpec::with_own: the same encounter flown with the ownship alone equipped (its d_min and loss), for the
  /// table of `own` against `all`, encounter by encounter. has_own false otherwise.
  bool has_own = false;
  bool own_loss_of_separation = false;
  double own_d_min_m = 0.0;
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
  /// Who flies the strategies (`sweep --equipage`); kOwn keeps every byte of the sweep as it was.
  Equipage equipage = Equipage::kOwn;
  /// With kAll: also fly each encounter with the ownship alone equipped (`--equipage own,all`), kept in the records
  /// for the table of `own` against `all`.
  bool with_own = false;
  /// `sweep --right-of-way`: the rule es and es-robust fly with (strategy_params.<name>.right_of_way of every
  /// encounter; core/right_of_way.hpp); empty: their default (none). The other strategies have no such rule.
  std::string right_of_way;
  /// `sweep --strategy-param` (io::readStrategyParamOptions): parameters over the model's strategy_params in every
  /// encounter, after the right-of-way rule; empty: the model's (every existing sweep's bytes).
  sim::StrategyParams strategy_params;
};

/// The strategies `sweep --right-of-way` reaches: those that take a right_of_way parameter.
bool takesRightOfWay(std::string_view strategy) noexcept;

/// `over`'s parameters in place of, or beside, `base`'s, strategy by strategy and key by key.
void overlayStrategyParams(sim::StrategyParams& base, const sim::StrategyParams& over);
/// What the spec puts over an encounter's strategy parameters (the model's): the right-of-way rule of the
/// strategies that take one (takesRightOfWay), then strategy_params.
sim::StrategyParams sweepOverrides(const SweepSpec& spec);

/// The equipped intruders of an encounter under Equipage::kAll, in scenario order: each starts where its scripted
/// motion is at t0, with the velocity through the air it has there, and plans that motion: a recorded plan
/// (core::PlannedPath of records), sampled every t_sam / 2 from 0 to the run's end plus 120 s, over the ground in the
/// wind's constant part, so the strategy's tracking law follows its turns, climbs and accelerations of path while it
/// does not avoid (a strategy that keeps its speed, as ES does, keeps the speed it starts at). Its limits are the
/// model's widened to what the motion flies over the run (speeds, turn rate and the bank it takes, climb and dive,
/// acceleration), so that flying its own plan is within them. Deterministic; throws PreconditionError on an invalid
/// scenario.
std::vector<sim::AircraftSpec> reciprocalIntruders(const sim::Scenario& scenario);

/// The scenario a strategy of equipped intruder `i` is built from: the encounter's, with that intruder as its ownship
/// (plan and limits of reciprocalIntruders) and the others (the ownship's plan as a closed-form motion, then the
/// other intruders) as its intruders, so that it is sized for them.
sim::Scenario intruderScenario(const sim::Scenario& scenario, std::span<const sim::AircraftSpec> equipped_intruders,
                               std::size_t i);

/// What an encounter flown with every aircraft equipped measures: the ownship's outcome (the same observers as
/// flyEncounter, every other aircraft its intruder in scenario order) and the equipped pairs.
struct ReciprocalOutcome {
  Outcome own;
  std::uint32_t pairs = 0, losses = 0, near_collisions = 0;
};
/// Flies the encounter through the traffic engine with every aircraft equipped: `pilots[0]` the ownship's, then one
/// per intruder of `equipped_intruders` (reciprocalIntruders), every one seeing the others through the scenario's
/// sensing. The pairs are measured against the scenario's well-clear volume as the ownship is: the sphere by their
/// continuous d_min (a loss below r_safe, a near collision below `near_fraction` r_safe), a cylinder or do365 by
/// sim::TrafficVolumeObserver (a loss at a least ratio below 1, a near collision inside the NMAC cylinder). Deterministic. Throws PreconditionError on mismatched
/// sizes or an invalid scenario.
ReciprocalOutcome flyReciprocal(const sim::Scenario& scenario, std::span<const sim::AircraftSpec> equipped_intruders,
                                std::span<sim::Pilot* const> pilots, const sim::IntegrationPolicy& policy,
                                const model::WindField& wind, double near_fraction);

/// Strategy `k` of the spec built for `scenario`: by its maker when it has one, else by strategies::makeStrategy.
/// `aircraft_number`: its number in the encounter's traffic (0 the ownship, i + 1 equipped intruder i), the
/// right-of-way rule's identity (StrategyContext::aircraft_number); a maker is not told it.
std::unique_ptr<strategies::Strategy> makeSweepStrategy(const SweepSpec& spec, std::size_t k,
                                                        const sim::Scenario& scenario, int aircraft_number = 0);

/// Throws std::invalid_argument unless the spec names at least one strategy, every one known (built for encounter
/// 0, so a bad name or parameter fails before anything is flown), and at least one encounter.
void checkSweepSpec(const SweepSpec& spec);

/// Encounter `index` of the spec as its strategies fly it: generated from the model, with the spec's overrides
/// (sweepOverrides) over its strategy parameters.
encounters::Encounter generateSweepEncounter(const SweepSpec& spec, std::uint64_t index);

/// Generates encounter `index` and flies it with every strategy of the spec, appending one record per strategy in
/// the spec's order. Returns the encounter.
encounters::Encounter sweepEncounter(const SweepSpec& spec, std::uint64_t index, std::vector<SweepRecord>& records);

/// Encounter `index` flown with strategy `k` of the spec alone, as sweepEncounter flies it among the others (its
/// equipage, right of way and model): the record the sweep keeps of it, and the encounter. `replay` of a sweep's
/// encounter. Throws std::out_of_range on a bad k.
SweepRecord sweepRecord(const SweepSpec& spec, std::uint64_t index, std::size_t k, encounters::Encounter* encounter = nullptr);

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
