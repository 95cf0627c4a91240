// The scan for the first crossing of a scalar function (src/core/root_scan.hpp) on functions with known roots:
// simple and several roots, tangency and near-double roots, no root in range, flat stretches, root steps that
// leave the bracket, non-finite samples, and the polish below the resolution of x.
#include "root_scan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

namespace deconflict::core::internal {
namespace {

constexpr RootScanLimits kLimits{
    .window = 1e-14,
    .tolerance = 1e-12,
    .max_root_step = 2.0,
    .max_short_steps = 3,
    .max_refinement_steps = 200,
    .max_polish_steps = 8,
};
// The same without short root steps, so that a long floor makes a bracket wider than the crossing's root step.
constexpr RootScanLimits kNoShortSteps{
    .window = kLimits.window,
    .tolerance = kLimits.tolerance,
    .max_root_step = kLimits.max_root_step,
    .max_short_steps = 0,
    .max_refinement_steps = kLimits.max_refinement_steps,
    .max_polish_steps = kLimits.max_polish_steps,
};
constexpr double kFloor = 0.01;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A scalar function with its first two derivatives (and optionally a safe step), sampled the way the scan wants
// it; records where it was sampled.
struct Sampled {
  std::function<double(double)> value;
  std::function<double(double)> slope;
  std::function<double(double)> curvature;
  std::function<double(double)> safe_step = [](double) { return 0.0; };
  mutable std::vector<double> sampled_at{};

