// The planner's set of an intruder seen manoeuvring (docs/swarm.md section 8.2): with the windowed
// fit every motion model is a member (the manoeuvre may end now or go on), and what no model explains raises the
// tube's deviation bound instead of growing with s^2, at least to a reaction's within the decision period at the
// airframe's limits (section 8.3); the tube's nodes are the one tube formula's.
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/robust/planner.hpp>
#include <deconflict/robust/tracker.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace deconflict::robust {
namespace {

constexpr double kTSam = 1.0;
constexpr double kAlertM = 500.0;

Planner makePlanner(std::size_t intruders) {
  return Planner(PlannerParams{}, TubeParams{}, model::FixedWingLimits{}, kTSam, kAlertM, intruders, 20.0);
}

// The state of an aircraft flying straight at `v0` until `t_turn`, then turning at `rate` (horizontally), at t.
core::IntruderState turnAfter(const Vec3& p0, const Vec3& v0, double t_turn, double rate, double t, int id) {
  core::IntruderState s;
  s.id = id;
  const double t1 = std::min(t, t_turn);
  Vec3 p = p0 + v0 * t1;
  Vec3 v = v0;
  const double dt = t - t1;
  if (dt > 0.0) {
    const double speed_h = std::hypot(v0.x(), v0.y()), h0 = headingOf(v0), h = h0 + rate * dt;
    if (rate != 0.0) {
      p.x() += speed_h / rate * (std::sin(h) - std::sin(h0));
      p.y() += speed_h / rate * (std::cos(h0) - std::cos(h));
    } else {
      p += v0 * dt;
    }
    p.z() += v0.z() * dt;
    v = Vec3(speed_h * std::cos(h), speed_h * std::sin(h), v0.z());
  }
  s.position_m = p;
  s.velocity_mps = v;
  return s;
}

// Five exact reports of one intruder, t = 0 .. 4 s.
Tracker trackOf(const Vec3& p0, const Vec3& v0, double t_turn, double rate) {
  Tracker tracker(TrackerParams{}, 1);
  for (int k = 0; k < 5; ++k) {
    const core::IntruderState s = turnAfter(p0, v0, t_turn, rate, k, 0);
    tracker.update(k, std::span<const core::IntruderState>(&s, 1));
  }
  return tracker;
}

std::array<int, kMotionModels> membersByModel(const Planner& planner) {
  std::array<int, kMotionModels> n{};
  for (const IntruderPrediction& p : planner.predictions()) ++n[static_cast<std::size_t>(p.model)];
  return n;
}

// An intruder in a steady 6 deg/s turn: the fit gives the turn all the weight, yet the straight line it flies if
// it rolls out now is a member of the set, beside the turn (and CA's fading acceleration, a third path).
TEST(PlannerSet, AnIntruderSeenTurningKeepsTheEndOfItsTurnInTheSet) {
  const Tracker tracker = trackOf(Vec3(3000.0, 0.0, 1000.0), Vec3(-50.0, 0.0, 0.0), -10.0, degToRad(6.0));
  const MotionEstimate& e = tracker.estimates()[0];
  ASSERT_FALSE(e.filtered);
  ASSERT_LT(e.weight[0], PlannerParams{}.model_weight_min);  // the fit alone would leave the straight line out
  Planner planner = makePlanner(1);
  planner.predict(tracker.estimates());
  const auto n = membersByModel(planner);
  EXPECT_EQ(n[static_cast<std::size_t>(MotionModel::kConstantVelocity)], 1);
  EXPECT_EQ(n[static_cast<std::size_t>(MotionModel::kConstantTurn)], 1);
  for (const IntruderPrediction& p : planner.predictions()) {
    if (p.model != MotionModel::kConstantVelocity) continue;
    // The roll-out now: the newest report's velocity held.
    const core::IntruderState now = turnAfter(Vec3(3000.0, 0.0, 1000.0), Vec3(-50.0, 0.0, 0.0), -10.0, degToRad(6.0), 4.0, 0);
    for (std::size_t k = 0; k < p.path.nodes(); ++k) {
      EXPECT_LT((p.path.position(k) - (now.position_m + now.velocity_mps * static_cast<double>(k))).norm(), 1e-6) << k;
    }
  }
}

// A straight intruder: its CT and CA paths are its CV line, one member.
TEST(PlannerSet, AStraightIntruderIsOneMember) {
  const Tracker tracker = trackOf(Vec3(3000.0, 500.0, 1000.0), Vec3(-40.0, 10.0, 1.0), 100.0, 0.0);
  Planner planner = makePlanner(1);
  planner.predict(tracker.estimates());
  EXPECT_EQ(planner.predictions().size(), 1U);
}

// The filter's probabilities are predictions (its switching is in them): below model_weight_min a model stays out.
TEST(PlannerSet, FilteredEstimatesKeepTheWeightFloor) {
  MotionEstimate e;
  e.id = 0;
  e.reports = 5;
  e.filtered = true;
  e.position_m = Vec3(3000.0, 0.0, 1000.0);
  e.velocity_mps = e.ca_velocity_mps = Vec3(-50.0, 0.0, 0.0);
  e.horizontal_speed_mps = 50.0;
  e.heading_rad = kPi;
  e.turn_rate_rad_s = degToRad(6.0);
  e.weight = {0.01, 0.98, 0.01};
  Planner planner = makePlanner(1);
  planner.predict(std::span<const MotionEstimate>(&e, 1));
  const auto n = membersByModel(planner);
  EXPECT_EQ(n[0], 0);
  EXPECT_EQ(n[1], 1);
  EXPECT_EQ(n[2], 0);
}

// A reaction within one decision period at the limits of the airframe the planner knows (its own: makePlanner's
// model::FixedWingLimits{}), at the intruder's speed (docs/swarm.md section 8.3).
struct Reaction {
  double horizontal_mps2, vertical_mps2;
};
Reaction reactionOf(const MotionEstimate& e) {
  const model::FixedWingLimits lim;
  const double v = e.velocity_mps.norm();
  return {std::hypot(std::min(v * lim.turn_rate_max_rad_s, kGravity * std::tan(lim.bank_max_rad)), lim.acceleration_max_mps2),
          v * lim.elevation_rate_max_rad_s};
}

// An intruder whose motion a model explains (straight, a steady turn, a steady acceleration, seen without error) is
// not seen changing its manoeuvre: its members keep the strategy's tube, whatever the airframe can do. Scripted
// intruders of steady motions keep the prediction they had.
TEST(PlannerTube, AnIntruderSeenInASteadyMotionKeepsTheStrategysTube) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const TubeParams tube;
  const model::FixedWingLimits airframe;
  int members = 0;
  for (int draw = 0; draw < 500; ++draw) {
    const double speed = 30.0 + 50.0 * u(rng);
    const Vec3 v0 = velocityFrom(speed, kPi * (2.0 * u(rng) - 1.0), degToRad(10.0) * (2.0 * u(rng) - 1.0));
    const double rate = draw % 2 == 0 ? 0.0 : degToRad(10.0) * (2.0 * u(rng) - 1.0);
    const Tracker tracker = trackOf(Vec3(4000.0 * u(rng), 4000.0 * u(rng), 1000.0), v0, -10.0, rate);
    const MotionEstimate& e = tracker.estimates()[0];
    ASSERT_EQ(e.acceleration_sigma_mps2, 0.0) << "draw " << draw;
    TubeParams member_tube = tube;
    MotionEstimate adjusted;
    ASSERT_EQ(&memberTube(e, member_tube, adjusted, airframe), &e);
    Planner planner = makePlanner(1);
    planner.predict(tracker.estimates());
    for (const IntruderPrediction& p : planner.predictions()) {
      ++members;
      ASSERT_EQ(p.tube_params.horizontal_acceleration_mps2, tube.horizontal_acceleration_mps2) << "draw " << draw;
      ASSERT_EQ(p.tube_params.vertical_acceleration_mps2, tube.vertical_acceleration_mps2);
    }
  }
  EXPECT_GE(members, 500);
}

