// Pairwise geometry: closest approach, A_t, cone margin, the closed forms and their conversions to ownship angles.
#include <deconflict/core/diagnostics.hpp>
#include <deconflict/core/geometry.hpp>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace deconflict::core {
namespace {

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double u(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  Vec3 vec(double scale) { return {u(-scale, scale), u(-scale, scale), u(-scale, scale)}; }
};

TEST(ClosestApproachProperty, MissVectorIsOrthogonalToRelativeVelocityAndMinimal) {
  Rng rng(11);
  for (int i = 0; i < 10000; ++i) {
    const Vec3 r = rng.vec(1e4);
    const Vec3 v = rng.vec(200);
    const ClosestApproach ca = closestApproach(r, v);
    ASSERT_NEAR(ca.miss_vector_m.dot(v) / (v.norm() * std::max(1.0, r.norm())), 0.0, 1e-12);
    ASSERT_NEAR(ca.miss_m, (r + ca.tau_s * v).norm(), 1e-9);
    // No other time comes closer.
    for (double dt : {-1.0, 1.0}) ASSERT_GE((r + (ca.tau_s + dt) * v).norm(), ca.miss_m - 1e-9);
    ASSERT_EQ(ca.approach, ca.tau_s >= 0 ? Approach::kClosing : Approach::kReceding);
  }
}

TEST(ClosestApproach, ZeroRelativeVelocityNeverDivides) {
  const ClosestApproach ca = closestApproach({100, 0, 0}, {0, 0, 0});
  EXPECT_EQ(ca.approach, Approach::kNoRelativeMotion);
  EXPECT_EQ(ca.tau_s, 0.0);
  EXPECT_DOUBLE_EQ(ca.miss_m, 100.0);
  const ClosestApproach tiny = closestApproach({100, 0, 0}, {1e-7, 0, 0});
  EXPECT_EQ(tiny.approach, Approach::kNoRelativeMotion);
}

TEST(ClosestApproach, HeadOnMeetsAtTheOrigin) {
  const ClosestApproach ca = closestApproach({1000, 0, 0}, {-100, 0, 0});
  EXPECT_DOUBLE_EQ(ca.tau_s, 10.0);
  EXPECT_DOUBLE_EQ(ca.miss_m, 0.0);
}

TEST(AlertThreshold, Equation30And31) {
  EXPECT_DOUBLE_EQ(alertThreshold(556, 0.01), 561.56);
  EXPECT_THROW(alertThreshold(0, 0.01), PreconditionError);
  EXPECT_THROW(alertThreshold(556, -0.1), PreconditionError);
  EXPECT_THROW(alertThreshold(NAN, 0.1), PreconditionError);
  // Eq 31: sqrt((tau |V|)^2 + r^2) - r = c_r r.
  const double c_r = crFromEquation31(2.0, 100.0, 556.0);
  EXPECT_NEAR(556.0 * (1 + c_r), std::hypot(200.0, 556.0), 1e-9);
  EXPECT_DOUBLE_EQ(crFromEquation31(0.0, 100.0, 556.0), 0.0);
  EXPECT_GT(crFromEquation31(1e-9, 1.0, 556.0), 0.0);  // no cancellation to 0
  EXPECT_THROW(crFromEquation31(-1, 100, 556), PreconditionError);
}

TEST(ConeMargin, SignMatchesTheConflictTest) {
  Rng rng(12);
  const double alert = 561.56;
  int checked = 0;
  int conflicts = 0;
  for (int i = 0; i < 10000; ++i) {
    Vec3 r = rng.vec(1e4);
    if (r.norm() <= alert * 1.001) continue;
    // Half the relative velocities aim at a point within 2 A_t of the ownship, so that both signs are exercised
    // (uniform ones conflict about once in a thousand).
    Vec3 v = rng.vec(200);
    if (i % 2 == 0) v = v.norm() * (rng.vec(2.0 * alert) - r).normalized();
    const ClosestApproach ca = closestApproach(r, v);
    const bool conflict = ca.approach == Approach::kClosing && ca.miss_m <= alert;
    const double m = coneMargin(r, v, alert);
    if (std::abs(ca.miss_m - alert) > 1e-6) {
      ++checked;
      conflicts += conflict ? 1 : 0;
      ASSERT_EQ(m >= 0.0, conflict) << i;
    }
  }
  EXPECT_GT(checked, 9000);
  EXPECT_GT(conflicts, 1000) << "too few conflicts to test the positive side of the margin";
}

TEST(RelativeHeadingTargets, PlanarCaseIsLosPlusPiPlusMinusDelta) {
  const Vec3 r{3000, 1000, 0};
  const double alert = 561.56;
  const AngleBranches t = relativeHeadingTargets(r, {-100, 0, 0}, alert);
  ASSERT_TRUE(t.feasible);
  const double los = std::atan2(r.y(), r.x());
  const double delta = std::asin(alert / r.norm());
  EXPECT_NEAR(t.plus_rad, wrapAngle(los + kPi + delta), 1e-12);
  EXPECT_NEAR(t.minus_rad, wrapAngle(los + kPi - delta), 1e-12);
  // Both are exactly tangent in the plane.
  for (double g : {t.plus_rad, t.minus_rad}) {
    const ClosestApproach ca = closestApproach(r, 100.0 * horizontalUnit(g));
    EXPECT_NEAR(ca.miss_m, alert, 1e-9);
  }
  EXPECT_FALSE(relativeHeadingTargets({100, 0, 0}, {-1, 0, 0}, alert).feasible);  // inside
}

TEST(RelativeElevationTargets, TangentWithHeadingKept) {
  Rng rng(13);
  const double alert = 500;
  int checked = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 r = rng.vec(5000);
    if (r.norm() <= alert * 1.01) continue;
    const Vec3 v = rng.vec(100);
    const AngleBranches t = relativeElevationTargets(r, v, alert);
    if (!t.feasible) continue;
    const double speed = v.norm();
    const double gamma = headingOf(v);
    for (double th : {t.plus_rad, t.minus_rad}) {
      if (std::abs(th) > kPi / 2) continue;
      const Vec3 w = velocityFrom(speed, gamma, th);
      const ClosestApproach ca = closestApproach(r, w);
      if (ca.approach != Approach::kClosing) continue;
      ASSERT_NEAR(ca.miss_m, alert, 1e-6) << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(OwnshipHeadingProperty, ChosenBranchHasPositiveClosingSpeedAndHitsTheTarget) {
  Rng rng(14);
  int feasible = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 va = velocityFrom(rng.u(30, 100), rng.u(-kPi, kPi), rng.u(-0.3, 0.3));
    const Vec3 vb = velocityFrom(rng.u(30, 100), rng.u(-kPi, kPi), rng.u(-0.3, 0.3));
    const double target = rng.u(-kPi, kPi);
    const AngleSolution s = ownshipHeadingForRelativeHeading(va, vb, target);
    if (!s.feasible) continue;
    ++feasible;
    ASSERT_GT(s.closing_speed_mps, 0.0);
    ASSERT_GT(s.angle_rad, -kPi);
    ASSERT_LE(s.angle_rad, kPi);
    const Vec3 new_va = velocityFrom(va.norm(), s.angle_rad, elevationOf(va));
    const Vec3 rel = vb - new_va;
    ASSERT_NEAR(wrapAngle(headingOf(rel) - target), 0.0, 1e-9) << i;
    ASSERT_NEAR(rel.head<2>().dot(horizontalUnit(target).head<2>()), s.closing_speed_mps, 1e-9);
  }
  EXPECT_GT(feasible, 3000);
}

TEST(OwnshipHeading, HeadOnUsesThePiMinusAsinBranch) {
  // Head-on: a small relative-heading change must come from a small ownship turn, not a U-turn.
  const Vec3 va{51.5, 0, 0};
  const Vec3 vb{-51.5, 0, 0};
  const AngleSolution s = ownshipHeadingForRelativeHeading(va, vb, kPi - 0.1);
  ASSERT_TRUE(s.feasible);
  EXPECT_LT(std::abs(s.angle_rad), 0.5);
  EXPECT_FALSE(ownshipHeadingForRelativeHeading({0, 0, 50}, vb, 0.0).feasible);  // vertical ownship
  EXPECT_FALSE(ownshipHeadingForRelativeHeading(va, {-200, 0, 0}, kPi / 2).feasible);  // |s| > 1
}

TEST(OwnshipElevationProperty, UnsquaredRootWithinLimitsNearestCurrent) {
  Rng rng(15);
  int feasible = 0;
  const double lim = degToRad(30);
  for (int i = 0; i < 10000; ++i) {
    const Vec3 va = velocityFrom(rng.u(30, 100), rng.u(-kPi, kPi), rng.u(-0.3, 0.3));
    const Vec3 vb = velocityFrom(rng.u(30, 100), rng.u(-kPi, kPi), rng.u(-0.3, 0.3));
    const double target = rng.u(-1.2, 1.2);
    const AngleSolution s = ownshipElevationForRelativeElevation(va, vb, target, lim, lim);
    if (!s.feasible) continue;
    ++feasible;
    ASSERT_LE(s.angle_rad, lim + 1e-12);
    ASSERT_GE(s.angle_rad, -lim - 1e-12);
    const Vec3 rel = vb - velocityFrom(va.norm(), headingOf(va), s.angle_rad);
    ASSERT_NEAR(elevationOf(rel), target, 1e-9) << i;  // the un-squared condition: no spurious root
  }
  EXPECT_GT(feasible, 1000);
}

TEST(OwnshipElevation, RaisingTheOwnshipLowersTheRelativeElevation) {
  const Vec3 va{50, 0, 0};
  const Vec3 vb{-50, 0, 0};
  const AngleSolution s = ownshipElevationForRelativeElevation(va, vb, degToRad(5), degToRad(30), degToRad(30));
  ASSERT_TRUE(s.feasible);
  EXPECT_LT(s.angle_rad, 0.0);
}

TEST(MinimalTangentDirection, OnTheConeAndInThePlaneOfNAndVab) {
  Rng rng(16);
  const double alert = 561.56;
  int checked = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 r = rng.vec(8000);
    if (r.norm() <= alert * 1.001) continue;
    ++checked;
    const Vec3 vab = rng.vec(150);
    const Vec3 e = minimalTangentDirection(r, vab, {50, 0, 0}, alert);
    const Vec3 n = -r.normalized();
    ASSERT_NEAR(e.norm(), 1.0, 1e-12);
    ASSERT_NEAR(e.dot(n), std::sqrt(1 - std::pow(alert / r.norm(), 2)), 1e-12);
    ASSERT_NEAR(e.dot(n.cross(vab).normalized()), 0.0, 1e-9);  // coplanar with n and V_ab
    ASSERT_NEAR(closestApproach(r, 100 * e).miss_m, alert, 1e-6);
  }
  EXPECT_GT(checked, 9000);
}

TEST(MinimalTangentDirection, HeadOnTieBreakSwingsVabLeftSoTheOwnshipTurnsRight) {
  const Vec3 e = minimalTangentDirection({3000, 0, 0}, {-100, 0, 0}, {50, 0, 0}, 500);
  EXPECT_GT(e.y(), 0.0);
  EXPECT_NEAR(e.z(), 0.0, 1e-12);
  const VelocitySolution v = ownshipVelocityForRelativeDirection({50, 0, 0}, {-50, 0, 0}, e);
  ASSERT_TRUE(v.feasible);
  EXPECT_LT(v.velocity_mps.y(), 0.0);  // right turn
}

TEST(OwnshipVelocityProperty, KeepsTheSpeedAndPointsVabAlongE) {
  Rng rng(17);
  int feasible = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 va = velocityFrom(rng.u(30, 100), rng.u(-kPi, kPi), rng.u(-0.3, 0.3));
    const Vec3 vb = velocityFrom(rng.u(30, 100), rng.u(-kPi, kPi), rng.u(-0.3, 0.3));
    const Vec3 e = rng.vec(1).normalized();
    const VelocitySolution s = ownshipVelocityForRelativeDirection(va, vb, e);
    if (!s.feasible) continue;
    ++feasible;
    ASSERT_NEAR(s.velocity_mps.norm(), va.norm(), 1e-9);
    const Vec3 rel = vb - s.velocity_mps;
    ASSERT_NEAR(rel.normalized().dot(e), 1.0, 1e-9);
  }
  EXPECT_GT(feasible, 1000);
}

