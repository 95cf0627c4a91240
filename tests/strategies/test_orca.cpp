// ORCA: the half-space's u against a brute-force search of the truncated velocity obstacle, and the LP against
// brute-force sampling of the max-speed ball. Seeded, deterministic.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace deconflict::strategies {
namespace {

// The truncated VO: relative velocities W for which |W t - P| < rho for some t in (0, tau].
bool inTruncatedVo(const Vec3& w, const Vec3& p, double rho, double tau) {
  const double w_sq = w.squaredNorm();
  if (w_sq == 0.0) return false;
  const double t = std::clamp(w.dot(p) / w_sq, 0.0, tau);
  return t > 0.0 && (w * t - p).norm() < rho;
}

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v(n(rng), n(rng), n(rng));
  return v.normalized();
}

TEST(OrcaHalfSpace, SmallestChangeToTheTruncatedVoBoundaryAgainstBruteForce) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> range(1.5, 20.0), comp(-4.0, 4.0), horizon(0.5, 5.0), unit(0.0, 1.0);
  const double rho = 1.0;
  int inside_cases = 0;
  for (int k = 0; k < 1000; ++k) {
    const Vec3 p = randomUnit(rng) * range(rng) * rho;
    const double tau = horizon(rng);
    // Half the states aimed into the obstacle so both sides of the boundary are exercised.
    Vec3 w(comp(rng), comp(rng), comp(rng));
    if (k % 2 == 0) w = p / (tau * (0.3 + unit(rng))) + 0.3 * Vec3(comp(rng), comp(rng), comp(rng)) / tau;
    Vec3 u;
    (void)orcaHalfSpace(p, Vec3::Zero(), w, rho, tau, 0.1, 1.0, &u);
    const bool inside = inTruncatedVo(w, p, rho, tau);
    inside_cases += inside ? 1 : 0;
    const double len = u.norm();
    if (len < 1e-6) continue;  // W on the boundary already
    // W + u is on the boundary: just beyond it the membership differs from W's...
    EXPECT_NE(inTruncatedVo(w + (1.0 + 1e-6) * u, p, rho, tau), inside) << "k=" << k;
    EXPECT_EQ(inTruncatedVo(w + (1.0 - 1e-6) * u, p, rho, tau), inside) << "k=" << k;
    // ...and no smaller change crosses it: brute force over 2000 directions at 0.999 |u| and inside that ball.
    for (int j = 0; j < 2000; ++j) {
      const Vec3 d = randomUnit(rng) * len * (j % 2 == 0 ? 0.999 : 0.999 * std::cbrt(unit(rng)));
      ASSERT_EQ(inTruncatedVo(w + d, p, rho, tau), inside) << "k=" << k << " a change of " << d.norm()
                                                           << " crosses the boundary, |u| = " << len;
    }
  }
  EXPECT_GT(inside_cases, 200);
}

double violation(const std::vector<OrcaPlane>& planes, const Vec3& v) {
  double worst = 0.0;
  for (const OrcaPlane& p : planes) worst = std::max(worst, p.normal.dot(p.point - v));
  return worst;
}

TEST(OrcaSolve, FeasibleAndNearestWhenPossibleElseLeastViolation) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> comp(-2.0, 2.0), speed(1.0, 3.0), unit(0.0, 1.0);
  int feasible_cases = 0, infeasible_cases = 0;
  for (int k = 0; k < 400; ++k) {
    const std::size_t n = 1 + static_cast<std::size_t>(k % 6);
    std::vector<OrcaPlane> planes(n), scratch(n);
    for (OrcaPlane& p : planes) {
      p.normal = randomUnit(rng);
      p.point = Vec3(comp(rng), comp(rng), comp(rng));
    }
    const double max_speed = speed(rng);
    const Vec3 preferred(comp(rng), comp(rng), comp(rng));
    Vec3 result;
    const bool ok = orcaSolve(planes.data(), n, max_speed, preferred, scratch.data(), result);
    EXPECT_LE(result.norm(), max_speed + 1e-9);

    // Brute force: samples of the ball.
    double best_distance = 1e300, least_violation = 1e300;
    bool any_feasible = false;
    for (int j = 0; j < 20000; ++j) {
      const Vec3 s = randomUnit(rng) * max_speed * std::cbrt(unit(rng));
      const double viol = violation(planes, s);
      least_violation = std::min(least_violation, viol);
      if (viol <= 0.0) {
        any_feasible = true;
        best_distance = std::min(best_distance, (s - preferred).norm());
      }
    }
    if (any_feasible) {
      ++feasible_cases;
      ASSERT_TRUE(ok) << "k=" << k << ": a feasible velocity exists but the LP reported none";
      EXPECT_LE(violation(planes, result), 1e-9) << "k=" << k;
      EXPECT_LE((result - preferred).norm(), best_distance + 1e-9) << "k=" << k;
    } else if (!ok) {
      ++infeasible_cases;
      EXPECT_LE(violation(planes, result), least_violation + 1e-6) << "k=" << k;
    }
  }
  EXPECT_GT(feasible_cases, 100);
  EXPECT_GT(infeasible_cases, 10);
}

TEST(OrcaStrategy, HeadOnLeavesTheVelocityObstacle) {
  const StrategyContext c = testing::context(Vec3::Zero(), Vec3(51.5, 0, 0), 1);
  OrcaStrategy orca(c);
  const std::vector<core::IntruderState> b{{Vec3(3000, 0, 0), Vec3(-51.5, 0, 0)}};
  const core::StrategyOutput out = orca.decide(testing::input(0.0, Vec3::Zero(), Vec3(51.5, 0, 0), b));
  EXPECT_EQ(out.phase, core::Phase::kAvoiding);
  // The new relative velocity passes the safety sphere within the horizon at r_safe or more (1e-6 m: round-off of
  // the LP and of the velocity rebuilt from the command).
  const Vec3 w = velocityFrom(out.speed_mps, out.heading_rad, out.elevation_rad) - b[0].velocity_mps;
  const double t = std::clamp(w.dot(b[0].position_m) / w.squaredNorm(), 0.0, orca.params().time_horizon_s);
  EXPECT_GE((w * t - b[0].position_m).norm(), 556.0 - 1e-6);
}

}  // namespace
}  // namespace deconflict::strategies
