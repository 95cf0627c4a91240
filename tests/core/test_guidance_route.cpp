// ES's recovery on a waypoint route: its goal is the route up to its destination, never the route's extension past
// the last waypoint, so an aircraft that avoided near its destination still arrives (docs/design.md section 4.8).
#include <deconflict/core/guidance.hpp>

#include "kinematic_ownship.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace deconflict::core {
namespace {

using test::Kinematic;

GuidanceParams swarmParams() {
  GuidanceParams g;
  g.avoidance.r_safe_m = 150.0;
  g.avoidance.c_r = 0.01;
  g.turn_rate_max_rad_s = degToRad(10.0);
  return g;
}

struct RouteFlight {
  bool arrived = false;
  bool avoided = false;
  double closest_m = 1e300;  // to the destination
};

// One route flown by ES against one straight-flying intruder that crosses the route at plan time t_c, reported
// while it is within 3 km (a sensor's range, as the traffic engine's neighbour radius) and until 60 s after its
// crossing (then it has left: an intruder that matched the ownship's velocity would otherwise keep it avoiding for
// ever), so that the route is clear of others after the avoidance. Arrived: within `arrival_m` of the last waypoint
// at a sample, within the time limit.
constexpr double kShownAfterCrossing_s = 60.0;
RouteFlight flyRoute(const PlannedPath& plan, const Vec3& crossing_m, const Vec3& intruder_v_mps, double t_c_s,
                     double arrival_m, double limit_s) {
  const GuidanceParams params = swarmParams();
  Guidance g(params, plan, 1);
  Kinematic k{plan.at(0.0).position_m, plan.speed(), plan.at(0.0).heading_rad, plan.at(0.0).elevation_rad};
  RouteFlight f;
  std::vector<IntruderState> shown;
  for (double t = 0.0; t <= limit_s; t += params.t_sam_s) {
    const double to_end = (k.p - plan.routeEnd()).norm();
    f.closest_m = std::min(f.closest_m, to_end);
    if (to_end <= arrival_m) {
      f.arrived = true;
      return f;
    }
    const Vec3 b = crossing_m + intruder_v_mps * (t - t_c_s);
    shown.clear();
    if ((b - k.p).norm() <= 3000.0 && t <= t_c_s + kShownAfterCrossing_s) shown.push_back({b, intruder_v_mps, 0});
    const GuidanceOutput out = g.update(t, k.state(), shown);
    f.avoided = f.avoided || out.phase == Phase::kAvoiding;
    k.fly(out, params.t_sam_s);
  }
  return f;
}

TEST(GuidanceRoute, EveryAircraftThatAvoidedNearItsDestinationArrivesOnceItsRouteIsClear) {
  // Random routes of one or two legs, each crossed by an intruder in the second half of the route, where an
  // avoidance and its hold take the aircraft past its destination (the route's time runs out during them).
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int avoided = 0, flights = 0;
  for (int c = 0; c < 4000; ++c) {
    const Vec3 start(0.0, 0.0, 1000.0);
    const double h0 = -kPi + 2.0 * kPi * u(rng);
    std::vector<Vec3> waypoints{start + (1500.0 + 4500.0 * u(rng)) * Vec3(std::cos(h0), std::sin(h0), 0.0) +
                                Vec3(0.0, 0.0, -100.0 + 200.0 * u(rng))};
    if (u(rng) < 0.5) {
      const double h1 = h0 + degToRad(-120.0 + 240.0 * u(rng));
      waypoints.push_back(waypoints.back() + (1500.0 + 3500.0 * u(rng)) * Vec3(std::cos(h1), std::sin(h1), 0.0));
    }
    const PlannedPath plan = PlannedPath::route(start, waypoints, 50.0);
    const double t_c = plan.routeDuration() * (0.5 + 0.5 * u(rng));
    const Vec3 crossing = plan.at(t_c).position_m + Vec3(-60.0 + 120.0 * u(rng), -60.0 + 120.0 * u(rng), -30.0 + 60.0 * u(rng));
    const double hb = -kPi + 2.0 * kPi * u(rng);
    const Vec3 v_b = (40.0 + 20.0 * u(rng)) * Vec3(std::cos(hb), std::sin(hb), 0.0);
    const RouteFlight f = flyRoute(plan, crossing, v_b, t_c, 150.0, 3.0 * plan.routeDuration() + 300.0);
    ++flights;
    avoided += f.avoided ? 1 : 0;
    EXPECT_TRUE(f.arrived) << "case " << c << ": " << waypoints.size() << " waypoint(s), route " << plan.routeDuration()
                           << " s, crossing at " << t_c << " s; closest to the destination " << f.closest_m << " m";
  }
  // The property is about avoidances: most flights had one.
  EXPECT_GT(avoided, flights / 2);
}

TEST(GuidanceRoute, RecoveryPastTheDestinationTurnsBackToIt) {
  // An aircraft beside its route and past its destination when recovery starts (here: the intruder shown only
  // until then) does not join the route's extension: it turns back and arrives.
  const PlannedPath plan = PlannedPath::route({0, 0, 1000}, {{3000, 0, 1000}}, 50.0);
  const RouteFlight f = flyRoute(plan, {2950, 0, 1000}, {0, -50, 0}, 59.0, 150.0, 400.0);
  EXPECT_TRUE(f.avoided);
  EXPECT_TRUE(f.arrived) << f.closest_m;
}

}  // namespace
}  // namespace deconflict::core
