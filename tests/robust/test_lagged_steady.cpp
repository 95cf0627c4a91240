// The lagged hold's steady samples (the elevation and speed at their commands, before the closed-form tail) against
// the general lagged sample they stand for: the same path to round-off.
#include <deconflict/core/plan.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/robust/prediction.hpp>

#include "seeded_lagged_holds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace deconflict::robust {
namespace {

// The sample from which a hold flown by `reference.step` could be in the closed-form tail: its state before it is at
// the elevation and speed commanded (within 1e-9 rad: the elevation lag is snapped there) with the heading error
// and bank within twice kLaggedTailRad (the step flies the predictor's path to 1e-9 rad, so the predictor cannot
// have begun its tail earlier). Samples before it are the predictor's stepped ones.
std::size_t tailCannotBeginBefore(const OwnshipPredictor& reference, OwnshipKinematics s, const HoldCommand& c,
                                  double t_sam_s, std::size_t samples) {
  const model::FixedWingLimits& lim = reference.limits();
  const double theta_c = std::clamp(c.elevation_rad, -lim.dive_max_rad, lim.climb_max_rad);
  const double speed_c = std::clamp(c.speed_mps, lim.speed_min_mps, lim.speed_max_mps);
  const double q = speed_c * std::cos(theta_c) / (kGravity * t_sam_s);
  const double bound = 2.0 * OwnshipPredictor::kLaggedTailRad;
  for (std::size_t i = 1; i <= samples; ++i) {
    const bool steady = std::abs(s.speed_mps - speed_c) <= 1e-9 && std::abs(s.elevation_rad - theta_c) <= 1e-9;
    if (steady && std::abs(wrapAngle(c.heading_rad - s.heading_rad)) * std::max(1.0, q) <= bound &&
        std::abs(s.bank_rad) * std::max(1.0, 1.0 / q) <= bound) {
      return i;
    }
    s = reference.step(s, c);
  }
  return samples + 1;
}

// Over 4,200 seeded holds (seeded_lagged_holds.hpp: bank and elevation lags, three sample times and strides, speeds
// over the envelope, winds, turns large, small, at the rate limit's edge, near zero and none, elevation and speed
// changes), the nodes flown before the tail can begin lie within 1e-9 m and 1e-11 m/s of the same hold flown by the
// general lagged sample throughout (a predictor built for fewer nodes); the heading of the velocity within 1e-12 rad.
TEST(OwnshipPredictor, LaggedSteadySamplesMatchTheGeneralSample) {
  std::mt19937_64 rng(77);
  double worst_p = 0.0, worst_v = 0.0, worst_heading = 0.0;
  int holds = 0, compared = 0, differing = 0;
  for (const test_holds::LaggedCase& cs : test_holds::kLaggedCases) {
    const model::FixedWingLimits limits = test_holds::laggedLimits(cs);
    const std::size_t nodes = 61, samples = (nodes - 1) * cs.stride;
    const double ds = cs.t_sam * static_cast<double>(cs.stride);
    OwnshipPredictor fast(limits, cs.t_sam, nodes, cs.stride);
    OwnshipPredictor reference(limits, cs.t_sam, 1, cs.stride);  // laggedSample throughout, no tail
    for (int trial = 0; trial < 600; ++trial) {
      const auto [s, c, wind] = test_holds::seededHold(rng, limits, cs.t_sam, trial);
      fast.setWind(wind);
      reference.setWind(wind);
      SampledPath got(nodes, ds), want(nodes, ds);
      fast.hold(s, c, nodes, got);
      reference.hold(s, c, nodes, want);
      const std::size_t tail = tailCannotBeginBefore(reference, s, c, cs.t_sam, samples);
      bool differs = false;
      for (std::size_t k = 0; k * cs.stride < tail && k < nodes; ++k) {
        const double dp = (got.position(k) - want.position(k)).norm(), dv = (got.velocity(k) - want.velocity(k)).norm();
        const Vec3 a = got.velocity(k), b = want.velocity(k);
        const double dh = std::abs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.x() * b.x() + a.y() * b.y()));
        worst_p = std::max(worst_p, dp);
        worst_v = std::max(worst_v, dv);
        worst_heading = std::max(worst_heading, dh);
        differs = differs || dp > 0.0 || dv > 0.0;
        ++compared;
      }
      ++holds;
      if (differs) ++differing;
    }
  }
  EXPECT_EQ(holds, 7 * 600);
  // Most of a 60-node hold is before its tail, and the steady samples were taken (their round-off differs) in a
  // good part of the holds.
  EXPECT_GT(compared, 7 * 600 * 10);
  EXPECT_GT(differing, 7 * 600 / 4);
  EXPECT_LT(worst_p, 1e-9) << "worst position " << worst_p;
  EXPECT_LT(worst_v, 1e-11) << "worst velocity " << worst_v;
  EXPECT_LT(worst_heading, 1e-12) << "worst heading " << worst_heading;
  std::printf("compared %d nodes of %d holds (%d differing): worst %.3g m, %.3g m/s, %.3g rad\n", compared, holds,
              differing, worst_p, worst_v, worst_heading);
}

