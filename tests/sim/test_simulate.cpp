// sim::simulate and its observers: episodes, limits, manoeuvre cost, the trace.
#include <deconflict/sim/simulate.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::sim {
namespace {

// The phases as a strategy reports them; kHolding is ES's holding (the generic avoiding phase, es.holding set).
using Phase = core::ReportedPhase;

// Flies straight on and reports a scripted phase per decision (the last one repeats), with an optional heading
// offset (a turn the limits must clip).
class Scripted final : public Pilot {
 public:
  explicit Scripted(std::vector<Phase> phases, double heading_offset_rad = 0.0)
      : phases_(std::move(phases)), offset_(heading_offset_rad) {}
  core::StrategyOutput decide(const core::StrategyInput& in) override {
    core::StrategyOutput out;
    const Phase p = phases_[std::min(k_++, phases_.size() - 1)];
    out.phase = p == Phase::kNominal      ? core::Phase::kNominal
                : p == Phase::kRecovering ? core::Phase::kRecovering
                                          : core::Phase::kAvoiding;
    out.es.holding = p == Phase::kHolding;
    out.heading_rad = headingOf(in.own.velocity_mps) + (p == Phase::kAvoiding ? offset_ : 0.0);
    out.elevation_rad = elevationOf(in.own.velocity_mps);
    out.speed_mps = in.own.velocity_mps.norm();
    if (p == Phase::kAvoiding) {
      out.mode = core::Mode::kHorizontal;
      out.status = k_ % 2 == 0 ? core::Status::kInfeasible : core::Status::kOk;
      out.conflict = true;
    }
    return out;
  }
  core::PlanSample plannedAt(double t_s) const noexcept override {
    return core::PlannedPath(Vec3::Zero(), Vec3(50, 0, 0), 0.0).at(t_s);
  }

