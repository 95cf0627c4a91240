// Every strategy: registered with its provenance, no NaN on the degenerate states of the core tests, no allocation
// in decide(), and parameter overrides validated with errors that name the key.
#include "test_support.hpp"

#include <deconflict/sim/bands_observer.hpp>
#include <deconflict/sim/simulate.hpp>
#include <deconflict/sim/traffic.hpp>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"

#include <algorithm>
#include <memory>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace deconflict::strategies {
namespace {

const char* const kAll[] = {"es", "es-robust", "fftc", "dapf", "orca", "mvp", "none"};

TEST(Registry, EveryStrategyByNameWithItsProvenance) {
  const StrategyContext c = testing::context();
  const std::vector<std::string_view> names = strategyNames();
  for (const char* name : kAll) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
    const auto s = makeStrategy(name, c);
    EXPECT_EQ(s->name(), name);
  }
  EXPECT_EQ(makeStrategy("fftc", c)->provenance(), Provenance::kReconstructed);
  EXPECT_EQ(makeStrategy("dapf", c)->provenance(), Provenance::kReconstructed);
  EXPECT_EQ(makeStrategy("orca", c)->provenance(), Provenance::kPublished);
  EXPECT_EQ(makeStrategy("mvp", c)->provenance(), Provenance::kPublished);
  EXPECT_EQ(makeStrategy("es-robust", c)->provenance(), Provenance::kOurs);
}

struct Degenerate {
  const char* regime;
  Vec3 own_v;
  core::IntruderState b;
};

std::vector<Degenerate> degenerateStates() {
  const Vec3 v(51.5, 0, 0);
  return {
      {"HeadOnExactlyCollinear", v, {Vec3(3000, 0, 0), Vec3(-51.5, 0, 0)}},
      {"ZeroRelativeVelocity", v, {Vec3(1000, 200, 0), v}},
      {"InsideAlertSphere", v, {Vec3(300, 100, 0), Vec3(-51.5, 0, 0)}},
      {"InsideAndCoincident", v, {Vec3(0, 0, 0), Vec3(-51.5, 0, 0)}},
      {"VerticalApproach", v, {Vec3(0, 0, 2000), Vec3(51.5, 0, -60)}},
      {"VerticalApproachStacked", Vec3(0.0, 0.0, 0.0) + v, {Vec3(0, 0, 600), Vec3(51.5, 0, 0)}},
      {"FarAway", v, {Vec3(1e6, -1e6, 0), Vec3(0, 51.5, 0)}},
      {"TailChaseSlowerIntruder", v, {Vec3(1500, 0, 0), Vec3(20, 0, 0)}},
  };
}

TEST(EveryStrategy, NoNanOnDegenerateStates) {
  for (const char* name : kAll) {
    for (const Degenerate& d : degenerateStates()) {
      auto s = makeStrategy(name, testing::context(Vec3::Zero(), Vec3(51.5, 0, 0), 1));
      const std::vector<core::IntruderState> b{d.b};
      // Several samples, so the stateful strategies (observer, damping, latches) see their second step too.
      for (int k = 0; k < 3; ++k) {
        core::StrategyOutput out;
        ASSERT_NO_THROW(out = s->decide(testing::input(k, d.own_v * k, d.own_v, b))) << name << " " << d.regime;
        EXPECT_TRUE(testing::finite(out)) << name << " " << d.regime << " k=" << k;
      }
    }
  }
}

