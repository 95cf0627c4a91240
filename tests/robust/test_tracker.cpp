// Intruder tracking: convergence per motion model with exact reports, track bookkeeping, noise, bad input.
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/model/intruder_motion.hpp>
#include <deconflict/robust/tracker.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace deconflict::robust {
namespace {

core::IntruderState report(const model::IntruderMotion& m, double t, int id) {
  core::IntruderState s;
  m.stateAt(t, s.position_m, s.velocity_mps);
  s.id = id;
  return s;
}

model::IntruderMotion turning(double rate_rad_s) {
  model::IntruderMotion m;
  m.position_m = Vec3(2000.0, 500.0, 100.0);
  m.velocity_mps = Vec3(-60.0, 10.0, 2.0);
  m.heading_rate_rad_s = rate_rad_s;
  return m;
}

// The test: with exact sensing a constant-turn intruder's turn rate is known to 1e-6 rad/s after two
// samples, over many random turns, speeds and climbs.
TEST(Tracker, ConstantTurnRateExactAfterTwoSamples) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> rate(-0.15, 0.15), speed(20.0, 150.0), heading(-kPi, kPi), climb(-8.0, 8.0);
  for (int trial = 0; trial < 2000; ++trial) {
    model::IntruderMotion m;
    m.position_m = Vec3(1000.0, -300.0, 50.0);
    m.velocity_mps = velocityFrom(speed(rng), heading(rng), 0.0);
    m.velocity_mps.z() = climb(rng);
    m.heading_rate_rad_s = rate(rng);
    Tracker tracker({}, 4);
    const double t0 = 3.0 * trial;
    tracker.update(t0, std::vector{report(m, t0, 7)});
    tracker.update(t0 + 1.0, std::vector{report(m, t0 + 1.0, 7)});
    const MotionEstimate* e = tracker.find(7);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->reports, 2);
    EXPECT_NEAR(e->turn_rate_rad_s, m.heading_rate_rad_s, 1e-6) << "trial " << trial;
    EXPECT_NEAR(e->climb_rate_mps, m.velocity_mps.z(), 1e-9);
  }
}

TEST(Tracker, ConstantTurnIsTheModelAfterThreeSamplesAndPredictsTheHelix) {
  const model::IntruderMotion m = turning(degToRad(5.0));
  Tracker tracker({}, 2);
  for (int k = 0; k < 5; ++k) tracker.update(k, std::vector{report(m, k, 0)});
  const MotionEstimate& e = tracker.estimates()[0];
  EXPECT_GT(e.weight[static_cast<std::size_t>(MotionModel::kConstantTurn)], 0.99);
  // The CT prediction 40 s ahead is the truth (the helix is exact in both).
  for (double s : {1.0, 10.0, 40.0}) {
    Vec3 p, v, pt, vt;
    predictState(e, MotionModel::kConstantTurn, s, p, v);
    m.stateAt(4.0 + s, pt, vt);
    EXPECT_LT((p - pt).norm(), 1e-6) << s;
    EXPECT_LT((v - vt).norm(), 1e-8) << s;
  }
}

TEST(Tracker, ConstantAccelerationIsTheModelAndItsAccelerationIsExact) {
  model::IntruderMotion m;
  m.position_m = Vec3(-1500.0, 800.0, 0.0);
  m.velocity_mps = Vec3(40.0, -20.0, 1.0);
  m.acceleration_knots_mps2 = {Vec3(0.6, 0.3, 0.05)};  // one knot: a constant acceleration
  Tracker tracker({}, 2);
  for (int k = 0; k < 5; ++k) tracker.update(k, std::vector{report(m, k, 3)});
  const MotionEstimate& e = tracker.estimates()[0];
  EXPECT_GT(e.weight[static_cast<std::size_t>(MotionModel::kConstantAcceleration)], 0.99);
  EXPECT_LT((e.acceleration_mps2 - Vec3(0.6, 0.3, 0.05)).norm(), 1e-9);
  Vec3 p, v, pt, vt;
  m.stateAt(4.0, pt, vt);
  EXPECT_LT((e.position_m - pt).norm(), 1e-6);
  EXPECT_LT((e.ca_velocity_mps - vt).norm(), 1e-9);
  // The prediction fades the acceleration (Singer): at s the velocity change is a0 tau (1 - exp(-s / tau)).
  predictState(e, MotionModel::kConstantAcceleration, 30.0, p, v);
  const double tau = e.acceleration_persistence_s;
  EXPECT_LT((v - (vt + Vec3(0.6, 0.3, 0.05) * tau * (1.0 - std::exp(-30.0 / tau)))).norm(), 1e-9);
}