 private:
  std::vector<Phase> phases_;
  double offset_;
  std::size_t k_ = 0;
};

class Rows final : public TraceSink {
 public:
  void write(const TraceRow& row) override { rows.push_back(row); }
  std::vector<TraceRow> rows;
};

Scenario straightScenario(double duration_s) {
  Scenario s;
  s.name = "straight";
  s.duration_s = duration_s;
  s.dt_s = 0.1;
  s.t_sam_s = 1.0;
  s.ownship.velocity_mps = Vec3(50, 0, 0);
  IntruderSpec b;
  b.id = "b";
  b.motion.position_m = Vec3(2000, 300, 0);  // passes 300 m to the left at t = 20 s
  b.motion.velocity_mps = Vec3(-50, 0, 0);
  s.intruders.push_back(b);
  return s;
}

std::vector<Phase> phases(std::initializer_list<std::pair<int, Phase>> runs) {
  std::vector<Phase> v;
  for (const auto& [n, p] : runs) v.insert(v.end(), static_cast<std::size_t>(n), p);
  return v;
}

TEST(EpisodeObserver, OpensAtAvoidanceAndClosesAtTheFirstNominalDecision) {
  const Scenario s = straightScenario(40.0);
  Scripted strategy(phases({{5, Phase::kNominal}, {4, Phase::kAvoiding}, {3, Phase::kHolding},
                            {6, Phase::kRecovering}, {1, Phase::kNominal}}));
  const RunResult r = simulate(s, strategy);
  ASSERT_EQ(r.metrics.episodes.size(), 1u);
  const Episode& e = r.metrics.episodes[0];
  EXPECT_EQ(e.start_s, 5.0);
  EXPECT_EQ(e.recovery_start_s, 12.0);
  EXPECT_EQ(e.end_s, 18.0);
  EXPECT_EQ(e.avoidanceDuration(), 7.0);
  EXPECT_EQ(e.recoveryDuration(), 6.0);
  EXPECT_EQ(e.mode_counts[static_cast<std::size_t>(core::Mode::kHorizontal)], 4);
  EXPECT_EQ(e.infeasible_samples, 2);
  // The window is [0, 18] s: the closest approach (300 m at 20 s) is outside it; the window's minimum is at its end.
  EXPECT_NEAR(e.t_d_min_s, 18.0, 1e-9);
  EXPECT_GT(e.d_min_m, 300.0);
  EXPECT_NEAR(r.metrics.d_min_m, 300.0, 1e-6);
  EXPECT_NEAR(r.metrics.t_d_min_s, 20.0, 1e-5);
}

TEST(EpisodeObserver, AvoidanceInterruptingRecoveryVoidsIt) {
  const Scenario s = straightScenario(30.0);
  Scripted strategy(phases({{2, Phase::kAvoiding}, {3, Phase::kRecovering}, {2, Phase::kAvoiding},
                            {2, Phase::kRecovering}, {1, Phase::kNominal}}));
  const RunResult r = simulate(s, strategy);
  ASSERT_EQ(r.metrics.episodes.size(), 1u);
  EXPECT_EQ(r.metrics.episodes[0].start_s, 0.0);
  EXPECT_EQ(r.metrics.episodes[0].recovery_start_s, 7.0);  // the second recovery
  EXPECT_EQ(r.metrics.episodes[0].end_s, 9.0);
}

TEST(EpisodeObserver, AnEpisodeStillOpenAtTheEndKeepsItsWindowToTheEnd) {
  const Scenario s = straightScenario(30.0);
  Scripted strategy(phases({{3, Phase::kNominal}, {1, Phase::kAvoiding}}));
  const RunResult r = simulate(s, strategy);
  ASSERT_EQ(r.metrics.episodes.size(), 1u);
  EXPECT_FALSE(r.metrics.episodes[0].completed());
  EXPECT_EQ(r.metrics.episodes[0].recovery_start_s, -1.0);
  EXPECT_EQ(r.metrics.episodes[0].avoidanceDuration(), -1.0);
  EXPECT_NEAR(r.metrics.episodes[0].d_min_m, r.metrics.d_min_m, 1e-9);  // the whole run is its window
}

TEST(EpisodeObserver, TheNextWindowStartsWhereTheLastEpisodeEnded) {
  const Scenario s = straightScenario(40.0);
  // Episode 1: 2-4 s; episode 2: 22-24 s, after the closest approach at 20 s, which lies in episode 2's window.
  Scripted strategy(phases({{2, Phase::kNominal}, {2, Phase::kAvoiding}, {18, Phase::kNominal},
                            {2, Phase::kAvoiding}, {1, Phase::kNominal}}));
  const RunResult r = simulate(s, strategy);
  ASSERT_EQ(r.metrics.episodes.size(), 2u);
  EXPECT_EQ(r.metrics.episodes[0].end_s, 4.0);
  EXPECT_NEAR(r.metrics.episodes[0].t_d_min_s, 4.0, 1e-9);
  EXPECT_EQ(r.metrics.episodes[1].start_s, 22.0);
  EXPECT_NEAR(r.metrics.episodes[1].d_min_m, 300.0, 1e-6);
  EXPECT_NEAR(r.metrics.episodes[1].t_d_min_s, 20.0, 1e-5);
}

TEST(LimitsObserver, AHugeRequestedTurnIsClippedAndStillWithinLimits) {
  const Scenario s = straightScenario(10.0);
  Scripted strategy(phases({{1, Phase::kAvoiding}}), 2.5);  // asks for 143 deg in one sample
  const RunResult r = simulate(s, strategy);
  EXPECT_NEAR(r.metrics.turn_rate_requested_max_rad_s, 2.5, 0.2);
  EXPECT_NEAR(r.metrics.turn_rate_applied_max_rad_s, s.limits.turn_rate_max_rad_s, 1e-12);
  EXPECT_LE(r.metrics.turn_rate_flown_max_rad_s, s.limits.turn_rate_max_rad_s + 1e-9);
  EXPECT_TRUE(r.metrics.commands_within_limits);
  EXPECT_EQ(r.metrics.decisions, 10);
}

TEST(CostObserver, CountsTimeOffPlanFirstAlertAndPathDeviation) {
  const Scenario s = straightScenario(20.0);
  Scripted strategy(phases({{3, Phase::kNominal}, {4, Phase::kAvoiding}, {1, Phase::kNominal}}), 0.3);
  const RunResult r = simulate(s, strategy);
  const FlightCost& c = r.metrics.cost;
  EXPECT_EQ(c.first_alert_s, 3.0);
  EXPECT_EQ(c.time_off_plan_s, 4.0);
  EXPECT_EQ(c.mode_counts[static_cast<std::size_t>(core::Mode::kHorizontal)], 4);
  EXPECT_GT(c.max_path_deviation_m, 50.0);   // it turned off the straight plan and never came back
  EXPECT_GT(c.extra_distance_m, 1.0);        // and lags behind it
  // The offset from the plan's path ignores the lag: it is the sideways part of the deviation.
  EXPECT_GT(c.max_plan_offset_m, 50.0);
  EXPECT_LE(c.max_plan_offset_m, c.max_path_deviation_m + 1e-9);
  EXPECT_GT(c.turn_effort_deg, 0.0);
  EXPECT_EQ(c.elevation_effort_deg_s, 0.0);  // level throughout
}

TEST(Simulate, TraceHasEveryNodeOwnshipFirst) {
  const Scenario s = straightScenario(5.0);
  Scripted strategy(phases({{1, Phase::kNominal}}));
  Rows sink;
  simulate(s, strategy, &sink);
  ASSERT_EQ(sink.rows.size(), 2u * 51u);  // 5 s at 0.1 s, 2 UAVs
  EXPECT_EQ(sink.rows[0].uav, 0);
  EXPECT_EQ(sink.rows[1].uav, 1);
  EXPECT_EQ(sink.rows.back().t_s, 5.0);
  EXPECT_NEAR(sink.rows[1].distance_m, std::hypot(2000.0, 300.0), 1e-9);
  // Under the sweep's policy only the samples are traced.
  Rows coarse;
  Scripted again(phases({{1, Phase::kNominal}}));
  simulate(s, again, &coarse, IntegrationPolicy::perSample(1.0, s.limits));
  EXPECT_EQ(coarse.rows.size(), 2u * 6u);
}

TEST(Simulate, RejectsAnInvalidScenarioBeforeFlying) {
  Scenario s = straightScenario(10.0);
  s.dt_s = 0.3;  // does not divide t_sam
  Scripted strategy(phases({{1, Phase::kNominal}}));
  EXPECT_THROW(simulate(s, strategy), PreconditionError);
}

// ---- separation against a volume ----

TEST(VolumeObserver, CylinderCountsTheLossAndItsRatioBetweenSamplesInContinuousTime) {
  // Passing 300 m abeam and 40 m above at t = 20.25 s (between two samples of the sweep's policy): the cylinder's
  // least ratio is max(300 / dthr, 40 / zthr) there, found on the chord between the samples.
  Scenario s = straightScenario(40.0);
  s.intruders[0].motion.position_m = Vec3(2025, 300, 40);
  s.guidance.avoidance.r_safe_m = 556.0;
  Scripted pilot({Phase::kNominal});
  s.well_clear = core::WellClearVolume::cylinder(350, 50);
  for (const IntegrationPolicy& policy : {s.fixedStepPolicy(), IntegrationPolicy::perSample(1.0, s.limits)}) {
    const RunMetrics m = simulate(s, pilot, nullptr, policy).metrics;
    EXPECT_EQ(m.volume, core::VolumeKind::kCylinder);
    EXPECT_NEAR(m.well_clear_ratio, 300.0 / 350.0, 1e-9);  // > 40 / 50
    EXPECT_NEAR(m.t_well_clear_ratio_s, 20.25, 1e-9);
    EXPECT_TRUE(m.loss_of_separation);
    ASSERT_EQ(m.intruder_loss.size(), 1u);
    EXPECT_EQ(m.intruder_loss[0], 1);
    EXPECT_NEAR(m.d_min_m, std::hypot(300.0, 40.0), 1e-6);  // the distance is still reported as it is
  }
  s.well_clear = core::WellClearVolume::cylinder(250, 50);
  for (const IntegrationPolicy& policy : {s.fixedStepPolicy(), IntegrationPolicy::perSample(1.0, s.limits)}) {
    const RunMetrics m = simulate(s, pilot, nullptr, policy).metrics;
    EXPECT_NEAR(m.well_clear_ratio, 1.2, 1e-9);  // 300 / 250, at the horizontal closest approach
    EXPECT_NEAR(m.t_well_clear_ratio_s, 20.25, 1e-9);
    EXPECT_FALSE(m.loss_of_separation);  // though d_min = 302.6 m is well inside the 556 m sphere
    EXPECT_EQ(m.intruder_loss[0], 0);
  }
  s.well_clear = core::WellClearVolume{};  // the sphere: r_safe's, d_min's figures
  const RunMetrics m = simulate(s, pilot, nullptr, IntegrationPolicy::perSample(1.0, s.limits)).metrics;
  EXPECT_TRUE(m.loss_of_separation);
  EXPECT_EQ(m.well_clear_ratio, m.d_min_m / 556.0);
  EXPECT_EQ(m.t_well_clear_ratio_s, m.t_d_min_s);
}

TEST(VolumeObserver, FiveHundredFeetAboveIsWellClearOfDo365AndNotAnNmac) {
  Scenario s = straightScenario(40.0);
  s.intruders[0].motion.position_m = Vec3(2025, 0, 500 * 0.3048);
  s.guidance.avoidance.r_safe_m = 556.0;
  Scripted pilot({Phase::kNominal});
  RunMetrics m = simulate(s, pilot).metrics;
  EXPECT_TRUE(m.loss_of_separation);  // the sphere
  s.well_clear = core::WellClearVolume::do365();
  m = simulate(s, pilot).metrics;
  EXPECT_FALSE(m.loss_of_separation);
  EXPECT_NEAR(m.well_clear_ratio, 500.0 / 450.0, 1e-9);
  EXPECT_FALSE(m.nmac);
  EXPECT_NEAR(m.nmac_ratio, 5.0, 1e-9);  // 500 ft over the NMAC's 100 ft
  // 400 ft above: a loss of DO-365's well clear; 20 m above and straight over: an NMAC too.
  s.intruders[0].motion.position_m = Vec3(2025, 0, 400 * 0.3048);
  EXPECT_TRUE(simulate(s, pilot).metrics.loss_of_separation);
  s.intruders[0].motion.position_m = Vec3(2025, 100, 20);
  m = simulate(s, pilot).metrics;
  EXPECT_TRUE(m.nmac);
  EXPECT_NEAR(m.nmac_ratio, 100.0 / 152.4, 1e-9);
}

TEST(VolumeObserver, RejectsAnNmacThatIsNotACylinder) {
  Scenario s = straightScenario(10.0);
  s.nmac = core::WellClearVolume::do365();
  Scripted pilot({Phase::kNominal});
  EXPECT_THROW(simulate(s, pilot), PreconditionError);
}

// ---- the alert monitor ----

TEST(AlertObserver, HeadOnRisesThroughTheLevelsAtTheHandComputedSamples) {
  // Co-altitude head-on 10 km apart closing at 100 m/s. DO-365's volume is entered when tau_mod reaches 35 s, at
  // r* = (3500 + sqrt(3500^2 + 4 DMOD^2)) / 2 = 3884.6 m, so the entry is 61.15 - t seconds ahead at time t: raw
  // level 2 (and 1: co-altitude, the preventive volume too) from t = 7, 3 from t = 37; two of four raises the output
  // one sample later. Whatever the pilot: it flies straight on and says nothing.
  Scenario s = straightScenario(60.0);
  s.intruders[0].motion.position_m = Vec3(10000, 0, 0);
  Scripted pilot({Phase::kNominal});
  Rows rows;
  const RunResult r = simulate(s, pilot, &rows);
  EXPECT_EQ(r.metrics.first_alert_level_s, (std::array<double, 3>{8.0, 8.0, 38.0}));
  for (const TraceRow& row : rows.rows) {
    if (row.uav != 0 || std::abs(row.t_s - std::round(row.t_s)) > 1e-9) continue;
    const int expected = row.t_s >= 38.0 ? 3 : row.t_s >= 8.0 ? 2 : 0;
    // After the closest approach (t = 50 s) the levels fall once the window and the persistence let them.
    if (row.t_s < 50.0) {
      EXPECT_EQ(row.alert_level, expected) << "t " << row.t_s;
    }
  }
  // The intruder's own rows carry its level.
  const auto it = std::find_if(rows.rows.begin(), rows.rows.end(), [](const TraceRow& x) { return x.uav == 1 && x.t_s >= 40.0; });
  ASSERT_NE(it, rows.rows.end());
  EXPECT_EQ(it->alert_level, 3);
}

TEST(AlertObserver, ALevelNeverReachedIsMinusOne) {
  // 300 m abeam at the same altitude: within DMOD, so DO-365 alerts; 1000 m above it, nothing (700 ft preventive).
  Scenario s = straightScenario(40.0);
  s.intruders[0].motion.position_m = Vec3(2000, 300, 1000);
  Scripted pilot({Phase::kNominal});
  EXPECT_EQ(simulate(s, pilot).metrics.first_alert_level_s, (std::array<double, 3>{-1.0, -1.0, -1.0}));
}

TEST(AlertObserver, AnUnreportedIntruderIsNotTrafficAndItsWindowWaits) {
  // Head-on 100 m/s closure, 3 km apart: raw level 3 (DO-365's volume entered within the warning's 25 s) whenever
  // shown. Shown at t = 0 and 1, hidden at 2 and 3 (within the 5 s hysteresis), shown at 4: two of four raise the
  // output at t = 0 (a fresh window takes its first value as it is) and keep it when the intruder is back; while
  // hidden there is no alert and the window neither advances nor takes zeros.
  AlertObserver monitor(core::AlertingParams::do365b(), 1);
  const auto decide = [&](double t, bool shown) {
    const core::IntruderState intruder{.position_m = Vec3(3000.0 - 50.0 * t, 0, 0), .velocity_mps = Vec3(-50, 0, 0),
                                       .id = 0};
    core::StrategyInput input;
    input.t_s = t;
    input.own = {.position_m = Vec3(50.0 * t, 0, 0), .velocity_mps = Vec3(50, 0, 0)};
    if (shown) input.intruders = std::span<const core::IntruderState>(&intruder, 1);
    monitor.onDecision(DecisionView{.node = nullptr, .input = &input, .sensor = nullptr});
    return std::pair{monitor.level(), monitor.intruderLevel(0)};
  };
  EXPECT_EQ(decide(0.0, true), std::pair(3, 3));
  EXPECT_EQ(decide(1.0, true), std::pair(3, 3));
  EXPECT_EQ(decide(2.0, false), std::pair(0, 0));
  EXPECT_EQ(decide(3.0, false), std::pair(0, 0));
  EXPECT_EQ(decide(4.0, true), std::pair(3, 3));
  EXPECT_EQ(monitor.firstAtLevel(), (std::array<double, 3>{0.0, 0.0, 0.0}));
}

}  // namespace
}  // namespace deconflict::sim
