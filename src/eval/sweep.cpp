// The sweep driver: encounters flown with every strategy, in blocks whose results are kept in index order, so the
// records and their text do not depend on how many threads flew them.
#include <deconflict/eval/sweep.hpp>

#include <deconflict/strategies/registry.hpp>

#if DECONFLICT_HAVE_TBB
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#endif

#include <algorithm>
#include <stdexcept>
#include <string>

namespace deconflict::eval {

namespace {
// Encounters between progress reports. Each block's results are appended in index order once it is done.
constexpr std::uint64_t kBlock = 1024;
// Encounters a worker takes at a time: enough to amortise the scheduling, few enough to balance 1-3 intruders.
constexpr std::uint64_t kGrain = 4;
}  // namespace

std::unique_ptr<strategies::Strategy> makeSweepStrategy(const SweepSpec& spec, std::size_t k,
                                                        const sim::Scenario& scenario, int aircraft_number) {
  const std::string& name = spec.strategies.at(k);
  const auto maker = spec.makers.find(name);
  if (maker != spec.makers.end()) return maker->second(scenario);
  strategies::StrategyContext context = strategies::contextFor(scenario);
  context.aircraft_number = aircraft_number;
  return strategies::makeStrategy(name, context);
}

bool takesRightOfWay(std::string_view strategy) noexcept { return strategy == "es" || strategy == "es-robust"; }

void overlayStrategyParams(sim::StrategyParams& base, const sim::StrategyParams& over) {
  for (const auto& [name, keys] : over)
    for (const auto& [key, value] : keys) base[name][key] = value;
}

sim::StrategyParams sweepOverrides(const SweepSpec& spec) {
  sim::StrategyParams over;
  if (!spec.right_of_way.empty())
    for (const std::string& name : spec.strategies)
      if (takesRightOfWay(name)) over[name]["right_of_way"] = spec.right_of_way;
  overlayStrategyParams(over, spec.strategy_params);
  return over;
}

encounters::Encounter generateSweepEncounter(const SweepSpec& spec, std::uint64_t index) {
  encounters::Encounter e = encounters::generateEncounter(spec.model, spec.seed, index);
  if (!spec.right_of_way.empty() || !spec.strategy_params.empty())
    overlayStrategyParams(e.scenario.strategy_params, sweepOverrides(spec));
  return e;
}

void checkSweepSpec(const SweepSpec& spec) {
  if (spec.strategies.empty()) throw std::invalid_argument("sweep: no strategy named");
  if (spec.encounters < 1) throw std::invalid_argument("sweep: encounters must be >= 1");
  for (std::size_t k = 0; k < spec.strategies.size(); ++k)
    if (std::find(spec.strategies.begin(), spec.strategies.begin() + static_cast<std::ptrdiff_t>(k), spec.strategies[k]) !=
        spec.strategies.begin() + static_cast<std::ptrdiff_t>(k))
      throw std::invalid_argument("sweep: strategy " + spec.strategies[k] + " is named twice");
  if (spec.equipage == Equipage::kAll) {
    for (const std::string& name : spec.strategies) {
      if (name == "clairvoyant") {
        throw std::invalid_argument(
            "sweep --equipage all: clairvoyant cannot fly every aircraft of an encounter: it needs every aircraft's "
            "future, and equipped aircraft choose theirs as they fly; sweep it with --equipage own");
      }
    }
  }
  if (spec.with_own && spec.equipage != Equipage::kAll)
    throw std::invalid_argument("sweep: with_own (--equipage own,all) needs the equipage all");
  // Unknown names and bad parameters fail here, before any encounter is flown.
  const encounters::Encounter e = generateSweepEncounter(spec, 0);
  for (std::size_t k = 0; k < spec.strategies.size(); ++k) (void)makeSweepStrategy(spec, k, e.scenario);
}

encounters::Encounter sweepEncounter(const SweepSpec& spec, std::uint64_t index, std::vector<SweepRecord>& records) {
  encounters::Encounter e = generateSweepEncounter(spec, index);
  const model::WindField wind = e.scenario.windField();  // once for every strategy's flight
  const bool all = spec.equipage == Equipage::kAll;
  std::vector<sim::AircraftSpec> equipped;
  std::vector<sim::Scenario> intruder_scenarios;
  if (all) {
    equipped = reciprocalIntruders(e.scenario);
    for (std::size_t i = 0; i < equipped.size(); ++i) intruder_scenarios.push_back(intruderScenario(e.scenario, equipped, i));
  }
  for (std::size_t k = 0; k < spec.strategies.size(); ++k) {
    SweepRecord rec;
    rec.index = index;
    rec.strategy = static_cast<std::uint32_t>(k);
    rec.intruders = static_cast<std::uint32_t>(e.draws.size());
    for (std::size_t i = 0; i < e.draws.size(); ++i) rec.motion[i] = static_cast<std::uint8_t>(e.draws[i].motion);
    rec.r_safe_m = e.scenario.guidance.avoidance.r_safe_m;
    if (!all || spec.with_own) {
      const auto strategy = makeSweepStrategy(spec, k, e.scenario);
      rec.outcome = flyEncounter(e.scenario, *strategy, sweepPolicy(e.scenario), wind);
    }
    if (all) {
      rec.has_own = spec.with_own;
      rec.own_loss_of_separation = rec.outcome.loss_of_separation;
      rec.own_d_min_m = rec.outcome.d_min_m;
      std::vector<std::unique_ptr<strategies::Strategy>> strategies;
      std::vector<sim::Pilot*> pilots;
      strategies.push_back(makeSweepStrategy(spec, k, e.scenario));
      for (std::size_t i = 0; i < intruder_scenarios.size(); ++i)
        strategies.push_back(makeSweepStrategy(spec, k, intruder_scenarios[i], static_cast<int>(i) + 1));
      for (const auto& st : strategies) pilots.push_back(st.get());
      const ReciprocalOutcome r =
          flyReciprocal(e.scenario, equipped, pilots, sweepPolicy(e.scenario), wind, spec.model.r_collision_fraction);
      rec.outcome = r.own;
      rec.equipped_pairs = r.pairs;
      rec.equipped_pair_losses = r.losses;
      rec.equipped_pair_near_collisions = r.near_collisions;
      if (!rec.has_own) {
        rec.own_loss_of_separation = false;
        rec.own_d_min_m = 0.0;
      }
    }
    records.push_back(rec);
  }
  return e;
}

SweepRecord sweepRecord(const SweepSpec& spec, std::uint64_t index, std::size_t k, encounters::Encounter* encounter) {
  // Each strategy's flight reads only its own name, parameters and maker: the spec cut down to strategy k flies it
  // as the whole spec does.
  SweepSpec one = spec;
  one.strategies = {spec.strategies.at(k)};
  std::vector<SweepRecord> records;
  encounters::Encounter e = sweepEncounter(one, index, records);
  records.front().strategy = static_cast<std::uint32_t>(k);
  if (encounter != nullptr) *encounter = std::move(e);
  return records.front();
}

SweepSlice runSweep(const SweepSpec& spec, std::uint64_t first, std::uint64_t last, int threads,
                    const EncounterText& text, const SweepProgress& progress, const SweepControl& control) {
  if (threads < 1) detail::throwPrecondition("eval::runSweep", "threads = " + std::to_string(threads) + " must be >= 1");
  if (first > last) {
    detail::throwPrecondition("eval::runSweep", "first = " + std::to_string(first) + " must be <= last = " +
                                                    std::to_string(last));
  }
  checkSweepSpec(spec);
  std::vector<std::vector<SweepRecord>> slot_records(kBlock);
  std::vector<std::string> slot_text(kBlock);
  std::vector<char> slot_flown(kBlock, 0);  // char, not bool: threads write neighbouring slots
  const auto stopped = [&] { return control.stop != nullptr && control.stop->load(std::memory_order_relaxed); };
  auto flyOne = [&](std::uint64_t i, std::uint64_t block_start) {
    const std::uint64_t slot = i - block_start;
    auto& records = slot_records[slot];
    auto& out = slot_text[slot];
    records.clear();
    out.clear();
    slot_flown[slot] = 0;
    if (stopped()) return;  // dropped: flown again on resume
    const encounters::Encounter e = sweepEncounter(spec, i, records);
    if (text) text(e, records, out);
    slot_flown[slot] = 1;
  };
#if DECONFLICT_HAVE_TBB
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
#endif
  auto flyBlock = [&](std::uint64_t b0, std::uint64_t b1) {
#if DECONFLICT_HAVE_TBB
    if (threads > 1) {
      using Range = tbb::blocked_range<std::uint64_t>;
      tbb::parallel_for(Range(b0, b1, kGrain), [&](const Range& r) {
        for (std::uint64_t i = r.begin(); i != r.end(); ++i) flyOne(i, b0);
      });
      return;
    }
#endif
    for (std::uint64_t i = b0; i < b1; ++i) flyOne(i, b0);
  };

  SweepSlice slice;
  std::string block_text;
  for (std::uint64_t b0 = first; b0 < last && !stopped(); b0 += kBlock) {
    std::uint64_t b1 = std::min(last, b0 + kBlock);
    flyBlock(b0, b1);
    // After a stop only the flown prefix of the block counts: the slice stays a whole prefix of the range.
    for (std::uint64_t i = b0; i < b1; ++i) {
      if (!slot_flown[i - b0]) {
        b1 = i;
        break;
      }
    }
    const std::size_t records_before = slice.records.size();
    block_text.clear();
    for (std::uint64_t i = b0; i < b1; ++i) {
      slice.records.insert(slice.records.end(), slot_records[i - b0].begin(), slot_records[i - b0].end());
      block_text += slot_text[i - b0];
    }
    slice.done = b1 - first;
    if (control.commit) {
      control.commit(b0, b1, std::span<const SweepRecord>(slice.records).subspan(records_before), block_text);
    } else {
      slice.text += block_text;
    }
    if (progress) progress(b1 - first, last - first);
  }
  return slice;
}

}  // namespace deconflict::eval
