// The ownship predictor's held paths as es-robust's heading search asks for them: from one start (mid-turn, banked),
// twenty held headings 0-95 degrees to one side at the start's elevation and speed, 61 nodes at 1 s (the planner's
// defaults). Ideal response, the lagged one (T_phi = 0.5 s: the turn at the limit replayed from the prefix cache,
// the tail in closed form) and the lagged one flown a sample at a time throughout (a predictor built for one node,
// the reference OwnshipPredictor.LaggedTailMatchesTheSteppedPath tests against): what issue 18 section 4 changed.
#include <deconflict/robust/prediction.hpp>

#include <benchmark/benchmark.h>

namespace {

using namespace deconflict;

void holdScan(benchmark::State& state, double t_phi_s, std::size_t built_for_nodes) {
  model::FixedWingLimits limits;
  limits.t_phi_s = t_phi_s;
  const robust::OwnshipPredictor predictor(limits, 1.0, built_for_nodes, 1);
  const Vec3 v0 = velocityFrom(50.0, 0.3, 0.0);
  const robust::OwnshipKinematics start = robust::kinematicsOf(Vec3(10.0, -20.0, 0.0), v0, degToRad(12.0));
  robust::SampledPath path(61, 1.0);
  double sum = 0.0;
  for (auto _ : state) {
    for (int k = 0; k < 20; ++k) {
      predictor.hold(start, {0.3 + degToRad(5.0 * k), 0.0, 50.0}, 61, path);
      sum += path.position(60).y();
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(20 * state.iterations());
}

void BM_OwnshipHoldScanIdeal(benchmark::State& state) { holdScan(state, 0.0, 61); }
BENCHMARK(BM_OwnshipHoldScanIdeal);

void BM_OwnshipHoldScanLagged(benchmark::State& state) { holdScan(state, 0.5, 61); }
BENCHMARK(BM_OwnshipHoldScanLagged);

void BM_OwnshipHoldScanLaggedStepped(benchmark::State& state) { holdScan(state, 0.5, 1); }
BENCHMARK(BM_OwnshipHoldScanLaggedStepped);

}  // namespace
