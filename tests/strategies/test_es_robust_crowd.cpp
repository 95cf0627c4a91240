// es-robust's look-ahead in a crowd (EsRobustParams::crowd_intruders, docs/swarm.md section 6.2.3): the time to
// reverse course plus a decision, used only from crowd_intruders intruders shown. What it does to the symmetric
// swaps: RightOfWayFlight.SixteenAircraftSwappingWithTheRulesOfTheAirAllArrive.
#include <deconflict/robust/planner.hpp>
#include <deconflict/robust/tracker.hpp>
#include <deconflict/strategies/es_robust.hpp>
#include <deconflict/types.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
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
    EXPECT_DOUBLE_EQ(s.planner().horizon(), c.horizon_s) << c.speed_mps << " " << c.shown << " " << c.crowd_intruders;
  }
  EXPECT_GT(at100, 19.0);
  // A given crowd look-ahead is taken, never beyond horizon_s.
  StrategyContext ctx = contextAt(50.0);
  ctx.strategy_params["es-robust"]["crowd_horizon_s"] = 30.0;
  EsRobustStrategy given(ctx);
  (void)given.decide(inputWith(intruders, 6));
  EXPECT_DOUBLE_EQ(given.planner().horizon(), 30.0);
  ctx.strategy_params["es-robust"]["crowd_horizon_s"] = 90.0;
  EsRobustStrategy capped(ctx);
  (void)capped.decide(inputWith(intruders, 6));
  EXPECT_DOUBLE_EQ(capped.planner().horizon(), 60.0);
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

// `n` intruders within 2.5 km at 50 m/s, tracked from three exact reports 1 s apart: on straight lines, or with
// `drifting` every second one drifting sideways faster and faster (the fit's CT and CA members then part from CV).
void trackCrowd(std::mt19937_64& rng, robust::Tracker& tracker, std::size_t n, bool drifting = false) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<core::IntruderState> b(n);
  std::vector<Vec3> p0(n), v0(n);
  for (std::size_t i = 0; i < n; ++i) {
    p0[i] = Vec3(2500.0 * u(rng), 2500.0 * u(rng), 1000.0 + 150.0 * u(rng));
    const double heading = kPi * u(rng);
    v0[i] = Vec3(50.0 * std::cos(heading), 50.0 * std::sin(heading), 2.0 * u(rng));
  }
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      b[i].id = static_cast<int>(i);
      const double drift = drifting && i % 2 == 1 ? 2.0 * static_cast<double>(k * k) : 0.0;
      b[i].position_m = p0[i] + v0[i] * static_cast<double>(k) + Vec3(0.0, drift, 0.0);
      b[i].velocity_mps = v0[i];
    }
    tracker.update(k, std::span<const core::IntruderState>(b.data(), n));
  }
}

// Two planners that predicted the same estimates search bit for bit alike from `start`; the first's result.
robust::PlanResult expectSameSearch(const robust::Planner& x, const robust::Planner& y, const robust::OwnshipKinematics& start,
                                    const robust::HoldCommand& reference, int trial) {
  EXPECT_EQ(x.predictions().size(), y.predictions().size()) << trial;
  const double m_x = x.holdMargin(start, reference), m_y = y.holdMargin(start, reference);
  EXPECT_TRUE(m_x == m_y || (std::isnan(m_x) && std::isnan(m_y))) << trial << " " << m_x << " " << m_y;
  const robust::PlanResult a = x.solve(start, reference, {}), c = y.solve(start, reference, {});
  EXPECT_EQ(a.command.heading_rad, c.command.heading_rad) << trial;
  EXPECT_EQ(a.command.elevation_rad, c.command.elevation_rad) << trial;
  EXPECT_EQ(a.command.speed_mps, c.command.speed_mps) << trial;
  EXPECT_EQ(a.margin_m, c.margin_m) << trial;
  EXPECT_EQ(a.mode, c.mode) << trial;
  EXPECT_EQ(a.status, c.status) << trial;
  EXPECT_EQ(a.evaluations, c.evaluations) << trial;
  EXPECT_EQ(a.boundary_slope, c.boundary_slope) << trial;
  return a;
}

