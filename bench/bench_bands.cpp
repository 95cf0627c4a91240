// Bands (docs/design.md section 4.12): one dimension against one intruder at DO-365B's levels, instantaneous and
// kinematic, and a paper case flown with the bands observer beside it (what `run --bands` costs, without the file).
#include <deconflict/core/bands.hpp>
#include <deconflict/eval/flight.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/sim/bands_observer.hpp>
#include <deconflict/strategies/registry.hpp>

#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <vector>

namespace {

using namespace deconflict;
using namespace deconflict::core;

// Converging intruders (aimed within 1.5 km of where the ownship will be in 20-100 s), as the bands' tests draw them.
std::vector<IntruderState> intruders(const OwnshipState& own, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  std::vector<IntruderState> out;
  for (int i = 0; i < count; ++i) {
    const double tc = u(20, 100), g = u(40, 110), h = u(-kPi, kPi);
    const Vec3 meet = own.position_m + own.velocity_mps * tc + Vec3(u(-1500, 1500), u(-1500, 1500), u(-150, 150));
    const Vec3 v(g * std::cos(h), g * std::sin(h), u(-5, 5));
    out.push_back({.position_m = meet - v * tc, .velocity_mps = v});
  }
  return out;
}

// Arguments: the dimension (0 track, 1 horizontal speed, 2 vertical speed, 3 altitude), the manoeuvre (0
// instantaneous, 1 kinematic). Items: bands computed, over 64 states.
void BM_BandsOneIntruder(benchmark::State& st) {
  const auto dim = kBandDimensions[static_cast<std::size_t>(st.range(0))];
  const Manoeuvre man = st.range(1) == 0 ? Manoeuvre::kInstantaneous : Manoeuvre::kKinematic;
  BandsSolver solver(BandsParams::fromAlerting(AlertingParams::do365b()), 1);
  const OwnshipState own{{0, 0, 1000}, {70, 10, 0}};
  const std::vector<IntruderState> traffic = intruders(own, 64, 19);
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(solver.compute(dim, man, own, std::span(&traffic[i], 1)).size());
    i = (i + 1) % traffic.size();
  }
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(std::string(toString(dim)) + " " + std::string(toString(man)));
}
BENCHMARK(BM_BandsOneIntruder)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

class DiscardBands final : public sim::BandsSink {
 public:
  void write(double, BandDimension, Manoeuvre, BandList bands) override { count += bands.size(); }
  std::size_t count = 0;
};

// `run --bands` on paper case 1 without writing files: the flight, its `none` twin, and the bands of every
// decision (4 dimensions x 2 manoeuvres). BM_PaperCase1 is the flight alone.
void BM_RunBandsPaperCase(benchmark::State& st) {
  const io::LoadedScenario loaded = io::loadScenario(DECONFLICT_SOURCE_DIR "/scenarios/paper/case1.yaml");
  const sim::Scenario& s = loaded.scenario;
  const BandsParams params = sim::bandsParamsFor(s.alerting, s.limits, s.ownship.velocity_mps.norm());
  for (auto _ : st) {
    auto es = strategies::makeStrategy("es", s);
    DiscardBands discard;
    sim::BandsObserver bands(params, s.intruders.size(), discard);
    sim::Observer* extra[] = {&bands};
    benchmark::DoNotOptimize(eval::flyScenario(s, *es, nullptr, s.fixedStepPolicy(), extra).run.metrics.d_min_m);
    benchmark::DoNotOptimize(discard.count);
  }
  st.SetLabel("paper case 1 with the bands observer");
}
BENCHMARK(BM_RunBandsPaperCase)->Unit(benchmark::kMillisecond);

}  // namespace