// A tracking start drawn for trial `trial`: the plan, the ownship's start and the wind.
struct TrackCase {
  core::PlannedPath plan;
  OwnshipKinematics start;
  Vec3 wind;
};

// What a set of seeded tracks flown by the predictor differs from the same tracks flown by the general lagged sample
// throughout (a predictor built for one node): the worst node distance and velocity, and the reference's own change
// when its start moves by one ulp in x and y.
struct TrackComparison {
  double worst_p = 0.0, worst_v = 0.0, worst_ulp = 0.0;
  int tracks = 0, differing = 0;
};

template <typename Draw>
TrackComparison compareTracksWithTheGeneralSample(int trials_per_lag, Draw draw) {
  TrackComparison r;
  for (const double t_phi : {0.5, 0.2, 1.5}) {
    model::FixedWingLimits limits;
    limits.t_phi_s = t_phi;
    OwnshipPredictor fast(limits, 1.0, 61, 1);
    OwnshipPredictor reference(limits, 1.0, 1, 1);  // laggedSample throughout
    for (int trial = 0; trial < trials_per_lag; ++trial) {
      const TrackCase tc = draw(trial);
      fast.setWind(tc.wind);
      reference.setWind(tc.wind);
      SampledPath got(61, 1.0), want(61, 1.0), moved(61, 1.0);
      fast.track(tc.start, tc.plan, 0.0, 2.5, 61, got);
      reference.track(tc.start, tc.plan, 0.0, 2.5, 61, want);
      OwnshipKinematics s_ulp = tc.start;  // the start one ulp away in x and y
      s_ulp.position_m.x() = std::nextafter(s_ulp.position_m.x(), std::numeric_limits<double>::infinity());
      s_ulp.position_m.y() = std::nextafter(s_ulp.position_m.y(), std::numeric_limits<double>::infinity());
      reference.track(s_ulp, tc.plan, 0.0, 2.5, 61, moved);
      bool differs = false;
      for (std::size_t k = 0; k < 61; ++k) {
        const double dp = (got.position(k) - want.position(k)).norm(), dv = (got.velocity(k) - want.velocity(k)).norm();
        r.worst_p = std::max(r.worst_p, dp);
        r.worst_v = std::max(r.worst_v, dv);
        r.worst_ulp = std::max(r.worst_ulp, (moved.position(k) - want.position(k)).norm());
        differs = differs || dp > 0.0 || dv > 0.0;
      }
      ++r.tracks;
      if (differs) ++r.differing;
    }
  }
  return r;
}

