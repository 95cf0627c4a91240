// Polynomials of fixed capacity and their roots (core/polynomial.hpp), on polynomials built from known roots: the sign
// changes on [0, 1] from the coefficients alone (simple roots however close together, double roots touching 0, roots
// outside the interval, coefficients that are not finite), and every root on [lo, hi] with an accurate evaluator
// (clustered roots, and slivers next to a double root, where the coefficients alone are not enough). Seeded,
// thousands of polynomials.
#include <deconflict/core/polynomial.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

namespace deconflict::core {
namespace {

constexpr double kTolerance = 1e-9;

// scale * prod (x - r_i).
Polynomial fromRoots(const std::vector<double>& roots, double scale) {
  Polynomial p;
  p.degree = 0;
  p.c[0] = scale;
  for (double r : roots) {
    Polynomial f;
    f.degree = 1;
    f.c = {-r, 1.0};
    p = p * f;
  }
  return p;
}

std::vector<double> signChanges(const Polynomial& p) {
  std::array<double, kMaxPolynomialDegree> out;
  const int n = signChangesInUnitInterval(p, bernstein(p), kTolerance, out);
  return {out.begin(), out.begin() + n};
}

TEST(Polynomial, ArithmeticAndBernsteinForm) {
  Polynomial a, b;
  a.degree = 2;
  a.c = {1.0, -2.0, 3.0};  // 1 - 2x + 3x^2
  b.degree = 1;
  b.c = {0.5, 4.0};
  const Polynomial prod = a * b, sum = a + b, diff = a - b, scaled = 2.0 * a;
  for (double x : {-1.5, 0.0, 0.3, 1.0, 2.0}) {
    EXPECT_NEAR(prod(x), a(x) * b(x), 1e-12);
    EXPECT_NEAR(sum(x), a(x) + b(x), 1e-12);
    EXPECT_NEAR(diff(x), a(x) - b(x), 1e-12);
    EXPECT_NEAR(scaled(x), 2.0 * a(x), 1e-12);
  }
  EXPECT_EQ(prod.degree, 3);
  // Bernstein coefficients: the end values at the ends, and the polynomial back from them.
  const auto bern = bernstein(prod);
  EXPECT_NEAR(bern[0], prod(0.0), 1e-12);
  EXPECT_NEAR(bern[3], prod(1.0), 1e-12);
  for (double x : {0.1, 0.5, 0.9}) {
    const double y = bern[0] * std::pow(1 - x, 3) + 3 * bern[1] * x * std::pow(1 - x, 2) + 3 * bern[2] * x * x * (1 - x) +
                     bern[3] * std::pow(x, 3);
    EXPECT_NEAR(y, prod(x), 1e-12);
  }
  Polynomial positive;
  positive.degree = 2;
  positive.c = {1.0, -1.0, 1.0};  // > 0 everywhere, Bernstein coefficients 1, 0.5, 1
  EXPECT_TRUE(positiveOnUnitInterval(bernstein(positive), 2));
  EXPECT_TRUE(nonNegativeOnUnitInterval(bernstein(positive), 2));
  EXPECT_FALSE(positiveOnUnitInterval(bernstein(a * b - 10.0 * b), 3));
}

// Random simple roots in (0, 1), some a few ulps of the tolerance apart, with others outside: every one inside is
// found, to the tolerance, and nothing else.
TEST(Polynomial, EverySimpleRootInTheIntervalIsFound) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int total = 0, close_pairs = 0, well_conditioned = 0, skipped = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const int degree = 1 + static_cast<int>(u(rng) * kMaxPolynomialDegree);
    std::vector<double> roots, inside;
    for (int k = 0; k < degree; ++k) {
      double r;
      const double kind = u(rng);
      if (kind < 0.2 && !inside.empty()) {
        // A close neighbour: a window 10 us to 1 ms wide on a node interval of 1 s (the scan this replaced stepped
        // 15.6 ms). Closer roots than ~1e-7 are not resolved in double precision from the power basis.
        r = inside.back() + std::pow(10.0, -5.0 + 2.0 * u(rng));
        ++close_pairs;
      } else if (kind < 0.4) {
        r = u(rng) < 0.5 ? -u(rng) : 1.0 + u(rng);  // outside
      } else {
        r = 0.001 + 0.998 * u(rng);
      }
      roots.push_back(r);
      if (r > 0.0 && r < 1.0) inside.push_back(r);
    }
    std::sort(inside.begin(), inside.end());
    const Polynomial p = fromRoots(roots, (u(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, 12.0 * u(rng) - 4.0));
    // Each root to the tolerance plus what round-off of the coefficients moves it: their error (a few ulps of
    // sum |c_i| on [0, 1]) over the slope there. A root whose shift could reach a tenth of the way to its nearest
    // neighbour (clusters of three within 1e-5, say) is beyond double precision in this basis: such a trial is left
    // out.
    double size = 0.0;
    for (int i = 0; i <= p.degree; ++i) size += std::abs(p.c[static_cast<std::size_t>(i)]);
    std::vector<double> shift(inside.size());
    bool resolvable = true;
    for (std::size_t k = 0; k < inside.size(); ++k) {
      double slope = p.c[static_cast<std::size_t>(p.degree)], nearest = 1.0;
      for (double r : roots) {
        if (r != inside[k]) {
          slope *= inside[k] - r;
          nearest = std::min(nearest, std::abs(inside[k] - r));
        }
      }
      shift[k] = 64.0 * std::numeric_limits<double>::epsilon() * size / std::abs(slope);
      resolvable = resolvable && shift[k] < 0.1 * nearest;
    }
    if (!resolvable) {
      ++skipped;
      continue;
    }
    const std::vector<double> found = signChanges(p);
    ASSERT_EQ(found.size(), inside.size()) << "trial " << trial;
    for (std::size_t k = 0; k < inside.size(); ++k) {
      EXPECT_NEAR(found[k], inside[k], kTolerance + shift[k]) << "trial " << trial;
      well_conditioned += shift[k] < kTolerance ? 1 : 0;
    }
    total += static_cast<int>(inside.size());
  }
  EXPECT_GT(total, 10000);
  EXPECT_GT(close_pairs, 1000);
  EXPECT_GT(well_conditioned, total / 2);
  EXPECT_LT(skipped, 1000);  // 656 of 5000
}

// A double root (the polynomial touching 0 without crossing): round-off leaves two roots a few 1e-8 apart, or none,
// and either may be reported; the simple root beside it is found, and nothing is reported anywhere else.
TEST(Polynomial, TouchingRootsAreReportedOnlyWhereTheyAre) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int reported = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const double r = 0.01 + 0.98 * u(rng), other = 0.01 + 0.98 * u(rng);
    if (std::abs(r - other) < 1e-3) continue;
    const Polynomial p = fromRoots({r, r, other, 3.0}, 1.0 + u(rng));
    const std::vector<double> found = signChanges(p);
    int near_other = 0;
    for (double x : found) {
      const bool at_r = std::abs(x - r) <= 1e-6, at_other = std::abs(x - other) <= kTolerance;
      EXPECT_TRUE(at_r || at_other) << "trial " << trial << " x " << x;
      near_other += at_other ? 1 : 0;
      reported += at_r ? 1 : 0;
    }
    EXPECT_EQ(near_other, 1) << "trial " << trial;
    EXPECT_LE(found.size(), 3u);
  }
  std::printf("double roots reported: %d\n", reported);
}

