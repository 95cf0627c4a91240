// The fixed-wing point-mass model: guidance-to-command clipping (eq 50), ideal and lagged responses (eq 49),
// RK4 kinematics (eqs 46a-46d).
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/model/intruder_motion.hpp>
#include <deconflict/core/plan.hpp>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace deconflict::model {
namespace {

constexpr double kDt = 0.01;
constexpr double kTSam = 1.0;
constexpr int kStepsPerSample = 100;

FixedWingState levelState(double speed, double heading = 0.0) {
  FixedWingState s;
  s.position_m = Vec3(100.0, -200.0, 50.0);
  s.speed_mps = speed;
  s.heading_rad = heading;
  return s;
}

void flySample(FixedWing& uav, int steps = kStepsPerSample) {
  for (int i = 0; i < steps; ++i) uav.step(kDt);
}

std::string thrownMessage(const FixedWingLimits& limits) {
  try {
    limits.validate();
  } catch (const PreconditionError& e) {
    return e.what();
  }
  return "";
}

TEST(FixedWing, IdealResponseFollowsHelix) {
  // Paper case 1 ownship: a right-turning climbing helix of radius ~985 m.
  const core::PlannedPath plan(Vec3(-983.1, 0, 50), Vec3(0, 51.5, 5), -0.0523);
  const core::PlanSample p0 = plan.at(0.0);
  FixedWing uav(FixedWingLimits{}, kTSam, {p0.position_m, plan.speed(), p0.heading_rad, p0.elevation_rad, 0.0});
  double worst_position = 0.0;
  double worst_heading = 0.0;
  for (int k = 0; k < 100; ++k) {
    const FixedWingState& s = uav.state();
    const CommandRecord c = uav.setCommand(s.heading_rad + plan.headingRate() * kTSam, p0.elevation_rad, s.speed_mps);
    EXPECT_NEAR(c.turn_rate_applied_rad_s, plan.headingRate(), 1e-12);
    flySample(uav);
    const core::PlanSample want = plan.at((k + 1) * kTSam);
    worst_position = std::max(worst_position, (uav.state().position_m - want.position_m).norm());
    worst_heading = std::max(worst_heading, std::abs(wrapAngle(uav.state().heading_rad - want.heading_rad)));
  }
  EXPECT_LT(worst_position, 1e-6);
  EXPECT_LT(worst_heading, 1e-12);
  EXPECT_NEAR(uav.state().elevation_rad, p0.elevation_rad, 1e-15);
  EXPECT_DOUBLE_EQ(uav.state().speed_mps, plan.speed());
}

TEST(FixedWing, StraightLevelFlightIsAStraightLine) {
  FixedWing uav(FixedWingLimits{}, kTSam, levelState(60.0, 0.7));
  const Vec3 start = uav.state().position_m;
  for (int k = 0; k < 10; ++k) {
    uav.setCommand(0.7, 0.0, 60.0);
    flySample(uav);
  }
  EXPECT_LT((uav.state().position_m - (start + velocityFrom(60.0, 0.7, 0.0) * 10.0)).norm(), 1e-9);
  EXPECT_EQ(uav.state().bank_rad, 0.0);
  EXPECT_EQ(uav.turnRate(), 0.0);
}

TEST(FixedWing, TurnRateMatchesEq46d) {
  FixedWingState s = levelState(70.0);
  s.elevation_rad = 0.2;
  s.bank_rad = -0.3;
  const FixedWing uav(FixedWingLimits{}, kTSam, s);
  EXPECT_DOUBLE_EQ(uav.turnRate(), kGravity * std::tan(-0.3) / (70.0 * std::cos(0.2)));
}

TEST(FixedWing, TurnRateClippedAtLimit) {
  const FixedWingLimits limits;
  FixedWing uav(limits, kTSam, levelState(50.0, 0.0));
  const CommandRecord c = uav.setCommand(1.0, 0.0, 50.0);  // asks for 57 deg/s
  EXPECT_DOUBLE_EQ(c.turn_rate_requested_rad_s, 1.0);
  EXPECT_DOUBLE_EQ(c.turn_rate_applied_rad_s, limits.turn_rate_max_rad_s);
  EXPECT_DOUBLE_EQ(c.bank_requested_rad, std::atan(1.0 * 50.0 / kGravity));
  EXPECT_DOUBLE_EQ(c.bank_applied_rad, std::atan(limits.turn_rate_max_rad_s * 50.0 / kGravity));
  flySample(uav);
  EXPECT_NEAR(uav.state().heading_rad, limits.turn_rate_max_rad_s * kTSam, 1e-12);
  EXPECT_NEAR(std::abs(uav.turnRate()), limits.turn_rate_max_rad_s, 1e-12);

  // And the same to the right.
  const CommandRecord r = uav.setCommand(uav.state().heading_rad - 2.0, 0.0, 50.0);
  EXPECT_DOUBLE_EQ(r.turn_rate_applied_rad_s, -limits.turn_rate_max_rad_s);
  EXPECT_LT(r.bank_applied_rad, 0.0);
}

TEST(FixedWing, BankCommandClipped) {
  // At 100 m/s, 10 deg/s needs a 60.7 deg bank: the 45 deg bank limit binds and the turn is slower.
  const FixedWingLimits limits;
  FixedWing uav(limits, kTSam, levelState(100.0, 0.0));
  const CommandRecord c = uav.setCommand(-1.0, 0.0, 100.0);
  EXPECT_DOUBLE_EQ(c.turn_rate_applied_rad_s, -limits.turn_rate_max_rad_s);
  EXPECT_NEAR(c.bank_requested_rad, std::atan(-1.0 * 100.0 / kGravity), 1e-15);
  EXPECT_DOUBLE_EQ(c.bank_applied_rad, -limits.bank_max_rad);
  EXPECT_DOUBLE_EQ(uav.state().bank_rad, -limits.bank_max_rad);
  flySample(uav);
  EXPECT_NEAR(uav.state().heading_rad, -kGravity / 100.0 * kTSam, 1e-12);
}

TEST(FixedWing, HeadingWrapTakesTheShortWay) {
  FixedWing uav(FixedWingLimits{}, kTSam, levelState(50.0, 3.1));
  const CommandRecord c = uav.setCommand(-3.1, 0.0, 50.0);  // 0.083 rad to the left, across pi
  EXPECT_NEAR(c.turn_rate_requested_rad_s, 2.0 * kPi - 6.2, 1e-12);
  flySample(uav);
  EXPECT_NEAR(uav.state().heading_rad, -3.1, 1e-12);
}

TEST(FixedWing, ElevationRateLimited) {
  const FixedWingLimits limits;
  FixedWing uav(limits, kTSam, levelState(50.0));
  const CommandRecord c = uav.setCommand(0.0, degToRad(30.0), 50.0);
  EXPECT_DOUBLE_EQ(c.elevation_applied_rad, degToRad(30.0));
  flySample(uav, 50);
  EXPECT_NEAR(uav.state().elevation_rad, 0.5 * limits.elevation_rate_max_rad_s, 1e-12);
  flySample(uav, 50);
  EXPECT_NEAR(uav.state().elevation_rad, limits.elevation_rate_max_rad_s, 1e-12);
  // z gained over the uniform ramp: integral of V sin(r t) = V (1 - cos(r)) / r.
  const double r = limits.elevation_rate_max_rad_s;
  EXPECT_NEAR(uav.state().position_m.z() - 50.0, 50.0 * (1.0 - std::cos(r)) / r, 1e-8);
  uav.setCommand(0.0, degToRad(30.0), 50.0);
  flySample(uav);
  EXPECT_NEAR(uav.state().elevation_rad, degToRad(30.0), 1e-12);
}

TEST(FixedWing, ElevationReachesCommandAndHolds) {
  FixedWing uav(FixedWingLimits{}, kTSam, levelState(50.0));
  uav.setCommand(0.0, degToRad(-5.0), 50.0);
  flySample(uav);
  EXPECT_DOUBLE_EQ(uav.state().elevation_rad, degToRad(-5.0));
  flySample(uav, 150);  // no new command: it stays there
  EXPECT_DOUBLE_EQ(uav.state().elevation_rad, degToRad(-5.0));
}

TEST(FixedWing, ElevationCommandClipped) {
  const FixedWingLimits limits;
  FixedWing uav(limits, kTSam, levelState(50.0));
  CommandRecord c = uav.setCommand(0.0, degToRad(50.0), 50.0);
  EXPECT_DOUBLE_EQ(c.elevation_requested_rad, degToRad(50.0));
  EXPECT_DOUBLE_EQ(c.elevation_applied_rad, limits.climb_max_rad);
  c = uav.setCommand(0.0, degToRad(-80.0), 50.0);
  EXPECT_DOUBLE_EQ(c.elevation_applied_rad, -limits.dive_max_rad);
}

TEST(FixedWing, FirstOrderLagConverges) {
  FixedWingLimits limits;
  limits.t_phi_s = 0.3;
  limits.t_theta_s = 0.4;
  FixedWing uav(limits, kTSam, levelState(50.0));
  const double rate = degToRad(5.0);
  const CommandRecord c = uav.setCommand(rate * kTSam, degToRad(3.0), 50.0);
  EXPECT_EQ(uav.state().bank_rad, 0.0);  // the lag starts from the current bank
  flySample(uav, 50);
  // Eq 49 solved exactly: x(t) = x_com (1 - exp(-t / T)); 3 deg over 0.4 s is 7.5 deg/s, under the rate limit.
  EXPECT_NEAR(uav.state().bank_rad, c.bank_applied_rad * (1.0 - std::exp(-0.5 / 0.3)), 1e-12);
  EXPECT_NEAR(uav.state().elevation_rad, degToRad(3.0) * (1.0 - std::exp(-0.5 / 0.4)), 1e-9);
  flySample(uav, 500);
  EXPECT_NEAR(uav.state().bank_rad, c.bank_applied_rad, 1e-7);
  EXPECT_NEAR(uav.state().elevation_rad, degToRad(3.0), 1e-6);
  EXPECT_NEAR(uav.turnRate(), kGravity * std::tan(uav.state().bank_rad) / (50.0 * std::cos(uav.state().elevation_rad)),
              1e-12);
}

TEST(FixedWing, LaggedElevationRateStillClipped) {
  FixedWingLimits limits;
  limits.t_theta_s = 0.1;  // 30 deg / 0.1 s would be 300 deg/s
  FixedWing uav(limits, kTSam, levelState(50.0));
  uav.setCommand(0.0, degToRad(30.0), 50.0);
  double previous = 0.0;
  for (int i = 0; i < 50; ++i) {
    uav.step(kDt);
    EXPECT_LE((uav.state().elevation_rad - previous) / kDt, limits.elevation_rate_max_rad_s + 1e-9);
    previous = uav.state().elevation_rad;
  }
  EXPECT_NEAR(uav.state().elevation_rad, 0.5 * limits.elevation_rate_max_rad_s, 1e-9);
}

TEST(FixedWing, SpeedChangesWithinAcceleration) {
  const FixedWingLimits limits;  // 5 m/s^2, speeds [40, 110]
  FixedWing uav(limits, kTSam, levelState(50.0));
  CommandRecord c = uav.setCommand(0.0, 0.0, 60.0);
  EXPECT_DOUBLE_EQ(c.speed_applied_mps, 60.0);
  flySample(uav);
  EXPECT_NEAR(uav.state().speed_mps, 55.0, 1e-12);
  // x gained under uniform acceleration from 50 m/s.
  EXPECT_NEAR(uav.state().position_m.x() - 100.0, 50.0 + 0.5 * 5.0, 1e-9);
  uav.setCommand(0.0, 0.0, 57.0);
  flySample(uav);
  EXPECT_DOUBLE_EQ(uav.state().speed_mps, 57.0);
  c = uav.setCommand(0.0, 0.0, 500.0);
  EXPECT_DOUBLE_EQ(c.speed_requested_mps, 500.0);
  EXPECT_DOUBLE_EQ(c.speed_applied_mps, limits.speed_max_mps);
  c = uav.setCommand(0.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(c.speed_applied_mps, limits.speed_min_mps);
}

TEST(FixedWing, NonFiniteCommandRejected) {
  FixedWing uav(FixedWingLimits{}, kTSam, levelState(50.0));
  EXPECT_THROW(uav.setCommand(NAN, 0.0, 50.0), PreconditionError);
  EXPECT_THROW(uav.setCommand(0.0, INFINITY, 50.0), PreconditionError);
  EXPECT_THROW(uav.setCommand(0.0, 0.0, NAN), PreconditionError);
}

TEST(FixedWing, BadInitialStateRejected) {
  const FixedWingLimits limits;
  EXPECT_THROW(FixedWing(limits, kTSam, levelState(0.0)), PreconditionError);
  EXPECT_THROW(FixedWing(limits, 0.0, levelState(50.0)), PreconditionError);
  EXPECT_THROW(FixedWing(limits, -1.0, levelState(50.0)), PreconditionError);
  FixedWingState s = levelState(50.0);
  s.elevation_rad = kPi / 2;
  EXPECT_THROW(FixedWing(limits, kTSam, s), PreconditionError);
  s = levelState(50.0);
  s.position_m.x() = NAN;
  EXPECT_THROW(FixedWing(limits, kTSam, s), PreconditionError);
  FixedWingLimits bad;
  bad.bank_max_rad = 0.0;
  EXPECT_THROW(FixedWing(bad, kTSam, levelState(50.0)), PreconditionError);
}

TEST(FixedWingLimits, DefaultsAreTheePapersAndValid) {
  const FixedWingLimits limits;
  EXPECT_NO_THROW(limits.validate());
  EXPECT_DOUBLE_EQ(limits.turn_rate_max_rad_s, degToRad(10.0));
  EXPECT_DOUBLE_EQ(limits.elevation_rate_max_rad_s, degToRad(15.0));
  EXPECT_DOUBLE_EQ(limits.bank_max_rad, degToRad(45.0));
  EXPECT_DOUBLE_EQ(limits.climb_max_rad, degToRad(30.0));
  EXPECT_DOUBLE_EQ(limits.dive_max_rad, degToRad(30.0));
}

TEST(FixedWingLimits, ValidateNamesFieldValueAndRule) {
  struct Case {
    const char* field;
    double FixedWingLimits::*member;
    double value;
  };
  const Case cases[] = {
      {"turn_rate_max_rad_s", &FixedWingLimits::turn_rate_max_rad_s, 0.0},
      {"turn_rate_max_rad_s", &FixedWingLimits::turn_rate_max_rad_s, NAN},
      {"elevation_rate_max_rad_s", &FixedWingLimits::elevation_rate_max_rad_s, -1.0},
      {"bank_max_rad", &FixedWingLimits::bank_max_rad, 2.0},
      {"climb_max_rad", &FixedWingLimits::climb_max_rad, 0.0},
      {"dive_max_rad", &FixedWingLimits::dive_max_rad, INFINITY},
      {"speed_min_mps", &FixedWingLimits::speed_min_mps, 0.0},
      {"speed_max_mps", &FixedWingLimits::speed_max_mps, 30.0},  // below speed_min
      {"acceleration_max_mps2", &FixedWingLimits::acceleration_max_mps2, 0.0},
      {"t_phi_s", &FixedWingLimits::t_phi_s, -0.1},
      {"t_theta_s", &FixedWingLimits::t_theta_s, NAN},
  };
  for (const Case& c : cases) {
    FixedWingLimits limits;
    limits.*c.member = c.value;
    const std::string message = thrownMessage(limits);
    EXPECT_NE(message.find(c.field), std::string::npos) << c.field << ": " << message;
    EXPECT_NE(message.find(" = "), std::string::npos) << message;
  }
  FixedWingLimits limits;
  limits.speed_max_mps = 30.0;
  EXPECT_NE(thrownMessage(limits).find("speed_min_mps"), std::string::npos);
}

TEST(FixedWing, StepAndCommandDoNotAllocate) {
  FixedWingLimits limits;
  limits.t_phi_s = 0.2;
  FixedWing uav(limits, kTSam, levelState(50.0));
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 5; ++k) {
    uav.setCommand(uav.state().heading_rad + 0.05, 0.05, 55.0);
    flySample(uav);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(RecordedMotion, IntruderStateAndPlanSamplesDoNotAllocate) {
  IntruderMotion motion;
  std::vector<TimedState> path;
  for (int k = 0; k <= 20; ++k) {
    motion.records.push_back({1.0 * k, Vec3(10.0 * k, 0.1 * k * k, 0), Vec3(10, 0.2 * k, 0)});
    path.push_back({1.0 * k, Vec3(0, 50.0 * k, 100), Vec3(0, 50, 0)});
  }
  const core::PlannedPath plan(path);
  const core::PlannedPath copy = plan;  // shares the records
  Vec3 p, v;
  double sum = 0.0;
  g_allocations = 0;
  g_counting = true;
  for (double t = -1.0; t < 22.0; t += 0.01) {
    motion.stateAt(t, p, v);
    sum += p.x() + motion.accelerationAt(t).y() + copy.at(t).position_m.y() + copy.headingRateAt(t);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(FixedWingLimits, ValuesPastTheirBoundsNameTheBound) {
  FixedWingLimits limits;
  limits.speed_max_mps = 1e300;
  EXPECT_EQ(thrownMessage(limits),
            "FixedWingLimits::validate: speed_max_mps = 1e+300: speed 1e+300 m/s exceeds the bound 1000 m/s");
  limits = {};
  limits.acceleration_max_mps2 = 1e6;
  EXPECT_NE(thrownMessage(limits).find("acceleration 1e+06 m/s^2 exceeds the bound 100 m/s^2"), std::string::npos);
  limits = {};
  limits.t_phi_s = 1e7;
  EXPECT_NE(thrownMessage(limits).find("t_phi_s = 1e+07: duration 1e+07 s exceeds the bound 1e+06 s"), std::string::npos);
}

}  // namespace
}  // namespace deconflict::model
