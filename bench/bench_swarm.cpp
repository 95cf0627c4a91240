// The traffic engine at scale (docs/swarm.md): one sample of N equipped aircraft (BM_SwarmSample/N), and the
// neighbour index it stands on, the uniform grid against a nanoflann k-d tree over the same points and queries
// (BM_SwarmIndexGrid/N, BM_SwarmIndexKdTree/N), which is how the grid was chosen.
#include <deconflict/robust/tracker.hpp>
#include <deconflict/sim/random.hpp>
#include <deconflict/sim/traffic.hpp>
#include <deconflict/strategies/registry.hpp>

#include "spatial_grid.hpp"

#include <benchmark/benchmark.h>
#include <nanoflann.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace {

using namespace deconflict;

// Level crossing traffic at a density of 1 aircraft per km^3 in a box 300 m deep (an altitude band): the side of the
// box follows from N. Headings uniform, 40-60 m/s. Positions drawn from one counter-based stream: the same traffic
// on every run.
constexpr double kDensityPerKm3 = 1.0;
constexpr double kBandM = 300.0;
constexpr double kConflictRangeM = 2000.0;  // neighbours an aircraft decides about with perfect sensing
constexpr std::size_t kMaxNeighbours = 8;

struct Flows {
  std::vector<Vec3> position;
  std::vector<double> heading, speed;
  explicit Flows(std::size_t n) {
    const double side_m = std::sqrt(static_cast<double>(n) / kDensityPerKm3 / (kBandM / 1000.0)) * 1000.0;
    sim::CounterRng rng(2026, 17);
    for (std::size_t i = 0; i < n; ++i) {
      position.emplace_back(rng.uniform(0, side_m), rng.uniform(0, side_m), rng.uniform(0, kBandM));
      heading.push_back(rng.uniform(-kPi, kPi));
      speed.push_back(rng.uniform(40, 60));
    }
  }
};

// The CPU time of every thread of the process (the flight's TBB workers included).
double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The wall clock and the process's CPU time at every node of a flight.
class NodeClock final : public sim::TrafficObserver {
 public:
  explicit NodeClock(std::size_t nodes) {
    wall_.reserve(nodes);
    cpu_s_.reserve(nodes);
  }
  void onTrafficNode(const sim::TrafficNodeView&) override {
    wall_.push_back(std::chrono::steady_clock::now());
    cpu_s_.push_back(processCpuSeconds());
  }
  const std::vector<std::chrono::steady_clock::time_point>& wall() const noexcept { return wall_; }
  const std::vector<double>& cpuSeconds() const noexcept { return cpu_s_; }

 private:
  std::vector<std::chrono::steady_clock::time_point> wall_;
  std::vector<double> cpu_s_;
};

// One sample: every aircraft decides (its own instance of `strategy`), moves, and every pair within 2 km is observed.
// `threads`: Traffic::threads (0: TBB's default arena, the machine's cores).
//
// The time per sample is a running flight's: from the first node (sample 0, its decisions and pairs done) to the
// final one, over the samples after the first. That interval holds their 4 rounds of decisions and 5 of moves and
// pairs (the final node's), so a sample is counted with one move and pairs too many. The flight's start, its state
// built and touched for the first time and sample 0 flown, is `start_ms`: on a host whose page faults are dear it is
// most of a 5-sample flight (docs/swarm.md section 6.4).
void swarmSample(benchmark::State& st, const char* strategy, int threads = 0) {
  const auto n = static_cast<std::size_t>(st.range(0));
  // es-robust keeps a silent track for its tracker's drop time: room for the neighbours of that many decisions, as
  // makeStrategies builds it in a swarm.
  const std::size_t tracks = std::string_view(strategy) == "es-robust"
                                 ? strategies::tracksForNeighbours(kMaxNeighbours, 1.0, robust::TrackerParams{}.drop_after_s)
                                 : kMaxNeighbours;
  const Flows flows(n);
  std::vector<std::unique_ptr<strategies::Strategy>> pilots;
  std::vector<sim::EquippedAircraft> equipped(n);
  const double samples = 5.0;
  std::size_t decisions = 0;
  double flown_s = 0.0, flown_cpu_s = 0.0, start_s = 0.0;
  for (auto _ : st) {
    pilots.clear();
    for (std::size_t i = 0; i < n; ++i) {
      strategies::StrategyContext c;
      const Vec3 v = velocityFrom(flows.speed[i], flows.heading[i], 0.0);
      c.plan = core::PlannedPath(flows.position[i], v, 0.0);
      c.guidance.avoidance.r_safe_m = 150.0;
      c.guidance.t_sam_s = 1.0;
      c.max_intruders = tracks;
      pilots.push_back(strategies::makeStrategy(strategy, c));
      equipped[i].initial.position_m = flows.position[i];
      equipped[i].initial.speed_mps = flows.speed[i];
      equipped[i].initial.heading_rad = flows.heading[i];
      equipped[i].pilot = pilots.back().get();
    }
    sim::Traffic t;
    t.equipped = equipped;
    t.duration_s = samples;
    t.conflict_range_m = kConflictRangeM;
    t.max_neighbours = kMaxNeighbours;
    t.threads = threads;
    sim::TrafficSeparationObserver separation(n, 150.0, 150.0);
    NodeClock clock(static_cast<std::size_t>(samples) + 1);
    sim::TrafficObserver* observers[] = {&separation, &clock};
    // Only the flight is timed (building 100,000 strategies is not a sample).
    const auto start = std::chrono::steady_clock::now();
    sim::flyTraffic(t, sim::IntegrationPolicy::perSample(1.0, {}), observers);
    const std::chrono::steady_clock::time_point first = clock.wall().front();
    const double s = std::chrono::duration<double>(clock.wall().back() - first).count();
    flown_cpu_s += clock.cpuSeconds().back() - clock.cpuSeconds().front();
    st.SetIterationTime(s / (samples - 1.0));  // per sample after the first
    flown_s += s;
    start_s += std::chrono::duration<double>(first - start).count();
    benchmark::DoNotOptimize(separation.overall().d_m);
    decisions += n * static_cast<std::size_t>(samples - 1.0);
  }
  // Wall and CPU (every thread) per aircraft-sample of a running flight: decision, neighbour search, move and pairs,
  // all in (the final node's pairs too).
  st.counters["agent_decision_us"] = flown_s / static_cast<double>(decisions) * 1e6;
  st.counters["agent_decision_cpu_us"] = flown_cpu_s / static_cast<double>(decisions) * 1e6;
  st.counters["sim_s_per_wall_s"] = (samples - 1.0) * static_cast<double>(st.iterations()) / flown_s;
  st.counters["start_ms"] = start_s / static_cast<double>(st.iterations()) * 1e3;
  st.SetLabel(std::string(strategy) + ", flows at 1 per km^3 in a 300 m band, 2 km conflict range, 8 neighbours, 5 samples per iteration");
}