std::vector<double> realRoots(const Polynomial& p, double lo, double hi) {
  std::vector<double> out;
  realRootsIn(p, lo, hi, [&](double x) { out.push_back(x); });
  return out;
}

TEST(Polynomial, DerivativeAndShiftToAnInterval) {
  const Polynomial p = fromRoots({-3.0, 50.0, 50.01, 80.0}, 2.0);
  const Polynomial d = derivative(p), q = onInterval(p, 40.0, 110.0);
  EXPECT_EQ(d.degree, 3);
  EXPECT_EQ(q.degree, 4);
  for (double x : {0.0, 0.1, 0.5, 0.77, 1.0}) {
    EXPECT_NEAR(q(x), p(40.0 + 70.0 * x), 1e-9 * 1e8);
    const double y = 40.0 + 70.0 * x, h = 1e-4;
    EXPECT_NEAR(d(y), (p(y + h) - p(y - h)) / (2 * h), 1e-6 * std::abs(d(y)) + 1e-3);
  }
  Polynomial constant;
  constant.c[0] = 4.0;
  EXPECT_EQ(derivative(constant).degree, 0);
  EXPECT_EQ(derivative(constant).c[0], 0.0);
}

TEST(Polynomial, RealRootsInARangeIncludingClusteredOnes) {
  // (x - 50)(x - 50.01)(x - 80)(x + 3): the two near 50 0.01 apart, -3 outside [40, 110]. (The test of the bands'
  // quartic solver this isolator replaced, at its tolerance.)
  const std::vector<double> out = realRoots(fromRoots({50.0, 50.01, 80.0, -3.0}, 1.0), 40.0, 110.0);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR(out[0], 50.0, 1e-9);
  EXPECT_NEAR(out[1], 50.01, 1e-9);
  EXPECT_NEAR(out[2], 80.0, 1e-9);
  // Roots at the ends are roots; nothing outside.
  const std::vector<double> ends = realRoots(fromRoots({40.0, 110.0}, -1.0), 40.0, 110.0);
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_EQ(ends[0], 40.0);
  EXPECT_EQ(ends[1], 110.0);
  EXPECT_TRUE(realRoots(fromRoots({10.0, 120.0}, 1.0), 40.0, 110.0).empty());
}