// The predictions of a decision in the thread's workspace (Planner::Workspace::kThread, docs/swarm.md section 6.5),
// shared with other planners of the thread that predict between its decisions (other capacities, horizons, node
// spacings, so the workspace grows and is re-spaced under it): over seeded crowds, every search and margin is the
// bits of a planner with a workspace of its own, and predictions() is empty once another planner has predicted.
TEST(EsRobustCrowd, AThreadsWorkspaceSearchesAsAPlannerOfItsOwn) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const model::FixedWingLimits lim;
  const core::WellClearVolume cylinder = core::WellClearVolume::cylinder(1200.0, 140.0);
  int checked = 0, avoiding = 0;
  for (int trial = 0; trial < 120; ++trial) {
    robust::PlannerParams params, other_params;
    params.horizon_s = trial % 3 == 0 ? 60.0 : (trial % 3 == 1 ? 19.0 : 33.5);
    params.node_spacing_s = trial % 4 == 3 ? 2.0 : 1.0;
    other_params.horizon_s = trial % 5 == 0 ? 90.0 : 45.0;
    other_params.node_spacing_s = trial % 7 == 0 ? 2.0 : 1.0;
    const std::size_t n = 2 + static_cast<std::size_t>(trial % 7);
    const std::size_t other_n = 1 + static_cast<std::size_t>((5 * trial) % 11);
    robust::Planner own(params, robust::TubeParams{}, lim, 1.0, 500.0, n, 20.0);
    robust::Planner shared(params, robust::TubeParams{}, lim, 1.0, 500.0, n, 20.0, robust::Planner::Workspace::kThread);
    robust::Planner other(other_params, robust::TubeParams{}, lim, 1.0, 500.0, other_n, 20.0,
                          robust::Planner::Workspace::kThread);
    ASSERT_EQ(shared.workspace(), robust::Planner::Workspace::kThread);
    ASSERT_EQ(own.workspace(), robust::Planner::Workspace::kOwn);
    if (trial % 2 == 1) {
      own.setVolume(cylinder, 1.2);
      shared.setVolume(cylinder, 1.2);
    }
    robust::Tracker tracker(robust::TrackerParams{}, n), other_tracker(robust::TrackerParams{}, other_n);
    trackCrowd(rng, tracker, n, true);
    trackCrowd(rng, other_tracker, other_n, true);
    const double heading = kPi * u(rng);
    const Vec3 own_v(50.0 * std::cos(heading), 50.0 * std::sin(heading), 0.0);
    const robust::OwnshipKinematics start = robust::kinematicsOf(Vec3(200.0 * u(rng), 200.0 * u(rng), 1000.0), own_v, 0.0);
    const robust::HoldCommand reference{heading, 0.0, 50.0};
    const robust::HoldCommand other_reference{heading + 1.0, 0.0, 50.0};
    // Another planner's decision first, then this one's, then the other's again and this one's once more.
    for (int round = 0; round < 2; ++round) {
      other.predict(other_tracker.estimates());
      (void)other.solve(start, other_reference, {});
      EXPECT_TRUE(shared.predictions().empty() || round == 0) << trial;
      own.predict(tracker.estimates());
      shared.predict(tracker.estimates());
      EXPECT_TRUE(other.predictions().empty()) << trial;
      const robust::PlanResult a = expectSameSearch(own, shared, start, reference, trial);
      ++checked;
      avoiding += a.at_reference ? 0 : 1;
    }
  }
  EXPECT_EQ(checked, 240);
  EXPECT_GT(avoiding, 30);  // the searches ran, not only the reference's margin
}

