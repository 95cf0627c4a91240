// BM_SweepEncounter: one generated 1-3 intruder, 100-s encounter flown with ES by the sweep's flight
// (eval::flyEncounter), strategy construction included; the encounters cycle through a fixed set drawn from the
// default model. Target (issue 5): >= 1,000 encounters per second per core. The d_min accuracy of this flight
// against RK4 at dt = 1 ms is checked by tests/encounters (EncounterFlight.DMinWithin5CmOfRk4AtOneMillisecond).
#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/sim/sensing.hpp>
#include <deconflict/strategies/registry.hpp>

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace {

using namespace deconflict;

std::vector<encounters::Encounter> drawEncounters(double t_phi_s, const char* sensing = "perfect") {
  auto model = io::loadEncounterModel(std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml");
  model.limits.t_phi_s = t_phi_s;
  model.sensing = *sim::sensingPreset(sensing);
  std::vector<encounters::Encounter> v;
  for (std::uint64_t i = 0; i < 256; ++i) v.push_back(encounters::generateEncounter(model, 1, i));
  return v;
}

const std::vector<encounters::Encounter>& encounterSet() {
  static const std::vector<encounters::Encounter> set = drawEncounters(0.0);
  return set;
}

// The same encounters with the bank lagged by T_phi = 0.5 s (docs/sensing.md section 5), as the degrade table's
// lagged rows fly them.
const std::vector<encounters::Encounter>& laggedEncounterSet() {
  static const std::vector<encounters::Encounter> set = drawEncounters(0.5);
  return set;
}

// The same encounters seen through adsb-poor's reports (every 2 s, 1.2 s late, noisy: the tracker's filter).
const std::vector<encounters::Encounter>& adsbPoorEncounterSet() {
  static const std::vector<encounters::Encounter> set = drawEncounters(0.0, "adsb-poor");
  return set;
}

void flyWith(benchmark::State& state, const char* strategy, const std::vector<encounters::Encounter>& set = encounterSet()) {
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const auto& e = set[i++ % set.size()];
    auto s = strategies::makeStrategy(strategy, e.scenario);
    const auto o = eval::flyEncounter(e.scenario, *s);
    sum += o.d_min_m;
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["encounters_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_SweepEncounter(benchmark::State& state) { flyWith(state, "es"); }
BENCHMARK(BM_SweepEncounter);

// es-robust: target >= 1,000 encounters per second per core.
void BM_SweepEncounterRobust(benchmark::State& state) { flyWith(state, "es-robust"); }
BENCHMARK(BM_SweepEncounterRobust);

// es-robust with T_phi = 0.5 s: target (issue 18) at most 1.5 times BM_SweepEncounterRobust's time.
void BM_SweepEncounterRobustLagged(benchmark::State& state) { flyWith(state, "es-robust", laggedEncounterSet()); }
BENCHMARK(BM_SweepEncounterRobustLagged);

// es-robust at adsb-poor: target (issue 18) at most 3 times BM_SweepEncounterRobust's time.
void BM_SweepEncounterRobustAdsbPoor(benchmark::State& state) { flyWith(state, "es-robust", adsbPoorEncounterSet()); }
BENCHMARK(BM_SweepEncounterRobustAdsbPoor);

void BM_SweepEncounterNone(benchmark::State& state) { flyWith(state, "none"); }
BENCHMARK(BM_SweepEncounterNone);

void BM_SweepEncounterClairvoyant(benchmark::State& state) { flyWith(state, "clairvoyant"); }
BENCHMARK(BM_SweepEncounterClairvoyant);

// Generation plus ES, none and clairvoyant with records and JSON lines: what one index of the default sweep costs.
void BM_SweepIndexThreeStrategies(benchmark::State& state) {
  eval::SweepSpec spec;
  spec.model = io::loadEncounterModel(std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml");
  spec.seed = 1;
  spec.strategies = {"es", "none", "clairvoyant"};
  const eval::EncounterText lines = io::encounterJsonLines(spec);
  std::uint64_t index = 0;
  std::vector<eval::SweepRecord> records;
  std::string jsonl;
  for (auto _ : state) {
    records.clear();
    jsonl.clear();
    const encounters::Encounter e = eval::sweepEncounter(spec, index++ % 256, records);
    lines(e, records, jsonl);
    benchmark::DoNotOptimize(jsonl.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SweepIndexThreeStrategies);

}  // namespace