TEST(WrapProperty, IntoMinusPiExclusivePiInclusive) {
  Rng rng(18);
  for (int i = 0; i < 10000; ++i) {
    const double a = rng.u(-100, 100);
    const double w = wrapAngle(a);
    ASSERT_GT(w, -kPi);
    ASSERT_LE(w, kPi);
    ASSERT_NEAR(std::remainder(w - a, 2 * kPi), 0.0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(3 * kPi), kPi);
}

TEST(SuccessDiagnostics, Equations24To29) {
  // Outward, 10 s to go at 100 m/s, miss 300 of A_t 500: 9 s * 100 - sqrt(500^2 - 300^2) = 900 - 400.
  SuccessDiagnostics d = successDiagnostics(10, 100, -1, 300, 500, 1, true);
  EXPECT_DOUBLE_EQ(d.margin_constant_speed_m, 500);
  EXPECT_DOUBLE_EQ(d.relative_acceleration_mps2, 0);
  EXPECT_DOUBLE_EQ(d.acceleration_max_mps2, 1000);
  d = successDiagnostics(10, 100, 98, 300, 500, 1, false);  // inward: minus A_t
  EXPECT_DOUBLE_EQ(d.margin_constant_speed_m, 400);
  EXPECT_DOUBLE_EQ(d.relative_acceleration_mps2, 2);
  EXPECT_DOUBLE_EQ(d.margin_accelerating_m, 399);
  d = successDiagnostics(10, 100, -1, 700, 500, 1, true);  // miss beyond A_t: no half chord
  EXPECT_DOUBLE_EQ(d.margin_constant_speed_m, 900);
  d = successDiagnostics(10, 100, -1, 300, 500, 0, true);  // no interval: infinities, never NaN
  EXPECT_TRUE(std::isinf(d.acceleration_max_mps2));
  EXPECT_FALSE(std::isnan(d.margin_accelerating_m));
}

}  // namespace
}  // namespace deconflict::core
