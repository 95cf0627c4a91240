// Core hot paths (docs/design.md section 10): closest approach, one ES decision against 1 and 10 intruders.
#include <deconflict/core/avoidance.hpp>

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace {

using namespace deconflict;
using namespace deconflict::core;

struct State {
  OwnshipState own;
  std::vector<IntruderState> intruders;
};

// Random 3-D encounters: intruders aimed within A_t of the ownship (most conflict), speeds 30-100 m/s.
std::vector<State> states(int count, int intruders_per_state, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto direction = [&] {
    const double z = u(-1, 1), phi = u(-kPi, kPi), s = std::sqrt(1 - z * z);
    return Vec3(s * std::cos(phi), s * std::sin(phi), z);
  };
  std::vector<State> out;
  for (int i = 0; i < count; ++i) {
    State s;
    s.own = {{0, 0, 0}, velocityFrom(u(30, 100), u(-kPi, kPi), degToRad(u(-15, 15)))};
    for (int k = 0; k < intruders_per_state; ++k) {
      const Vec3 p = u(1500, 10000) * direction();
      const Vec3 aim = u(0, 500) * direction();
      const Vec3 v_ab = u(20, 200) * (aim - p).normalized();
      s.intruders.push_back({p, s.own.velocity_mps + v_ab});
    }
    out.push_back(std::move(s));
  }
  return out;
}

void BM_ClosestApproach(benchmark::State& st) {
  const auto s = states(1024, 1, 1);
  std::size_t i = 0;
  for (auto _ : st) {
    const State& x = s[i++ & 1023];
    benchmark::DoNotOptimize(closestApproach(x.intruders[0].position_m - x.own.position_m,
                                             x.intruders[0].velocity_mps - x.own.velocity_mps));
  }
}
BENCHMARK(BM_ClosestApproach);

void decideOver(benchmark::State& st, int n) {
  const auto s = states(1024, n, 2);
  AvoidanceParams p;
  std::vector<IntruderAssessment> a(static_cast<std::size_t>(n));
  std::vector<int> priority(static_cast<std::size_t>(n));
  std::size_t i = 0;
  for (auto _ : st) {
    const State& x = s[i++ & 1023];
    benchmark::DoNotOptimize(decide(x.own, x.intruders, p, {}, a, priority));
  }
}

void BM_DecideOneIntruder(benchmark::State& st) { decideOver(st, 1); }
BENCHMARK(BM_DecideOneIntruder);

void BM_DecideTenIntruders(benchmark::State& st) { decideOver(st, 10); }
BENCHMARK(BM_DecideTenIntruders);

}  // namespace