// Every strategy's plannedPositionAt (what the cost and trace observers read at every node) is its plannedAt's
// position bit for bit, through its avoidance and re-timing: states flown against a head-on intruder, every name.
TEST(EveryStrategy, PlannedPositionIsThePlannedSamplesPositionBitForBit) {
  int checked = 0;
  for (const std::string_view name : strategyNames()) {
    auto s = makeStrategy(name, testing::context(Vec3::Zero(), Vec3(51.5, 0, 0), 1));
    const std::vector<core::IntruderState> b{{Vec3(3000, 40, 0), Vec3(-51.5, 0, 0)}};
    for (int k = 0; k < 60; ++k) {
      (void)s->decide(testing::input(k, Vec3(51.5 * k, 0, 0), Vec3(51.5, 0, 0), b));
      for (const double t : {k - 0.5, k + 0.0, k + 0.25, 1e3 * k}) {
        const Vec3 p = s->plannedAt(t).position_m, q = s->plannedPositionAt(t);
        ASSERT_TRUE(std::memcmp(p.data(), q.data(), sizeof(double) * 3) == 0) << name << " t = " << t;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, static_cast<int>(strategyNames().size()) * 60 * 4);
}

void expectNoAllocation(const char* name, const core::WellClearVolume& volume = core::WellClearVolume::sphere(556.0),
                        double t_phi_s = 0.0) {
  {
    StrategyContext c = testing::context(Vec3::Zero(), Vec3(51.5, 0, 0), 3);
    c.well_clear = volume;
    c.limits.t_phi_s = t_phi_s;
    auto s = makeStrategy(name, c);
    const std::vector<core::IntruderState> b{{Vec3(3000, 100, 0), Vec3(-51.5, 0, 0)},
                                             {Vec3(2000, -1500, 0), Vec3(0, 51.5, 0)},
                                             {Vec3(-500, 2500, 100), Vec3(10, -50, -1)}};
    (void)s->decide(testing::input(0.0, Vec3::Zero(), Vec3(51.5, 0, 0), b));
    g_allocations = 0;
    g_counting = true;
    for (int k = 1; k < 20; ++k) (void)s->decide(testing::input(k, Vec3(51.5 * k, 0, 0), Vec3(51.5, 0, 0), b));
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << name << " against " << core::toString(volume.kind);
  }
}

TEST(EveryBaseline, DecideDoesNotAllocate) {
  for (const char* name : {"fftc", "dapf", "orca", "mvp", "none"}) expectNoAllocation(name);
}

TEST(EveryBaseline, DecideDoesNotAllocateAgainstACylinderOrDo365) {
  for (const char* name : {"fftc", "dapf", "orca", "mvp"}) {
    expectNoAllocation(name, core::WellClearVolume::cylinder(900.0, 150.0));
    expectNoAllocation(name, core::WellClearVolume::do365());
  }
}

TEST(EveryStrategy, EsDecideDoesNotAllocate) { expectNoAllocation("es"); }

TEST(EveryStrategy, EsRobustDecideDoesNotAllocate) { expectNoAllocation("es-robust"); }

// A lagged airframe: the ownship predictor's prefix cache and closed-form tail are sized when it is built.
TEST(EveryStrategy, EsRobustDecideWithALaggedBankDoesNotAllocate) {
  expectNoAllocation("es-robust", core::WellClearVolume::sphere(556.0), 0.5);
}

// Its volume test between the nodes (do365's switches as polynomial roots, the pieces' searches) included.
TEST(EveryStrategy, EsRobustDecideDoesNotAllocateAgainstACylinderOrDo365) {
  expectNoAllocation("es-robust", core::WellClearVolume::cylinder(900.0, 150.0));
  expectNoAllocation("es-robust", core::WellClearVolume::do365());
}

// In a crowd (crowd_intruders = 4 shown) under a right-of-way rule: the rule's sides against the nearest intruder at
// every decision and the planner's preferred vertical side (docs/swarm.md 6.2.7), without a heap allocation.
TEST(EveryStrategy, EsRobustDecideInACrowdUnderARuleDoesNotAllocate) {
  StrategyContext c = testing::context(Vec3::Zero(), Vec3(51.5, 0, 0), 5);
  c.strategy_params["es-robust"]["right_of_way"] = std::string("rules-of-the-air");
  auto s = makeStrategy("es-robust", c);
  std::vector<core::IntruderState> b{{Vec3(3000, 100, 0), Vec3(-51.5, 0, 0)},
                                     {Vec3(2000, -1500, 0), Vec3(0, 51.5, 0)},
                                     {Vec3(-500, 2500, 100), Vec3(10, -50, -1)},
                                     {Vec3(2500, 1200, -50), Vec3(-40, -25, 0)},
                                     {Vec3(3500, -300, 30), Vec3(-50, 5, 0)}};
  for (std::size_t i = 0; i < b.size(); ++i) b[i].id = static_cast<int>(i);
  (void)s->decide(testing::input(0.0, Vec3::Zero(), Vec3(51.5, 0, 0), b));
  g_allocations = 0;
  g_counting = true;
  int avoiding = 0;
  for (int k = 1; k < 20; ++k) {
    const core::StrategyOutput out = s->decide(testing::input(k, Vec3(51.5 * k, 0, 0), Vec3(51.5, 0, 0), b));
    avoiding += out.phase == core::Phase::kAvoiding ? 1 : 0;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(avoiding, 5);  // not vacuous: the crowd's avoidance ran
}

// The bands of run --bands, computed at every decision (sim::BandsObserver): every dimension, both manoeuvres, with
// three intruders in conflict at every level, without a heap allocation once built.
TEST(BandsObserver, OnDecisionDoesNotAllocate) {
  struct CountingSink final : sim::BandsSink {
    std::size_t bands = 0;
    void write(double, core::BandDimension, core::Manoeuvre, core::BandList b) override { bands += b.size(); }
  } sink;
  sim::BandsObserver observer(sim::bandsParamsFor(core::AlertingParams::do365b(), model::FixedWingLimits{}, 51.5), 3, sink);
  const std::vector<core::IntruderState> b{{Vec3(3000, 100, 0), Vec3(-51.5, 0, 0)},
                                           {Vec3(2000, -1500, 0), Vec3(0, 51.5, 0)},
                                           {Vec3(-500, 2500, 100), Vec3(10, -50, -1)}};
  core::StrategyInput input = testing::input(0.0, Vec3::Zero(), Vec3(51.5, 0, 0), b);
  sim::DecisionView view;
  view.input = &input;
  observer.onDecision(view);
  g_allocations = 0;
  g_counting = true;
  for (int k = 1; k < 5; ++k) {
    input = testing::input(k, Vec3(51.5 * k, 0, 0), Vec3(51.5, 0, 0), b);
    observer.onDecision(view);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(sink.bands, 5u * 8u * 2u);  // not vacuous: conflicts split the dimensions
}

// Counts allocations from the end of the first node to the final node of a traffic flight.
class CountAfterFirstNode final : public sim::TrafficObserver {
 public:
  void onTrafficNode(const sim::TrafficNodeView& v) override {
    g_counting = !v.final;
    if (!v.final && nodes_++ == 0) g_allocations = 0;
  }

 private:
  int nodes_ = 0;
};

TEST(EveryStrategy, TrafficFlightAllocatesNothingOnceItRuns) {
  // Ten equipped aircraft on a circle, each to its antipode, every strategy twice (one instance each), with noisy
  // sensing, a neighbour cap, two scripted intruders through the middle, and every pair observed.
  std::vector<std::unique_ptr<Strategy>> pilots;
  std::vector<sim::EquippedAircraft> equipped;
  const sim::Sensing sensing = *sim::sensingPreset("adsb-poor");
  const char* names[] = {"es", "es-robust", "fftc", "dapf", "orca", "mvp", "none", "es", "es-robust", "orca"};
  const std::size_t cap = 4;
  for (std::size_t i = 0; i < 10; ++i) {
    const double bearing = 2.0 * kPi * static_cast<double>(i) / 10.0;
    const Vec3 p(3000.0 * std::cos(bearing), 3000.0 * std::sin(bearing), 0.0);
    const Vec3 v = -p.normalized() * 51.5;
    // es-robust keeps a silent track for 5 s: at 1 Hz up to 6 decisions' worth of neighbours (tracksForNeighbours).
    pilots.push_back(makeStrategy(names[i], testing::context(p, v, 6 * cap)));
    sim::EquippedAircraft a;
    a.initial.position_m = p;
    a.initial.speed_mps = 51.5;
    a.initial.heading_rad = headingOf(v);
    a.pilot = pilots.back().get();
    a.sensing = &sensing;
    equipped.push_back(a);
  }
  std::vector<sim::IntruderSpec> scripted(2);
  scripted[0].motion.position_m = Vec3(-4000.0, 100.0, 0.0);
  scripted[0].motion.velocity_mps = Vec3(60.0, 0.0, 0.0);
  scripted[1].motion.position_m = Vec3(100.0, -4000.0, 50.0);
  scripted[1].motion.velocity_mps = Vec3(0.0, 60.0, 0.0);
  sim::Traffic t;
  t.equipped = equipped;
  t.scripted = scripted;
  t.duration_s = 80.0;
  t.seed = 5;
  t.max_neighbours = cap;
  sim::TrafficSeparationObserver separation(12, 556.0, 1500.0);
  CountAfterFirstNode counter;
  sim::TrafficObserver* observers[] = {&counter, &separation};
  sim::flyTraffic(t, sim::IntegrationPolicy::perSample(1.0, {}), observers);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // It did fly into traffic: some pair came within the observed range.
  EXPECT_LT(separation.overall().d_m, 1500.0);
}

TEST(Registry, OneStrategyInstancePerEquippedAircraftWithRoomForItsTracks) {
  sim::Scenario s;
  s.guidance = testing::context().guidance;
  s.traffic.max_neighbours = 3;
  for (int i = 0; i < 5; ++i) {
    sim::AircraftSpec a;
    a.id = "u" + std::to_string(i);
    a.scripted = i == 4;
    a.own.position_m = Vec3(1000.0 * i, 0, 0);
    a.own.velocity_mps = Vec3(0, 50, 0);
    a.motion.velocity_mps = Vec3(0, 50, 0);
    a.strategy = i == 1 ? "orca" : "";
    s.aircraft.push_back(a);
  }
  s.ownship = s.aircraft[0].own;  // as io fills it: the first equipped aircraft
  const auto pilots = makeStrategies(s, "es-robust");
  ASSERT_EQ(pilots.size(), 4u);
  EXPECT_EQ(pilots[0]->name(), "es-robust");
  EXPECT_EQ(pilots[1]->name(), "orca");
  EXPECT_NE(pilots[0].get(), pilots[2].get());
  // 3 neighbours at a time, a track kept 5 s at 1 Hz: room for 3 * 6.
  EXPECT_EQ(tracksForNeighbours(3, 1.0, 5.0), 18u);
  EXPECT_EQ(tracksForNeighbours(3, 1.0, 0.0), 3u);
  EXPECT_THROW(tracksForNeighbours(3, 0.0, 5.0), std::invalid_argument);
  try {
    (void)makeStrategies(s, "clairvoyant");
    ADD_FAILURE() << "clairvoyant flew four equipped aircraft";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("clairvoyant cannot fly 4 equipped aircraft"), std::string::npos) << e.what();
  }
  // One equipped aircraft: the ownship flight, clairvoyant included.
  for (std::size_t i = 1; i < 4; ++i) s.aircraft[i].scripted = true;
  EXPECT_EQ(makeStrategies(s, "clairvoyant").size(), 1u);
}

// `aircraft` equipped aircraft 1 km apart, all northbound, each shown at most 3 neighbours at a time by `sensing`.
sim::Scenario lineAbreast(int aircraft, const sim::Sensing& sensing) {
  sim::Scenario s;
  s.guidance = testing::context().guidance;
  s.traffic.max_neighbours = 3;
  s.sensing = sensing;
  for (int i = 0; i < aircraft; ++i) {
    sim::AircraftSpec a;
    a.id = "u" + std::to_string(i);
    a.own.position_m = Vec3(1000.0 * i, 0, 0);
    a.own.velocity_mps = Vec3(0, 50, 0);
    s.aircraft.push_back(a);
  }
  s.ownship = s.aircraft[0].own;
  return s;
}

// The first aircraft's decision at time t (it flies north at 50 m/s from the origin) among far intruders of these ids.
::testing::AssertionResult decidesAmong(Strategy& pilot, double t, const std::vector<int>& ids) {
  std::vector<core::IntruderState> b;
  for (const int id : ids) b.push_back({Vec3(8000.0 + 100.0 * static_cast<double>(b.size()), 8000.0, 0.0), Vec3(0, 50, 0), id});
  try {
    (void)pilot.decide(testing::input(t, Vec3(0, 50 * t, 0), Vec3(0, 50, 0), b));
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "t = " << t << ": " << e.what();
  }
  return ::testing::AssertionSuccess();
}

// es-robust drops a silent track after five of the sensor's update periods, and a traffic flight sizes its tracks by
// that time: with reports every 2 s (adsb-poor) a track is kept 10 s, so 3 neighbours shown at a time, each replaced
// every decision, leave 3 * 11 tracks alive at once, beyond the 3 * 6 a 5-s drop time would have room for (40
// aircraft: 39 others to be shown, each under its own id).
TEST(Registry, TracksAreSizedByTheSensorsDropTime) {
  const auto pilots = makeStrategies(lineAbreast(40, *sim::sensingPreset("adsb-poor")), "es-robust");
  ASSERT_EQ(pilots.size(), 40u);
  // Three fresh ids per decision for 12 s: up to 33 live tracks at once.
  for (int k = 0; k <= 12; ++k) EXPECT_TRUE(decidesAmong(*pilots[0], k, {3 * k, 3 * k + 1, 3 * k + 2}));
}

// However long a silent track is kept, a tracker needs no more tracks than the flight has other aircraft: a sensor
// reporting once in 32 years keeps es-robust's tracks for 160 years, and each of the five aircraft below gets room for
// its four others, not for 3 * (5e9 + 1) tracks (which no allocator could give).
TEST(Registry, TracksAreNeverMoreThanTheOtherAircraft) {
  EXPECT_EQ(tracksForNeighbours(3, 1.0, 5.0, 100), 18u);
  EXPECT_EQ(tracksForNeighbours(3, 1.0, 5.0, 18), 18u);
  EXPECT_EQ(tracksForNeighbours(3, 1.0, 5.0, 17), 17u);
  EXPECT_EQ(tracksForNeighbours(3, 1.0, 1e300, 4), 4u);
  EXPECT_EQ(tracksForNeighbours(3, 1e-300, 5.0, 7), 7u);
  sim::Sensing sensing = *sim::sensingPreset("adsb-poor");
  sensing.update_period_s = 1e9;
  const auto pilots = makeStrategies(lineAbreast(5, sensing), "es-robust");
  ASSERT_EQ(pilots.size(), 5u);
  for (int k = 0; k <= 3; ++k) EXPECT_TRUE(decidesAmong(*pilots[0], k, {0, 1, 2, 3}));
}

TEST(EveryBaseline, MoreIntrudersThanBuffersIsAPreconditionError) {
  const std::vector<core::IntruderState> b(2, {Vec3(3000, 0, 0), Vec3(-51.5, 0, 0)});
  for (const char* name : {"fftc", "dapf", "orca", "mvp"}) {
    auto s = makeStrategy(name, testing::context(Vec3::Zero(), Vec3(51.5, 0, 0), 1));
    EXPECT_THROW(s->decide(testing::input(0.0, Vec3::Zero(), Vec3(51.5, 0, 0), b)), PreconditionError) << name;
  }
}

TEST(Parameters, UnknownKeyNamesItAndTheKnownOnes) {
  StrategyContext c = testing::context();
  c.strategy_params["orca"]["time_horizon"] = 30.0;
  const std::string what = testing::invalidArgumentMessage([&] { (void)makeStrategy("orca", c); });
  EXPECT_NE(what.find("'time_horizon'"), std::string::npos) << what;
  EXPECT_NE(what.find("time_horizon_s"), std::string::npos) << what;
}

TEST(Parameters, BadValueNamesKeyValueAndRule) {
  StrategyContext c = testing::context();
  c.strategy_params["fftc"]["alpha"] = 1.5;
  EXPECT_EQ(testing::invalidArgumentMessage([&] { (void)makeStrategy("fftc", c); }), "strategy_params.fftc.alpha = 1.5 must be in (0, 1)");
  c = testing::context();
  c.strategy_params["mvp"]["heading_only"] = 2.0;
  EXPECT_THROW((void)makeStrategy("mvp", c), std::invalid_argument);
  c = testing::context();
  c.strategy_params["dapf"]["k_v"] = 0.0;
  EXPECT_THROW((void)makeStrategy("dapf", c), std::invalid_argument);
}

TEST(Parameters, OverridesAreApplied) {
  StrategyContext c = testing::context();
  c.strategy_params["dapf"]["rho_0_m"] = 1234.0;
  c.strategy_params["orca"]["time_horizon_s"] = 15.0;
  c.strategy_params["mvp"]["heading_only"] = 1.0;
  c.strategy_params["fftc"]["k1_1_s"] = 2.0;
  EXPECT_EQ(DapfStrategy(c).params().rho_0_m, 1234.0);
  EXPECT_EQ(OrcaStrategy(c).params().time_horizon_s, 15.0);
  EXPECT_TRUE(MvpStrategy(c).params().heading_only);
  EXPECT_EQ(FftcStrategy(c).params().k1_1_s, 2.0);
  const ParameterList list = makeStrategy("dapf", c)->parameters();
  EXPECT_FALSE(list.empty());
}

TEST(Parameters, CountsAndFlagsAreTyped) {
  StrategyContext c = testing::context();
  c.strategy_params["mvp"]["heading_only"] = true;     // a scenario file's `true`
  c.strategy_params["mvp"]["horizontal_only"] = 0.0;   // and the 0 / 1 files said before
  c.strategy_params["orca"]["max_neighbors"] = 2.0;
  const MvpStrategy mvp(c);
  EXPECT_TRUE(mvp.params().heading_only);
  EXPECT_FALSE(mvp.params().horizontal_only);
  EXPECT_EQ(OrcaStrategy(c).params().max_neighbors, 2);
  const ParameterList list = mvp.parameters();
  const auto flag = std::find_if(list.begin(), list.end(), [](const auto& p) { return p.first == "heading_only"; });
  ASSERT_NE(flag, list.end());
  EXPECT_EQ(std::get<bool>(flag->second), true);

  c = testing::context();
  c.strategy_params["orca"]["max_neighbors"] = 2.5;
  EXPECT_EQ(testing::invalidArgumentMessage([&] { (void)makeStrategy("orca", c); }), "strategy_params.orca.max_neighbors = 2.5 must be a whole number >= 0");
  c = testing::context();
  c.strategy_params["orca"]["time_horizon_s"] = true;  // a flag where a number belongs
  EXPECT_EQ(testing::invalidArgumentMessage([&] { (void)makeStrategy("orca", c); }), "strategy_params.orca.time_horizon_s = true must be a number");
}

TEST(MvpStrategy, HeadingOnlyKeepsTheSpeed) {
  StrategyContext c = testing::context(Vec3::Zero(), Vec3(51.5, 0, 0), 1);
  c.strategy_params["mvp"]["heading_only"] = 1.0;
  MvpStrategy mvp(c);
  const std::vector<core::IntruderState> b{{Vec3(2000, 100, 0), Vec3(-51.5, 0, 0)}};
  const core::StrategyOutput out = mvp.decide(testing::input(0.0, Vec3::Zero(), Vec3(51.5, 0, 0), b));
  EXPECT_EQ(out.phase, core::Phase::kAvoiding);
  EXPECT_DOUBLE_EQ(out.speed_mps, 51.5);
}

}  // namespace
}  // namespace deconflict::strategies

namespace deconflict::strategies {
namespace {

TEST(EveryBaseline, FliesItsPlanWhenNoIntruderMatters) {
  // Case 7's planned right-hand circle with the intruder 100 km away: every baseline stays on its plan.
  sim::Scenario s;
  s.name = "far";
  s.duration_s = 60.0;
  s.guidance.avoidance.r_safe_m = 556.0;
  s.guidance.avoidance.c_r = 0.0;
  s.ownship.position_m = Vec3(-983.1, 0, 50);
  s.ownship.velocity_mps = Vec3(0, 51.5, 0);
  s.ownship.heading_rate_rad_s = -0.0523;
  sim::IntruderSpec b;
  b.id = "b";
  b.motion.position_m = Vec3(1e5, 1e5, 50);
  b.motion.velocity_mps = Vec3(0, 51.5, 0);
  s.intruders.push_back(b);
  StrategyContext c;
  c.plan = s.ownship.plan();
  c.guidance = s.guidance;
  c.limits = s.limits;
  c.max_intruders = 1;
  for (const char* name : {"fftc", "dapf", "orca", "mvp"}) {
    auto strategy = makeStrategy(name, c);
    const sim::RunResult r = sim::simulate(s, *strategy);
    EXPECT_LT(r.metrics.cost.max_path_deviation_m, 1.0) << name;
    EXPECT_TRUE(r.metrics.episodes.empty()) << name;
    EXPECT_NEAR(r.metrics.speed_min_mps, 51.5, 1e-6) << name;
  }
}

}  // namespace
}  // namespace deconflict::strategies
