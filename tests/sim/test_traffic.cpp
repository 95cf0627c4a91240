// The traffic engine: several equipped aircraft in one sample loop, their simultaneous decisions from one snapshot,
// neighbours from the spatial index, every pair's separation in continuous time, bytes for any thread count.
#include <deconflict/sim/random.hpp>
#include <deconflict/sim/traffic.hpp>
#include <deconflict/sim/volume_observer.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace deconflict::sim {
namespace {

// Flies straight on, or turns at `turn_rad` per decision; records what it saw.
class Recording final : public Pilot {
 public:
  explicit Recording(double turn_rad = 0.0) : turn_rad_(turn_rad) {}
  core::StrategyOutput decide(const core::StrategyInput& in) override {
    inputs.push_back({in.t_s, in.own.position_m, {in.intruders.begin(), in.intruders.end()}});
    core::StrategyOutput out;
    out.heading_rad = headingOf(in.own.velocity_mps) + turn_rad_;
    out.elevation_rad = elevationOf(in.own.velocity_mps);
    out.speed_mps = in.own.velocity_mps.norm();
    return out;
  }
  core::PlanSample plannedAt(double) const noexcept override { return {}; }
  struct Seen {
    double t_s;
    Vec3 own_m;
    std::vector<core::IntruderState> intruders;
  };
  std::vector<Seen> inputs;

 private:
  double turn_rad_;
};

// Every traffic node's positions, and every pair event.
class TrafficRecorder final : public TrafficObserver {
 public:
  explicit TrafficRecorder(double range_m = 0.0) : range_m_(range_m) {}
  double pairRange() const noexcept override { return range_m_; }
  void onPair(const PairView& p) override { pairs.push_back(p); }
  void onTrafficNode(const TrafficNodeView& v) override {
    t.push_back(v.t_s);
    positions.emplace_back(v.position_m.begin(), v.position_m.end());
    decisions.emplace_back();
    for (const core::StrategyOutput& d : v.decision) decisions.back().push_back(d.heading_rad);
  }
  std::vector<double> t;
  std::vector<std::vector<Vec3>> positions;
  std::vector<std::vector<double>> decisions;
  std::vector<PairView> pairs;