  RootScanSample operator()(double x) const {
    sampled_at.push_back(x);
    return {.value = value(x), .safe_step = safe_step(x), .slope = slope(x), .curvature = curvature(x)};
  }
};

std::optional<double> scan(const Sampled& f, double x0, int side, double span, double min_step = kFloor,
                           const RootScanLimits& limits = kLimits) {
  const RootScanSample e0 = f(x0);
  f.sampled_at.clear();
  return scanForRoot(f, x0, e0, side, span, min_step, limits);
}

// A root the scan accepts: never on the f > 0 side, and inside the window.
void expectInsideTheWindow(const Sampled& f, double x) {
  EXPECT_LE(f.value(x), 0.0) << "x = " << x;
  EXPECT_GE(f.value(x), -kLimits.window) << "x = " << x;
}

// Bisection to the last ulp: the oracle for roots without a closed form.
double bisectRoot(const std::function<double(double)>& f, double positive, double negative) {
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (positive + negative);
    if (mid == positive || mid == negative) break;
    (f(mid) > 0.0 ? positive : negative) = mid;
  }
  return negative;
}

Sampled twoMinusSquare() {
  return {.value = [](double x) { return 2.0 - x * x; },
          .slope = [](double x) { return -2.0 * x; },
          .curvature = [](double) { return -2.0; }};
}

TEST(RootScanSimpleRoot, IsFoundInsideTheWindowOnEitherSide) {
  const Sampled f = twoMinusSquare();
  const std::optional<double> right = scan(f, 0.0, 1, 10.0);
  const std::optional<double> left = scan(f, 0.0, -1, 10.0);
  ASSERT_TRUE(right && left);
  EXPECT_NEAR(*right, std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(*left, -std::sqrt(2.0), 1e-14);
  expectInsideTheWindow(f, *right);
  expectInsideTheWindow(f, *left);
}

TEST(RootScanSimpleRoot, AQuadraticIsSolvedByItsFirstRootStep) {
  // The quadratic model is f itself, so Cauchy's step lands in the window at once, even from the top of the
  // parabola, where the slope is 0 and Newton's step would not exist.
  const Sampled f = twoMinusSquare();
  const std::optional<double> x = scan(f, 0.0, 1, 10.0);
  ASSERT_TRUE(x);
  expectInsideTheWindow(f, *x);
  EXPECT_EQ(f.sampled_at.size(), 1U);
}

TEST(RootScanSeveralRoots, TheFirstCrossingAlongTheScanIsFound) {
  // f > 0 below 1 and between 3 and 5.
  const Sampled f{.value = [](double x) { return -(x - 1.0) * (x - 3.0) * (x - 5.0); },
                  .slope = [](double x) { return -(3.0 * x * x - 18.0 * x + 23.0); },
                  .curvature = [](double x) { return -(6.0 * x - 18.0); }};
  const std::optional<double> from_zero = scan(f, 0.0, 1, 10.0);
  const std::optional<double> up_from_four = scan(f, 4.0, 1, 10.0);
  const std::optional<double> down_from_four = scan(f, 4.0, -1, 10.0);
  ASSERT_TRUE(from_zero && up_from_four && down_from_four);
  EXPECT_NEAR(*from_zero, 1.0, 1e-12);
  EXPECT_NEAR(*up_from_four, 5.0, 1e-12);
  EXPECT_NEAR(*down_from_four, 3.0, 1e-12);
}

TEST(RootScanTangency, ADoubleRootThatDoesNotCrossIsNoRoot) {
  // (x - 2)^2 touches 0 without going below it: Newton's steps halve the distance, the short ones end after
  // max_short_steps, and the floor steps past the touch.
  const Sampled f{.value = [](double x) { return (x - 2.0) * (x - 2.0); },
                  .slope = [](double x) { return 2.0 * (x - 2.0); },
                  .curvature = [](double) { return 2.0; }};
  EXPECT_FALSE(scan(f, 0.0, 1, 5.0));
}

TEST(RootScanTangency, TwoRootsCloserThanTheFloorGiveTheFirst) {
  // Roots at 2 -/+ 1e-4, a clear gap of 2e-4, far below the floor: the root step lands on the first.
  const Sampled f{.value = [](double x) { return (x - 2.0) * (x - 2.0) - 1e-8; },
                  .slope = [](double x) { return 2.0 * (x - 2.0); },
                  .curvature = [](double) { return 2.0; }};
  const std::optional<double> x = scan(f, 0.0, 1, 5.0);
  ASSERT_TRUE(x);
  EXPECT_NEAR(*x, 2.0 - 1e-4, 1e-10);
  EXPECT_LE(f.value(*x), 0.0);
}

TEST(RootScanTangency, ATripleRootIsCrossedAndRefined) {
  // Slope and curvature vanish at the root: Newton creeps, the floor crosses, the bracket is bisected.
  const Sampled f{.value = [](double x) { return (2.0 - x) * (2.0 - x) * (2.0 - x); },
                  .slope = [](double x) { return -3.0 * (2.0 - x) * (2.0 - x); },
                  .curvature = [](double x) { return 6.0 * (2.0 - x); }};
  const std::optional<double> x = scan(f, 0.0, 1, 5.0);
  ASSERT_TRUE(x);
  EXPECT_LE(f.value(*x), 0.0);
  EXPECT_NEAR(*x, 2.0, std::cbrt(kLimits.window) + kLimits.tolerance);
}

TEST(RootScanNoRoot, AFunctionThatStaysPositiveHasNone) {
  const Sampled f{.value = [](double x) { return 1.0 + x * x; },
                  .slope = [](double x) { return 2.0 * x; },
                  .curvature = [](double) { return 2.0; }};
  EXPECT_FALSE(scan(f, 0.0, 1, 10.0));
  EXPECT_FALSE(scan(f, 0.0, -1, 10.0));
}

TEST(RootScanNoRoot, ARootBeyondTheSpanIsNotReached) {
  const Sampled f{.value = [](double x) { return 1.0 - x; },
                  .slope = [](double) { return -1.0; },
                  .curvature = [](double) { return 0.0; }};
  EXPECT_FALSE(scan(f, 0.0, 1, 0.5));
  const std::optional<double> x = scan(f, 0.0, 1, 1.5);
  ASSERT_TRUE(x);
  expectInsideTheWindow(f, *x);
}

TEST(RootScanNoRoot, AnEmptyOrNaNSpanIsNotScanned) {
  const Sampled f{.value = [](double x) { return 1.0 - x; },
                  .slope = [](double) { return -1.0; },
                  .curvature = [](double) { return 0.0; }};
  for (double span : {0.0, -1.0, kNaN}) {
    EXPECT_FALSE(scan(f, 0.0, 1, span)) << "span " << span;
    EXPECT_TRUE(f.sampled_at.empty());
  }
}

TEST(RootScanFlatValley, APlateauIsCrossedByFloorSteps) {
  // No slope and no curvature on [0, 5]: no root step exists there, so the scan advances by its floor.
  const Sampled f{.value = [](double x) { return x < 5.0 ? 1.0 : 6.0 - x; },
                  .slope = [](double x) { return x < 5.0 ? 0.0 : -1.0; },
                  .curvature = [](double) { return 0.0; }};
  const std::optional<double> x = scan(f, 0.0, 1, 10.0, 0.1);
  ASSERT_TRUE(x);
  EXPECT_NEAR(*x, 6.0, 1e-12);
  EXPECT_LE(f.sampled_at.size(), 5.0 / 0.1 + 5);
}

TEST(RootScanFlatValley, ASafeStepCrossesThePlateauAtOnce) {
  const Sampled f{.value = [](double x) { return x < 5.0 ? 1.0 : 6.0 - x; },
                  .slope = [](double x) { return x < 5.0 ? 0.0 : -1.0; },
                  .curvature = [](double) { return 0.0; },
                  .safe_step = [](double x) { return x < 5.0 ? 5.0 - x : 0.0; }};
  const std::optional<double> x = scan(f, 0.0, 1, 10.0, 0.1);
  ASSERT_TRUE(x);
  EXPECT_NEAR(*x, 6.0, 1e-12);
  EXPECT_LE(f.sampled_at.size(), 3U);
}

TEST(RootScanFlatValley, AMinimumAboveZeroIsPassedToTheLaterRoot) {
  // 0.1 + (x - 1)^2 (3 - x) / 2: a valley bottom at x = 1 (slope 0, value 0.1), a hump at 7/3, the root past 3.
  const auto value = [](double x) { return 0.1 + 0.5 * (x - 1.0) * (x - 1.0) * (3.0 - x); };
  const Sampled f{.value = value,
                  .slope = [](double x) { return 0.5 * (x - 1.0) * (7.0 - 3.0 * x); },
                  .curvature = [](double x) { return 5.0 - 3.0 * x; }};
  const std::optional<double> x = scan(f, 0.0, 1, 10.0);
  ASSERT_TRUE(x);
  EXPECT_NEAR(*x, bisectRoot(value, 3.0, 4.0), 1e-12);
  expectInsideTheWindow(f, *x);
}

TEST(RootScanLeavingTheBracket, RootStepsOutOfTheBracketAreBisected) {
  // -tanh(x - 1) is flat far from its root: from the clear end of the bracket [0, 4] that a 4-unit floor makes,
  // the model's step lands far outside it (Newton diverges on tanh), so the refinement must bisect first.
  const Sampled f{.value = [](double x) { return -std::tanh(x - 1.0); },
                  .slope = [](double x) { return -1.0 / (std::cosh(x - 1.0) * std::cosh(x - 1.0)); },
                  .curvature = [](double x) {
                    const double c = std::cosh(x - 1.0);
                    return 2.0 * std::tanh(x - 1.0) / (c * c);
                  }};
  const std::optional<double> x = scan(f, 0.0, 1, 10.0, 4.0, kNoShortSteps);
  ASSERT_TRUE(x);
  EXPECT_NEAR(*x, 1.0, 1e-12);
  EXPECT_LE(f.value(*x), 0.0);
  ASSERT_GE(f.sampled_at.size(), 2U);
  EXPECT_EQ(f.sampled_at[0], 4.0);  // the floor step
  EXPECT_EQ(f.sampled_at[1], 2.0);  // the bisection
  EXPECT_LE(f.sampled_at.size(), 8U);
}

TEST(RootScanNonFinite, NaNSamplesCountAsNotClear) {
  // NaN (value and derivatives) on [0.5, 1.5): the scan steps through by its floor and finds the root at 2.
  const auto nan_between = [](double x, double v) { return x >= 0.5 && x < 1.5 ? kNaN : v; };
  const Sampled f{.value = [&](double x) { return nan_between(x, 2.0 - x); },
                  .slope = [&](double x) { return nan_between(x, -1.0); },
                  .curvature = [&](double x) { return nan_between(x, 0.0); }};
  const std::optional<double> x = scan(f, 0.0, 1, 10.0, 0.1);
  ASSERT_TRUE(x);
  EXPECT_NEAR(*x, 2.0, 1e-12);
}

TEST(RootScanNonFinite, ANaNInsideTheBracketIsNeverReturned) {
  // A NaN sample inside the bracket moves its conflict end past it: the answer is then a later clear point, not
  // the crossing, but never a NaN or a point with f > 0.
  const auto value = [](double x) { return x > 1.5 && x < 2.5 ? kNaN : -std::tanh(x - 1.0); };
  const Sampled f{.value = value,
                  .slope = [](double x) { return -1.0 / (std::cosh(x - 1.0) * std::cosh(x - 1.0)); },
                  .curvature = [](double) { return 0.0; }};
  const std::optional<double> x = scan(f, 0.0, 1, 10.0, 4.0, kNoShortSteps);
  ASSERT_TRUE(x);
  EXPECT_LE(value(*x), 0.0);
}

TEST(RootScanPolish, RootStepsEndInsideTheWindowFromEitherSide) {
  const Sampled f = twoMinusSquare();
  const double root = std::sqrt(2.0);
  for (double offset : {-1.5 * kLimits.tolerance, -0.3 * kLimits.tolerance, 0.4 * kLimits.tolerance, 1.9 * kLimits.tolerance})
    expectInsideTheWindow(f, polishRoot(f, root + offset, kLimits));
}

// The polish refines a root found in another form of f, which lies within the scan's tolerance: a step that would
// take it farther than twice that from the start ends it (docs/reliability.md finding 10), with the last clear point
// it reached, or the start.
TEST(RootScanPolish, AStepFartherThanTwiceTheToleranceEndsIt) {
  const Sampled f = twoMinusSquare();
  EXPECT_EQ(polishRoot(f, 1.3, kLimits), 1.3);  // 0.11 from the root, and not clear
  EXPECT_EQ(polishRoot(f, 1.5, kLimits), 1.5);  // clear, 0.09 past the root
  f.sampled_at.clear();
  polishRoot(f, 1.3, kLimits);
  EXPECT_EQ(f.sampled_at.size(), 1u);
}

TEST(RootScanPolish, BelowTheResolutionOfXTheClearNeighbourIsReturned) {
  // The root lies half an ulp above 1, and one ulp of x moves f by 20 windows: no double is inside the window,
  // so the answer is the clear one of the two doubles about the root.
  const double half_ulp = 0.5 * (std::nextafter(1.0, 2.0) - 1.0);
  const double k = 1e3;
  const Sampled f{.value = [&](double x) { return k * ((1.0 - x) + half_ulp); },
                  .slope = [&](double) { return -k; },
                  .curvature = [](double) { return 0.0; }};
  EXPECT_EQ(polishRoot(f, 1.0, kLimits), std::nextafter(1.0, 2.0));
}

TEST(RootScanPolish, WithoutAClearPointTheStartIsReturned) {
  const Sampled f{.value = [](double x) { return 1.0 + x * x; },
                  .slope = [](double x) { return 2.0 * x; },
                  .curvature = [](double) { return 2.0; }};
  EXPECT_EQ(polishRoot(f, 0.5, kLimits), 0.5);
}

}  // namespace
}  // namespace deconflict::core::internal