// A sliver next to a double root, as the bands' speed quartic has when a band just appears:
// ((x - r)^2 - d^2)(x - a)(x - b) on [40, 110], d from 1e-9 to 1e-3 (a minimum from 1e-15 to 1e-3 below 0, relative
// to the values there), evaluated accurately in long double from its factors. Both roots of the sliver are found
// to 1e-9 (the tolerance the bands hold their edges to), and the simple roots beside them. From the coefficients
// alone (p as its own evaluator), the shallow slivers are below their round-off: many are missed or misplaced.
TEST(Polynomial, SliverNextToADoubleRootIsFoundWithAnAccurateEvaluator) {
  std::mt19937_64 rng(1919);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int slivers = 0, wrong_from_coefficients = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double r = 45.0 + 60.0 * u(rng), d = std::pow(10.0, -9.0 + 6.0 * u(rng));
    const double a = -50.0 + 250.0 * u(rng), b = -50.0 + 250.0 * u(rng);
    if (std::abs(a - r) < 1e-2 || std::abs(b - r) < 1e-2 || std::abs(a - b) < 1e-2) continue;
    const double scale = (u(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, 6.0 * u(rng) - 3.0);
    Polynomial p = fromRoots({r, r, a, b}, scale);
    p.c[0] -= scale * d * d * a * b;        // ((x - r)^2 - d^2)(x - a)(x - b): the d^2 terms
    p.c[1] += scale * d * d * (a + b);
    p.c[2] -= scale * d * d;
    const auto exact = [&](double x) {
      const long double y = x, e = static_cast<long double>(y - r);
      return static_cast<double>(static_cast<long double>(scale) * (e * e - static_cast<long double>(d) * d) * (y - a) * (y - b));
    };
    std::vector<long double> expected{static_cast<long double>(r) - d, static_cast<long double>(r) + d};
    for (double s : {a, b})
      if (s >= 40.0 && s <= 110.0) expected.push_back(s);
    std::sort(expected.begin(), expected.end());
    std::vector<double> found;
    realRootsIn(p, 40.0, 110.0, exact, [&](double x) { found.push_back(x); });
    ASSERT_EQ(found.size(), expected.size()) << "trial " << trial << " r " << r << " d " << d;
    for (std::size_t k = 0; k < found.size(); ++k)
      EXPECT_NEAR(static_cast<long double>(found[k]), expected[k], 1e-9L) << "trial " << trial << " d " << d;
    ++slivers;
    const std::vector<double> coarse = realRoots(p, 40.0, 110.0);
    bool same = coarse.size() == expected.size();
    for (std::size_t k = 0; same && k < coarse.size(); ++k) same = std::abs(static_cast<long double>(coarse[k]) - expected[k]) <= 1e-9L;
    wrong_from_coefficients += same ? 0 : 1;
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(slivers, 2900);
  EXPECT_GT(wrong_from_coefficients, 500);
  std::printf("slivers %d, of which wrong from the coefficients alone: %d\n", slivers, wrong_from_coefficients);
}

// An exact double root (d = 0): the evaluator is > 0 at the critical point beside it, or exactly 0 there; at most
// one root is reported there, within round-off of it, and the simple roots are found.
TEST(Polynomial, TouchingPointIsAtMostOneRootWithAnAccurateEvaluator) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const double r = 45.0 + 60.0 * u(rng), a = 40.0 + 70.0 * u(rng);
    if (std::abs(a - r) < 1e-2) continue;
    const Polynomial p = fromRoots({r, r, a, 200.0}, 1.0);
    const auto exact = [&](double x) {
      const long double e = static_cast<long double>(x) - r;
      return static_cast<double>(e * e * (static_cast<long double>(x) - a) * (static_cast<long double>(x) - 200.0L));
    };
    std::vector<double> found;
    realRootsIn(p, 40.0, 110.0, exact, [&](double x) { found.push_back(x); });
    int at_a = 0, at_r = 0;
    for (double x : found) {
      at_a += std::abs(x - a) <= 1e-9 ? 1 : 0;
      at_r += std::abs(x - r) <= 1e-6 ? 1 : 0;
    }
    EXPECT_EQ(at_a, 1) << "trial " << trial;
    EXPECT_LE(at_r, 1) << "trial " << trial;
    EXPECT_EQ(found.size(), static_cast<std::size_t>(at_a + at_r)) << "trial " << trial;
  }
}

TEST(Polynomial, NoRootsAndNotFiniteCoefficients) {
  EXPECT_TRUE(signChanges(fromRoots({-0.5, 1.5, 2.0}, 3.0)).empty());
  Polynomial constant;
  constant.c[0] = -2.0;
  EXPECT_TRUE(signChanges(constant).empty());
  Polynomial zero;
  zero.degree = 3;
  EXPECT_TRUE(signChanges(zero).empty());
  // A coefficient that is not finite is never a root-free interval: it ends in reports, and the search ends.
  Polynomial bad = fromRoots({0.2, 0.7}, 1.0);
  bad.c[1] = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> found = signChanges(bad);
  EXPECT_FALSE(found.empty());
  EXPECT_LE(found.size(), static_cast<std::size_t>(kMaxPolynomialDegree));
}

}  // namespace
}  // namespace deconflict::core
