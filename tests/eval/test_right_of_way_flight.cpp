// The right-of-way rule flown (core/right_of_way.hpp): two equipped aircraft head-on choose complementary
// manoeuvres (both turn right), and the mirror-symmetric swap that es-robust lost without it is kept apart.
#include <deconflict/eval/sweep.hpp>
#include <deconflict/eval/traffic.hpp>
#include <deconflict/eval/workloads.hpp>

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

namespace deconflict::eval {
namespace {

struct Rows final : TrafficTraceSink {
  void write(const TrafficTraceRow& row) override { by_aircraft[row.aircraft].push_back(row); }
  std::map<int, std::vector<TrafficTraceRow>> by_aircraft;
};

sim::Scenario headOnPair(const std::string& strategy, const std::string& rule) {
  WorkloadParams p;
  p.agents = 2;  // two aircraft on a circle, each to the other's start: exactly head-on, mirror-symmetric
  sim::Scenario s = makeWorkload("circle", p);
  if (!rule.empty()) s.strategy_params[strategy]["right_of_way"] = rule;
  return s;
}

// The first avoidance of each aircraft turns it right: its velocity a few samples on is clockwise of the one it
// started avoiding with (both right: their relative velocity turns the same way for both, and they pass).
TEST(RightOfWayFlight, TwoEquippedAircraftHeadOnBothTurnRight) {
  for (const std::string strategy : {"es-robust", "es"}) {
    const sim::Scenario s = headOnPair(strategy, "rules-of-the-air");
    Rows rows;
    TrafficFlightOptions o;
    o.strategy = strategy;
    o.sink = &rows;
    const TrafficSummary t = flyScenarioTraffic(s, o, sweepPolicy(s));
    ASSERT_EQ(rows.by_aircraft.size(), 2u);
    for (const auto& [aircraft, trace] : rows.by_aircraft) {
      std::size_t first = trace.size();
      for (std::size_t k = 0; k < trace.size(); ++k) {
        if (trace[k].phase == core::ReportedPhase::kAvoiding) {
          first = k;
          break;
        }
      }
      ASSERT_LT(first + 3, trace.size()) << strategy << " aircraft " << aircraft << " never avoided";
      const Vec3 before = first > 0 ? trace[first - 1].velocity_mps : trace[first].velocity_mps;
      const Vec3 after = trace[first + 3].velocity_mps;
      EXPECT_LT(before.x() * after.y() - before.y() * after.x(), 0.0) << strategy << " aircraft " << aircraft;
    }
    EXPECT_EQ(t.los_pairs, 0u) << strategy;
  }
}

// The exact swap of two aircraft. es-robust without a rule lost it (docs/swarm.md 6.2: both picked the same sense of a
// vertical or horizontal side in a mirror; with the tube of section 8.3 alone, by 0.4 m); the id rule, which pairs
// only the vertical senses, left it 2.8 m inside r_safe. Since a route's destination is flown to (section 6.2.2:
// the way back is the direct course, the reference the avoidance departs from), the two aircraft resolve to the same
// side in their own frames with or without a rule (each turns right), 193.9 m apart, and both arrive; the rules of
// the air give the same flight.
TEST(RightOfWayFlight, TheMirrorSymmetricPairNoLongerMirrorsIntoALoss) {
  TrafficFlightOptions o;
  o.strategy = "es-robust";
  for (const std::string rule : {"", "id", "rules-of-the-air"}) {
    const sim::Scenario s = headOnPair("es-robust", rule);
    const TrafficSummary t = flyScenarioTraffic(s, o, sweepPolicy(s));
    EXPECT_EQ(t.los_pairs, 0u) << rule;
    EXPECT_GT(t.min_separation_m, 1.2 * s.guidance.avoidance.r_safe_m) << rule;
    EXPECT_EQ(t.arrived, 2u) << rule;
  }
}

// The symmetric swaps of sixteen aircraft (docs/swarm.md 6.2.2 and 6.2.3), es-robust with the rules of the air: no
// loss of separation, every aircraft arrives, the last within 1.3 x its straight-line time, on the circle and on the
// sphere. Before a route's destination was flown to (EsRobustStrategy::directCourse), 12 to 14 of 16 arrived on the
// circle: those an avoidance carried past their antipode took the way back along the route's extension and flew on
// away from it. Before the crowd's short look-ahead (EsRobustParams::crowd_intruders) the circle finished at
// 2.025 x and the sphere at 1.375 x: the aircraft avoided tubes a minute ahead in most of their samples.
TEST(RightOfWayFlight, SixteenAircraftSwappingWithTheRulesOfTheAirAllArrive) {
  for (const std::string workload : {"circle", "sphere"}) {
    WorkloadParams p;
    p.agents = 16;
    sim::Scenario s = makeWorkload(workload, p);
    s.strategy_params["es-robust"]["right_of_way"] = std::string("rules-of-the-air");
    TrafficFlightOptions o;
    o.strategy = "es-robust";
    const TrafficSummary t = flyScenarioTraffic(s, o, sweepPolicy(s));
    EXPECT_EQ(t.los_pairs, 0u) << workload;
    EXPECT_EQ(t.nmac_pairs, 0u) << workload;
    EXPECT_EQ(t.arrived, 16u) << workload;
    EXPECT_LE(t.max_arrival_ratio, 1.3) << workload;
  }
}

// The smaller symmetric swaps, 2, 4 and 8 aircraft on the circle and on the sphere (docs/swarm.md 6.2.3: below the
// crowd's 4 intruders at N = 2 and 4, with it at 8), es-robust with the rules of the air: no loss of separation,
// every aircraft arrives, the last within 1.3 x its straight-line time (measured 0.975 to 1.000 on 6.2.3's code).
TEST(RightOfWayFlight, SmallSwapsWithTheRulesOfTheAirKeepApartAndArriveInTime) {
  for (const std::string workload : {"circle", "sphere"}) {
    for (const int n : {2, 4, 8}) {
      WorkloadParams p;
      p.agents = n;
      sim::Scenario s = makeWorkload(workload, p);
      s.strategy_params["es-robust"]["right_of_way"] = std::string("rules-of-the-air");
      TrafficFlightOptions o;
      o.strategy = "es-robust";
      const TrafficSummary t = flyScenarioTraffic(s, o, sweepPolicy(s));
      EXPECT_EQ(t.los_pairs, 0u) << workload << " " << n;
      EXPECT_GT(t.min_separation_m, s.guidance.avoidance.r_safe_m) << workload << " " << n;
      EXPECT_EQ(t.arrived, static_cast<std::size_t>(n)) << workload << " " << n;
      EXPECT_LE(t.max_arrival_ratio, 1.3) << workload << " " << n;
    }
  }
}

// The rule is a parameter of es and es-robust alone, named in their parameters only when set; any other word is
// refused naming the key, and a strategy without the rule refuses the key.
TEST(RightOfWayFlight, TheRuleIsADocumentedParameterAndABadOneIsNamed) {
  sim::Scenario s = headOnPair("es-robust", "rules-of-the-air");
  TrafficFlightOptions o;
  o.strategy = "es-robust";
  s.strategy_params["es-robust"]["right_of_way"] = std::string("left");
  try {
    (void)flyScenarioTraffic(s, o, sweepPolicy(s));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "strategy_params.es-robust.right_of_way = left must be none, rules-of-the-air or id");
  }
  s.strategy_params.clear();
  s.strategy_params["orca"]["right_of_way"] = std::string("id");
  o.strategy = "orca";
  EXPECT_THROW((void)flyScenarioTraffic(s, o, sweepPolicy(s)), std::invalid_argument);
}

}  // namespace
}  // namespace deconflict::eval