// The tracking law's lagged path flies its samples at the commanded elevation and speed the same way. The law
// feeds the position back into the command, which amplifies round-off: the reference itself moves by up to 2e-8 m
// when its start moves by one ulp. Over 2,000 seeded tracks (level plans, where the law commands the level flight
// the ownship is at, and climbing ones; winds; banked starts off the plan), every node lies within 1e-8 m and
// 1e-9 m/s of the same track flown by the general lagged sample throughout, and no farther than the reference's
// own one-ulp change.
TEST(OwnshipPredictor, LaggedSteadyTrackMatchesTheGeneralSample) {
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const TrackComparison r = compareTracksWithTheGeneralSample(2000 / 3 + 1, [&](int trial) {
    const bool level = trial % 3 != 0;
    const core::PlannedPath plan(Vec3::Zero(), velocityFrom(30.0 + 20.0 * u(rng), kPi * u(rng), level ? 0.0 : degToRad(3.0) * u(rng)),
                                 trial % 4 == 0 ? 0.0 : degToRad(2.0) * u(rng));
    const core::PlanSample at = plan.at(0.0);
    const Vec3 v0 = velocityFrom(plan.speed(), headingOf(at.velocity_mps) + 0.5 * u(rng), 0.0);
    const OwnshipKinematics s = kinematicsOf(at.position_m + Vec3(300.0 * u(rng), 300.0 * u(rng), level ? 0.0 : 50.0 * u(rng)), v0,
                                             degToRad(30.0) * u(rng));
    const Vec3 wind = trial % 2 == 0 ? Vec3(10.0 * u(rng), 10.0 * u(rng), 0.0) : Vec3(Vec3::Zero());
    return TrackCase{plan, s, wind};
  });
  EXPECT_EQ(r.tracks, 3 * (2000 / 3 + 1));
  EXPECT_GT(r.differing, r.tracks / 4);  // the steady samples were flown
  EXPECT_LT(r.worst_p, 1e-8) << "worst position " << r.worst_p;
  EXPECT_LT(r.worst_v, 1e-9) << "worst velocity " << r.worst_v;
  EXPECT_LE(r.worst_p, r.worst_ulp) << "the reference's one-ulp change " << r.worst_ulp;
  std::printf("%d tracks (%d differing): worst %.3g m, %.3g m/s; the reference's one-ulp change %.3g m\n", r.tracks,
              r.differing, r.worst_p, r.worst_v, r.worst_ulp);
}

// On a climbing plan the law's elevation command moves every sample, so the samples at the plan's speed are the
// climbing sample's (the elevation's trigonometry turned through the elevation flown, the bank limit on the
// command's tan). Over 1,500 seeded climbing and descending tracks (plans up to 10 degrees, starts up to 6 degrees
// off the plan's elevation and 300 m off its position, banked, in winds and not), every node lies within 1e-8 m and
// 1e-9 m/s of the same track flown by the general lagged sample throughout, and no farther than the reference's own
// one-ulp change.
TEST(OwnshipPredictor, LaggedClimbingSamplesMatchTheGeneralSample) {
  std::mt19937_64 rng(79);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const TrackComparison r = compareTracksWithTheGeneralSample(500, [&](int trial) {
    const double gamma = degToRad(10.0) * u(rng);
    const core::PlannedPath plan(Vec3::Zero(), velocityFrom(45.0 + 10.0 * u(rng), kPi * u(rng), gamma),
                                 trial % 3 == 0 ? 0.0 : degToRad(2.0) * u(rng));
    const core::PlanSample at = plan.at(0.0);
    const Vec3 v0 = velocityFrom(plan.speed(), headingOf(at.velocity_mps) + 0.5 * u(rng), gamma + degToRad(6.0) * u(rng));
    const OwnshipKinematics s =
        kinematicsOf(at.position_m + Vec3(300.0 * u(rng), 300.0 * u(rng), 50.0 * u(rng)), v0, degToRad(30.0) * u(rng));
    const Vec3 wind = trial % 2 == 0 ? Vec3(10.0 * u(rng), 10.0 * u(rng), 0.0) : Vec3(Vec3::Zero());
    return TrackCase{plan, s, wind};
  });
  EXPECT_EQ(r.tracks, 3 * 500);
  EXPECT_GT(r.differing, r.tracks * 9 / 10);  // the climbing samples were flown
  EXPECT_LT(r.worst_p, 1e-8) << "worst position " << r.worst_p;
  EXPECT_LT(r.worst_v, 1e-9) << "worst velocity " << r.worst_v;
  EXPECT_LE(r.worst_p, r.worst_ulp) << "the reference's one-ulp change " << r.worst_ulp;
  std::printf("%d climbing tracks (%d differing): worst %.3g m, %.3g m/s; the reference's one-ulp change %.3g m\n",
              r.tracks, r.differing, r.worst_p, r.worst_v, r.worst_ulp);
}

}  // namespace
}  // namespace deconflict::robust