TEST(Tracker, StraightIntruderIsStraightWhateverTheModel) {
  model::IntruderMotion m;
  m.position_m = Vec3(3000.0, 0.0, 0.0);
  m.velocity_mps = Vec3(-70.0, 5.0, 0.0);
  Tracker tracker({}, 1);
  for (int k = 0; k < 5; ++k) tracker.update(k, std::vector{report(m, k, 1)});
  const MotionEstimate& e = tracker.estimates()[0];
  EXPECT_GT(e.weight[static_cast<std::size_t>(MotionModel::kConstantVelocity)], 0.5);  // the simplest wins ties
  EXPECT_NEAR(e.turn_rate_rad_s, 0.0, 1e-12);
  EXPECT_LT(e.acceleration_mps2.norm(), 1e-12);
  for (std::size_t k = 0; k < kMotionModels; ++k) {
    Vec3 p, v, pt, vt;
    predictState(e, static_cast<MotionModel>(k), 25.0, p, v);
    m.stateAt(29.0, pt, vt);
    EXPECT_LT((p - pt).norm(), 1e-6) << k;
  }
}

TEST(Tracker, OneReportIsConstantVelocity) {
  Tracker tracker({}, 1);
  tracker.update(0.0, std::vector{report(turning(0.1), 0.0, 5)});
  const MotionEstimate& e = tracker.estimates()[0];
  EXPECT_EQ(e.reports, 1);
  EXPECT_EQ(e.weight[0], 1.0);
  EXPECT_EQ(e.weight[1], 0.0);
  EXPECT_EQ(e.weight[2], 0.0);
}

TEST(Tracker, TracksAreKeyedByIdStartLateAndDropAfterSilence) {
  TrackerParams p;
  p.drop_after_s = 3.0;
  Tracker tracker(p, 3);
  const model::IntruderMotion a = turning(0.02), b = turning(-0.05), c = turning(0.0);
  tracker.update(0.0, std::vector{report(a, 0.0, 10)});
  tracker.update(1.0, std::vector{report(a, 1.0, 10), report(b, 1.0, 20)});  // b appears late
  ASSERT_EQ(tracker.estimates().size(), 2u);
  EXPECT_EQ(tracker.estimates()[0].id, 10);
  EXPECT_EQ(tracker.estimates()[1].id, 20);
  EXPECT_EQ(tracker.find(20)->reports, 1);
  // a goes silent; its track survives the gap while shorter than drop_after_s.
  tracker.update(2.0, std::vector{report(b, 2.0, 20)});
  tracker.update(3.5, std::vector{report(b, 3.5, 20), report(c, 3.5, 30)});
  ASSERT_NE(tracker.find(10), nullptr);
  EXPECT_EQ(tracker.find(10)->t_s, 1.0);
  tracker.update(4.5, std::vector{report(b, 4.5, 20)});  // 3.5 s after a's last report: dropped
  EXPECT_EQ(tracker.find(10), nullptr);
  ASSERT_NE(tracker.find(20), nullptr);
  EXPECT_EQ(tracker.find(20)->reports, 4);
  EXPECT_NEAR(tracker.find(20)->turn_rate_rad_s, -0.05, 1e-9);  // uneven report times are fine
  // a comes back: a new track.
  tracker.update(5.0, std::vector{report(a, 5.0, 10)});
  EXPECT_EQ(tracker.find(10)->reports, 1);
}