// Over thousands of seeded intruders that start or stop a turn of up to 10 deg/s (the limit an avoiding UAV turns
// at) inside the fit's window: no model explains the window, the fit has an acceleration sigma, and the set takes
// it as a raised deviation bound. Every member's estimate has no acceleration sigma left, its tube parameters carry
// a_h + k sigma_a and a_v + k sigma_a, or a reaction's at the airframe's limits where that is more (its velocity
// departure bounds dv_h and dv_v unchanged), its nodes are tubeRadius of those (what clearance() takes between nodes),
// and the tube grows at most linearly, by dv_h + dv_v + k sigma_v per second, after the first: bounded, where the
// old k sigma_a s^2 / 2 reached kilometres. Vacuity: most draws must have a misfit.
TEST(PlannerTube, AMisfitRaisesTheDeviationBoundAndTheTubeStaysBounded) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const TubeParams tube;
  const model::FixedWingLimits airframe;  // makePlanner's
  int misfits = 0, reacting = 0;
  double widest_m = 0.0, unbounded_m = 0.0;
  constexpr int kDraws = 2000;
  for (int draw = 0; draw < kDraws; ++draw) {
    const double speed = 30.0 + 50.0 * u(rng);
    const Vec3 v0 = velocityFrom(speed, kPi * (2.0 * u(rng) - 1.0), degToRad(10.0) * (2.0 * u(rng) - 1.0));
    const double rate = degToRad(10.0) * (2.0 * u(rng) - 1.0);
    const double t_turn = 0.5 + 3.0 * u(rng);  // inside the window 0 .. 4 s
    const Tracker tracker = trackOf(Vec3(4000.0 * u(rng), 4000.0 * u(rng), 1000.0), v0, t_turn, rate);
    const MotionEstimate& e = tracker.estimates()[0];
    Planner planner = makePlanner(1);
    planner.predict(tracker.estimates());
    ASSERT_GE(planner.predictions().size(), 1U);
    if (e.acceleration_sigma_mps2 <= 0.0) continue;
    ++misfits;
    const double departure = tube.sigma_scale * e.acceleration_sigma_mps2;
    const Reaction reaction = reactionOf(e);
    // The rule the planner applies is the one others (the track log) call: inPredictionSet and memberTube.
    TubeParams member_tube = tube;
    MotionEstimate adjusted;
    const MotionEstimate& member = memberTube(e, member_tube, adjusted, airframe);
    ASSERT_NE(&member, &e);
    for (const IntruderPrediction& p : planner.predictions()) {
      ASSERT_TRUE(inPredictionSet(e, p.model, PlannerParams{}.model_weight_min));
      ASSERT_EQ(member_tube.horizontal_acceleration_mps2, p.tube_params.horizontal_acceleration_mps2);
      ASSERT_EQ(member_tube.vertical_acceleration_mps2, p.tube_params.vertical_acceleration_mps2);
      ASSERT_EQ(member.acceleration_sigma_mps2, p.estimate->acceleration_sigma_mps2);
      ASSERT_EQ(p.estimate->acceleration_sigma_mps2, 0.0);
      ASSERT_DOUBLE_EQ(p.tube_params.horizontal_acceleration_mps2,
                       std::max(tube.horizontal_acceleration_mps2 + departure, reaction.horizontal_mps2));
      ASSERT_DOUBLE_EQ(p.tube_params.vertical_acceleration_mps2,
                       std::max(tube.vertical_acceleration_mps2 + departure, reaction.vertical_mps2));
      reacting += p.tube_params.horizontal_acceleration_mps2 > tube.horizontal_acceleration_mps2 + departure;
      ASSERT_EQ(p.tube_params.horizontal_velocity_mps, tube.horizontal_velocity_mps);
      ASSERT_EQ(p.tube_params.vertical_velocity_mps, tube.vertical_velocity_mps);
      const double rate_bound = tube.horizontal_velocity_mps + tube.vertical_velocity_mps +
                                p.tube_params.sigma_scale * p.estimate->velocity_sigma_mps;
      for (std::size_t k = 0; k < p.path.nodes(); ++k) {
        const double s = static_cast<double>(k) * p.path.ds();
        const TubeRadius r = tubeRadius(p.tube_params, *p.estimate, p.model, s);
        ASSERT_NEAR(p.tube[k].r_m, r.r_m, 1e-9 * (1.0 + r.r_m)) << "draw " << draw << " node " << k;
        ASSERT_NEAR(p.tube[k].rate_mps, r.rate_mps, 1e-9 * (1.0 + std::abs(r.rate_mps)));
        if (k > 0) {
          ASSERT_LE(p.tube[k].r_m - p.tube[k - 1].r_m, rate_bound * p.path.ds() + 1e-9) << "draw " << draw << " node " << k;
        }
      }
      widest_m = std::max(widest_m, p.tube[p.path.nodes() - 1].r_m);
    }
    const double h = planner.predictions()[0].path.horizon();
    unbounded_m = std::max(unbounded_m, 0.5 * departure * h * h);
  }
  EXPECT_GT(misfits, kDraws / 2);
  EXPECT_GT(reacting, misfits / 2);  // mostly the reaction, not the misfit's sigma, sets a_h
  // What the set now needs at the horizon against what the s^2 growth asked for.
  EXPECT_LT(widest_m, 1000.0);
  EXPECT_GT(unbounded_m, 4.0 * widest_m) << widest_m;
}

}  // namespace
}  // namespace deconflict::robust
