// es-robust's look-ahead in a crowd (EsRobustParams::crowd_intruders, docs/swarm.md section 6.2.3): the time to
// reverse course plus a decision, used only from crowd_intruders intruders shown. What it does to the symmetric
// swaps: RightOfWayFlight.SixteenAircraftSwappingWithTheRulesOfTheAirAllArrive.
#include <deconflict/strategies/es_robust.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace deconflict::strategies {
namespace {

StrategyContext contextAt(double speed_mps) {
  StrategyContext c;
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
    StrategyContext ctx = contextAt(c.speed_mps);
    ctx.strategy_params["es-robust"]["crowd_intruders"] = c.crowd_intruders;
    EsRobustStrategy s(ctx);
    const core::StrategyInput in = inputWith(intruders, c.shown);
    (void)s.decide(in);
    EXPECT_DOUBLE_EQ(s.planner().params().horizon_s, c.horizon_s) << c.speed_mps << " " << c.shown << " " << c.crowd_intruders;
  }
  EXPECT_GT(at100, 19.0);
  // A given crowd look-ahead is taken, never beyond horizon_s.
  StrategyContext ctx = contextAt(50.0);
  ctx.strategy_params["es-robust"]["crowd_horizon_s"] = 30.0;
  EsRobustStrategy given(ctx);
  (void)given.decide(inputWith(intruders, 6));
  EXPECT_DOUBLE_EQ(given.planner().params().horizon_s, 30.0);
  ctx.strategy_params["es-robust"]["crowd_horizon_s"] = 90.0;
  EsRobustStrategy capped(ctx);
  (void)capped.decide(inputWith(intruders, 6));
  EXPECT_DOUBLE_EQ(capped.planner().params().horizon_s, 60.0);
}

// The defaults are not listed (every es-robust summary keeps its bytes); set, they are; a bad value is named.
TEST(EsRobustCrowd, TheCrowdParametersAreListedWhenSetAndABadOneIsNamed) {
  auto listed = [](const ParameterList& l, const std::string& key) {
    for (const auto& [k, v] : l)
      if (k == key) return true;
    return false;
  };
  StrategyContext ctx = contextAt(50.0);
  const ParameterList defaults = EsRobustStrategy(ctx).parameters();
  EXPECT_FALSE(listed(defaults, "crowd_intruders"));
  EXPECT_FALSE(listed(defaults, "crowd_horizon_s"));
  ctx.strategy_params["es-robust"]["crowd_intruders"] = 0;
  ctx.strategy_params["es-robust"]["crowd_horizon_s"] = 25.0;
  const ParameterList set = EsRobustStrategy(ctx).parameters();
  EXPECT_TRUE(listed(set, "crowd_intruders"));
  EXPECT_TRUE(listed(set, "crowd_horizon_s"));
  ctx.strategy_params["es-robust"]["crowd_horizon_s"] = -1.0;
  try {
    EsRobustStrategy bad(ctx);
    ADD_FAILURE() << "a negative crowd_horizon_s was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("crowd_horizon_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace deconflict::strategies