TEST(Tracker, NoisyReportsGiveBoundedEstimatesAndHonestSigmas) {
  // adsb-good-like noise: 15 m, 1.5 m/s. A 3 deg/s turn: the filter's turn rate stays within a few sigma, and the
  // estimate's own sigmas are positive and below the first report's (the filter's steady state, set by its process
  // noise, is reached within a few reports; the NEES tests check it is the right one).
  TrackerParams p;
  p.position_sigma_m = 15.0;
  p.velocity_sigma_mps = 1.5;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> pn(0.0, 15.0), vn(0.0, 1.5);
  const model::IntruderMotion m = turning(degToRad(3.0));
  double worst_rate = 0.0, worst_position = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    Tracker tracker(p, 1);
    double sigma_two = 0.0;
    for (int k = 0; k < 8; ++k) {
      core::IntruderState s = report(m, k, 0);
      s.position_m += Vec3(pn(rng), pn(rng), pn(rng));
      s.velocity_mps += Vec3(vn(rng), vn(rng), vn(rng));
      tracker.update(100.0 * trial + k, std::vector{s});
      if (k == 0) sigma_two = tracker.estimates()[0].velocity_sigma_mps;
    }
    const MotionEstimate& e = tracker.estimates()[0];
    EXPECT_GT(e.position_sigma_m, 0.0);
    EXPECT_LT(e.velocity_sigma_mps, sigma_two);
    EXPECT_GT(e.acceleration_sigma_mps2, 0.0);
    Vec3 pt, vt;
    m.stateAt(7.0, pt, vt);
    worst_rate = std::max(worst_rate, std::abs(e.turn_rate_rad_s - degToRad(3.0)));
    worst_position = std::max(worst_position, (e.position_m - pt).norm());
    for (double w : e.weight) EXPECT_TRUE(std::isfinite(w));
  }
  EXPECT_LT(worst_rate, degToRad(6.0));   // never wild: a 1.5 m/s velocity noise over a 4-s window
  EXPECT_LT(worst_position, 5 * 15.0 * std::sqrt(3.0));
}

// Feeds the same noisy reports of a turning intruder to `tracker`, each stating `stated_p` / `stated_v` (NaN: not
// stated), and returns the final estimate.
MotionEstimate noisyTrack(Tracker& tracker, double stated_p, double stated_v, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> pn(0.0, 15.0), vn(0.0, 1.5);
  const model::IntruderMotion m = turning(degToRad(3.0));
  for (int k = 0; k < 8; ++k) {
    core::IntruderState s = report(m, k, 0);
    s.position_m += Vec3(pn(rng), pn(rng), pn(rng));
    s.velocity_mps += Vec3(vn(rng), vn(rng), vn(rng));
    s.position_sigma_h_m = stated_p;
    s.position_sigma_v_m = stated_p;
    s.velocity_sigma_h_mps = stated_v;
    s.velocity_sigma_v_mps = stated_v;
    tracker.update(k, std::vector{s});
  }
  return tracker.estimates()[0];
}

