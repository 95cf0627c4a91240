// The bands' quartics in closed form (docs/design.md section 4.12): the trigonometric root helper on polynomials with
// known roots (simple, double; the real polynomials' isolator, realRootsIn, is tested in test_polynomial.cpp), and
// the sphere's track edges and DO-365's HMD > DMOD edges against the scan and bisection they replaced, on seeded
// states built next to a tangency (a band that just appears).
#include <deconflict/core/bands.hpp>

#include "root_scan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace deconflict::core {
namespace {

using internal::TrigQuadratic;
using internal::trigQuadraticRoots;

std::vector<double> trigRoots(const TrigQuadratic& f) {
  std::vector<double> out;
  trigQuadraticRoots(f, [&](double x) { out.push_back(x); });
  return out;
}

TEST(BandsQuartic, TrigQuadraticFindsFourSimpleRoots) {
  // cos 2x - 0.5 = 0 at x = +-pi/6, +-5 pi/6.
  const std::vector<double> r = trigRoots({-0.5, 0.0, 0.0, 1.0, 0.0});
  ASSERT_EQ(r.size(), 4u);
  const double expected[4]{-5 * kPi / 6, -kPi / 6, kPi / 6, 5 * kPi / 6};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(r[static_cast<std::size_t>(k)], expected[k], 1e-14);
}

TEST(BandsQuartic, TrigQuadraticDoubleRootIsFoundAtItsMinimum) {
  // (cos x - cos a)^2 touches 0 at +-a without crossing: the critical points are the roots, where f is 0 to
  // round-off. Shifted down by 1e-12 the pair splits into two simple roots each, 2 sqrt(1e-12) / sin a apart.
  const double a = 1.1, c = std::cos(a);
  const TrigQuadratic sq = internal::squareOfTrigLinear(-c, 1.0, 0.0);
  TrigQuadratic below = sq;
  below.a0 -= 1e-12;
  const std::vector<double> split = trigRoots(below);
  ASSERT_EQ(split.size(), 4u);
  const double half = 1e-6 / std::sin(a);
  EXPECT_NEAR(split[0], -a - half, 1e-9);
  EXPECT_NEAR(split[1], -a + half, 1e-9);
  EXPECT_NEAR(split[2], a - half, 1e-9);
  EXPECT_NEAR(split[3], a + half, 1e-9);
  for (const double x : split) EXPECT_LT(std::abs(below(x)), 1e-15);
  TrigQuadratic above = sq;
  above.a0 += 1e-12;
  EXPECT_TRUE(trigRoots(above).empty());
}

TEST(BandsQuartic, TrigQuadraticOfDegreeOneAndZero) {
  // sin x - 0.5: two roots; a constant: none (or every point, which it reports as the range's ends).
  const std::vector<double> r = trigRoots({-0.5, 0.0, 1.0, 0.0, 0.0});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0], kPi / 6, 1e-14);
  EXPECT_NEAR(r[1], 5 * kPi / 6, 1e-14);
  EXPECT_TRUE(trigRoots({1.0, 0.0, 0.0, 0.0, 0.0}).empty());
}

// One level of `volume`, unlimited lookahead.
BandsParams oneLevel(const WellClearVolume& volume) {
  BandsParams p;
  p.level_count = 1;
  p.levels[0] = {volume, std::numeric_limits<double>::infinity()};
  p.lookahead_s = std::numeric_limits<double>::infinity();
  return p;
}

// The least of g over [-pi, pi] (a grid, then golden-section refinement of its best cell) and where.
template <class G>
std::pair<double, double> minimumOver(const G& g) {
  constexpr int kCells = 20000;
  double best = std::numeric_limits<double>::infinity(), at = 0.0;
  for (int i = 0; i <= kCells; ++i) {
    const double x = -kPi + 2 * kPi * i / kCells;
    if (g(x) < best) {
      best = g(x);
      at = x;
    }
  }
  double lo = at - 2 * kPi / kCells, hi = at + 2 * kPi / kCells;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < 80; ++k) {
    const double a = hi - phi * (hi - lo), b = lo + phi * (hi - lo);
    if (g(a) < g(b)) hi = b; else lo = a;
  }
  at = 0.5 * (lo + hi);
  return {g(at), at};
}

// The two solvers' bands of one dimension: the same regions in the same order, edges within `tolerance`.
void expectSameBands(BandsSolver& closed, BandsSolver& scanned, BandDimension dim, const OwnshipState& own,
                     std::span<const IntruderState> intruders, double tolerance, const std::string& what) {
  const BandList a = closed.compute(dim, Manoeuvre::kInstantaneous, own, intruders);
  const std::vector<Band> copy(a.begin(), a.end());
  const BandList b = scanned.compute(dim, Manoeuvre::kInstantaneous, own, intruders);
  ASSERT_EQ(copy.size(), b.size()) << what;
  for (std::size_t j = 0; j < b.size(); ++j) {
    EXPECT_EQ(copy[j].region, b[j].region) << what << " band " << j;
    EXPECT_NEAR(copy[j].lower, b[j].lower, tolerance) << what << " band " << j;
    EXPECT_NEAR(copy[j].upper, b[j].upper, tolerance) << what << " band " << j;
  }
}

