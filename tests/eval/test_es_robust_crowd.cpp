// es-robust's look-ahead in a crowd (EsRobustParams::crowd_intruders, docs/swarm.md section 6.2.3): the symmetric
// swaps of sixteen aircraft finish within 1.3 x the straight-line time, and the crowd's look-ahead is the time to
// reverse course plus a decision, used only from crowd_intruders intruders shown.
#include <deconflict/eval/sweep.hpp>
#include <deconflict/eval/traffic.hpp>
#include <deconflict/eval/workloads.hpp>
#include <deconflict/strategies/es_robust.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace deconflict::eval {
namespace {

// The swaps of sixteen aircraft with the rules of the air: no loss, every aircraft arrives, the last within 1.3 x
// its straight-line time. With the 60 s look-ahead in the crowd (main before this change) the circle finished at
// 2.025 x and the sphere at 1.375 x: the aircraft avoided tubes a minute ahead in 56 to 89 % of their samples.
TEST(EsRobustCrowd, SixteenAircraftSwappingFinishWithinOnePointThreeOfTheStraightLineTime) {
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

strategies::StrategyContext contextAt(double speed_mps) {
  strategies::StrategyContext c;
  c.plan = core::PlannedPath::route(Vec3(0.0, 0.0, 1000.0), {Vec3(10000.0, 0.0, 1000.0)}, speed_mps);
  c.guidance.t_sam_s = 1.0;
  c.max_intruders = 8;
  return c;
}

core::StrategyInput inputWith(std::vector<core::IntruderState>& intruders, std::size_t n) {
  intruders.clear();
  for (std::size_t i = 0; i < n; ++i) {
    core::IntruderState b;
    b.id = static_cast<int>(i);
    b.position_m = Vec3(5000.0, 2000.0 + 1000.0 * static_cast<double>(i), 1000.0);
    b.velocity_mps = Vec3(-50.0, 0.0, 0.0);
    intruders.push_back(b);
  }
  core::StrategyInput in;
  in.t_s = 0.0;
  in.own.position_m = Vec3(0.0, 0.0, 1000.0);
  in.own.velocity_mps = Vec3(50.0, 0.0, 0.0);
  in.intruders = intruders;
  return in;
}

// The crowd's look-ahead: pi / turn rate at the plan's speed in whole decisions, plus one (19 s at 50 m/s and
// 10 deg/s; at 100 m/s the bank limit's rate g tan(45 deg) / V = 5.6 deg/s gives 33 + 1 s), taken from
// crowd_intruders intruders shown; below, or with crowd_intruders 0, the planner's horizon_s.
TEST(EsRobustCrowd, TheCrowdsLookAheadIsTheTimeToReverseCourseFromCrowdIntrudersShown) {
  std::vector<core::IntruderState> intruders;
  struct Case {
    double speed_mps;
    std::size_t shown;
    int crowd_intruders;
    double horizon_s;
  };
  const model::FixedWingLimits lim;
  const double at100 = std::ceil(kPi / lim.turnRateMaxAt(100.0)) + 1.0;
  for (const Case c : {Case{50.0, 3, 4, 60.0}, Case{50.0, 4, 4, 19.0}, Case{50.0, 8, 4, 19.0}, Case{50.0, 8, 0, 60.0},
                       Case{50.0, 1, 1, 19.0}, Case{100.0, 5, 4, at100}}) {
    strategies::StrategyContext ctx = contextAt(c.speed_mps);
    ctx.strategy_params["es-robust"]["crowd_intruders"] = c.crowd_intruders;
    strategies::EsRobustStrategy s(ctx);
    const core::StrategyInput in = inputWith(intruders, c.shown);
    (void)s.decide(in);
    EXPECT_DOUBLE_EQ(s.planner().params().horizon_s, c.horizon_s) << c.speed_mps << " " << c.shown << " " << c.crowd_intruders;
  }
  EXPECT_GT(at100, 19.0);
  // A given crowd look-ahead is taken, never beyond horizon_s.
  strategies::StrategyContext ctx = contextAt(50.0);
  ctx.strategy_params["es-robust"]["crowd_horizon_s"] = 30.0;
  strategies::EsRobustStrategy given(ctx);
  (void)given.decide(inputWith(intruders, 6));
  EXPECT_DOUBLE_EQ(given.planner().params().horizon_s, 30.0);
  ctx.strategy_params["es-robust"]["crowd_horizon_s"] = 90.0;
  strategies::EsRobustStrategy capped(ctx);
  (void)capped.decide(inputWith(intruders, 6));
  EXPECT_DOUBLE_EQ(capped.planner().params().horizon_s, 60.0);
}

// The defaults are not listed (every es-robust summary keeps its bytes); set, they are; a bad value is named.
TEST(EsRobustCrowd, TheCrowdParametersAreListedWhenSetAndABadOneIsNamed) {
  auto listed = [](const strategies::ParameterList& l, const std::string& key) {
    for (const auto& [k, v] : l)
      if (k == key) return true;
    return false;
  };
  strategies::StrategyContext ctx = contextAt(50.0);
  const strategies::ParameterList defaults = strategies::EsRobustStrategy(ctx).parameters();
  EXPECT_FALSE(listed(defaults, "crowd_intruders"));
  EXPECT_FALSE(listed(defaults, "crowd_horizon_s"));
  ctx.strategy_params["es-robust"]["crowd_intruders"] = 0;
  ctx.strategy_params["es-robust"]["crowd_horizon_s"] = 25.0;
  const strategies::ParameterList set = strategies::EsRobustStrategy(ctx).parameters();
  EXPECT_TRUE(listed(set, "crowd_intruders"));
  EXPECT_TRUE(listed(set, "crowd_horizon_s"));
  ctx.strategy_params["es-robust"]["crowd_horizon_s"] = -1.0;
  try {
    strategies::EsRobustStrategy bad(ctx);
    ADD_FAILURE() << "a negative crowd_horizon_s was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("crowd_horizon_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace deconflict::eval