// The crowd's look-ahead is the one planner's (Planner::setHorizon), no second planner: over seeded crowds (4 to 8
// intruders tracked from exact reports, a random ownship) a planner of horizon_s 60 s shortened to h searches bit for
// bit as one constructed with horizon_s h, after a decision over its whole horizon and back to it after, in a sphere
// and a cylinder.
TEST(EsRobustCrowd, AShortenedPlannerSearchesAsOneBuiltWithThatHorizon) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const model::FixedWingLimits lim;
  const core::WellClearVolume cylinder = core::WellClearVolume::cylinder(1200.0, 140.0);
  int checked = 0, avoiding = 0;
  for (int trial = 0; trial < 240; ++trial) {
    const double h = trial % 3 == 0 ? 19.0 : (trial % 3 == 1 ? 33.5 : 5.0);
    robust::PlannerParams short_params;
    short_params.horizon_s = h;
    const std::size_t n = 4 + static_cast<std::size_t>(trial % 5);
    robust::Planner whole(robust::PlannerParams{}, robust::TubeParams{}, lim, 1.0, 500.0, n, 20.0);
    robust::Planner built(short_params, robust::TubeParams{}, lim, 1.0, 500.0, n, 20.0);
    if (trial % 2 == 1) {
      whole.setVolume(cylinder, 1.2);
      built.setVolume(cylinder, 1.2);
    }
    robust::Tracker tracker(robust::TrackerParams{}, n);
    trackCrowd(rng, tracker, n);
    const double heading = kPi * u(rng);
    const Vec3 own_v(50.0 * std::cos(heading), 50.0 * std::sin(heading), 0.0);
    const robust::OwnshipKinematics start = robust::kinematicsOf(Vec3(200.0 * u(rng), 200.0 * u(rng), 1000.0), own_v, 0.0);
    const robust::HoldCommand reference{heading, 0.0, 50.0};
    // A decision over the whole horizon first (its caches then hold a longer path's).
    whole.predict(tracker.estimates());
    const robust::PlanResult full = whole.solve(start, reference, {});
    whole.setHorizon(h);
    ASSERT_DOUBLE_EQ(whole.horizon(), h);
    ASSERT_EQ(whole.nodes(), built.nodes());
    whole.predict(tracker.estimates());
    built.predict(tracker.estimates());
    const robust::PlanResult a = expectSameSearch(whole, built, start, reference, trial);
    // And back: the whole horizon searches as before the shortening.
    whole.setHorizon(whole.params().horizon_s);
    whole.predict(tracker.estimates());
    const robust::PlanResult again = whole.solve(start, reference, {});
    EXPECT_EQ(again.command.heading_rad, full.command.heading_rad) << trial;
    EXPECT_EQ(again.margin_m, full.margin_m) << trial;
    EXPECT_EQ(again.evaluations, full.evaluations) << trial;
    ++checked;
    avoiding += a.at_reference ? 0 : 1;
  }
  EXPECT_EQ(checked, 240);
  EXPECT_GT(avoiding, 40);  // the searches, not only the reference, were compared
}

