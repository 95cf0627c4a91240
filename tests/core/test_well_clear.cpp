// Well-clear volumes: DO-365's values, hand-computed entries (a head-on's tau_mod, the 500 ft overflight that is a
// loss for the sphere and well clear for DO-365), and the closed-form entry time against a dense sampling of the
// violation test over thousands of seeded states, for every kind.
#include <deconflict/core/well_clear.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

namespace deconflict::core {
namespace {

constexpr double kFoot = 0.3048;

TEST(WellClearVolume, Do365ValuesAreDo365s) {
  const WellClearVolume w = WellClearVolume::do365();
  EXPECT_EQ(w.kind, VolumeKind::kDo365);
  EXPECT_DOUBLE_EQ(w.dmod_m, 0.66 * 1852.0);
  EXPECT_DOUBLE_EQ(w.hmd_m, 0.66 * 1852.0);
  EXPECT_DOUBLE_EQ(w.zthr_m, 450 * kFoot);
  EXPECT_DOUBLE_EQ(w.tthr_s, 35.0);
  EXPECT_DOUBLE_EQ(w.tcoa_s, 0.0);
  const WellClearVolume nc = WellClearVolume::do365NonCooperative();
  EXPECT_DOUBLE_EQ(nc.dmod_m, 2200 * kFoot);
  EXPECT_DOUBLE_EQ(nc.tthr_s, 0.0);
  const WellClearVolume nmac = WellClearVolume::nmac();
  EXPECT_DOUBLE_EQ(nmac.dthr_m, 500 * kFoot);
  EXPECT_DOUBLE_EQ(nmac.zthr_m, 100 * kFoot);
  EXPECT_NO_THROW(w.validate());
  WellClearVolume bad = w;
  bad.hmd_m = 0.0;
  EXPECT_THROW(bad.validate(), PreconditionError);
}

TEST(WellClearVolume, HeadOnEntersWhenTauModReachesTthr) {
  // Co-altitude head-on, 5000 m apart, closing at 100 m/s: s . v = -100 r, so tau_mod = (D^2 - r^2) / (-100 r) = 35
  // at r^2 - 3500 r - D^2 = 0, r = (3500 + sqrt(3500^2 + 4 D^2)) / 2, at t = (5000 - r) / 100.
  const WellClearVolume w = WellClearVolume::do365();
  const double d = w.dmod_m;
  const double r = (3500.0 + std::sqrt(3500.0 * 3500.0 + 4.0 * d * d)) / 2.0;
  const auto t = w.entryTime({5000, 0, 0}, {-100, 0, 0}, 1e9);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, (5000.0 - r) / 100.0, 1e-9);
  EXPECT_FALSE(w.entryTime({5000, 0, 0}, {-100, 0, 0}, (5000.0 - r) / 100.0 - 1e-6));
  // The sphere of r_safe 556 m is entered at (5000 - 556) / 100 s.
  EXPECT_NEAR(*WellClearVolume::sphere(556).entryTime({5000, 0, 0}, {-100, 0, 0}, 1e9), 44.44, 1e-9);
}

TEST(WellClearVolume, FiveHundredFeetAboveIsALossForTheSphereAndWellClearForDo365) {
  // The intruder 500 ft (152.4 m) straight above: inside a 556 m sphere, outside DO-365's 450 ft.
  const Vec3 above(0, 0, 500 * kFoot), level(0, 0, 0);
  EXPECT_TRUE(WellClearVolume::sphere(556).violated(above, level));
  EXPECT_FALSE(WellClearVolume::do365().violated(above, level));
  EXPECT_FALSE(WellClearVolume::do365().entryTime(above, {-100, 0, 0}, 1e9));
  EXPECT_TRUE(WellClearVolume::do365().violated({0, 0, 400 * kFoot}, level));
  // Descending onto it at 5 m/s, it enters when the altitude difference is 450 ft: (500 - 450) ft / 5 m/s.
  EXPECT_NEAR(*WellClearVolume::do365().entryTime(above, {0, 0, -5}, 1e9), 50 * kFoot / 5.0, 1e-9);
}

TEST(WellClearVolume, OpeningAndParallelTrafficOutsideDmodIsWellClear) {
  const WellClearVolume w = WellClearVolume::do365();
  EXPECT_FALSE(w.entryTime({2000, 0, 0}, {100, 0, 0}, 1e9));   // opening
  EXPECT_FALSE(w.entryTime({2000, 0, 0}, {0, 0, 0}, 1e9));     // no relative motion
  EXPECT_TRUE(w.entryTime({1000, 0, 0}, {0, 0, 0}, 0.0));      // inside DMOD now
  EXPECT_FALSE(w.entryTime({0, 2000, 0}, {-100, 0, 0}, 1e9));  // passing 2000 m abeam: HMD above 0.66 nmi
}

// The entry time against the violation test sampled every 0.02 s over the horizon: nothing violated before it,
// violated at it (or a hair after: the boundary is closed), and nothing violated at all when there is none.
TEST(WellClearVolumeProperty, EntryTimeAgreesWithDenseSamplingOfTheViolationTest) {
  std::mt19937_64 rng(19);
  const auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  WellClearVolume tcoa = WellClearVolume::do365();
  tcoa.tcoa_s = 20.0;
  const WellClearVolume volumes[] = {WellClearVolume::sphere(556), WellClearVolume::cylinder(900, 150),
                                     WellClearVolume::do365(), tcoa};
  constexpr double kHorizon = 120.0, kStep = 0.02;
  int entries = 0, none = 0;
  for (int i = 0; i < 2000; ++i) {
    // Aimed at a point near the ownship, reached in 5 to 100 s: about half the states enter each volume.
    const Vec3 s(u(-6000, 6000), u(-6000, 6000), u(-400, 400));
    const Vec3 aim(u(-1500, 1500), u(-1500, 1500), u(-200, 200));
    const Vec3 v = (aim - s) / u(5, 100) + Vec3(u(-5, 5), u(-5, 5), u(-1, 1));
    for (const WellClearVolume& w : volumes) {
      const std::optional<double> t = w.entryTime(s, v, kHorizon);
      const double until = t ? *t : kHorizon;
      for (double x = 0.0; x < until - 1e-6; x += kStep)
        ASSERT_FALSE(w.violated(s + v * x, v)) << toString(w.kind) << " state " << i << " t " << x << " entry " << until;
      if (t) {
        ++entries;
        ASSERT_TRUE(w.violated(s + v * *t, v) || w.violated(s + v * (*t + 1e-6), v)) << toString(w.kind) << " " << i;
      } else {
        ++none;
        ASSERT_FALSE(w.violated(s + v * kHorizon, v));
      }
    }
  }
  EXPECT_GT(entries, 1000);  // vacuity guard: both outcomes occur often
  EXPECT_GT(none, 1000);
}


// One volume of each kind and variant: the sphere, a cylinder, DO-365's cooperative and non-cooperative ones, and
// DO-365 with a TCOA.
std::array<WellClearVolume, 5> everyKind() {
  WellClearVolume tcoa = WellClearVolume::do365();
  tcoa.tcoa_s = 20.0;
  return {WellClearVolume::sphere(556), WellClearVolume::cylinder(900, 150), WellClearVolume::do365(),
          WellClearVolume::do365NonCooperative(), tcoa};
}

// The normalised range is <= 1 exactly when the volume is violated (to round-off at the boundary), for every kind,
// over thousands of seeded states, and it is the hand value in the regimes it is defined by.
TEST(WellClearVolumeProperty, RatioAtMostOneExactlyWhenViolated) {
  std::mt19937_64 rng(1919);
  const auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const std::array<WellClearVolume, 5> volumes = everyKind();
  int inside = 0, outside = 0;
  for (int i = 0; i < 5000; ++i) {
    const Vec3 s(u(-4000, 4000), u(-4000, 4000), u(-400, 400));
    const Vec3 v(u(-150, 150), u(-150, 150), u(-15, 15));
    for (const WellClearVolume& w : volumes) {
      const double q = w.ratio(s, v);
      ASSERT_TRUE(std::isfinite(q) && q >= 0.0);
      if (std::abs(q - 1.0) < 1e-12) continue;  // the boundary itself: either answer is round-off
      ASSERT_EQ(q < 1.0, w.violated(s, v)) << toString(w.kind) << " state " << i << " ratio " << q;
      (q < 1.0 ? inside : outside) += 1;
    }
  }
  EXPECT_GT(inside, 500);  // vacuity guard: both answers occur (about 900 and 24000 of 25000)
  EXPECT_GT(outside, 10000);
}

// verticalThreshold is thresholds().vertical_m bit for bit (es-robust prunes on it before the horizontal part), for
// every kind, closing and opening vertically, with and without a TCOA.
TEST(WellClearVolumeProperty, VerticalThresholdIsTheThresholdsOwn) {
  std::mt19937_64 rng(365);
  const auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const std::array<WellClearVolume, 5> volumes = everyKind();
  int stretched = 0;
  for (int i = 0; i < 5000; ++i) {
    const Vec3 s(u(-4000, 4000), u(-4000, 4000), u(-400, 400));
    const Vec3 v(u(-150, 150), u(-150, 150), u(-15, 15));
    for (const WellClearVolume& w : volumes) {
      ASSERT_EQ(w.verticalThreshold(s, v), w.thresholds(s, v).vertical_m) << toString(w.kind) << " state " << i;
      stretched += w.verticalThreshold(s, v) > w.zthr_m && w.kind == VolumeKind::kDo365 ? 1 : 0;
    }
  }
  EXPECT_GT(stretched, 500);  // the TCOA's |v_z| TCOA was exercised
}

TEST(WellClearVolume, RatioHandValues) {
  // 500 ft above, level: the do365 ratio is 500 / 450, the sphere's 152.4 / 556, the cylinder's max of the two parts.
  EXPECT_NEAR(WellClearVolume::do365().ratio({0, 0, 500 * kFoot}, {-100, 0, 0}), 500.0 / 450.0, 1e-12);
  EXPECT_NEAR(WellClearVolume::sphere(556).ratio({0, 0, 500 * kFoot}, {0, 0, 0}), 152.4 / 556.0, 1e-12);
  EXPECT_NEAR(WellClearVolume::cylinder(900, 150).ratio({450, 0, 30}, {0, 0, 0}), 0.5, 1e-12);
  // Head-on closing at 100 m/s at r = 3000 m: D^2 = DMOD^2 + 35 * 100 * 3000.
  const double d = WellClearVolume::do365().dmod_m;
  EXPECT_NEAR(WellClearVolume::do365().ratio({3000, 0, 0}, {-100, 0, 0}), 3000.0 / std::sqrt(d * d + 35.0 * 3e5),
              1e-12);
  // Opening: the time test does not stretch DMOD.
  EXPECT_NEAR(WellClearVolume::do365().ratio({3000, 0, 0}, {100, 0, 0}), 3000.0 / d, 1e-12);
}

// The least ratio along a segment against a dense sampling of the ratio (every 1e-4 of the segment): never above
// the sampled minimum (to 1e-9) for the sphere and the cylinder (exact there), never below the true minimum for any
// kind, and below 1 for do365 whenever a sample is strictly inside.
TEST(WellClearVolumeProperty, MinimumRatioAgreesWithDenseSampling) {
  std::mt19937_64 rng(365);
  const auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const WellClearVolume volumes[] = {WellClearVolume::sphere(556), WellClearVolume::cylinder(900, 150),
                                     WellClearVolume::do365()};
  int crossed = 0;
  for (int i = 0; i < 1500; ++i) {
    const Vec3 s(u(-3000, 3000), u(-3000, 3000), u(-300, 300));
    const Vec3 v(u(-150, 150), u(-150, 150), u(-15, 15));
    const double h = u(0.5, 40.0);
    for (const WellClearVolume& w : volumes) {
      const WellClearVolume::RatioMinimum m = w.minimumRatio(s, v, h);
      ASSERT_GE(m.t_s, 0.0);
      ASSERT_LE(m.t_s, h);
      ASSERT_NEAR(m.ratio, w.ratio(s + v * m.t_s, v), 1e-12);
      double sampled = w.ratio(s, v);
      for (int k = 1; k <= 10000; ++k) sampled = std::min(sampled, w.ratio(s + v * (h * k / 10000.0), v));
      if (w.kind != VolumeKind::kDo365) {
        ASSERT_LE(m.ratio, sampled + 1e-9) << toString(w.kind) << " state " << i;
      }
      if (sampled < 1.0 - 1e-9) {
        ++crossed;
        ASSERT_LT(m.ratio, 1.0) << toString(w.kind) << " state " << i;
      }
    }
  }
  EXPECT_GT(crossed, 500);  // vacuity guard
}

}  // namespace
}  // namespace deconflict::core
