// ES on waypoint routes in a flow: an aircraft whose avoidance (and the hold after it) carried it past its
// destination turns back to it instead of joining its route's extension (docs/design.md section 4.8; docs/swarm.md
// section 6.3).
#include <deconflict/eval/sweep.hpp>
#include <deconflict/eval/traffic.hpp>
#include <deconflict/eval/workloads.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/io/traffic.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace deconflict::eval {
namespace {

TEST(RouteArrival, EsAircraftThatPassedTheirDestinationWhileAvoidingFlyBackToIt) {
  // `deconflict swarm flows --agents 150 --density-per-km3 1 --duration-s 300 --strategy es`: the flight of its
  // scenario.yaml. Before the rule 30 of the 150 did not arrive; these ten of them passed their destination while
  // holding or recovering and then recovered onto their route's extension (u44: 876 m abeam of its destination in a
  // 100 s hold, then nominal along the extension to 8.8 km past it).
  WorkloadParams p;
  p.agents = 150;
  p.density_per_km3 = 1.0;
  p.duration_s = 300.0;
  const sim::Scenario built = makeWorkload("flows", p);
  const sim::Scenario s = io::loadScenarioText(io::aircraftScenarioYaml(built, "es", "test"), "flows.yaml").scenario;
  TrafficFlightOptions o;
  o.strategy = "es";
  const TrafficSummary t = flyScenarioTraffic(s, o, sweepPolicy(s));
  for (const std::string id : {"u1", "u44", "u47", "u48", "u51", "u56", "u97", "u99", "u118", "u141"}) {
    const auto it = std::find_if(t.outcomes.begin(), t.outcomes.end(), [&](const AircraftOutcome& a) { return a.id == id; });
    ASSERT_NE(it, t.outcomes.end()) << id;
    EXPECT_TRUE(it->arrived) << id;
  }
  EXPECT_EQ(t.arrived + t.not_arrived, 150u);
  EXPECT_LE(t.not_arrived, 20u);
}

}  // namespace
}  // namespace deconflict::eval