// Planner::solve's preferred vertical side (es-robust in a crowd under a rule, docs/swarm.md 6.2.7), over seeded
// crowds: 0 is Table 1's order bit for bit; with +1 or -1 a reference that is clear stays the result, an elevation
// resolution is on the preferred side and clear, and one that replaces a heading resolution is smaller, weighted by
// its time to undo, than the heading's angle; otherwise the heading resolution stands.
TEST(EsRobustCrowd, APreferredVerticalSideReplacesAHeadingOnlyWithASmallerWeightedClimbOrDive) {
  std::mt19937_64 rng(20261226);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const model::FixedWingLimits lim;
  int replaced = 0, kept = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 2 + static_cast<std::size_t>(trial % 7);
    robust::Planner planner(robust::PlannerParams{}, robust::TubeParams{}, lim, 1.0, 500.0, n, 20.0);
    robust::Tracker tracker(robust::TrackerParams{}, n);
    trackCrowd(rng, tracker, n, trial % 2 == 1);
    planner.predict(tracker.estimates());
    const double heading = kPi * u(rng);
    const Vec3 own_v(50.0 * std::cos(heading), 50.0 * std::sin(heading), 0.0);
    const robust::OwnshipKinematics start = robust::kinematicsOf(Vec3(200.0 * u(rng), 200.0 * u(rng), 1000.0), own_v, 0.0);
    const double th0 = 0.4 * u(rng);
    const robust::HoldCommand reference{heading, th0, 50.0};
    const core::SideLock lock{trial % 3 - 1, (trial / 3) % 3 - 1};
    const robust::PlanResult plain = planner.solve(start, reference, lock);
    const robust::PlanResult zero = planner.solve(start, reference, lock, nullptr, 0);
    EXPECT_EQ(zero.command.heading_rad, plain.command.heading_rad) << trial;
    EXPECT_EQ(zero.command.elevation_rad, plain.command.elevation_rad) << trial;
    EXPECT_EQ(zero.evaluations, plain.evaluations) << trial;
    for (const int side : {1, -1}) {
      const robust::PlanResult r = planner.solve(start, reference, lock, nullptr, side);
      if (plain.at_reference) {
        EXPECT_TRUE(r.at_reference) << trial;
        EXPECT_EQ(r.command.heading_rad, plain.command.heading_rad) << trial;
        continue;
      }
      if (r.mode == core::Mode::kVertical) {
        EXPECT_EQ(r.side_vertical, side) << trial;
        EXPECT_EQ(r.side_horizontal, 0) << trial;
        EXPECT_FALSE(r.at_reference) << trial;
        EXPECT_EQ(r.command.heading_rad, reference.heading_rad) << trial;
        EXPECT_GE(r.margin_m, 0.0) << trial;
        EXPECT_LE(r.margin_m, 1e-6) << trial;
      }
      if (plain.mode != core::Mode::kHorizontal || plain.speed_changed || plain.side_horizontal == 0 ||
          (lock.horizontal != 0 && plain.side_horizontal != lock.horizontal))
        continue;  // not step 1's heading resolution
      const double angle = std::abs(wrapAngle(plain.command.heading_rad - reference.heading_rad));
      if (r.mode == core::Mode::kVertical) {
        const double opposite = side > 0 ? -lim.dive_max_rad : lim.climb_max_rad;
        const double weight = std::abs(std::sin(opposite)) / std::abs(std::sin(opposite) - std::sin(th0));
        EXPECT_LT(weight * std::abs(r.command.elevation_rad - th0), angle * (1.0 + 1e-12)) << trial;
        ++replaced;
      } else {
        EXPECT_EQ(r.command.heading_rad, plain.command.heading_rad) << trial;
        EXPECT_EQ(r.command.elevation_rad, plain.command.elevation_rad) << trial;
        EXPECT_EQ(r.side_horizontal, plain.side_horizontal) << trial;
        ++kept;
      }
    }
  }
  EXPECT_GT(replaced, 10);  // both outcomes were met
  EXPECT_GT(kept, 10);
}

// setHorizon takes any finite positive look-ahead, capped at horizon_s; anything else throws with the value.
TEST(EsRobustCrowd, ThePlannersHorizonIsCappedAndABadOneThrows) {
  robust::Planner planner(robust::PlannerParams{}, robust::TubeParams{}, model::FixedWingLimits{}, 1.0, 500.0, 4, 20.0);
  EXPECT_EQ(planner.nodes(), 61u);
  planner.setHorizon(19.0);
  EXPECT_DOUBLE_EQ(planner.horizon(), 19.0);
  EXPECT_EQ(planner.nodes(), 20u);
  planner.setHorizon(0.5);
  EXPECT_EQ(planner.nodes(), 2u);
  planner.setHorizon(600.0);
  EXPECT_DOUBLE_EQ(planner.horizon(), 60.0);
  EXPECT_EQ(planner.nodes(), 61u);
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      planner.setHorizon(bad);
      ADD_FAILURE() << "horizon " << bad << " was taken";
    } catch (const PreconditionError& e) {
      EXPECT_NE(std::string(e.what()).find("horizon_s = "), std::string::npos) << e.what();
    }
  }
  EXPECT_DOUBLE_EQ(planner.horizon(), 60.0);
}

}  // namespace
}  // namespace deconflict::strategies