void BM_SwarmSample(benchmark::State& st) { swarmSample(st, "es"); }
BENCHMARK(BM_SwarmSample)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseManualTime();
// The same on an arena of a given number of threads (BM_SwarmSampleThreads/N/threads): what one thread costs, and
// what a second adds.
void BM_SwarmSampleThreads(benchmark::State& st) { swarmSample(st, "es", static_cast<int>(st.range(1))); }
BENCHMARK(BM_SwarmSampleThreads)->Args({10000, 1})->Args({10000, 2})->Unit(benchmark::kMillisecond)->UseManualTime();
// es-robust (docs/swarm.md section 6.4). Its target's 10,000 aircraft need about 6.3 GB (0.65 MB of tracker per
// aircraft at 8 neighbours), more than `make bench` may take of a small machine: /10000 is registered only when the
// environment asks for it, DECONFLICT_BENCH_LARGE=1 (docs/performance.md).
void BM_SwarmSampleRobust(benchmark::State& st) { swarmSample(st, "es-robust"); }
BENCHMARK(BM_SwarmSampleRobust)->Arg(1000)->Unit(benchmark::kMillisecond)->UseManualTime();
bool largeBenchmarksAsked() {
  const char* v = std::getenv("DECONFLICT_BENCH_LARGE");
  return v != nullptr && *v != '\0' && std::string_view(v) != "0";
}
[[maybe_unused]] const bool kLargeRegistered = [] {
  if (largeBenchmarksAsked())
    benchmark::RegisterBenchmark("BM_SwarmSampleRobust", BM_SwarmSampleRobust)
        ->Arg(10000)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime();
  return true;
}();

// The index alone: build over N points, then one radius query per point (counting what it finds).
void BM_SwarmIndexGrid(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const Flows flows(n);
  sim::spatial::SpatialGrid grid(n);
  std::size_t found = 0;
  for (auto _ : st) {
    grid.build(flows.position, kConflictRangeM);
    for (const Vec3& p : flows.position) grid.forEachWithin(p, kConflictRangeM, [&](std::uint32_t, double) { ++found; });
  }
  benchmark::DoNotOptimize(found);
  st.counters["found_per_query"] = static_cast<double>(found) / static_cast<double>(st.iterations() * n);
}
BENCHMARK(BM_SwarmIndexGrid)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

struct PointCloud {
  const std::vector<Vec3>* p;
  std::size_t kdtree_get_point_count() const { return p->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*p)[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

// Counts the points within the radius without storing them (as the engine's visit does).
struct CountWithin {
  double radius2;
  std::size_t count = 0;
  std::size_t size() const { return count; }
  bool full() const { return true; }
  bool addPoint(double d2, std::uint32_t) {
    if (d2 <= radius2) ++count;
    return true;
  }
  double worstDist() const { return radius2; }
};

void BM_SwarmIndexKdTree(benchmark::State& st) {
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 3>;
  const auto n = static_cast<std::size_t>(st.range(0));
  const Flows flows(n);
  const PointCloud cloud{&flows.position};
  std::size_t found = 0;
  for (auto _ : st) {
    Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();
    for (const Vec3& p : flows.position) {
      CountWithin r{kConflictRangeM * kConflictRangeM};
      const double q[3] = {p.x(), p.y(), p.z()};
      tree.findNeighbors(r, q, nanoflann::SearchParams(32, 0.0, false));
      found += r.count;
    }
  }
  benchmark::DoNotOptimize(found);
  st.counters["found_per_query"] = static_cast<double>(found) / static_cast<double>(st.iterations() * n);
}
BENCHMARK(BM_SwarmIndexKdTree)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