// A report that states its accuracy is weighed by it instead of the nominal: the same reports stating 15 m and
// 1.5 m/s to a tracker whose nominal is something else give the estimate of a tracker whose nominal is 15 m and
// 1.5 m/s; the navigation sigma adds in quadrature to what is stated; a report stating nothing keeps the nominal.
TEST(Tracker, StatedReportAccuracyReplacesTheNominal) {
  TrackerParams nominal;
  nominal.position_sigma_m = 15.0;
  nominal.velocity_sigma_mps = 1.5;
  TrackerParams other;
  other.position_sigma_m = 80.0;
  other.velocity_sigma_mps = 6.0;
  TrackerParams with_nav = other;
  with_nav.nav_position_sigma_m = 9.0;
  with_nav.nav_velocity_sigma_mps = 0.8;
  TrackerParams nominal_nav;  // a nominal includes the navigation part (EsRobustParams::fromContext)
  nominal_nav.position_sigma_m = std::hypot(15.0, 9.0);
  nominal_nav.velocity_sigma_mps = std::hypot(1.5, 0.8);
  nominal_nav.nav_position_sigma_m = 9.0;
  nominal_nav.nav_velocity_sigma_mps = 0.8;
  const double nan = std::nan("");
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    Tracker a(nominal, 1), b(other, 1), c(other, 1), d(with_nav, 1), e(nominal_nav, 1);
    const MotionEstimate ref = noisyTrack(a, nan, nan, seed);
    const MotionEstimate stated = noisyTrack(b, 15.0, 1.5, seed);
    const MotionEstimate silent = noisyTrack(c, nan, nan, seed);
    const MotionEstimate nav = noisyTrack(d, 15.0, 1.5, seed);
    const MotionEstimate nav_ref = noisyTrack(e, nan, nan, seed);
    for (const auto& [x, y] : {std::pair{&stated, &ref}, std::pair{&nav, &nav_ref}}) {
      EXPECT_NEAR((x->position_m - y->position_m).norm(), 0.0, 1e-9) << "seed " << seed;
      EXPECT_NEAR(x->turn_rate_rad_s, y->turn_rate_rad_s, 1e-12);
      EXPECT_NEAR(x->position_sigma_m, y->position_sigma_m, 1e-9);
      EXPECT_NEAR(x->velocity_sigma_mps, y->velocity_sigma_mps, 1e-9);
      EXPECT_NEAR(x->acceleration_sigma_mps2, y->acceleration_sigma_mps2, 1e-9);
      for (std::size_t k = 0; k < kMotionModels; ++k) EXPECT_NEAR(x->weight[k], y->weight[k], 1e-9);
    }
    // Stating nothing leaves the nominal 80 m / 6 m/s: a wider estimate than the stated 15 m / 1.5 m/s (by less
    // than the reports' ratio of 4: the filter's process noise is the same in both).
    EXPECT_GT(silent.velocity_sigma_mps, 2.0 * stated.velocity_sigma_mps);
  }
}

// Each report weighs by its own figure: a window whose newest report states a tenth of the others' sigma follows
// that report more closely than one where all state the same.
TEST(Tracker, AnAccurateReportCountsMore) {
  const model::IntruderMotion m = turning(0.0);
  double closer = 0.0, total = 0.0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    Tracker even({}, 1), sharp({}, 1);
    for (int k = 0; k < 5; ++k) {
      core::IntruderState s = report(m, k, 0);
      const double sp = k == 4 ? 3.0 : 30.0;
      s.position_m += sp * Vec3(n(rng), n(rng), n(rng));
      s.velocity_mps += 3.0 * Vec3(n(rng), n(rng), n(rng));
      s.position_sigma_h_m = s.position_sigma_v_m = 30.0;
      s.velocity_sigma_h_mps = s.velocity_sigma_v_mps = 3.0;
      even.update(k, std::vector{s});
      s.position_sigma_h_m = s.position_sigma_v_m = sp;
      sharp.update(k, std::vector{s});
    }
    Vec3 pt, vt;
    m.stateAt(4.0, pt, vt);
    const double e_even = (even.estimates()[0].position_m - pt).norm();
    const double e_sharp = (sharp.estimates()[0].position_m - pt).norm();
    closer += e_sharp < e_even ? 1.0 : 0.0;
    total += 1.0;
    EXPECT_LT(sharp.estimates()[0].position_sigma_m, even.estimates()[0].position_sigma_m);
  }
  EXPECT_GT(closer / total, 0.8);
}

