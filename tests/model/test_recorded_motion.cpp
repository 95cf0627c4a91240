// Recorded intruder motion (model::IntruderMotion::records): exact at the records, continuous between them,
// constant velocity outside them, and validated field by field.
#include <deconflict/model/intruder_motion.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace deconflict::model {
namespace {

// A cubic p(t) = c0 + c1 t + c2 t^2 + c3 t^3 and its derivatives: the curve reproduces any cubic exactly.
struct Cubic {
  Vec3 c0{100, -50, 300}, c1{40, 10, -2}, c2{-0.3, 0.8, 0.05}, c3{0.004, -0.006, 0.0001};
  Vec3 p(double t) const { return c0 + t * c1 + t * t * c2 + t * t * t * c3; }
  Vec3 v(double t) const { return c1 + 2 * t * c2 + 3 * t * t * c3; }
  Vec3 a(double t) const { return 2 * c2 + 6 * t * c3; }
};

IntruderMotion recordedFrom(const Cubic& c, const std::vector<double>& times) {
  IntruderMotion m;
  for (const double t : times) m.records.push_back({t, c.p(t), c.v(t)});
  return m;
}

const std::vector<double> kTimes = {0.0, 1.0, 2.5, 3.0, 7.0, 7.5, 12.0};

TEST(RecordedIntruderMotion, EqualsTheRecordsBitForBitAtTheRecordTimes) {
  const IntruderMotion m = recordedFrom(Cubic{}, kTimes);
  m.validate();
  for (const TimedState& r : m.records) {
    Vec3 p, v;
    m.stateAt(r.t_s, p, v);
    EXPECT_EQ(p, r.position_m) << "t = " << r.t_s;
    EXPECT_EQ(v, r.velocity_mps) << "t = " << r.t_s;
  }
}

TEST(RecordedIntruderMotion, ReproducesACubicBetweenRecords) {
  const Cubic c;
  const IntruderMotion m = recordedFrom(c, kTimes);
  for (double t = 0.0; t <= 12.0; t += 0.037) {
    Vec3 p, v;
    m.stateAt(t, p, v);
    EXPECT_NEAR((p - c.p(t)).norm(), 0.0, 1e-9) << "t = " << t;
    EXPECT_NEAR((v - c.v(t)).norm(), 0.0, 1e-10) << "t = " << t;
    EXPECT_NEAR((m.accelerationAt(t) - c.a(t)).norm(), 0.0, 1e-10) << "t = " << t;
  }
}

TEST(RecordedIntruderMotion, PositionAndVelocityAreContinuousAcrossRecordsWhateverTheRecords) {
  // Records that no smooth motion fits (velocities unrelated to the positions): the curve still joins up.
  IntruderMotion m;
  m.records = {{0, {0, 0, 0}, {50, 0, 0}}, {2, {90, 30, 5}, {0, 60, -3}}, {5, {40, 200, 0}, {-70, 10, 1}},
               {6, {0, 210, 2}, {-30, -30, 0}}};
  const double e = 1e-7;
  for (std::size_t k = 1; k + 1 < m.records.size(); ++k) {
    const double t = m.records[k].t_s;
    Vec3 p_before, v_before, p_after, v_after;
    m.stateAt(t - e, p_before, v_before);
    m.stateAt(t + e, p_after, v_after);
    EXPECT_NEAR((p_after - p_before).norm(), 0.0, 1e-4) << "record " << k;
    EXPECT_NEAR((v_after - v_before).norm(), 0.0, 1e-4) << "record " << k;
  }
  // And the velocity is the position's derivative everywhere.
  for (double t = 0.01; t < 6.0; t += 0.13) {
    const double h = 1e-5;
    Vec3 p0, p1, v, unused;
    m.stateAt(t - h, p0, unused);
    m.stateAt(t + h, p1, unused);
    m.stateAt(t, unused, v);
    EXPECT_NEAR(((p1 - p0) / (2 * h) - v).norm(), 0.0, 1e-4) << "t = " << t;
  }
}

TEST(RecordedIntruderMotion, GoesOnAtConstantVelocityBeforeTheFirstAndAfterTheLastRecord) {
  const IntruderMotion m = recordedFrom(Cubic{}, kTimes);
  const TimedState& first = m.records.front();
  const TimedState& last = m.records.back();
  Vec3 p, v;
  m.stateAt(-4.0, p, v);
  EXPECT_NEAR((p - (first.position_m - 4.0 * first.velocity_mps)).norm(), 0.0, 1e-12);
  EXPECT_EQ(v, first.velocity_mps);
  m.stateAt(last.t_s + 30.0, p, v);
  EXPECT_NEAR((p - (last.position_m + 30.0 * last.velocity_mps)).norm(), 0.0, 1e-9);
  EXPECT_EQ(v, last.velocity_mps);
  EXPECT_EQ(m.accelerationAt(last.t_s + 30.0), Vec3::Zero());
}

TEST(RecordedIntruderMotion, ValidateNamesTheBadRecordOrTheClosedFormFieldLeftSet) {
  const auto message = [](const IntruderMotion& m) -> std::string {
    try {
      m.validate();
    } catch (const PreconditionError& e) {
      return e.what();
    }
    return "";
  };
  IntruderMotion m = recordedFrom(Cubic{}, {0.0, 1.0, 2.0});
  m.records[2].t_s = 1.0;
  EXPECT_NE(message(m).find("records[2].t_s = 1 must be > records[1].t_s = 1"), std::string::npos) << message(m);
  m = recordedFrom(Cubic{}, {0.0, 1.0});
  m.records[1].position_m.y() = NAN;
  EXPECT_NE(message(m).find("records[1].position_m"), std::string::npos) << message(m);
  m = recordedFrom(Cubic{}, {0.0, 1.0});
  m.velocity_mps = {1, 0, 0};
  EXPECT_NE(message(m).find("velocity_mps must keep its default when records are given"), std::string::npos)
      << message(m);
  m = recordedFrom(Cubic{}, {0.0, 1.0});
  m.acceleration_knots_mps2 = {{0, 0, 1}};
  EXPECT_NE(message(m).find("acceleration_knots_mps2"), std::string::npos) << message(m);
}

}  // namespace
}  // namespace deconflict::model
