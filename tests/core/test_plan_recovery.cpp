// Planned paths and the geometric pieces of trajectory recovery (section VI).
#include <deconflict/core/plan.hpp>
#include <deconflict/core/recovery.hpp>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace deconflict::core {
namespace {

TEST(PlannedPath, StraightLineWhenRateIsZero) {
  const PlannedPath plan({1, 2, 3}, {10, 0, 1}, 0.0);
  const PlanSample s = plan.at(5.0);
  EXPECT_NEAR((s.position_m - Vec3(51, 2, 8)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.heading_rad, 0.0, 1e-15);
  EXPECT_NEAR((s.velocity_mps - Vec3(10, 0, 1)).norm(), 0.0, 1e-12);
}

TEST(PlannedPath, HelixStaysOnItsCircle) {
  // Paper case 1 ownship: a right turn of radius V_h / |w| about the origin.
  const double w = -0.0523;
  const PlannedPath plan({-983.1, 0, 50}, {0, 51.5, 5}, w);
  const double radius = 51.5 / std::abs(w);
  const Vec3 centre(-983.1 + radius, 0, 0);
  for (double t = 0; t <= 200; t += 7.3) {
    const PlanSample s = plan.at(t);
    EXPECT_NEAR(std::hypot(s.position_m.x() - centre.x(), s.position_m.y() - centre.y()), radius, 1e-9);
    EXPECT_NEAR(s.position_m.z(), 50 + 5 * t, 1e-9);
    EXPECT_NEAR(s.heading_rad, wrapAngle(kPi / 2 + w * t), 1e-12);
  }
}

TEST(PlannedPath, VelocityIsDerivativeOfPosition) {
  const PlannedPath plan({0, 0, 0}, {30, 40, -3}, 0.07);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> t(0, 300);
  for (int k = 0; k < 1000; ++k) {
    const double tk = t(rng), h = 1e-4;
    const Vec3 numeric = (plan.at(tk + h).position_m - plan.at(tk - h).position_m) / (2 * h);
    EXPECT_NEAR((numeric - plan.at(tk).velocity_mps).norm(), 0.0, 1e-5);
  }
}

// The point abeam: one step is exact for a line; for a helix, a few steps from a guess 10 s off reach the point
// whose tangent is orthogonal to the offset, at the offset's distance, over seeded offsets below the turn radius.
TEST(PlannedPath, AbeamTimeFindsThePointWhoseTangentIsOrthogonal) {
  const PlannedPath line(Vec3(10, -5, 100), Vec3(30, 40, 2), 0.0);
  const Vec3 off = line.at(17.0).position_m + Vec3(-40, 30, 0) * 3.0;  // horizontal, orthogonal to the track
  EXPECT_NEAR(line.abeamTime(off, 3.0), 17.0, 1e-12);

  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const PlannedPath helix(Vec3(0, 0, 500), Vec3(50, 0, 3), 0.05);  // turn radius about 1 km
  for (int k = 0; k < 2000; ++k) {
    const double t = 100.0 * u(rng);
    const PlanSample at = helix.at(t);
    Vec3 n = Vec3(u(rng), u(rng), u(rng)).normalized();
    n -= n.dot(at.velocity_mps.normalized()) * at.velocity_mps.normalized();  // orthogonal to the tangent
    const double d = 300.0 * std::abs(u(rng));
    const Vec3 p = at.position_m + d * n.normalized();
    const double found = helix.abeamTime(p, t + 10.0 * u(rng), 40);
    EXPECT_NEAR(found, t, 1e-6) << k;
    EXPECT_NEAR((p - helix.at(found).position_m).norm(), d, 1e-6) << k;
  }
}

// Outside the turn and farther from the path than its radius (an ownship that swung wide of a tight planned turn):
// Gauss-Newton's slope |V|^2 there is less than half of the true slope, so its steps overshoot and grow; Newton's
// iteration reaches the nearest point from half a second off, over seeded points up to three turn radii out.
TEST(PlannedPath, AbeamTimeOutsideTheTurnFartherThanItsRadius) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (const double w : {0.05, -0.12, 0.17}) {
    const PlannedPath helix(Vec3(100, -40, 800), Vec3(30, 40, 4), w);
    const double radius = 50.0 * std::cos(std::atan2(4.0, 50.0)) / std::abs(w);
    for (int k = 0; k < 1000; ++k) {
      const double t = 60.0 * u(rng);
      const PlanSample at = helix.at(t);
      const Vec3 tangent = at.velocity_mps.normalized();
      const Vec3 outward = Vec3(tangent.y(), -tangent.x(), 0.0).normalized() * (w > 0.0 ? 1.0 : -1.0);
      const Vec3 binormal = tangent.cross(outward);
      const double d = radius * (1.0 + 2.0 * std::abs(u(rng)));
      const Vec3 n = (outward + 0.5 * u(rng) * binormal).normalized();
      const Vec3 p = at.position_m + d * n;
      const double found = helix.abeamTime(p, t + 0.5 * u(rng), 8);
      EXPECT_NEAR(found, t, 1e-6) << "w " << w << " k " << k;
      EXPECT_NEAR((p - helix.at(found).position_m).norm(), d, 1e-6) << "w " << w << " k " << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3000);
}

TEST(PlannedPath, ZeroSpeedThrows) {
  EXPECT_THROW(PlannedPath({0, 0, 0}, {0, 0, 0}, 0.0), PreconditionError);
  EXPECT_THROW(PlannedPath({0, 0, NAN}, {1, 0, 0}, 0.0), PreconditionError);
}

// Records of the helix of case 1 every `step` seconds, as a recorded ownship plan would hold them.
std::vector<TimedState> helixRecords(const PlannedPath& helix, double step, double end) {
  std::vector<TimedState> records;
  for (double t = 0.0; t <= end + 1e-9; t += step) {
    const PlanSample s = helix.at(t);
    records.push_back({t, s.position_m, s.velocity_mps});
  }
  return records;
}

TEST(RecordedPlannedPath, EqualsTheRecordsAtTheRecordTimes) {
  const PlannedPath helix({-983.1, 0, 50}, {0, 51.5, 5}, -0.0523);
  const std::vector<TimedState> records = helixRecords(helix, 1.0, 60.0);
  const PlannedPath recorded(records);
  EXPECT_TRUE(recorded.recorded());
  EXPECT_FALSE(helix.recorded());
  for (const TimedState& r : records) {
    const PlanSample s = recorded.at(r.t_s);
    EXPECT_EQ(s.position_m, r.position_m);
    EXPECT_EQ(s.velocity_mps, r.velocity_mps);
    EXPECT_EQ(s.heading_rad, headingOf(r.velocity_mps));
    EXPECT_EQ(s.elevation_rad, elevationOf(r.velocity_mps));
  }
}

TEST(RecordedPlannedPath, FollowsTheRecordedHelixBetweenRecords) {
  // Hermite error over a 1 s record interval on a 985 m radius turn: below a millimetre.
  const double w = -0.0523;
  const PlannedPath helix({-983.1, 0, 50}, {0, 51.5, 5}, w);
  const PlannedPath recorded(helixRecords(helix, 1.0, 60.0));
  for (double t = 0.0; t <= 60.0; t += 0.173) {
    EXPECT_NEAR((recorded.at(t).position_m - helix.at(t).position_m).norm(), 0.0, 1e-3) << "t = " << t;
    EXPECT_NEAR((recorded.at(t).velocity_mps - helix.at(t).velocity_mps).norm(), 0.0, 1e-2) << "t = " << t;
    EXPECT_NEAR(wrapAngle(recorded.at(t).heading_rad - helix.at(t).heading_rad), 0.0, 1e-4) << "t = " << t;
    EXPECT_NEAR(recorded.headingRateAt(t), w, 1e-3) << "t = " << t;
  }
  // headingRate() and speed() are the first record's; a helix's are its constants at every t.
  EXPECT_DOUBLE_EQ(recorded.headingRate(), recorded.headingRateAt(0.0));
  EXPECT_DOUBLE_EQ(recorded.speed(), Vec3(0, 51.5, 5).norm());
  EXPECT_EQ(helix.headingRateAt(17.0), w);
  // returnVelocity works on the recorded plan as on the helix: on the plan it is the next planned velocity.
  const Vec3 on = recorded.at(10.0).position_m;
  EXPECT_NEAR((recorded.returnVelocity(10.0, 1.0, on, 0.2) - recorded.at(11.0).velocity_mps).norm(), 0.0, 1e-12);
}

// elevationAt and positionAt are at()'s elevation and position bit for bit: helices, lines, a climbing route with a
// turn (past its first leg too) and a recorded plan, at seeded times and at infinite and NaN times.
TEST(PlannedPath, ElevationAtAndPositionAtAreAtsBitForBitOverSeededPlansAndTimes) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<PlannedPath> plans;
  for (int k = 0; k < 20; ++k)
    plans.emplace_back(Vec3(0, 0, 500), Vec3(40 + 20 * u(rng), 10 * u(rng), 5 * u(rng)), k % 3 == 0 ? 0.0 : 0.1 * u(rng));
  plans.push_back(PlannedPath::route(Vec3(0, 0, 0), {Vec3(300, 400, 0), Vec3(300, 400, 120), Vec3(0, 0, 50)}, 50.0));
  const std::vector<TimedState> records = helixRecords(PlannedPath(Vec3(0, 0, 1000), Vec3(55, 0, 3), 0.05), 1.0, 60.0);
  plans.emplace_back(records);
  int checked = 0;
  for (const PlannedPath& plan : plans) {
    std::vector<double> times{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                              std::numeric_limits<double>::quiet_NaN(), 0.0, -0.0};
    for (int k = 0; k < 200; ++k) times.push_back(100.0 * u(rng));
    for (double t : times) {
      const double a = plan.at(t).elevation_rad, b = plan.elevationAt(t);
      ASSERT_TRUE(std::memcmp(&a, &b, sizeof a) == 0) << t;
      const Vec3 p = plan.at(t).position_m, q = plan.positionAt(t);
      ASSERT_TRUE(std::memcmp(p.data(), q.data(), sizeof(double) * 3) == 0) << t << " " << plan.isRoute();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 22 * 205);
}

TEST(RecordedPlannedPath, BadRecordsThrowNamingTheRecord) {
  const auto message = [](std::vector<TimedState> records) -> std::string {
    try {
      (void)PlannedPath(std::move(records));
    } catch (const PreconditionError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({}).find("records is empty"), std::string::npos);
  EXPECT_NE(message({{0, {0, 0, 0}, {50, 0, 0}}, {1, {50, 0, 0}, {0, 0, 0}}}).find("records[1].velocity_mps"),
            std::string::npos);
  EXPECT_NE(message({{0, {0, 0, 0}, {50, 0, 0}}, {0, {50, 0, 0}, {50, 0, 0}}}).find("records[1].t_s = 0 must be >"),
            std::string::npos);
}

TEST(SegmentSphere, MissesEntersAndStartsInside) {
  const Vec3 c(0, 0, 0);
  EXPECT_FALSE(segmentSphereEntry({-10, 5, 0}, {10, 5, 0}, c, 4.0));
  const auto e = segmentSphereEntry({-10, 0, 0}, {10, 0, 0}, c, 4.0);
  ASSERT_TRUE(e);
  EXPECT_NEAR((*e - Vec3(-4, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(segmentSphereEntry({-10, 0, 0}, {-6, 0, 0}, c, 4.0));  // stops short
  const auto inside = segmentSphereEntry({1, 0, 0}, {10, 0, 0}, c, 4.0);
  ASSERT_TRUE(inside);
  EXPECT_EQ(*inside, Vec3(1, 0, 0));
}

TEST(SegmentSphere, LevelFlightIsNotSingular) {
  // The printed q, p form of eq 40 divides by z_g - z_a, which is zero in level flight.
  const auto e = segmentSphereEntry({-10, 1, 50}, {10, 1, 50}, {0, 0, 50}, 2.0);
  ASSERT_TRUE(e);
  EXPECT_NEAR(((*e) - Vec3(0, 0, 50)).norm(), 2.0, 1e-12);
}

TEST(Bypass, ClearPathNeedsNoBypass) {
  OwnshipState own{{0, 0, 0}, {50, 0, 0}};
  const IntruderState b{{0, 2000, 0}, {0, 50, 0}};
  EXPECT_FALSE(bypassCommand(own, {1000, 0, 0}, std::span(&b, 1), 500, degToRad(30), degToRad(30)));
}

TEST(Bypass, BlockedPathTurnsAroundTheSphereTowardsTheGoal) {
  OwnshipState own{{0, 0, 0}, {50, 0, 0}};
  const IntruderState b{{1000, 100, 0}, {0, 0, 0}};  // stationary sphere just left of the path
  const auto cmd = bypassCommand(own, {2000, 0, 0}, std::span(&b, 1), 500, degToRad(30), degToRad(30));
  ASSERT_TRUE(cmd);
  EXPECT_EQ(cmd->intruder, 0);
  // Still progressing towards the goal, and tangent at the entry point: heading right of the intruder.
  const Vec3 v = velocityFrom(50, cmd->heading_rad, cmd->elevation_rad);
  EXPECT_GT(v.x(), 0.0);
  EXPECT_LT(cmd->heading_rad, 0.0);
}

TEST(ApproachGoal, PicksNearestPointAheadOutsideTurnCircles) {
  const PlannedPath plan({0, 0, 0}, {50, 0, 0}, 0.0);  // the plan: the x axis
  OwnshipState own{{100, 300, 0}, {50, 0, 0}};          // 300 m left of the plan, flying parallel
  const double w = degToRad(10);                        // r_min = 286 m
  const int n = selectApproachGoal(own, plan, 0.0, 1.0, 100, w, degToRad(30), degToRad(30));
  ASSERT_GE(n, 0);
  const Vec3 p = plan.at(n).position_m;
  EXPECT_GT(p.x(), own.position_m.x());
  EXPECT_TRUE(isReachableGoal(own, p, w, degToRad(30), degToRad(30)));
  EXPECT_FALSE(isReachableGoal(own, plan.at(n - 1).position_m, w, degToRad(30), degToRad(30)));
}

// selectApproachGoal skips points that cannot be nearer than its best so far; over seeded plans (lines, helices,
// climbing and level) and ownship states around them, it picks the index a plain scan of every point picks, and
// the seeds reach both answers (a goal, none).
TEST(ApproachGoal, SameIndexAsAScanOfEveryPointOverSeededStates) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int with_goal = 0, without = 0;
  for (int k = 0; k < 3000; ++k) {
    const double w = k % 3 == 0 ? 0.0 : 0.15 * u(rng);
    const PlannedPath plan(Vec3(0, 0, 500), Vec3(40 + 20 * u(rng), 10 * u(rng), 5 * u(rng)), w);
    const double t_own = 50.0 * std::abs(u(rng));
    const Vec3 offset = Vec3(u(rng), u(rng), 0.2 * u(rng)) * 3000.0 * std::abs(u(rng));
    const OwnshipState own{plan.at(t_own).position_m + offset, velocityFrom(50, kPi * u(rng), 0.3 * u(rng))};
    // A quarter start far behind the ownship (the scan from a recovery's start after a long avoidance).
    const double t0 = t_own - (k % 4 == 1 ? 400.0 : 30.0) * std::abs(u(rng));
    const double t_sam = k % 2 == 0 ? 1.0 : 0.37;
    const int count = 1 + static_cast<int>(600.0 * std::abs(u(rng)));
    const double turn_max = degToRad(10), climb = degToRad(30), dive = degToRad(25);
    int expected = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int n = 0; n < count; ++n) {
      const Vec3 p = plan.at(t0 + n * t_sam).position_m;
      if (!isReachableGoal(own, p, turn_max, climb, dive)) continue;
      const double d = (p - own.position_m).squaredNorm();
      if (d < best) {
        best = d;
        expected = n;
      }
    }
    ASSERT_EQ(selectApproachGoal(own, plan, t0, t_sam, count, turn_max, climb, dive), expected) << k;
    ++(expected >= 0 ? with_goal : without);
  }
  EXPECT_GT(with_goal, 1000);
  EXPECT_GT(without, 50);
}

TEST(ApproachGoal, PointBehindOrTooSteepIsUnreachable) {
  OwnshipState own{{0, 0, 0}, {50, 0, 0}};
  EXPECT_FALSE(isReachableGoal(own, {-100, 0, 0}, 0.17, 0.5, 0.5));
  EXPECT_FALSE(isReachableGoal(own, {1000, 0, 1000}, 0.17, 0.5, 0.5));
  EXPECT_TRUE(isReachableGoal(own, {1000, 0, 100}, 0.17, 0.5, 0.5));
}

}  // namespace
}  // namespace deconflict::core

namespace deconflict::core {
namespace {

TEST(PlannedRoute, FollowsItsLegsAtItsSpeedAndGoesOnAlongTheLastLeg) {
  const PlannedPath p = PlannedPath::route(Vec3(0, 0, 0), {Vec3(300, 400, 0), Vec3(300, 400, 120)}, 50.0);
  ASSERT_TRUE(p.isRoute());
  EXPECT_EQ(p.speed(), 50.0);
  EXPECT_NEAR(p.routeDuration(), 10.0 + 120.0 / 50.0, 1e-12);
  // Every sample on its leg, at the route's speed, the legs' times exact.
  for (int k = -20; k <= 200; ++k) {
    const double t = 0.1 * k;
    const PlanSample s = p.at(t);
    EXPECT_NEAR(s.velocity_mps.norm(), 50.0, 1e-12);
    if (t < 10.0) {
      EXPECT_NEAR((s.position_m - Vec3(30, 40, 0) * t).norm(), 0.0, 1e-9) << t;
      EXPECT_NEAR(s.heading_rad, std::atan2(400.0, 300.0), 1e-12);
    } else {
      EXPECT_NEAR((s.position_m - Vec3(300, 400, 50 * (t - 10.0))).norm(), 0.0, 1e-9) << t;
      EXPECT_NEAR(s.elevation_rad, kPi / 2, 1e-12);
    }
  }
  EXPECT_EQ(p.routeEnd(), Vec3(300, 400, 120));
  EXPECT_EQ(p.headingRateAt(5.0), 0.0);
  // The abeam time of a point beside the first leg is where it projects.
  EXPECT_NEAR(p.abeamTime(Vec3(150, 200, 0) + Vec3(-40, 30, 0), 0.0, 8), 5.0, 1e-9);
}

TEST(PlannedRoute, RefusesEmptyRepeatedAndNonFiniteWaypointsAndSpeeds) {
  EXPECT_THROW(PlannedPath::route(Vec3::Zero(), {}, 50.0), PreconditionError);
  EXPECT_THROW(PlannedPath::route(Vec3::Zero(), {Vec3::Zero()}, 50.0), PreconditionError);
  EXPECT_THROW(PlannedPath::route(Vec3::Zero(), {Vec3(1, 0, 0)}, 0.0), PreconditionError);
  EXPECT_THROW(PlannedPath::route(Vec3::Zero(), {Vec3(1, 0, 0)}, std::nan("")), PreconditionError);
  EXPECT_THROW(PlannedPath::route(Vec3::Zero(), {Vec3(1, 0, 0), Vec3(std::nan(""), 0, 0)}, 50.0), PreconditionError);
  try {
    (void)PlannedPath::route(Vec3::Zero(), {Vec3(1, 0, 0), Vec3(1, 0, 0)}, 50.0);
  } catch (const PreconditionError& e) {
    EXPECT_STREQ(e.what(), "PlannedPath::route: waypoints_m[1] = (1, 0, 0) repeats the point before it");
  }
}

}  // namespace
}  // namespace deconflict::core
