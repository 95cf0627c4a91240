// BM_Decide_<strategy>: one decision of each avoiding strategy on the same recorded decision states (Table 12 of
// the paper, measured for real). The states are those every sample of paper case 7 flown without avoidance sees
// from t = 0 to 30 s (the approach to the closest point, conflict from about 7 s on), recorded once. Each
// iteration is one decide() on the next state; after the last one the next pass starts with a fresh strategy.
#include <deconflict/io/scenario.hpp>
#include <deconflict/robust/tracker.hpp>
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

// The states `flown_by` sees every sample of the scenario from t = 0 to 30 s.
Recorded record(sim::Scenario scenario, const char* flown_by = "none") {
  Recorded rec;
  rec.scenario = std::move(scenario);
  Recorder recorder(strategies::makeStrategy(flown_by, rec.scenario), rec);
  (void)sim::simulate(rec.scenario, recorder, nullptr);
  for (std::size_t i = 0; i < rec.inputs.size(); ++i) rec.inputs[i].intruders = rec.intruders[i];
  return rec;
}

const Recorded& recorded() {
  static const Recorded r =
      record(io::loadScenario(std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/paper/case7.yaml").scenario);
  return r;
}

// es-robust's own flight of case 7: the states its decisions see when it flies its commands (a fresh strategy
// replays them in order, so every pass is that flight's first 30 s, avoidance from the first sample).
const Recorded& recordedRobust() {
  static const Recorded r =
      record(io::loadScenario(std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/paper/case7.yaml").scenario, "es-robust");
  return r;
}

// Ten intruders converging on case 7's ownship from every side, a third turning (1-5 deg/s), a third accelerating
// (the paper's cosine, 1-2 m/s^2), the rest straight, with closest approaches 25-52 s ahead 0.3 r_safe above the
// plan; the states es-robust's own flight sees.
const Recorded& recordedTen() {
  static const Recorded r = [] {
    sim::Scenario s = io::loadScenario(std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/paper/case7.yaml").scenario;
    s.intruders.clear();
    const core::PlannedPath plan = s.ownship.plan();
    for (int i = 0; i < 10; ++i) {
      const double t_ca = 25.0 + 3.0 * i;
      const double angle = degToRad(60.0 + 24.0 * i);
      const core::PlanSample at = plan.at(t_ca);
      sim::IntruderSpec b;
      b.id = std::string(1, 'b').append(std::to_string(i));  // not "b" + ...: GCC 12 raises a false -Wrestrict (bug 105329)
      b.motion.velocity_mps = velocityFrom(45.0 + 3.0 * i, at.heading_rad + angle, degToRad(2.0 * (i % 3) - 2.0));
      b.motion.heading_rate_rad_s = i % 3 == 0 ? degToRad(1.0 + 0.5 * i) : 0.0;
      if (i % 3 == 1) b.motion.acceleration_mps2 = Vec3(1.0 + 0.1 * i, 0.5, 0.0);
      // Placed so that under its true motion it passes 0.3 r_safe from the plan at t_ca.
      Vec3 p, v;
      b.motion.position_m = Vec3::Zero();
      b.motion.stateAt(t_ca, p, v);
      const Vec3 offset(0.0, 0.0, 0.3 * s.guidance.avoidance.r_safe_m);
      b.motion.position_m = at.position_m + offset - p;
      s.intruders.push_back(b);
    }
    return record(s, "es-robust");
  }();
  return r;
}

void decideBenchmark(benchmark::State& state, const char* name, const Recorded& r = recorded()) {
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

// es-robust on the states above (case 7 flown without avoidance: a conflict that only grows, which a stateful
// strategy never meets in its own flight), and on its own flights of case 7 and of ten intruders (the targets:
// 20 us and 200 us per decision).
void BM_Decide_es_robust(benchmark::State& s) { decideBenchmark(s, "es-robust"); }
void BM_DecideRobustOneIntruder(benchmark::State& s) { decideBenchmark(s, "es-robust", recordedRobust()); }
void BM_DecideRobustTenIntruders(benchmark::State& s) { decideBenchmark(s, "es-robust", recordedTen()); }
BENCHMARK(BM_Decide_es_robust)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecideRobustOneIntruder)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecideRobustTenIntruders)->Unit(benchmark::kMicrosecond);

// The tracker's filter (noisy reports, issue 18): one update of three intruders, each with a fresh adsb-good-like
// report (15 m, 1.5 m/s stated) half a second late; the tracks settled first. Per update.
void BM_TrackerUpdateNoisyThreeIntruders(benchmark::State& state) {
  robust::Tracker tracker(robust::TrackerParams{}, 3);
  std::vector<core::IntruderState> reports(3);
  double t = 0.0;
  auto fill = [&] {
    for (int i = 0; i < 3; ++i) {
      core::IntruderState& r = reports[static_cast<std::size_t>(i)];
      const double w = 0.02 * (i - 1);
      r.id = i;
      r.time_s = t - 0.5;
      r.velocity_mps = Vec3(50.0 * std::cos(w * t), 50.0 * std::sin(w * t), 1.0);
      r.position_m = Vec3(1000.0 * i + 50.0 * t, 0.0, 100.0);
      r.position_sigma_h_m = r.position_sigma_v_m = 15.0;
      r.velocity_sigma_h_mps = r.velocity_sigma_v_mps = 1.5;
    }
  };
  for (int k = 0; k < 20; ++k) {
    t += 1.0;
    fill();
    tracker.update(t, reports);
  }
  for (auto _ : state) {
    t += 1.0;
    fill();
    tracker.update(t, reports);
    benchmark::DoNotOptimize(tracker.estimates().data());
  }
}
BENCHMARK(BM_TrackerUpdateNoisyThreeIntruders)->Unit(benchmark::kMicrosecond);

}  // namespace
