// Bands: hand-computed edges (a stationary intruder's cone, a level intruder's altitude slab), degenerate states,
// the edges against a brute-force sampling of the same conflict test over thousands of seeded states, and ES's
// command on an edge of its own heading band.
#include <deconflict/core/bands.hpp>

#include <deconflict/core/avoidance.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace deconflict::core {
namespace {

constexpr double kFoot = 0.3048;

// One level: a sphere of radius r over `time_s` (the lookahead the same).
BandsParams sphereParams(double r, double time_s) {
  BandsParams p;
  p.level_count = 1;
  p.levels[0] = {WellClearVolume::sphere(r), time_s};
  p.lookahead_s = time_s;
  return p;
}

BandRegion regionAt(BandList bands, double x) {
  for (const Band& b : bands)
    if (x >= b.lower && x <= b.upper) return b.region;
  return BandRegion::kNone;
}

// Recovery relabels near values (regionOf ignores it): the brute force compares without it.
BandRegion withoutRecovery(BandRegion r) { return r == BandRegion::kRecovery ? BandRegion::kNear : r; }

TEST(Bands, NoIntrudersIsOneNoneBandPerDimension) {
  BandsSolver solver(BandsParams::fromAlerting(AlertingParams::do365b()), 4);
  const OwnshipState own{{0, 0, 1000}, {50, 0, 0}};
  for (const BandDimension dim : kBandDimensions) {
    for (const Manoeuvre man : {Manoeuvre::kInstantaneous, Manoeuvre::kKinematic}) {
      const BandList bands = solver.compute(dim, man, own, {});
      ASSERT_EQ(bands.size(), 1u) << toString(dim);
      EXPECT_EQ(bands[0].region, BandRegion::kNone);
      const auto r = solver.range(dim, own);
      EXPECT_EQ(bands[0].lower, r[0]);
      EXPECT_EQ(bands[0].upper, r[1]);
    }
  }
}

TEST(Bands, CoLocatedIntruderIsNearEverywhereWithNoRecovery) {
  BandsSolver solver(BandsParams::fromAlerting(AlertingParams::do365b()), 1);
  const OwnshipState own{{0, 0, 1000}, {50, 0, 0}};
  const IntruderState b{.position_m = {0, 0, 1000}, .velocity_mps = {-50, 0, 0}};
  for (const BandDimension dim : kBandDimensions) {
    const BandList bands = solver.compute(dim, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
    ASSERT_EQ(bands.size(), 1u) << toString(dim);
    EXPECT_EQ(bands[0].region, BandRegion::kNear) << toString(dim);
  }
}

TEST(Bands, NonFiniteInputThrowsWithTheValue) {
  BandsSolver solver(BandsParams::fromAlerting(AlertingParams::do365b()), 1);
  const OwnshipState own{{0, 0, 0}, {50, 0, 0}};
  IntruderState b{.position_m = {1000, std::nan(""), 0}, .velocity_mps = {0, 0, 0}};
  try {
    solver.compute(BandDimension::kHorizontalDirection, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
    FAIL() << "no throw";
  } catch (const PreconditionError& e) {
    EXPECT_STREQ(e.what(), "BandsSolver::compute: intruders[0].position_m = (1000, nan, 0) is not finite");
  }
  const OwnshipState bad{{0, 0, 0}, {std::numeric_limits<double>::infinity(), 0, 0}};
  EXPECT_THROW(solver.compute(BandDimension::kAltitude, Manoeuvre::kKinematic, bad, {}), PreconditionError);
  const IntruderState two[2]{};
  EXPECT_THROW(solver.compute(BandDimension::kAltitude, Manoeuvre::kKinematic, own, two), PreconditionError);
  BandsParams p = BandsParams::fromAlerting(AlertingParams::do365b());
  p.speed_min_mps = 200.0;
  try {
    BandsSolver s(p, 1);
    FAIL() << "no throw";
  } catch (const PreconditionError& e) {
    EXPECT_STREQ(e.what(), "BandsParams::validate: speed_min_mps = 200 must be < speed_max_mps = 110");
  }
}

TEST(Bands, StationaryIntruderConeEdgesAreItsTangents) {
  // A still intruder 5000 m ahead: the directions within asin(R / d) of it hit the sphere (unlimited lookahead).
  const double d = 5000.0, r = 600.0;
  BandsSolver solver(sphereParams(r, std::numeric_limits<double>::infinity()), 1);
  const OwnshipState own{{0, 0, 0}, {50, 0, 0}};
  const IntruderState b{.position_m = {d, 0, 0}, .velocity_mps = {0, 0, 0}};
  const BandList bands = solver.compute(BandDimension::kHorizontalDirection, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
  ASSERT_EQ(bands.size(), 3u);
  const double half = std::asin(r / d);
  EXPECT_EQ(bands[0].region, BandRegion::kNone);
  EXPECT_EQ(bands[1].region, BandRegion::kNear);
  EXPECT_EQ(bands[2].region, BandRegion::kNone);
  EXPECT_NEAR(bands[1].lower, -half, 1e-9);
  EXPECT_NEAR(bands[1].upper, half, 1e-9);
}

TEST(Bands, TrackIntervalNarrowerThanTheScanStepIsFoundFromItsClosedFormEdges) {
  // A still intruder 100 km away in a 30 m cylinder: the conflicting tracks are within asin(30 / 1e5) = 3e-4 rad of
  // it, an interval narrower than the 0.05 deg (8.7e-4 rad) scan step, centred between two scan points so that no
  // scan point falls in it. The tangencies of the cylinder's cone are closed-form edges the scan looks either side of.
  BandsParams p;
  p.level_count = 1;
  p.levels[0] = {WellClearVolume::cylinder(30.0, 30.0), std::numeric_limits<double>::infinity()};
  p.lookahead_s = std::numeric_limits<double>::infinity();
  BandsSolver solver(p, 1);
  const double at = -kPi + 1234.5 * p.step_direction_rad, d = 1e5, half = std::asin(30.0 / d);
  const OwnshipState own{{0, 0, 1000}, {50, 0, 0}};
  const IntruderState b{.position_m = {d * std::cos(at), d * std::sin(at), 1000}, .velocity_mps = {0, 0, 0}};
  const BandList bands = solver.compute(BandDimension::kHorizontalDirection, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(bands[1].region, BandRegion::kNear);
  EXPECT_NEAR(bands[1].lower, at - half, 1e-9);
  EXPECT_NEAR(bands[1].upper, at + half, 1e-9);
}

TEST(Bands, LevelHeadOnAltitudeBandsAreDo365BsVerticalThresholds) {
  // Co-altitude head-on at 1000 m, 8000 m apart, closing at 100 m/s: DO-365's horizontal test is first met when
  // tau_mod = 35 s, at r = (3500 + sqrt(3500^2 + 4 DMOD^2)) / 2 = 3884.4 m, t_h = 41.2 s: inside the preventive
  // and corrective alerting times (55 s), outside the warning's (25 s). Flown to at 10 m/s, any altitude more than
  // ZTHR away is more than ZTHR away by t_h (10 t_h = 412 m > 700 ft), and the separation only grows after: the
  // corrective (mid) band is 1000 m +- 450 ft, the preventive (far) one +- 700 ft, the rest none.
  BandsSolver solver(BandsParams::fromAlerting(AlertingParams::do365b()), 1);
  const OwnshipState own{{0, 0, 1000}, {50, 0, 0}};
  const IntruderState b{.position_m = {8000, 0, 1000}, .velocity_mps = {-50, 0, 0}};
  const BandList bands = solver.compute(BandDimension::kAltitude, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
  ASSERT_EQ(bands.size(), 5u);
  const BandRegion expected[5]{BandRegion::kNone, BandRegion::kFar, BandRegion::kMid, BandRegion::kFar, BandRegion::kNone};
  const double edges[4]{1000 - 700 * kFoot, 1000 - 450 * kFoot, 1000 + 450 * kFoot, 1000 + 700 * kFoot};
  for (int j = 0; j < 5; ++j) EXPECT_EQ(bands[j].region, expected[j]) << j;
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(bands[j].upper, edges[j], 1e-6) << j;
}

TEST(Bands, RecoveryVerticalSpeedsAreThoseThatClearTheNmacCylinder) {
  // A level crossing 40 s before the collision: relative to the ownship the intruder closes head-on along the
  // diagonal at c = 60 sqrt(2) from r0 = 40 c, inside DO-365's tau_mod already, so every vertical speed is near. The
  // NMAC cylinder (500 ft, 100 ft) is entered at t_n = (r0 - 500 ft) / c: a vertical speed clears it exactly when
  // |v_z| t_n > 100 ft, and those are recovery.
  BandsSolver solver(BandsParams::fromAlerting(AlertingParams::do365b()), 1);
  const OwnshipState own{{0, 3600, 1000}, {0, 60, 0}};
  const IntruderState b{.position_m = {2400, 6000, 1000}, .velocity_mps = {-60, 0, 0}};
  const double c = 60.0 * std::sqrt(2.0), t_n = (40.0 * c - 500 * kFoot) / c, edge = 100 * kFoot / t_n;
  const BandList bands = solver.compute(BandDimension::kVerticalSpeed, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(bands[0].region, BandRegion::kRecovery);
  EXPECT_EQ(bands[1].region, BandRegion::kNear);
  EXPECT_EQ(bands[2].region, BandRegion::kRecovery);
  EXPECT_NEAR(bands[1].lower, -edge, 1e-6);
  EXPECT_NEAR(bands[1].upper, edge, 1e-6);
}

// One level of `volume` over `time_s` (the lookahead the same), the recovery volume the NMAC cylinder.
BandsParams oneLevel(const WellClearVolume& volume, double time_s) {
  BandsParams p;
  p.level_count = 1;
  p.levels[0] = {volume, time_s};
  p.lookahead_s = time_s;
  return p;
}

// The hand-computed edges below are held to 1e-7: an edge 1e-5 off fails.
constexpr double kHandTolerance = 1e-7;

TEST(BandsClosedForm, Do365TrackEdgesAreTheDmodConeOfAStillIntruder) {
  // A still co-altitude intruder 9000 m away, DO-365's volume, unlimited lookahead: the horizontal set is not empty
  // exactly when the miss distance is at most HMD = DMOD, the tracks within asin(DMOD / d) of it.
  const WellClearVolume w = WellClearVolume::do365();
  BandsSolver solver(oneLevel(w, std::numeric_limits<double>::infinity()), 1);
  const double d = 9000.0, at = 0.3, half = std::asin(w.dmod_m / d);
  const OwnshipState own{{0, 0, 1000}, {60, 0, 0}};
  const IntruderState b{.position_m = {d * std::cos(at), d * std::sin(at), 1000}, .velocity_mps = {0, 0, 0}};
  const BandList bands = solver.compute(BandDimension::kHorizontalDirection, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(bands[1].region, BandRegion::kNear);
  EXPECT_NEAR(bands[1].lower, at - half, kHandTolerance);
  EXPECT_NEAR(bands[1].upper, at + half, kHandTolerance);
}

TEST(BandsClosedForm, CylinderSpeedEdgeIsTheSpeedThatReachesTheThresholdAtTheHorizon) {
  // A still intruder 5000 m straight ahead, a 500 m cylinder over 60 s: the speeds at which the ownship covers
  // 4500 m within 60 s conflict, the edge (d - R) / H = 75 m/s.
  BandsSolver solver(oneLevel(WellClearVolume::cylinder(500.0, 100.0), 60.0), 1);
  const OwnshipState own{{0, 0, 1000}, {50, 0, 0}};
  const IntruderState b{.position_m = {5000, 0, 1000}, .velocity_mps = {0, 0, 0}};
  const BandList bands = solver.compute(BandDimension::kHorizontalSpeed, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
  ASSERT_EQ(bands.size(), 2u);
  EXPECT_EQ(bands[0].region, BandRegion::kNone);
  EXPECT_EQ(bands[1].region, BandRegion::kNear);
  EXPECT_NEAR(bands[0].upper, 75.0, kHandTolerance);
}

TEST(BandsClosedForm, Do365SpeedEdgeIsWhereTauModReachesTthrAtTheHorizon) {
  // The same still intruder 8000 m ahead, DO-365's volume over 55 s: at speed x the range at H is r = d - x H and
  // tau_mod = (r^2 - DMOD^2) / (x r) <= TTHR there first; the edge solves (d - x H)^2 - TTHR x (d - x H) = DMOD^2,
  // x^2 (H^2 + H TTHR) - x d (2 H + TTHR) + d^2 - DMOD^2 = 0.
  const WellClearVolume w = WellClearVolume::do365();
  const double d = 8000.0, h = 55.0, a = h * h + h * w.tthr_s, bq = -d * (2.0 * h + w.tthr_s);
  const double c = d * d - w.dmod_m * w.dmod_m, edge = (-bq - std::sqrt(bq * bq - 4.0 * a * c)) / (2.0 * a);
  ASSERT_GT(edge, 40.0);
  ASSERT_GT(d - edge * h, w.dmod_m);  // outside DMOD at H: the tau_mod part decides
  BandsSolver solver(oneLevel(w, h), 1);
  const OwnshipState own{{0, 0, 1000}, {50, 0, 0}};
  const IntruderState b{.position_m = {d, 0, 1000}, .velocity_mps = {0, 0, 0}};
  const BandList bands = solver.compute(BandDimension::kHorizontalSpeed, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
  ASSERT_EQ(bands.size(), 2u);
  EXPECT_EQ(bands[1].region, BandRegion::kNear);
  EXPECT_NEAR(bands[0].upper, edge, kHandTolerance);
}

TEST(BandsClosedForm, CylinderVerticalSpeedEdgesClearZthrByTheHorizontalEntry) {
  // A still co-altitude intruder 5000 m ahead at 50 m/s, a 500 m / 100 m cylinder over 120 s: the horizontal set is
  // [90 s, 110 s]; a vertical speed clears it when |v_z| 90 s > 100 m.
  BandsSolver solver(oneLevel(WellClearVolume::cylinder(500.0, 100.0), 120.0), 1);
  const OwnshipState own{{0, 0, 1000}, {50, 0, 0}};
  const IntruderState b{.position_m = {5000, 0, 1000}, .velocity_mps = {0, 0, 0}};
  const BandList bands = solver.compute(BandDimension::kVerticalSpeed, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(bands[1].region, BandRegion::kNear);
  EXPECT_NEAR(bands[1].lower, -100.0 / 90.0, kHandTolerance);
  EXPECT_NEAR(bands[1].upper, 100.0 / 90.0, kHandTolerance);
}

TEST(BandsClosedForm, CylinderAltitudeEdgesFollowAClimbingIntruderOverTheHorizontalSet) {
  // The horizontal set [90 s, 110 s] again; the intruder starts 300 m above and climbs at 1 m/s, so over the set it
  // is 390-410 m above; levelled off (10 m/s reaches any altitude here by 90 s) the conflicting altitudes are
  // z_a + 390 - 100 to z_a + 410 + 100.
  BandsSolver solver(oneLevel(WellClearVolume::cylinder(500.0, 100.0), 120.0), 1);
  const OwnshipState own{{0, 0, 1000}, {50, 0, 0}};
  const IntruderState b{.position_m = {5000, 0, 1300}, .velocity_mps = {0, 0, 1}};
  const BandList bands = solver.compute(BandDimension::kAltitude, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(bands[1].region, BandRegion::kNear);
  EXPECT_NEAR(bands[1].lower, 1290.0, kHandTolerance);
  EXPECT_NEAR(bands[1].upper, 1510.0, kHandTolerance);
}

// A random decision state: an ownship and 1-3 intruders converging within the lookahead (some not).
struct State {
  OwnshipState own;
  std::vector<IntruderState> intruders;
};

State randomState(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), speed(40.0, 110.0), t(10.0, 120.0);
  std::uniform_int_distribution<int> count(1, 3);
  State s;
  const double g = speed(rng);
  s.own.position_m = {0, 0, 1000};
  s.own.velocity_mps = {g * std::cos(kPi * u(rng)), g * std::sin(kPi * u(rng)), 5.0 * u(rng)};
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    // Aimed at a point near where the ownship will be after t, with a miss of up to 3 km and 300 m vertically.
    const double tc = t(rng);
    const Vec3 meet = s.own.position_m + s.own.velocity_mps * tc + Vec3(1500 * u(rng), 1500 * u(rng), 150 * u(rng));
    const double gb = speed(rng), hb = kPi * u(rng);
    const Vec3 vb(gb * std::cos(hb), gb * std::sin(hb), 5.0 * u(rng));
    IntruderState b;
    b.velocity_mps = vb;
    b.position_m = meet - vb * tc;
    s.intruders.push_back(b);
  }
  return s;
}

// Checks one dimension's bands against the test they are the boundary of: every edge between two regions is a
// change of the brute-force region 1e-6 either side, and every sample of a dense brute-force sampling (offset from
// the solver's own scan, so narrow intervals it missed would show) lies in a band of its region. Returns the number
// of edges checked.
int checkAgainstBruteForce(BandsSolver& solver, BandDimension dim, Manoeuvre man, const State& s, int samples,
                           std::mt19937_64& rng) {
  const BandList bands = solver.compute(dim, man, s.own, s.intruders);
  const auto range = solver.range(dim, s.own);
  EXPECT_FALSE(bands.empty());
  if (bands.empty()) return 0;
  EXPECT_EQ(bands.front().lower, range[0]);
  EXPECT_EQ(bands.back().upper, range[1]);
  int edges = 0;
  constexpr double kEps = 1e-6;
  for (std::size_t j = 0; j + 1 < bands.size(); ++j) {
    EXPECT_EQ(bands[j].upper, bands[j + 1].lower);
    EXPECT_NE(bands[j].region, bands[j + 1].region);
    const BandRegion left = withoutRecovery(bands[j].region), right = withoutRecovery(bands[j + 1].region);
    if (left == right) continue;
    const double e = bands[j].upper;
    if (bands[j].upper - bands[j].lower > 2 * kEps) {
      EXPECT_EQ(solver.regionOf(dim, man, s.own, s.intruders, e - kEps), left) << toString(dim) << " edge " << e;
    }
    if (bands[j + 1].upper - bands[j + 1].lower > 2 * kEps) {
      EXPECT_EQ(solver.regionOf(dim, man, s.own, s.intruders, e + kEps), right) << toString(dim) << " edge " << e;
    }
    ++edges;
  }
  std::uniform_real_distribution<double> where(range[0], range[1]);
  for (int k = 0; k < samples; ++k) {
    const double x = where(rng);
    bool near_edge = false;
    for (const Band& b : bands) near_edge = near_edge || std::abs(x - b.lower) < kEps || std::abs(x - b.upper) < kEps;
    if (near_edge) continue;
    EXPECT_EQ(withoutRecovery(regionAt(bands, x)), solver.regionOf(dim, man, s.own, s.intruders, x))
        << toString(dim) << ' ' << toString(man) << " at " << x;
  }
  return edges;
}

TEST(BandsProperty, InstantaneousEdgesAgreeWithBruteForceSampling) {
  std::mt19937_64 rng(19);
  BandsSolver solver(BandsParams::fromAlerting(AlertingParams::do365b()), 3);
  int edges = 0;
  for (int k = 0; k < 2000; ++k) {
    const State s = randomState(rng);
    for (const BandDimension dim : kBandDimensions) edges += checkAgainstBruteForce(solver, dim, Manoeuvre::kInstantaneous, s, 40, rng);
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(edges, 2000);  // vacuity guard: the states do have edges
}

TEST(BandsProperty, ClosedFormEdgesAgreeWithScanAndBisection) {
  // The closed-form edges against the numerical method they replaced (the scan, then bisection to 1e-10), over
  // thousands of seeded states, for DO-365B's levels, cylinders, spheres (the track a quartic) and DO-365 with
  // HMD > DMOD (the track and the speed quartics): the same regions in the same order, the edges within 1e-9.
  // Counted per dimension, so that no dimension passes vacuously.
  std::mt19937_64 rng(1965);
  std::vector<BandsParams> sets{BandsParams::fromAlerting(AlertingParams::do365b())};
  BandsParams cylinders = BandsParams::fromAlerting(AlertingParams::do365b());
  cylinders.levels[0].volume = WellClearVolume::cylinder(1500.0, 250.0);
  cylinders.levels[1].volume = WellClearVolume::cylinder(1200.0, 150.0);
  cylinders.levels[2].volume = WellClearVolume::cylinder(800.0, 120.0);
  sets.push_back(cylinders);
  BandsParams spheres = cylinders;
  for (int k = 0; k < 3; ++k) spheres.levels[static_cast<std::size_t>(k)].volume = WellClearVolume::sphere(600.0 + 300.0 * k);
  sets.push_back(spheres);
  // DO-365 with HMD above DMOD (the tau_mod set can vanish on its own: a quartic in the track and in the speed).
  BandsParams wide_hmd = BandsParams::fromAlerting(AlertingParams::do365b());
  for (int k = 0; k < 3; ++k) wide_hmd.levels[static_cast<std::size_t>(k)].volume.hmd_m *= 1.5 + 0.5 * k;
  sets.push_back(wide_hmd);
  std::array<int, 4> edges{};
  for (const BandsParams& p : sets) {
    BandsParams numerical = p;
    numerical.closed_form_edges = false;
    BandsSolver closed(p, 3), scanned(numerical, 3);
    for (int k = 0; k < 600; ++k) {
      const State s = randomState(rng);
      for (std::size_t d = 0; d < kBandDimensions.size(); ++d) {
        const BandDimension dim = kBandDimensions[d];
        const BandList a = closed.compute(dim, Manoeuvre::kInstantaneous, s.own, s.intruders);
        const std::vector<Band> copy(a.begin(), a.end());
        const BandList b = scanned.compute(dim, Manoeuvre::kInstantaneous, s.own, s.intruders);
        ASSERT_EQ(copy.size(), b.size()) << "state " << k << ' ' << toString(dim);
        for (std::size_t j = 0; j < b.size(); ++j) {
          EXPECT_EQ(copy[j].region, b[j].region) << "state " << k << ' ' << toString(dim) << " band " << j;
          EXPECT_NEAR(copy[j].lower, b[j].lower, 1e-9) << "state " << k << ' ' << toString(dim) << " band " << j;
          EXPECT_NEAR(copy[j].upper, b[j].upper, 1e-9) << "state " << k << ' ' << toString(dim) << " band " << j;
        }
        edges[d] += static_cast<int>(b.size()) - 1;
      }
      if (::testing::Test::HasFailure()) return;
    }
  }
  for (std::size_t d = 0; d < edges.size(); ++d) EXPECT_GT(edges[d], 1500) << toString(kBandDimensions[d]);
}

TEST(BandsProperty, KinematicEdgesAgreeWithBruteForceSampling) {
  std::mt19937_64 rng(365);
  BandsSolver solver(BandsParams::fromAlerting(AlertingParams::do365b()), 3);
  int edges = 0;
  for (int k = 0; k < 300; ++k) {
    const State s = randomState(rng);
    for (const BandDimension dim : kBandDimensions) edges += checkAgainstBruteForce(solver, dim, Manoeuvre::kKinematic, s, 20, rng);
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(edges, 300);
  // Every certified scan was done (none fell back to the fixed scan; one did, on an altitude, before the scan kept
  // only the samples either side of a change).
  EXPECT_EQ(solver.certifiedFallbacks(), 0u);
}

// DO-365B's alerting times with cylinders or spheres instead (every test positional: the certified kinematic scan
// on every dimension).
BandsParams positionalLevels(bool spheres) {
  BandsParams p = BandsParams::fromAlerting(AlertingParams::do365b());
  const double dthr[3]{1500.0, 1200.0, 800.0}, zthr[3]{250.0, 150.0, 120.0};
  for (std::size_t k = 0; k < 3; ++k)
    p.levels[k].volume = spheres ? WellClearVolume::sphere(dthr[k]) : WellClearVolume::cylinder(dthr[k], zthr[k]);
  return p;
}

TEST(BandsProperty, CertifiedKinematicEdgesAgreeWithBruteForceSampling) {
  // The certified scan (cylinders and spheres on every dimension; DO-365's on the vertical speed and the altitude,
  // in KinematicEdgesAgreeWithBruteForceSampling) against the brute force, 1e-6 either side of every edge and on
  // random samples, over 1600 seeded states.
  std::mt19937_64 rng(1919);
  int edges = 0;
  for (const bool spheres : {false, true}) {
    BandsSolver solver(positionalLevels(spheres), 3);
    for (int k = 0; k < 800; ++k) {
      const State s = randomState(rng);
      for (const BandDimension dim : kBandDimensions) edges += checkAgainstBruteForce(solver, dim, Manoeuvre::kKinematic, s, 10, rng);
      if (::testing::Test::HasFailure()) return;
    }
    // Every certified scan was done (67 of the 6400 fell back before the scan kept only the samples either side of
    // a change: margins that stay small over a long range).
    EXPECT_EQ(solver.certifiedFallbacks(), 0u) << (spheres ? "spheres" : "cylinders");
  }
  EXPECT_GT(edges, 3000);
}

TEST(BandsProperty, CertifiedScanPastItsBudgetIsCountedAndTheFixedScanAnswers) {
  // The ownship 1e-7 m outside the preventive cylinder of a still intruder: every path starts there, so every
  // value's margin is at most 1e-7 m and the certified scan steps by its 1e-9 floor over the whole track range. It
  // reaches its work budget, is counted, and the fixed scan answers (its edges the test's own, against the brute
  // force).
  BandsSolver solver(positionalLevels(false), 1);
  State s;
  s.own.position_m = {0, 0, 1000};
  s.own.velocity_mps = {0, 60, 0};
  IntruderState b;
  b.position_m = {1500.0000001, 0, 1000};
  b.velocity_mps = {0, 0, 0};
  s.intruders.push_back(b);
  ASSERT_EQ(solver.certifiedFallbacks(), 0u);
  std::mt19937_64 rng(7);
  EXPECT_GT(checkAgainstBruteForce(solver, BandDimension::kHorizontalDirection, Manoeuvre::kKinematic, s, 200, rng), 0);
  EXPECT_EQ(solver.certifiedFallbacks(), 1u);
}

// A near band's edges are the test's own: 1e-9 inside is near, 1e-9 outside none.
void expectNearBandEdgesAreTheTests(const BandsSolver& solver, BandDimension dim, Manoeuvre man, const OwnshipState& own,
                                    std::span<const IntruderState> intruders, const Band& band) {
  for (const double e : {band.lower, band.upper}) {
    const double inward = e == band.lower ? 1.0 : -1.0;
    EXPECT_EQ(solver.regionOf(dim, man, own, intruders, e + inward * 1e-9), BandRegion::kNear) << toString(dim) << " edge " << e;
    EXPECT_EQ(solver.regionOf(dim, man, own, intruders, e - inward * 1e-9), BandRegion::kNone) << toString(dim) << " edge " << e;
  }
}

TEST(BandsKinematic, NarrowTrackBandTheFixedScanMissesIsFound) {
  // A still intruder in a 2 m cylinder, placed on the line the ownship flies after turning left (10 deg/s, the
  // default) to a track midway between two points of the fixed 0.05 deg scan: the conflicting tracks are those whose
  // line passes within 2 m of it, 6000 m on, a band about 2 * 2 / 6000 = 6.7e-4 rad wide, narrower than the scan
  // step (8.7e-4 rad) and centred between two of its points. The fixed scan sees no conflict; the certified scan
  // finds the band around that track.
  BandsParams p;
  p.level_count = 1;
  p.levels[0] = {WellClearVolume::cylinder(2.0, 30.0), 300.0};
  p.lookahead_s = 300.0;
  // A recovery volume inside the level's, so that its own (wider, 0.05 rad) band does not hand the fixed scan an
  // interval whose middle falls in the narrow one (with DO-365's NMAC cylinder it reports that whole interval near).
  p.recovery_volume = WellClearVolume::cylinder(1.0, 30.0);
  const double g = 50.0, omega = p.turn_rate_rad_s, rho = g / omega;
  const auto n = static_cast<int>(std::ceil(2 * kPi / p.step_direction_rad));
  const int i = static_cast<int>(std::floor((kPi + 0.6) / (2 * kPi) * n));
  const double theta = -kPi + 2 * kPi * (i + 0.5) / n;  // midway between scan points i and i + 1
  // The turn's end (the chords' end points lie on the circle about (0, rho)), then 6000 m along the new track.
  const Vec3 end(rho * std::sin(theta), rho - rho * std::cos(theta), 1000.0);
  const OwnshipState own{{0, 0, 1000}, {g, 0, 0}};
  const IntruderState b{.position_m = end + 6000.0 * Vec3(std::cos(theta), std::sin(theta), 0.0), .velocity_mps = {0, 0, 0}};
  BandsSolver certified(p, 1);
  p.closed_form_edges = false;
  BandsSolver fixed(p, 1);
  const BandList scanned = fixed.compute(BandDimension::kHorizontalDirection, Manoeuvre::kKinematic, own, std::span(&b, 1));
  ASSERT_EQ(scanned.size(), 1u);
  EXPECT_EQ(scanned[0].region, BandRegion::kNone);
  EXPECT_EQ(certified.regionOf(BandDimension::kHorizontalDirection, Manoeuvre::kKinematic, own, std::span(&b, 1), theta), BandRegion::kNear);
  const BandList bands = certified.compute(BandDimension::kHorizontalDirection, Manoeuvre::kKinematic, own, std::span(&b, 1));
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(bands[1].region, BandRegion::kNear);
  EXPECT_LT(bands[1].lower, theta);
  EXPECT_GT(bands[1].upper, theta);
  EXPECT_NEAR(bands[1].upper - bands[1].lower, 2.0 * 2.0 / 6000.0, 1e-4);
  EXPECT_LT(bands[1].upper - bands[1].lower, p.step_direction_rad);
  expectNearBandEdgesAreTheTests(certified, BandDimension::kHorizontalDirection, Manoeuvre::kKinematic, own, std::span(&b, 1), bands[1]);
}

TEST(BandsProperty, DenseGridBetweenScanPointsFindsNoMissedInterval) {
  // The brute force on a grid offset by half the solver's step, in every dimension: an interval narrower than the
  // step, missed by the scan, would be caught here.
  std::mt19937_64 rng(2026);
  BandsParams p = BandsParams::fromAlerting(AlertingParams::do365b());
  BandsSolver solver(p, 3);
  const double steps[4]{p.step_direction_rad, p.step_speed_mps, p.step_vertical_speed_mps, p.step_altitude_m};
  long checked = 0;
  for (int k = 0; k < 120; ++k) {
    const State s = randomState(rng);
    // Kinematic on every fourth state (its paths cost more to test).
    const Manoeuvre man = k % 4 == 3 ? Manoeuvre::kKinematic : Manoeuvre::kInstantaneous;
    for (std::size_t d = 0; d < kBandDimensions.size(); ++d) {
      const BandDimension dim = kBandDimensions[d];
      const BandList bands = solver.compute(dim, man, s.own, s.intruders);
      const std::vector<Band> copy(bands.begin(), bands.end());
      const auto range = solver.range(dim, s.own);
      for (double x = range[0] + 0.5 * steps[d]; x < range[1]; x += steps[d]) {
        EXPECT_EQ(withoutRecovery(regionAt(copy, x)), solver.regionOf(dim, man, s.own, s.intruders, x))
            << "state " << k << ' ' << toString(dim) << ' ' << toString(man) << " at " << x;
        ++checked;
      }
    }
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(checked, 120L * 11000);
  EXPECT_EQ(solver.certifiedFallbacks(), 0u);
}

TEST(BandsProperty, EsCommandLiesOnAnEdgeOfItsOwnHeadingBand) {
  // ES's horizontal resolution is tangent to the alert sphere A_t with speed and elevation kept (so horizontal
  // speed and vertical speed kept): the heading band of a sphere of A_t with unlimited lookahead has an edge there.
  std::mt19937_64 rng(4);
  AvoidanceParams es;
  es.mode = ModePolicy::kHorizontal;
  BandsSolver solver(sphereParams(es.alertThreshold(), std::numeric_limits<double>::infinity()), 1);
  int checked = 0;
  for (int k = 0; k < 3000; ++k) {
    State s = randomState(rng);
    s.intruders.resize(1);
    IntruderAssessment assessment[1];
    int priority[1];
    const Decision d = decide(s.own, s.intruders, es, SideLock{}, assessment, priority);
    if (!d.conflict || d.command.status != Status::kOk || d.command.mode != Mode::kHorizontal) continue;
    const BandList bands = solver.compute(BandDimension::kHorizontalDirection, Manoeuvre::kInstantaneous, s.own, s.intruders);
    double nearest = 1e9;
    for (std::size_t j = 0; j + 1 < bands.size(); ++j)
      nearest = std::min(nearest, std::abs(wrapAngle(bands[j].upper - d.command.heading_rad)));
    EXPECT_LT(nearest, 1e-6) << "state " << k << " heading " << d.command.heading_rad;
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace deconflict::core

namespace deconflict::core {
namespace {

// ---- The track and the speed against DO-365, kinematic (the certificate of the path's tail) ----------------------

// DO-365B's levels, and variants: HMD above DMOD, the non-cooperative volume (TTHR 0), a TCOA (the fixed scan's).
std::vector<BandsParams> do365Sets(bool with_tcoa) {
  std::vector<BandsParams> sets{BandsParams::fromAlerting(AlertingParams::do365b())};
  BandsParams wide = sets[0];
  for (std::size_t k = 0; k < 3; ++k) wide.levels[k].volume.hmd_m *= 1.5 + 0.5 * static_cast<double>(k);
  sets.push_back(wide);
  BandsParams nc = sets[0];
  for (std::size_t k = 0; k < 3; ++k) nc.levels[k].volume = WellClearVolume::do365NonCooperative();
  sets.push_back(nc);
  if (with_tcoa) {
    BandsParams tcoa = sets[0];
    for (std::size_t k = 0; k < 3; ++k) tcoa.levels[k].volume.tcoa_s = 10.0 + 5.0 * static_cast<double>(k);
    sets.push_back(tcoa);
  }
  return sets;
}

TEST(BandsDo365, KinematicTrackAndSpeedEdgesAgreeWithDenseBruteForce) {
  // The certified scan of the kinematic track and speed against DO-365 (the tail's certificate: DO-365B's, HMD >
  // DMOD, the non-cooperative volume, TCOA 10-20 s), against the brute force: 1e-6 either side of every edge and 200
  // random samples per dimension, over 2400 seeded states (the old fixed scan fails on the TCOA states).
  std::mt19937_64 rng(3650);
  std::array<int, 2> edges{};
  for (const BandsParams& p : do365Sets(true)) {
    BandsSolver solver(p, 3);
    for (int k = 0; k < 600; ++k) {
      const State s = randomState(rng);
      for (std::size_t d = 0; d < 2; ++d)
        edges[d] += checkAgainstBruteForce(solver, kBandDimensions[d], Manoeuvre::kKinematic, s, 200, rng);
      if (::testing::Test::HasFailure()) return;
    }
    // Every certified scan was done: none fell back to the fixed scan (2 of the 4800 did before the scan kept only
    // the samples either side of a change: a full chord's end on a level's boundary, a margin ~0 over a range).
    EXPECT_EQ(solver.certifiedFallbacks(), 0u);
  }
  EXPECT_GT(edges[0], 2000);
  EXPECT_GT(edges[1], 1000);
}

TEST(BandsDo365, VerticalDimensionsWithTcoaEdgesAgreeWithDenseBruteForce) {
  // Against DO-365 with a TCOA (10-20 s: the time to co-altitude depends on the vertical speed, which jumps at the
  // level-off and on the last chord): the altitude, instantaneous and kinematic, by the certified scan with the
  // vertical margin's TCOA part, and the kinematic vertical speed by the tail's certificate, against the brute
  // force: 1e-6 either side of every edge and 200 random samples, over 1200 seeded states.
  std::mt19937_64 rng(1036);
  const BandsParams p = do365Sets(true).back();
  ASSERT_GT(p.levels[0].volume.tcoa_s, 0.0);
  BandsSolver solver(p, 3);
  std::array<int, 3> edges{};
  for (int k = 0; k < 1200; ++k) {
    const State s = randomState(rng);
    edges[0] += checkAgainstBruteForce(solver, BandDimension::kAltitude, Manoeuvre::kInstantaneous, s, 200, rng);
    edges[1] += checkAgainstBruteForce(solver, BandDimension::kAltitude, Manoeuvre::kKinematic, s, 200, rng);
    edges[2] += checkAgainstBruteForce(solver, BandDimension::kVerticalSpeed, Manoeuvre::kKinematic, s, 200, rng);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_EQ(solver.certifiedFallbacks(), 0u);  // one altitude fell back before (see above)
  for (const int e : edges) EXPECT_GT(e, 500);
}

TEST(BandsDo365, NarrowAltitudeBandWithTcoaTheFixedScanMissesIsFound) {
  // DO-365 with TCOA 20 s and ZTHR 0.2 m (no closed form: the TCOA test depends on the vertical speed), a level
  // intruder 50.5 m above, head-on with a 1000 m miss: the horizontal test holds from about 16 s, after any climb
  // to within +-60 m, so an altitude conflicts exactly when the ownship levels off within 0.2 m of the intruder's:
  // a band [1050.3, 1050.7] m, centred between two points of the fixed 1 m scan, which sees none kinematic. The
  // certified scan finds it, instantaneous and kinematic, its edges the test's own to 1e-9.
  BandsParams p;
  p.level_count = 1;
  WellClearVolume w = WellClearVolume::do365();
  w.zthr_m = 0.2;
  w.tcoa_s = 20.0;
  p.levels[0] = {w, 100.0};
  p.lookahead_s = 100.0;
  const OwnshipState own{{0, 0, 1000}, {50, 0, 0}};
  const IntruderState b{.position_m = {5000, 1000, 1050.5}, .velocity_mps = {-50, 0, 0}};
  const auto one = std::span(&b, 1);
  BandsSolver certified(p, 1);
  p.closed_form_edges = false;
  BandsSolver fixed(p, 1);
  for (const Manoeuvre man : {Manoeuvre::kInstantaneous, Manoeuvre::kKinematic}) {
    // (The instantaneous fixed scan is seeded 1e-9 either side of the closed-form values of TCOA 0, which bracket
    // this band; the kinematic one has no seeds.)
    if (man == Manoeuvre::kKinematic) {
      const BandList scanned = fixed.compute(BandDimension::kAltitude, man, own, one);
      ASSERT_EQ(scanned.size(), 1u);
      EXPECT_EQ(scanned[0].region, BandRegion::kNone);
    }
    const BandList bands = certified.compute(BandDimension::kAltitude, man, own, one);
    ASSERT_EQ(bands.size(), 3u) << toString(man);
    EXPECT_EQ(bands[1].region, BandRegion::kNear);
    EXPECT_NEAR(bands[1].lower, 1050.3, 1e-9) << toString(man);
    EXPECT_NEAR(bands[1].upper, 1050.7, 1e-9) << toString(man);
    expectNearBandEdgesAreTheTests(certified, BandDimension::kAltitude, man, own, one, bands[1]);
  }
}

TEST(BandsDo365, NarrowKinematicTrackBandTheFixedScanMissesIsFound) {
  // A still intruder and a DO-365 volume of DMOD = HMD = 2 m (TTHR 35 s, TCOA 0), placed on the line the ownship
  // flies after turning left (10 deg/s) to a track midway between two points of the fixed 0.05 deg scan: the
  // conflicting tracks are those whose line misses it by at most HMD, 6000 m on (the tau_mod test holds from
  // r ~ TTHR g = 1750 m, well within the 300 s), a band about 2 * 2 / 6000 = 6.7e-4 rad wide, narrower than the
  // scan step (8.7e-4 rad) and centred between two of its points. The fixed scan sees no conflict; the certified
  // scan of the path's tail finds the band, its edges the test's own to 1e-9.
  BandsParams p;
  p.level_count = 1;
  WellClearVolume w = WellClearVolume::do365();
  w.dmod_m = w.hmd_m = 2.0;
  w.zthr_m = 30.0;
  p.levels[0] = {w, 300.0};
  p.lookahead_s = 300.0;
  p.recovery_volume = WellClearVolume::cylinder(1.0, 30.0);  // inside the level's (as in BandsKinematic's twin)
  const double g = 50.0, omega = p.turn_rate_rad_s, rho = g / omega;
  const auto n = static_cast<int>(std::ceil(2 * kPi / p.step_direction_rad));
  const int i = static_cast<int>(std::floor((kPi + 0.6) / (2 * kPi) * n));
  const double theta = -kPi + 2 * kPi * (i + 0.5) / n;  // midway between scan points i and i + 1
  const Vec3 end(rho * std::sin(theta), rho - rho * std::cos(theta), 1000.0);
  const OwnshipState own{{0, 0, 1000}, {g, 0, 0}};
  const IntruderState b{.position_m = end + 6000.0 * Vec3(std::cos(theta), std::sin(theta), 0.0), .velocity_mps = {0, 0, 0}};
  const auto one = std::span(&b, 1);
  BandsSolver certified(p, 1);
  p.closed_form_edges = false;
  BandsSolver fixed(p, 1);
  const BandList scanned = fixed.compute(BandDimension::kHorizontalDirection, Manoeuvre::kKinematic, own, one);
  ASSERT_EQ(scanned.size(), 1u);
  EXPECT_EQ(scanned[0].region, BandRegion::kNone);
  EXPECT_EQ(certified.regionOf(BandDimension::kHorizontalDirection, Manoeuvre::kKinematic, own, one, theta), BandRegion::kNear);
  const BandList bands = certified.compute(BandDimension::kHorizontalDirection, Manoeuvre::kKinematic, own, one);
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(bands[1].region, BandRegion::kNear);
  EXPECT_LT(bands[1].lower, theta);
  EXPECT_GT(bands[1].upper, theta);
  EXPECT_NEAR(bands[1].upper - bands[1].lower, 2.0 * 2.0 / 6000.0, 1e-4);
  EXPECT_LT(bands[1].upper - bands[1].lower, p.step_direction_rad);
  expectNearBandEdgesAreTheTests(certified, BandDimension::kHorizontalDirection, Manoeuvre::kKinematic, own, one, bands[1]);
}

TEST(BandsDo365, CertificateMarginMovesByAtMostTheValue) {
  // The certificate itself, on the states of the brute-force test: from a random value a, at 40 values b up to its
  // reach (within one piece of the scan), every level's margin (in the value's unit, its bound per unit value
  // divided out) moves by at most |b - a|, and within the radius no bit changes. Every certified dimension; the
  // kinematic track and speed against DO-365 (TCOA 0 and > 0) are the tail's certificate, the others the positional
  // one. A bound too small by 2 (a margin twice too steep) fails here.
  std::mt19937_64 rng(4121);
  std::array<long, 4> checked{};
  for (const BandsParams& p : do365Sets(true)) {
    BandsSolver solver(p, 3);
    for (int k = 0; k < 150; ++k) {
      const State s = randomState(rng);
      for (std::size_t d = 0; d < kBandDimensions.size(); ++d) {
        const BandDimension dim = kBandDimensions[d];
        const auto range = solver.range(dim, s.own);
        const double a = std::uniform_real_distribution<double>(range[0], range[1])(rng);
        const std::optional<BandCertificate> ca = solver.certificate(dim, s.own, s.intruders, a);
        if (!ca) continue;
        double reach = 0.0;
        for (const double r : ca->reach) reach = std::max(reach, std::min(r, 0.25 * (range[1] - range[0])));
        // Short of the break by the scan's floor: where a piece's window appears or vanishes the test can jump,
        // at the break to the round-off of the break's own value (the scan samples the break itself).
        if (!(reach > 2e-9)) continue;
        for (int j = 1; j <= 40; ++j) {
          const double b = a + (reach - 1e-9) * j / 40.0;
          const std::optional<BandCertificate> cb = solver.certificate(dim, s.own, s.intruders, b);
          ASSERT_TRUE(cb.has_value());
          for (std::size_t l = 0; l < ca->margin.size(); ++l) {
            if (!(b - a < ca->reach[l]) || !std::isfinite(ca->margin[l]) || !std::isfinite(cb->margin[l])) continue;
            EXPECT_LE(std::abs(cb->margin[l] - ca->margin[l]), (b - a) * (1.0 + 1e-9) + 1e-12)
                << toString(dim) << " state " << k << " level " << l << " a " << a << " b " << b;
            ++checked[d];
          }
          if (b - a < ca->radius) {
            EXPECT_EQ(cb->mask, ca->mask) << toString(dim) << " state " << k << " a " << a << " b " << b;
          }
        }
        if (::testing::Test::HasFailure()) return;
      }
    }
  }
  for (std::size_t d = 0; d < checked.size(); ++d) EXPECT_GT(checked[d], 5000) << toString(kBandDimensions[d]);
}

}  // namespace
}  // namespace deconflict::core
