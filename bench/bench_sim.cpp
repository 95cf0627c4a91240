// A paper case end to end (docs/design.md section 10: under 5 ms), without writing files.
#include <deconflict/io/scenario.hpp>
#include <deconflict/sim/simulate.hpp>
#include <deconflict/strategies/registry.hpp>

#include <benchmark/benchmark.h>

namespace {

using namespace deconflict;

void BM_PaperCase1(benchmark::State& st) {
  const io::LoadedScenario loaded = io::loadScenario(DECONFLICT_SOURCE_DIR "/scenarios/paper/case1.yaml");
  const strategies::StrategyContext context = strategies::contextFor(loaded.scenario);
  for (auto _ : st) {
    auto es = strategies::makeStrategy("es", context);
    benchmark::DoNotOptimize(sim::simulate(loaded.scenario, *es, nullptr).metrics.d_min_m);
  }
  st.SetLabel("100 s at dt 0.01 s, t_sam 1 s");
}
BENCHMARK(BM_PaperCase1)->Unit(benchmark::kMillisecond);

}  // namespace