// Reports whose position errors drift (a Gauss-Markov error, tau = 60 s, over 1-s updates): averaging five of them
// barely shrinks the error. The estimate's position sigma is honest when the tracker counts the correlation (the
// mean squared normalised error per axis is about 1, within the chi-square band of 3 x 2000 draws) and
// overconfident when it takes the reports as independent (about 4: five nearly equal errors averaged as if
// independent).
TEST(Tracker, CorrelatedPositionErrorsKeepThePositionSigmaHonest) {
  const model::IntruderMotion m = turning(0.0);
  const double sigma = 12.0, tau = 60.0;
  auto meanNormalisedSquare = [&](double correlation_s) {
    TrackerParams p;
    p.position_sigma_m = sigma;
    p.velocity_sigma_mps = 0.5;
    p.position_correlation_s = correlation_s;
    double sum = 0.0;
    int n = 0;
    for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> z(0.0, 1.0);
      Tracker tracker(p, 1);
      const double phi = std::exp(-1.0 / tau);
      Vec3 err(z(rng), z(rng), z(rng));
      for (int k = 0; k < 5; ++k) {
        if (k > 0) err = phi * err + std::sqrt(1.0 - phi * phi) * Vec3(z(rng), z(rng), z(rng));
        core::IntruderState s = report(m, k, 0);
        s.position_m += sigma * err;
        s.velocity_mps += 0.5 * Vec3(z(rng), z(rng), z(rng));
        tracker.update(k, std::vector{s});
      }
      const MotionEstimate& e = tracker.estimates()[0];
      Vec3 pt, vt;
      m.stateAt(4.0, pt, vt);
      const Vec3 d = (e.position_m - pt) / e.position_sigma_m;
      sum += d.squaredNorm();
      n += 3;
    }
    return sum / n;
  };
  const double honest = meanNormalisedSquare(tau);
  EXPECT_GT(honest, 0.9);
  EXPECT_LT(honest, 1.1);
  EXPECT_GT(meanNormalisedSquare(0.0), 3.0);
}

// Noisy reports of a turning intruder, each describing t = k (stating 15 m and 1.5 m/s), for the filter's tests.
core::IntruderState noisyReport(const model::IntruderMotion& m, int k, std::mt19937_64& rng) {
  std::normal_distribution<double> pn(0.0, 15.0), vn(0.0, 1.5);
  core::IntruderState s = report(m, k, 0);
  s.position_m += Vec3(pn(rng), pn(rng), pn(rng));
  s.velocity_mps += Vec3(vn(rng), vn(rng), vn(rng));
  s.time_s = k;
  s.position_sigma_h_m = s.position_sigma_v_m = 15.0;
  s.velocity_sigma_h_mps = s.velocity_sigma_v_mps = 1.5;
  return s;
}

void expectSameEstimate(const MotionEstimate& a, const MotionEstimate& b, std::uint64_t seed) {
  EXPECT_NEAR((a.position_m - b.position_m).norm(), 0.0, 1e-9) << "seed " << seed;
  EXPECT_NEAR((a.velocity_mps - b.velocity_mps).norm(), 0.0, 1e-9) << "seed " << seed;
  EXPECT_NEAR(a.turn_rate_rad_s, b.turn_rate_rad_s, 1e-12) << "seed " << seed;
  EXPECT_NEAR(a.position_sigma_m, b.position_sigma_m, 1e-9) << "seed " << seed;
  for (std::size_t k = 0; k < kMotionModels; ++k) EXPECT_NEAR(a.weight[k], b.weight[k], 1e-12) << "seed " << seed;
  EXPECT_EQ(a.reports, b.reports);
}

