// BM_Decide_<strategy>: one decision of each avoiding strategy on the same recorded decision states (Table 12 of
// the paper, measured for real). The states are those every sample of paper case 7 flown without avoidance sees
// from t = 0 to 30 s (the approach to the closest point, conflict from about 7 s on), recorded once. Each
// iteration is one decide() on the next state; after the last one the next pass starts with a fresh strategy.
#include <deconflict/io/scenario.hpp>
#include <deconflict/sim/simulate.hpp>
#include <deconflict/strategies/registry.hpp>

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

namespace {

using namespace deconflict;

struct Recorded {
  sim::Scenario scenario;
  std::vector<core::StrategyInput> inputs;
  std::vector<std::vector<core::IntruderState>> intruders;  // storage behind each input's span
};

// Delegates to `none` and keeps every input it is given.
class Recorder final : public sim::Pilot {
 public:
  Recorder(std::unique_ptr<strategies::Strategy> inner, Recorded& out) : inner_(std::move(inner)), out_(out) {}
  core::StrategyOutput decide(const core::StrategyInput& input) override {
    if (input.t_s <= 30.0) {
      out_.intruders.emplace_back(input.intruders.begin(), input.intruders.end());
      out_.inputs.push_back(input);
    }
    return inner_->decide(input);
  }
  core::PlanSample plannedAt(double t_s) const noexcept override { return inner_->plannedAt(t_s); }

 private:
  std::unique_ptr<strategies::Strategy> inner_;
  Recorded& out_;
};

const Recorded& recorded() {
  static const Recorded r = [] {
    Recorded rec;
    rec.scenario = io::loadScenario(std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/paper/case7.yaml").scenario;
    Recorder recorder(strategies::makeStrategy("none", rec.scenario), rec);
    (void)sim::simulate(rec.scenario, recorder, nullptr);
    for (std::size_t i = 0; i < rec.inputs.size(); ++i) rec.inputs[i].intruders = rec.intruders[i];
    return rec;
  }();
  return r;
}

void decideBenchmark(benchmark::State& state, const char* name) {
  const Recorded& r = recorded();
  // Every pass over the states starts with a fresh strategy, so each pass is the same encounter from its start
  // (carrying the state over would show it the t = 0 state again in the middle of an avoidance). The fresh ones
  // are built in batches outside the timing, so the pause costs nothing per decision.
  constexpr std::size_t kBatch = 256;
  std::vector<std::unique_ptr<strategies::Strategy>> fresh;
  auto refill = [&] {
    fresh.clear();
    for (std::size_t k = 0; k < kBatch; ++k) fresh.push_back(strategies::makeStrategy(name, r.scenario));
  };
  refill();
  std::size_t pass = 0, i = 0;
  for (auto _ : state) {
    core::StrategyOutput out = fresh[pass]->decide(r.inputs[i]);
    benchmark::DoNotOptimize(out);
    if (++i == r.inputs.size()) {
      i = 0;
      if (++pass == kBatch) {
        state.PauseTiming();
        refill();
        pass = 0;
        state.ResumeTiming();
      }
    }
  }
  state.counters["states"] = static_cast<double>(r.inputs.size());
}

void BM_Decide_es(benchmark::State& s) { decideBenchmark(s, "es"); }
void BM_Decide_fftc(benchmark::State& s) { decideBenchmark(s, "fftc"); }
void BM_Decide_dapf(benchmark::State& s) { decideBenchmark(s, "dapf"); }
void BM_Decide_orca(benchmark::State& s) { decideBenchmark(s, "orca"); }
void BM_Decide_mvp(benchmark::State& s) { decideBenchmark(s, "mvp"); }
BENCHMARK(BM_Decide_es);
BENCHMARK(BM_Decide_fftc);
BENCHMARK(BM_Decide_dapf);
BENCHMARK(BM_Decide_orca);
BENCHMARK(BM_Decide_mvp);

}  // namespace
