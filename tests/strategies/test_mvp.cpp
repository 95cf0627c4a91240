// MVP: hand-computed head-on and crossing cases (BlueSky's formulas worked by hand), and the 10 m head-on guard.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace deconflict::strategies {
namespace {

constexpr double kRm = 556.0 * 1.05;  // 583.8 m

TEST(MvpResolution, HeadOnExactlyCollinearUsesTheGuard) {
  // Own at the origin along +x at 100 m/s, intruder 10 km ahead at 100 m/s towards it: d_cpa = 0 < 10 m, so
  // d_cpa := 10 m to the right of the LOS, (0, -10). t_cpa = 50 s, dist = 10 km > R_m:
  // E = cos(asin(583.8 / 10000) - asin(10 / 10000)) = 0.998352314; dv = (R_m / E - 10) (0, -10) / (50 x 10)
  // = (0, -11.4952701). The ownship subtracts it: it moves left, v_y = +11.4952701 m/s.
  const MvpParams p;
  const core::OwnshipState own{Vec3::Zero(), Vec3(100, 0, 0)};
  const core::IntruderState b{Vec3(10000, 0, 0), Vec3(-100, 0, 0)};
  const Vec3 dv = mvpResolution(p, 556.0, own, b);
  EXPECT_NEAR(dv.x(), 0.0, 1e-9);
  EXPECT_NEAR(dv.y(), -11.4952701308, 1e-8);
  EXPECT_EQ(dv.z(), 0.0);  // horizontal resolution by default
}

TEST(MvpResolution, GuardAppliesBelowTenMetres) {
  // A 5 m horizontal miss is treated exactly as a 0 m one: d_cpa becomes 10 m along the LOS normal.
  const MvpParams p;
  const core::OwnshipState own{Vec3::Zero(), Vec3(100, 0, 0)};
  const Vec3 exact = mvpResolution(p, 556.0, own, {Vec3(10000, 0, 0), Vec3(-100, 0, 0)});
  // Intruder offset 5 m: its d_cpa is 5 m (below the guard), and the LOS normal is almost the same.
  const Vec3 near = mvpResolution(p, 556.0, own, {Vec3(10000, 5, 0), Vec3(-100, 0, 0)});
  EXPECT_NEAR(near.y(), exact.y(), 1e-3);
  // Just above the guard (20 m) the real miss direction is used: +y offset pushes the ownship to -y.
  const Vec3 above = mvpResolution(p, 556.0, own, {Vec3(10000, 20, 0), Vec3(-100, 0, 0)});
  EXPECT_GT(above.y(), 0.0);
}

TEST(MvpResolution, CrossingHandComputed) {
  // Own at the origin along +x at 100 m/s; intruder at (5000, -4800) flying +y at 100 m/s.
  // drel = (5000, -4800), vrel = (-100, 100): t_cpa = 980000 / 20000 = 49 s, d_cpa = (100, 100), d_h = 141.421 m,
  // dist = 6931.09 m. E = cos(asin(583.8 / 6931.09) - asin(141.421 / 6931.09));
  // dv = (R_m / E - d_h) d_cpa / (49 d_h) = (6.4010979, 6.4010979).
  const MvpParams p;
  const core::OwnshipState own{Vec3::Zero(), Vec3(100, 0, 0)};
  const core::IntruderState b{Vec3(5000, -4800, 0), Vec3(0, 100, 0)};
  const Vec3 dv = mvpResolution(p, 556.0, own, b);
  EXPECT_NEAR(dv.x(), 6.4010979001, 1e-8);
  EXPECT_NEAR(dv.y(), 6.4010979001, 1e-8);
  // The new velocity puts the horizontal closest approach exactly on R_m (the point of the erratum E).
  const Vec3 v_new = own.velocity_mps - dv;
  const Vec3 vrel = b.velocity_mps - v_new;
  const double t = -b.position_m.dot(vrel) / vrel.squaredNorm();
  EXPECT_NEAR((b.position_m + vrel * t).norm(), kRm, 1e-6);
}

TEST(MvpStrategy, SpeedWithinLimitsAndResumesPastClosestApproach) {
  const StrategyContext c = testing::context(Vec3::Zero(), Vec3(51.5, 0, 0), 1);
  MvpStrategy mvp(c);
  // In conflict, closing fast and close: a large change, clipped to the speed limits.
  std::vector<core::IntruderState> b{{Vec3(800, 50, 0), Vec3(-100, 0, 0)}};
  core::StrategyOutput out = mvp.decide(testing::input(0.0, Vec3::Zero(), Vec3(51.5, 0, 0), b));
  EXPECT_EQ(out.phase, core::Phase::kAvoiding);
  EXPECT_GE(out.speed_mps, c.limits.speed_min_mps);
  EXPECT_LE(out.speed_mps, c.limits.speed_max_mps);
  // Past closest approach and out of the zone: released, back to the plan.
  b[0].position_m = Vec3(-2000, 600, 0);
  out = mvp.decide(testing::input(1.0, Vec3(51.5, 0, 0), Vec3(51.5, 0, 0), b));
  EXPECT_EQ(out.phase, core::Phase::kNominal);
}

}  // namespace
}  // namespace deconflict::strategies
