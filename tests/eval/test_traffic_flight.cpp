// A scenario's traffic through the traffic engine: the summary's figures against flights whose outcome is known,
// the single-ownship flight it must agree with, the workloads, and the bytes for any thread count.
// GCC 12 at -O2 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329) in the keys below.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <deconflict/eval/flight.hpp>
#include <deconflict/eval/sweep.hpp>
#include <deconflict/eval/traffic.hpp>
#include <deconflict/eval/workloads.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/io/traffic.hpp>
#include <deconflict/strategies/registry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace deconflict::eval {
namespace {

TEST(TrafficFlight, NoAvoidanceOnTheCircleLosesEveryPairAtTheCentreAndArrivesOnTime) {
  WorkloadParams p;
  p.agents = 6;
  const sim::Scenario s = makeWorkload("circle", p);
  TrafficFlightOptions o;
  o.strategy = "none";
  const TrafficSummary t = flyScenarioTraffic(s, o, sweepPolicy(s));
  EXPECT_EQ(t.aircraft, 6u);
  EXPECT_EQ(t.equipped, 6u);
  EXPECT_EQ(t.los_pairs, 15u);   // every pair meets at the centre
  EXPECT_EQ(t.nmac_pairs, 15u);
  EXPECT_EQ(t.losses.size(), 15u);
  EXPECT_LT(t.min_separation_m, 1.0);
  EXPECT_EQ(t.arrived, 6u);
  EXPECT_EQ(t.not_arrived, 0u);
  // Straight flight on its route: no extra distance; it arrives within r_safe (the arrival radius) of the antipode,
  // at most 3 s (r_safe / speed) before the route's end, at a sample.
  EXPECT_NEAR(t.mean_extra_distance_m, -150.0, 50.0 + 1e-6);
  EXPECT_LE(t.mean_extra_time_s, 0.0);
  EXPECT_GE(t.mean_extra_time_s, -3.0 - 1e-9);
  EXPECT_EQ(t.decisions, 6u * static_cast<std::size_t>(s.duration_s));
  EXPECT_NEAR(t.los_per_flight_hour, 15.0 / t.flight_hours, 1e-9);
  EXPECT_GT(t.agent_decision_p99_us, 0.0);
}

TEST(TrafficFlight, OneEquippedAircraftMeasuresWhatTheOwnshipFlightMeasures) {
  // A paper case flown as traffic: the equipped-scripted minimum is the single-ownship flight's d_min, to the bit.
  for (const char* name : {"es", "es-robust", "orca"}) {
    const io::LoadedScenario l = io::loadScenario(io::findPaperScenarios() / "case7.yaml");
    const sim::IntegrationPolicy policy = sweepPolicy(l.scenario);
    auto strategy = strategies::makeStrategy(name, l.scenario);
    const ScenarioRun run = flyScenario(l.scenario, *strategy, nullptr, policy);
    TrafficFlightOptions o;
    o.strategy = name;
    o.pair_range_m = 1e6;
    const TrafficSummary t = flyScenarioTraffic(l.scenario, o, policy);
    EXPECT_EQ(t.by_kind[static_cast<int>(sim::PairKind::kEquippedScripted)].min_separation_m, run.run.metrics.d_min_m)
        << name;
    EXPECT_EQ(t.los_pairs > 0, run.run.metrics.loss_of_separation) << name;
  }
}

TEST(TrafficFlight, SameSummaryForAnyThreadCount) {
  WorkloadParams p;
  p.agents = 80;
  p.seed = 4;
  const sim::Scenario s = makeWorkload("corridor", p);
  auto fly = [&](int threads) {
    TrafficFlightOptions o;
    o.strategy = "es";
    o.threads = threads;
    const TrafficSummary t = flyScenarioTraffic(s, o, sweepPolicy(s));
    std::string key = std::to_string(t.min_separation_m) + " " + std::to_string(t.los_pairs);
    for (const AircraftOutcome& a : t.outcomes) key += " " + std::to_string(a.flown_m) + "/" + std::to_string(a.arrival_s);
    return key;
  };
  const std::string one = fly(1);
  EXPECT_EQ(fly(2), one);
  EXPECT_EQ(fly(0), one);
}

TEST(Workloads, EveryWorkloadBuildsValidatesAndReadsBackFromItsFile) {
  for (std::string_view name : workloadNames()) {
    WorkloadParams p;
    p.agents = 12;
    const sim::Scenario s = makeWorkload(name, p);
    ASSERT_EQ(s.aircraft.size(), 12u) << name;
    EXPECT_EQ(s.equippedCount(), 12u);
    EXPECT_GT(s.duration_s, 60.0);
    // Every aircraft can reach its destination in the time limit flying straight.
    for (const sim::AircraftSpec& a : s.aircraft) {
      EXPECT_TRUE(a.plan().isRoute());
      EXPECT_LE(a.plan().routeDuration(), s.duration_s) << name << " " << a.id;
      // Within the climb and dive limits.
      EXPECT_LE(std::abs(elevationOf(a.own.velocity_mps)), a.limits.climb_max_rad) << name;
    }
    const std::string yaml = io::aircraftScenarioYaml(s, "es", "test");
    const sim::Scenario back = io::loadScenarioText(yaml, std::string(name) + ".yaml").scenario;
    ASSERT_EQ(back.aircraft.size(), s.aircraft.size());
    for (std::size_t i = 0; i < s.aircraft.size(); ++i) {
      EXPECT_LT((back.aircraft[i].own.position_m - s.aircraft[i].own.position_m).norm(), 1e-5);
      EXPECT_LT((back.aircraft[i].plan().routeEnd() - s.aircraft[i].plan().routeEnd()).norm(), 1e-5);
    }
    EXPECT_EQ(back.traffic.max_neighbours, s.traffic.max_neighbours);
    EXPECT_EQ(back.duration_s, s.duration_s);
  }
  EXPECT_THROW(makeWorkload("spiral", {}), std::invalid_argument);
  WorkloadParams one;
  one.agents = 1;
  EXPECT_THROW(makeWorkload("circle", one), std::invalid_argument);
  // A density past one aircraft per 10-m cube is refused by name, as the CLI refuses it (the Python call takes
  // this path).
  WorkloadParams packed;
  packed.density_per_km3 = 1e7;
  try {
    (void)makeWorkload("flows", packed);
    ADD_FAILURE() << "flows at 1e7 per km^3 was built";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "swarm workload: density_per_km3: density 1e+07 per km^3 exceeds the bound 1e+06 per km^3");
  }
}

TEST(Workloads, SameSeedSameTrafficOtherSeedOther) {
  WorkloadParams p;
  p.agents = 20;
  const sim::Scenario a = makeWorkload("flows", p), b = makeWorkload("flows", p);
  p.seed = 2;
  const sim::Scenario c = makeWorkload("flows", p);
  EXPECT_EQ(a.aircraft[7].own.position_m, b.aircraft[7].own.position_m);
  EXPECT_NE(a.aircraft[7].own.position_m, c.aircraft[7].own.position_m);
}

}  // namespace
}  // namespace deconflict::eval