TEST(BandsQuartic, SphereTrackBandThatJustAppearsAgreesWithTheScanAndTheTest) {
  // For a seeded state the sphere's radius is set to the least 3-D miss distance over every approaching track
  // times (1 + eps): the near band is then a sliver about the best track, a double root of the tangency quartic
  // as eps -> 0. The closed form finds it (regionOf is near at its middle) and agrees with the scan and bisection
  // seeded by it to 1e-9 rad; for eps < 0 (no band) both give none.
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(-1.0, 1.0), speed(40.0, 110.0);
  int slivers = 0, checked = 0;
  for (int k = 0; k < 250; ++k) {
    const double g = speed(rng), h = kPi * u(rng);
    const OwnshipState own{{0, 0, 1000}, {g * std::cos(h), g * std::sin(h), 3.0 * u(rng)}};
    const double gb = speed(rng), hb = kPi * u(rng), d = 3000.0 + 4000.0 * (1.0 + u(rng)), at = kPi * u(rng);
    const IntruderState b{.position_m = {d * std::cos(at), d * std::sin(at), 1000.0 + 200.0 * u(rng)},
                          .velocity_mps = {gb * std::cos(hb), gb * std::sin(hb), 3.0 * u(rng)}};
    const Vec3 s = b.position_m - own.position_m;
    auto miss = [&](double theta) {
      const Vec3 w = b.velocity_mps - Vec3(g * std::cos(theta), g * std::sin(theta), own.velocity_mps.z());
      if (s.dot(w) >= 0.0) return std::numeric_limits<double>::infinity();  // opening: no approach
      return s.cross(w).norm() / w.norm();
    };
    const auto [least, where] = minimumOver(miss);
    // A least at the edge of the approaching tracks (the miss is the range itself there) is no tangency.
    if (!std::isfinite(least) || least < 100.0 || least > 0.9 * s.norm()) continue;
    for (const double eps : {-1e-6, 1e-9, 1e-7, 1e-5, 1e-3}) {
      const double r = least * (1.0 + eps);
      BandsParams p = oneLevel(WellClearVolume::sphere(r));
      BandsSolver closed(p, 1);
      p.closed_form_edges = false;
      BandsSolver scanned(p, 1);
      const std::string what = "state " + std::to_string(k) + " eps " + std::to_string(eps);
      expectSameBands(closed, scanned, BandDimension::kHorizontalDirection, own, std::span(&b, 1), 1e-9, what);
      const BandList bands = closed.compute(BandDimension::kHorizontalDirection, Manoeuvre::kInstantaneous, own, std::span(&b, 1));
      if (eps < 0.0) {
        EXPECT_EQ(bands.size(), 1u) << what;
      } else if (eps >= 1e-7) {
        // The sliver is there, around the best track, and the test agrees at its middle.
        bool found = false;
        for (const Band& band : bands) {
          if (band.region != BandRegion::kNear) continue;
          found = true;
          const double mid = 0.5 * (band.lower + band.upper);
          EXPECT_EQ(closed.regionOf(BandDimension::kHorizontalDirection, Manoeuvre::kInstantaneous, own, std::span(&b, 1), mid),
                    BandRegion::kNear) << what;
        }
        EXPECT_TRUE(found) << what << " best track " << where;
        slivers += found ? 1 : 0;
      }
      ++checked;
    }
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(checked, 600);
  EXPECT_GT(slivers, 250);
}

TEST(BandsQuartic, Do365HmdAboveDmodTauSetThatJustAppearsAgreesWithTheScan) {
  // DO-365 with HMD far above DMOD: the tau_mod set alone appears where its discriminant reaches 0. DMOD is set so
  // that the least over the track of the DMOD^2 at which it appears, times (1 + eps), is the volume's: the set
  // appears at one track, a double root of the track's quartic. The track, and the speed in the same states, against
  // the scan and bisection, to 1e-9.
  std::mt19937_64 rng(5151);
  std::uniform_real_distribution<double> u(-1.0, 1.0), speed(40.0, 110.0);
  int checked = 0;
  for (int k = 0; k < 1200; ++k) {
    const double g = speed(rng), h = kPi * u(rng);
    const OwnshipState own{{0, 0, 1000}, {g * std::cos(h), g * std::sin(h), 0.0}};
    const double gb = speed(rng), hb = kPi * u(rng), d = 3000.0 + 3000.0 * (1.0 + u(rng)), at = kPi * u(rng);
    const IntruderState b{.position_m = {d * std::cos(at), d * std::sin(at), 1000.0},
                          .velocity_mps = {gb * std::cos(hb), gb * std::sin(hb), 0.0}};
    const double sx = b.position_m.x(), sy = b.position_m.y(), tthr = 35.0;
    // The tau set's discriminant / 4 >= 0  <=>  DMOD^2 >= |s|^2 - ((s . w)^2 + TTHR^2 |w|^4 / 4) / |w|^2.
    auto appears = [&](double wx, double wy) {
      const double sv = sx * wx + sy * wy, vv = wx * wx + wy * wy;
      return sx * sx + sy * sy - (sv * sv + 0.25 * tthr * tthr * vv * vv) / vv;
    };
    const auto [least, where] = minimumOver([&](double theta) {
      return appears(b.velocity_mps.x() - g * std::cos(theta), b.velocity_mps.y() - g * std::sin(theta));
    });
    (void)where;
    if (!(least > 200.0 * 200.0)) continue;
    for (const double eps : {-1e-6, 1e-9, 1e-6, 1e-3}) {
      WellClearVolume w = WellClearVolume::do365();
      w.dmod_m = std::sqrt(least * (1.0 + eps));
      w.hmd_m = 1e5;
      BandsParams p = oneLevel(w);
      BandsSolver closed(p, 1);
      p.closed_form_edges = false;
      BandsSolver scanned(p, 1);
      const std::string what = "state " + std::to_string(k) + " eps " + std::to_string(eps);
      expectSameBands(closed, scanned, BandDimension::kHorizontalDirection, own, std::span(&b, 1), 1e-9, what + " track");
      expectSameBands(closed, scanned, BandDimension::kHorizontalSpeed, own, std::span(&b, 1), 1e-9, what + " speed");
      ++checked;
    }
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace deconflict::core