// A report that arrives after a newer one is filtered at the time it describes: the filter re-runs from its state
// before that time, and the estimate is the one of the reports received in order (200 seeds).
TEST(Tracker, AnOutOfOrderReportIsFilteredAtTheTimeItDescribes) {
  const model::IntruderMotion m = turning(degToRad(3.0));
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<core::IntruderState> r;
    for (int k = 0; k < 8; ++k) r.push_back(noisyReport(m, k, rng));
    Tracker in_order(TrackerParams{}, 1), late(TrackerParams{}, 1);
    for (int k = 0; k < 8; ++k) in_order.update(k + 0.25, std::vector{r[static_cast<std::size_t>(k)]});
    for (int k = 0; k < 8; ++k) {
      if (k == 4) continue;  // report 4 comes after report 5
      late.update(k + 0.25, std::vector{r[static_cast<std::size_t>(k)]});
      if (k == 5) late.update(5.5, std::vector{r[4]});
    }
    ASSERT_TRUE(late.estimates()[0].filtered);
    expectSameEstimate(late.estimates()[0], in_order.estimates()[0], seed);
  }
}

// A report older than max_age_s at its update is stale: it adds nothing (its track stays alive); a report older
// than every report held cannot be placed and adds nothing either.
TEST(Tracker, StaleReportsAddNothing) {
  const model::IntruderMotion m = turning(degToRad(2.0));
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<core::IntruderState> r;
    for (int k = 0; k < 20; ++k) r.push_back(noisyReport(m, k, rng));
    TrackerParams p;
    p.window = 3;
    Tracker clean(p, 1), stale(p, 1);
    for (int k = 10; k < 16; ++k) {
      clean.update(k, std::vector{r[static_cast<std::size_t>(k)]});
      stale.update(k, std::vector{r[static_cast<std::size_t>(k)]});
    }
    core::IntruderState old = r[2];  // 14 s old at t = 16 (max_age_s = 6)
    old.time_s = 2.0;
    stale.update(16.0, std::vector{old});
    clean.update(16.0, std::vector<core::IntruderState>{});
    ASSERT_NE(stale.find(0), nullptr);
    expectSameEstimate(*stale.find(0), *clean.find(0), seed);
    core::IntruderState older = r[11];  // older than the 3 held (13, 14, 15), within max_age_s
    stale.update(16.5, std::vector{older});
    clean.update(16.5, std::vector<core::IntruderState>{});
    expectSameEstimate(*stale.find(0), *clean.find(0), seed);
  }
}

TEST(Tracker, BadInputThrowsNamingIt) {
  Tracker tracker({}, 1);
  core::IntruderState s;
  s.id = 1;
  s.velocity_mps = Vec3(50, 0, 0);
  tracker.update(1.0, std::vector{s});
  auto message = [&](double t, std::vector<core::IntruderState> r) {
    try {
      tracker.update(t, r);
    } catch (const PreconditionError& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message(1.0, {s}).find("must be after the previous update"), std::string::npos);
  EXPECT_NE(message(0.5, {s}).find("must be after the previous update"), std::string::npos);
  core::IntruderState bad = s;
  bad.position_m.x() = std::nan("");
  EXPECT_NE(message(2.0, {bad}).find("position_m"), std::string::npos);
  core::IntruderState anonymous = s;
  anonymous.id = -1;
  EXPECT_NE(message(3.0, {anonymous}).find("id = -1"), std::string::npos);
  EXPECT_NE(message(4.0, {s, s}).find("reported twice"), std::string::npos);
  core::IntruderState other = s;
  other.id = 2;
  EXPECT_NE(message(5.0, {s, other}).find("more than 1 tracks"), std::string::npos);
  core::IntruderState negative = s;
  negative.velocity_sigma_v_mps = -1.0;
  EXPECT_EQ(message(6.0, {negative}),
            "Tracker::update: reports[0].velocity_sigma_v_mps = -1 must be NaN (not stated) or finite and >= 0");
  TrackerParams p;
  p.window = 1;
  EXPECT_THROW(Tracker(p, 1), PreconditionError);
  EXPECT_THROW(Tracker({}, 0), PreconditionError);
}

}  // namespace
}  // namespace deconflict::robust