 private:
  double range_m_;
};

// The continuous-time minimum against every other aircraft, from an aircraft's own observers (which see all).
class OwnMinimum final : public Observer {
 public:
  explicit OwnMinimum(std::size_t others) : d(others, std::numeric_limits<double>::infinity()) {}
  void onNode(const NodeView& n) override {
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = std::min(d[i], n.distance_m[i]);
  }
  void onApproach(const ApproachView& a) override {
    d[static_cast<std::size_t>(a.intruder)] = std::min(d[static_cast<std::size_t>(a.intruder)], a.distance_m);
  }
  std::vector<double> d;
};

EquippedAircraft equipped(const Vec3& p, double heading_rad, Pilot& pilot, double speed_mps = 50.0) {
  EquippedAircraft a;
  a.initial.position_m = p;
  a.initial.speed_mps = speed_mps;
  a.initial.heading_rad = heading_rad;
  a.pilot = &pilot;
  return a;
}

IntruderSpec scripted(const Vec3& p, const Vec3& v) {
  IntruderSpec b;
  b.id = "s";
  b.motion.position_m = p;
  b.motion.velocity_mps = v;
  return b;
}

Traffic traffic(std::span<const EquippedAircraft> e, std::span<const IntruderSpec> s, double duration_s) {
  Traffic t;
  t.equipped = e;
  t.scripted = s;
  t.duration_s = duration_s;
  return t;
}

TEST(Traffic, EquippedNeighboursAreSeenByTheirCurrentStateUnderTheirOthersIds) {
  Recording p0, p1, p2(0.05);
  const std::vector<EquippedAircraft> e{equipped(Vec3(0, 0, 0), 0.0, p0), equipped(Vec3(4000, 0, 0), kPi, p1),
                                        equipped(Vec3(2000, 3000, 0), -kPi / 2, p2)};
  const std::vector<IntruderSpec> s{scripted(Vec3(0, 3000, 100), Vec3(0, -40, 0))};
  TrafficRecorder rec;
  TrafficObserver* obs[] = {&rec};
  flyTraffic(traffic(e, s, 10.0), IntegrationPolicy::perSample(1.0, {}), obs);
  ASSERT_EQ(p0.inputs.size(), 10u);
  ASSERT_EQ(rec.t.size(), 11u);
  int checked = 0;
  for (std::size_t k = 0; k < 10; ++k) {
    const std::vector<Vec3>& truth = rec.positions[k];
    const Recording* pilots[] = {&p0, &p1, &p2};
    for (std::size_t v = 0; v < 3; ++v) {
      const Recording::Seen& seen = pilots[v]->inputs[k];
      EXPECT_EQ(seen.own_m, truth[v]);
      ASSERT_EQ(seen.intruders.size(), 3u);
      for (std::size_t a = 0, i = 0; a < 4; ++a) {
        if (a == v) continue;
        // Aircraft a is id a below the viewer, a - 1 above it; its state is the snapshot's, the same sample.
        EXPECT_EQ(seen.intruders[i].id, static_cast<int>(a < v ? a : a - 1));
        EXPECT_EQ(seen.intruders[i].position_m, truth[a]) << "k=" << k << " v=" << v << " a=" << a;
        ++i;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 90);
}

TEST(Traffic, DecisionsAreSimultaneousFromOneSnapshot) {
  // Aircraft 1 turns hard; aircraft 0 decides at sample k from where 1 was at t_k, not where 1's own decision at t_k
  // will take it, and the same holds the other way round whatever the order of the list.
  for (bool swapped : {false, true}) {
    Recording straight, turning(0.3);
    Recording& first = swapped ? turning : straight;
    Recording& second = swapped ? straight : turning;
    const std::vector<EquippedAircraft> e{equipped(Vec3(0, 0, 0), 0.0, first), equipped(Vec3(0, 500, 0), 0.0, second)};
    TrafficRecorder rec;
    TrafficObserver* obs[] = {&rec};
    flyTraffic(traffic(e, {}, 6.0), IntegrationPolicy::perSample(1.0, {}), obs);
    for (std::size_t k = 0; k < 6; ++k) {
      EXPECT_EQ(first.inputs[k].intruders[0].position_m, rec.positions[k][1]);
      EXPECT_EQ(second.inputs[k].intruders[0].position_m, rec.positions[k][0]);
    }
  }
}

TEST(Traffic, SeparationOfEveryKindOfPairInContinuousTime) {
  // Three pairs whose closest approach falls between two samples: two equipped aircraft head-on with a 60 m lateral
  // miss at t = 10.5 s, an equipped one and a scripted one crossing with a 100 m vertical miss, two scripted ones
  // with a 30 m miss. Straight flight: d_min is exact.
  Recording p0, p1, p2;
  const double t_ca = 10.5;
  const std::vector<EquippedAircraft> e{equipped(Vec3(-50 * t_ca, 0, 0), 0.0, p0),
                                        equipped(Vec3(50 * t_ca, 60, 0), kPi, p1),
                                        equipped(Vec3(20000, 0, 0), kPi / 2, p2)};
  const std::vector<IntruderSpec> s{scripted(Vec3(20000 - 40 * t_ca, 50 * t_ca, 100), Vec3(40, 0, 0)),
                                    scripted(Vec3(-9000 - 45 * t_ca, -9000, 0), Vec3(45, 0, 0)),
                                    scripted(Vec3(-9000, -9000 - 45 * t_ca, 30), Vec3(0, 45, 0))};
  TrafficSeparationObserver sep(6, 150.0, 1000.0);
  TrafficObserver* obs[] = {&sep};
  flyTraffic(traffic(e, s, 20.0), IntegrationPolicy::perSample(1.0, {}), obs);
  const auto& ee = sep.minimum(PairKind::kEquippedEquipped);
  const auto& es = sep.minimum(PairKind::kEquippedScripted);
  const auto& ss = sep.minimum(PairKind::kScriptedScripted);
  EXPECT_NEAR(ee.d_m, 60.0, 1e-6);
  EXPECT_NEAR(ee.t_s, t_ca, 1e-5);
  EXPECT_EQ(std::make_pair(ee.a, ee.b), std::make_pair(0, 1));
  EXPECT_NEAR(es.d_m, 100.0, 1e-6);
  EXPECT_EQ(std::make_pair(es.a, es.b), std::make_pair(2, 3));
  EXPECT_NEAR(ss.d_m, 30.0, 1e-6);
  EXPECT_EQ(std::make_pair(ss.a, ss.b), std::make_pair(4, 5));
  EXPECT_NEAR(sep.overall().d_m, ss.d_m, 0.0);
  // Losses below r_safe = 150 m: all three pairs, each of its own kind; near collisions (below 15 m): none.
  const auto losses = sep.losses();
  ASSERT_EQ(losses.size(), 3u);
  EXPECT_EQ(losses[0].kind, PairKind::kEquippedEquipped);
  EXPECT_EQ(losses[1].kind, PairKind::kEquippedScripted);
  EXPECT_EQ(losses[2].kind, PairKind::kScriptedScripted);
  EXPECT_LT(losses[0].first_s, t_ca);
  EXPECT_EQ(sep.count(PairKind::kEquippedEquipped, 150.0), 1u);
  EXPECT_EQ(sep.count(PairKind::kEquippedEquipped, 15.0), 0u);
  EXPECT_NEAR(sep.aircraftDMin(2), 100.0, 1e-6);
}

// A random traffic of `n` aircraft (a quarter scripted) in a 6 km cube, headings and climbs at random.
struct RandomTraffic {
  std::vector<std::unique_ptr<Recording>> pilots;
  std::vector<EquippedAircraft> equipped;
  std::vector<IntruderSpec> scripted;
  RandomTraffic(std::uint64_t seed, std::size_t n) {
    CounterRng rng(seed, 17);
    const std::size_t e = n - n / 4;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 p(rng.uniform(0, 6000), rng.uniform(0, 6000), rng.uniform(0, 1500));
      const double heading = rng.uniform(-kPi, kPi), speed = rng.uniform(40, 100);
      if (i < e) {
        pilots.push_back(std::make_unique<Recording>(rng.uniform(-0.1, 0.1)));
        equipped.push_back(sim::equipped(p, heading, *pilots.back(), speed));
      } else {
        scripted.push_back(sim::scripted(p, velocityFrom(speed, heading, rng.uniform(-0.2, 0.2))));
      }
    }
  }
};

TEST(Traffic, NeighboursFromTheIndexAreTheNearestWithinTheRadius) {
  // Over many random traffics, each decision's neighbours are exactly the aircraft within the radius, the nearest
  // `cap` of them when there are more, in aircraft order: the grid finds what a search of every pair would.
  int checked = 0, capped = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    RandomTraffic r(seed, 80);
    Traffic t = traffic(r.equipped, r.scripted, 2.0);
    t.conflict_range_m = 900.0 + 20.0 * static_cast<double>(seed);
    t.max_neighbours = seed % 3 == 0 ? 4 : 0;
    TrafficRecorder rec;
    TrafficObserver* obs[] = {&rec};
    flyTraffic(t, IntegrationPolicy::perSample(1.0, {}), obs);
    for (std::size_t k = 0; k < 2; ++k) {
      const std::vector<Vec3>& truth = rec.positions[k];
      for (std::size_t v = 0; v < r.equipped.size(); ++v) {
        std::vector<std::pair<double, std::size_t>> within;
        for (std::size_t a = 0; a < truth.size(); ++a) {
          const double d2 = (truth[a] - truth[v]).squaredNorm();
          if (a != v && d2 <= t.conflict_range_m * t.conflict_range_m) within.emplace_back(d2, a);
        }
        std::sort(within.begin(), within.end());
        if (t.max_neighbours > 0 && within.size() > t.max_neighbours) {
          within.resize(t.max_neighbours);
          ++capped;
        }
        std::vector<int> expected;
        for (const auto& [d2, a] : within) expected.push_back(static_cast<int>(a < v ? a : a - 1));
        std::sort(expected.begin(), expected.end());
        std::vector<int> got;
        for (const core::IntruderState& b : r.pilots[v]->inputs[k].intruders) got.push_back(b.id);
        EXPECT_EQ(got, expected) << "seed " << seed << " k " << k << " v " << v;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 60 * 2 * 60);
  EXPECT_GT(capped, 100);
}

TEST(Traffic, PairsFromTheIndexMissNoApproachAnAllPairsSearchFinds) {
  // The traffic observer's per-aircraft minimum (pairs from the index) against each equipped aircraft's own
  // observers, which refine every other aircraft: equal wherever the minimum is within the pair range.
  int compared = 0;
  for (std::uint64_t seed = 100; seed < 130; ++seed) {
    RandomTraffic r(seed, 60);
    std::vector<std::unique_ptr<OwnMinimum>> own;
    std::vector<std::vector<Observer*>> lists(r.equipped.size());
    for (std::size_t v = 0; v < r.equipped.size(); ++v) {
      own.push_back(std::make_unique<OwnMinimum>(59));
      lists[v] = {own.back().get()};
      r.equipped[v].observers = lists[v];
    }
    const double range = 400.0;
    TrafficSeparationObserver sep(60, 150.0, range);
    TrafficObserver* obs[] = {&sep};
    flyTraffic(traffic(r.equipped, r.scripted, 40.0), IntegrationPolicy::perSample(1.0, {}), obs);
    for (std::size_t v = 0; v < r.equipped.size(); ++v) {
      const double all_pairs = *std::min_element(own[v]->d.begin(), own[v]->d.end());
      if (all_pairs < range) {
        EXPECT_EQ(sep.aircraftDMin(v), all_pairs) << "seed " << seed << " v " << v;
        ++compared;
      } else {
        EXPECT_TRUE(std::isinf(sep.aircraftDMin(v)));
      }
    }
  }
  EXPECT_GT(compared, 200);
}

TEST(TrafficVolumeObserver, HeadOnEquippedPairInsideACylinderBetweenSamplesIsALossAndAnNmac) {
  // The head-on pair of SeparationOfEveryKindOfPairInContinuousTime: a 60 m lateral miss at t = 10.5 s, between two
  // samples. A 100 m x 50 m cylinder: least ratio 0.6 there (a loss); the NMAC cylinder's 60 / 152.4 (a near
  // collision). A 50 m cylinder: ratio 1.2, neither, though the 60 m d_min is inside a 150 m sphere.
  Recording p0, p1;
  const double t_ca = 10.5;
  const std::vector<EquippedAircraft> e{equipped(Vec3(-50 * t_ca, 0, 0), 0.0, p0),
                                        equipped(Vec3(50 * t_ca, 60, 0), kPi, p1)};
  for (const double dthr : {100.0, 50.0}) {
    TrafficVolumeObserver volumes(core::WellClearVolume::cylinder(dthr, 50.0), core::WellClearVolume::nmac(), 2);
    TrafficObserver* obs[] = {&volumes};
    flyTraffic(traffic(e, {}, 20.0), IntegrationPolicy::perSample(1.0, {}), obs);
    EXPECT_NEAR(volumes.pair(0, 1).wellClear().ratio, 60.0 / dthr, 1e-9) << dthr;
    EXPECT_NEAR(volumes.pair(0, 1).wellClear().t_s, t_ca, 1e-6) << dthr;
    EXPECT_NEAR(volumes.pair(0, 1).nmac().ratio, 60.0 / 152.4, 1e-9);
    EXPECT_EQ(volumes.losses(), dthr == 100.0 ? 1u : 0u);
    EXPECT_EQ(volumes.nmacs(), 1u);
  }
  TrafficVolumeObserver three(core::WellClearVolume::cylinder(100.0, 50.0), core::WellClearVolume::nmac(), 3);
  TrafficObserver* obs[] = {&three};
  EXPECT_THROW(flyTraffic(traffic(e, {}, 20.0), IntegrationPolicy::perSample(1.0, {}), obs), PreconditionError);
  EXPECT_THROW(TrafficVolumeObserver(core::WellClearVolume::cylinder(0.0, 50.0), core::WellClearVolume::nmac(), 2),
               PreconditionError);
}

TEST(TrafficVolumeObserver, EveryEquippedPairIsMeasuredAsTheOwnshipsVolumeObserverMeasuresItsIntruders) {
  // One code for the ownship and the equipped pairs: each aircraft's own VolumeObserver (every other aircraft its
  // intruder) and the traffic observer's pairs give the same least ratios and times, bit for bit, for a cylinder
  // and do365, over random traffic of turning aircraft (the first observed node, chords at every sample after).
  int pairs = 0, inside = 0;
  for (const core::WellClearVolume& volume : {core::WellClearVolume::cylinder(600.0, 150.0), core::WellClearVolume::do365()}) {
    for (std::uint64_t seed = 200; seed < 215; ++seed) {
      RandomTraffic r(seed, 12);
      const std::size_t e = r.equipped.size();
      std::vector<std::unique_ptr<VolumeObserver>> own;
      std::vector<std::vector<Observer*>> lists(e);
      for (std::size_t v = 0; v < e; ++v) {
        own.push_back(std::make_unique<VolumeObserver>(volume, core::WellClearVolume::nmac(), 11));
        lists[v] = {own.back().get()};
        r.equipped[v].observers = lists[v];
      }
      TrafficVolumeObserver volumes(volume, core::WellClearVolume::nmac(), e);
      TrafficObserver* obs[] = {&volumes};
      flyTraffic(traffic(r.equipped, r.scripted, 40.0), IntegrationPolicy::perSample(1.0, {}), obs);
      std::size_t losses = 0, nmacs = 0;
      for (std::size_t a = 0; a < e; ++a)
        for (std::size_t b = a + 1; b < e; ++b) {
          const VolumeChord& c = volumes.pair(a, b);
          const std::size_t i = b - 1;  // b in a's others order
          EXPECT_EQ(c.wellClear().ratio, own[a]->intruderRatio(i)) << seed << " " << a << " " << b;
          EXPECT_EQ(c.wellClear().t_s, own[a]->intruderTRatio(i)) << seed << " " << a << " " << b;
          EXPECT_EQ(c.nmac().ratio, own[a]->intruderNmacRatio(i)) << seed << " " << a << " " << b;
          EXPECT_EQ(c.wellClear().ratio, own[b]->intruderRatio(a)) << seed << " " << a << " " << b;  // either way round
          losses += c.wellClear().ratio < 1.0 ? 1 : 0;
          nmacs += c.nmac().ratio < 1.0 ? 1 : 0;
          ++pairs;
        }
      EXPECT_EQ(volumes.losses(), losses);
      EXPECT_EQ(volumes.nmacs(), nmacs);
      inside += static_cast<int>(losses);
    }
  }
  EXPECT_GT(pairs, 1000);
  EXPECT_GT(inside, 10);  // not vacuous: some pairs came inside the volume
}

TEST(Traffic, SameBytesForAnyThreadCount) {
  // Positions, decisions and every pair event in the order the observers hear them (the pair pass runs on threads
  // in chunks of aircraft: 300 aircraft make two chunks, and events in both).
  auto run = [](int threads) {
    RandomTraffic r(7, 300);
    Traffic t = traffic(r.equipped, r.scripted, 20.0);
    t.conflict_range_m = 1500.0;
    t.max_neighbours = 8;
    t.parallel_from = 2;
    t.threads = threads;
    TrafficRecorder rec(300.0);
    TrafficObserver* obs[] = {&rec};
    flyTraffic(t, IntegrationPolicy::perSample(1.0, {}), obs);
    std::vector<std::tuple<int, int, int, double, double, bool>> pairs;
    for (const PairView& p : rec.pairs)
      pairs.emplace_back(p.a, p.b, static_cast<int>(p.kind), p.t_s, p.distance_m, p.approach);
    return std::make_tuple(rec.positions, rec.decisions, pairs);
  };
  const auto one = run(1);
  const auto& pairs = std::get<2>(one);
  EXPECT_GT(pairs.size(), 100u);  // not vacuous
  EXPECT_TRUE(std::any_of(pairs.begin(), pairs.end(), [](const auto& p) { return std::get<5>(p); }));
  EXPECT_TRUE(std::any_of(pairs.begin(), pairs.end(), [](const auto& p) { return std::get<0>(p) >= 256; }));
  EXPECT_EQ(run(2), one);
  EXPECT_EQ(run(0), one);
}

TEST(Traffic, RefusesSharedOrMissingPilotsAndNegativeValues) {
  Recording p;
  const std::vector<EquippedAircraft> shared{equipped(Vec3::Zero(), 0.0, p), equipped(Vec3(1000, 0, 0), 0.0, p)};
  EXPECT_THROW(
      {
        try {
          flyTraffic(traffic(shared, {}, 1.0), IntegrationPolicy::perSample(1.0, {}));
        } catch (const PreconditionError& e) {
          EXPECT_STREQ(e.what(),
                       "sim::flyTraffic: two equipped aircraft share one pilot: each needs its own strategy instance");
          throw;
        }
      },
      PreconditionError);
  std::vector<EquippedAircraft> missing{equipped(Vec3::Zero(), 0.0, p)};
  missing[0].pilot = nullptr;
  EXPECT_THROW(flyTraffic(traffic(missing, {}, 1.0), IntegrationPolicy::perSample(1.0, {})), PreconditionError);
  Traffic t = traffic(std::span<const EquippedAircraft>(shared).first(1), {}, 1.0);
  t.conflict_range_m = -1.0;
  EXPECT_THROW(flyTraffic(t, IntegrationPolicy::perSample(1.0, {})), PreconditionError);
  t.conflict_range_m = 0.0;
  t.threads = -2;
  EXPECT_THROW(flyTraffic(t, IntegrationPolicy::perSample(1.0, {})), PreconditionError);
  EXPECT_THROW(TrafficSeparationObserver(3, 150.0, 100.0), PreconditionError);
}

TEST(Traffic, SensedEquippedNeighboursAreBackExtrapolatedByTheLatency) {
  // With latency and no noise, a report of an equipped neighbour describes it latency_s ago, along its current
  // ground velocity; the single ownship of the pair keeps the flight's seed, the other its own.
  Recording p0, p1;
  const std::vector<EquippedAircraft> base{equipped(Vec3(0, 0, 0), 0.0, p0), equipped(Vec3(3000, 0, 0), kPi, p1)};
  Sensing s;
  s.latency_s = 0.5;
  std::vector<EquippedAircraft> e = base;
  for (auto& a : e) a.sensing = &s;
  TrafficRecorder rec;
  TrafficObserver* obs[] = {&rec};
  flyTraffic(traffic(e, {}, 5.0), IntegrationPolicy::perSample(1.0, {}), obs);
  for (std::size_t k = 0; k < 5; ++k) {
    ASSERT_EQ(p0.inputs[k].intruders.size(), 1u);
    const core::IntruderState& b = p0.inputs[k].intruders[0];
    EXPECT_DOUBLE_EQ(b.time_s, static_cast<double>(k) - 0.5);
    EXPECT_NEAR((b.position_m - (rec.positions[k][1] - Vec3(-50.0, 0, 0) * 0.5)).norm(), 0.0, 1e-9);
  }
  EXPECT_EQ(sensingSeed(42, 0), 42u);
  EXPECT_NE(sensingSeed(42, 1), sensingSeed(42, 2));
}

}  // namespace
}  // namespace deconflict::sim
