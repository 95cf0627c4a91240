// The tracker's late-report path (include/deconflict/robust/tracker.hpp, "Report times"; docs/robust.md section
// 2.2, "Reports at their own time"): a report older than the track's newest, put in its place in the history, gives
// the estimate the same reports give delivered in time order. The reference is a second tracker fed the reports the
// first one kept, each at the time it describes, then asked at the first one's update time; over seeded random
// streams (delays, drops, held reports, exact and noisy reports mixed, rings full and not) and one stream per defect
// found in the path (each fails on main at dda1082).
#include <deconflict/model/intruder_motion.hpp>
#include <deconflict/robust/tracker.hpp>

#include "noisy_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace deconflict::robust {
namespace {

constexpr int kId = 7;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Every number of an estimate, in one list.
std::vector<double> flatten(const MotionEstimate& e) {
  std::vector<double> x{static_cast<double>(e.id), e.t_s, e.age_s, static_cast<double>(e.reports),
                        e.turn_rate_rad_s, e.horizontal_speed_mps, e.heading_rad, e.climb_rate_mps,
                        e.acceleration_persistence_s, e.position_sigma_m, e.velocity_sigma_mps,
                        e.acceleration_sigma_mps2, e.filtered ? 1.0 : 0.0, e.turn_rate_sigma_rad_s, e.tracked_s};
  for (const Vec3* v : {&e.position_m, &e.velocity_mps, &e.ct_offset_m, &e.ca_offset_m, &e.ca_velocity_mps,
                        &e.acceleration_mps2}) {
    x.insert(x.end(), {v->x(), v->y(), v->z()});
  }
  x.insert(x.end(), e.weight.begin(), e.weight.end());
  for (const auto& model : e.spread)
    for (const MotionEstimate::Spread& s : model) x.insert(x.end(), {s.pp, s.pv, s.vv, s.pa, s.va, s.aa});
  return x;
}

// The first field where the two estimates differ by more than 1e-9 relative (1e-12 absolute near 0), or "".
std::string difference(const MotionEstimate& got, const MotionEstimate& want) {
  const std::vector<double> a = flatten(got), b = flatten(want);
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(std::abs(a[i] - b[i]) <= 1e-9 * std::max(std::abs(a[i]), std::abs(b[i])) + 1e-12)) {
      return "field " + std::to_string(i) + ": " + std::to_string(a[i]) + " against in time order " + std::to_string(b[i]);
    }
  }
  return "";
}

// The estimate of intruder kId at t_s from `kept` (the reports a tracker kept, in time order) delivered in time
// order, each at the update of the time it describes.
MotionEstimate inTimeOrder(const TrackerParams& p, const std::vector<core::IntruderState>& kept, double t_s) {
  Tracker reference(p, 1);
  for (core::IntruderState r : kept) {
    const double when = r.time_s;
    r.time_s = kNaN;  // describes its update
    reference.update(when, std::span<const core::IntruderState>(&r, 1));
  }
  if (t_s > reference.lastUpdate()) reference.update(t_s, {});
  const MotionEstimate* e = reference.find(kId);
  EXPECT_NE(e, nullptr);
  return e != nullptr ? *e : MotionEstimate{};
}

// The reports a tracker keeps (tracker.hpp, "Report times"): not older than max_age_s at its update, newer than its
// newest, or else between two of the last `window` kept and at a time none of them has.
bool keeps(const TrackerParams& p, const std::vector<core::IntruderState>& kept, double t_s, double when) {
  if (t_s - when > p.max_age_s) return false;
  if (kept.empty() || when > kept.back().time_s) return true;
  const std::size_t held = std::min(kept.size(), static_cast<std::size_t>(p.window));
  const double oldest = kept[kept.size() - held].time_s;
  if (!(when > oldest)) return false;
  for (std::size_t i = kept.size() - held; i < kept.size(); ++i)
    if (kept[i].time_s == when) return false;
  return true;
}

void keep(std::vector<core::IntruderState>& kept, const core::IntruderState& r) {
  const auto at = std::upper_bound(kept.begin(), kept.end(), r.time_s,
                                   [](double t, const core::IntruderState& s) { return t < s.time_s; });
  kept.insert(at, r);
}

core::IntruderState exactReport(core::IntruderState s) {
  s.position_sigma_h_m = s.position_sigma_v_m = s.velocity_sigma_h_mps = s.velocity_sigma_v_mps = 0.0;
  return s;
}

// Delivers `(update time, report)` pairs in the order given and returns, after the last, the difference between the
// tracker's estimate and the in-time-order one ("" when they agree).
struct Delivery {
  double t_s;
  core::IntruderState report;
};
std::string deliverAndCompare(const TrackerParams& p, const std::vector<Delivery>& deliveries) {
  Tracker tracker(p, 1);
  std::vector<core::IntruderState> kept;
  for (const Delivery& d : deliveries) {
    if (keeps(p, kept, d.t_s, d.report.time_s)) keep(kept, d.report);
    tracker.update(d.t_s, std::span<const core::IntruderState>(&d.report, 1));
  }
  const MotionEstimate* e = tracker.find(kId);
  if (e == nullptr) return "no track";
  return difference(*e, inTimeOrder(p, kept, deliveries.back().t_s));
}

// A report of a straight 50 m/s flight at time `when`, noisy (the nominal sigmas) unless `exact`, with a small
// deterministic error so that the filter has something to weigh.
core::IntruderState report(double when, bool exact) {
  core::IntruderState s;
  s.id = kId;
  s.time_s = when;
  s.position_m = Vec3(50.0 * when + 3.0 * std::sin(7.0 * when), 20.0 * std::cos(3.0 * when), 100.0 + when);
  s.velocity_mps = Vec3(50.0 + 0.8 * std::cos(5.0 * when), 0.5 * std::sin(2.0 * when), 1.0);
  return exact ? exactReport(s) : s;
}

TrackerParams noisyParams(int window) {
  TrackerParams p;
  p.window = window;
  p.position_sigma_m = 20.0;
  p.velocity_sigma_mps = 2.0;
  p.drop_after_s = 1000.0;
  return p;
}

// Defect 1: the report just before a late one was exact, so the filter has no state after it: the late noisy report
// starts the filter (as it would have in time order), it does not restart from a state never written.
TEST(TrackerLateReports, RestartsAfterAnExactReportFromTheLateReportItself) {
  const TrackerParams p = noisyParams(5);
  EXPECT_EQ(deliverAndCompare(p, {{1.0, report(1.0, false)},
                                  {2.0, report(2.0, true)},
                                  {4.0, report(4.0, false)},
                                  {5.0, report(3.0, false)}}),
            "");
}

// Defect 2: the ring is full and the late report belongs just before its oldest (j = window - 1): the filter
// restarts from the state after that oldest report, which the shift drops, not from the newest.
TEST(TrackerLateReports, RestartsFromTheOldestWhenTheRingIsFull) {
  for (int window : {2, 3, 5}) {
    const TrackerParams p = noisyParams(window);
    std::vector<Delivery> d;
    for (int k = 1; k <= window + 1; ++k) d.push_back({double(k), report(k, false)});
    const double late = 1.5 + 1.0;  // between the oldest held (2) and the next (3)
    d.push_back({window + 2.0, report(late, false)});
    EXPECT_EQ(deliverAndCompare(p, d), "") << "window " << window;
  }
}

// A late exact report between noisy ones ends the filter's run there, as it would have in time order: the newer
// noisy reports start it again.
TEST(TrackerLateReports, LateExactReportEndsTheFiltersRun) {
  const TrackerParams p = noisyParams(5);
  EXPECT_EQ(deliverAndCompare(p, {{1.0, report(1.0, false)},
                                  {2.0, report(2.0, false)},
                                  {4.0, report(4.0, false)},
                                  {5.0, report(5.0, false)},
                                  {6.0, report(3.0, true)}}),
            "");
}

// One seeded stream of one intruder (straight, turning or accelerating), 30 updates 1 s apart (now and then 2 s):
// each brings a report with probability 0.8: the previous one again (held), or one describing the update's time
// (NaN or stated), or 0-4 s before it (late: often older than several held), or 7 s before it (stale). Every report
// noisy, every one exact (stating zero sigmas), or each one exact with probability 0.4; noisy ones state their
// sigmas or not; windows 2 to 6; white or correlated errors. After every update the estimate is compared with the
// in-time-order one.
std::string streamDifference(std::uint64_t seed, int& inserted) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  TrackerParams p = noisyParams(2 + static_cast<int>(seed % 5));
  p.position_correlation_s = seed % 4 < 2 ? 0.0 : 10.0;
  const double exact_share = seed % 3 == 0 ? 0.0 : (seed % 3 == 1 ? 1.0 : 0.4);
  model::IntruderMotion truth;
  truth.position_m = Vec3(4000.0 * u(rng) - 2000.0, 4000.0 * u(rng) - 2000.0, 200.0 * u(rng));
  truth.velocity_mps = Vec3(60.0 * u(rng) - 30.0, 60.0 * u(rng) - 30.0, 4.0 * u(rng) - 2.0);
  if (seed % 7 < 3) truth.heading_rate_rad_s = degToRad(6.0 * u(rng) - 3.0);
  if (seed % 7 >= 5) truth.acceleration_mps2 = Vec3(u(rng) - 0.5, u(rng) - 0.5, 0.0);
  Tracker tracker(p, 1);
  std::vector<core::IntruderState> kept;
  core::IntruderState previous;
  bool has_previous = false;
  double t = 0.5;
  for (int k = 0; k < 30; ++k, t += u(rng) < 0.15 ? 2.0 : 1.0) {
    if (u(rng) < 0.8) {
      core::IntruderState s;
      const double kind = u(rng);
      if (!has_previous) {
        s.time_s = t;  // the first report describes its update: a track starts on a kept report
      } else if (kind < 0.1) {
        s = previous;  // held
      } else {
        s.time_s = kind < 0.15 ? t - 7.0 : (kind < 0.6 ? t - 4.0 * u(rng) : t);
      }
      if (!has_previous || kind >= 0.1) {
        s.id = kId;
        truth.stateAt(s.time_s, s.position_m, s.velocity_mps);
        if (u(rng) < exact_share) {
          s = exactReport(s);
        } else {
          addReportNoise(rng, u, n, s);
        }
        previous = s;
        has_previous = true;
      }
      if (keeps(p, kept, t, s.time_s)) {
        if (!kept.empty() && s.time_s < kept.back().time_s) ++inserted;
        keep(kept, s);
      }
      core::IntruderState delivered = s;
      if (delivered.time_s == t && u(rng) < 0.5) delivered.time_s = kNaN;
      tracker.update(t, std::span<const core::IntruderState>(&delivered, 1));
    } else {
      tracker.update(t, {});
    }
    if (kept.empty()) continue;
    const MotionEstimate* e = tracker.find(kId);
    if (e == nullptr) return "seed " + std::to_string(seed) + ": no track at t = " + std::to_string(t);
    const std::string d = difference(*e, inTimeOrder(p, kept, t));
    if (!d.empty()) return "seed " + std::to_string(seed) + " at t = " + std::to_string(t) + ": " + d;
  }
  return "";
}

TEST(TrackerLateReports, EveryStreamGivesTheInTimeOrderEstimate) {
  int inserted = 0, failed = 0;
  std::string first;
  for (std::uint64_t seed = 1; seed <= 3000; ++seed) {
    const std::string d = streamDifference(seed, inserted);
    if (!d.empty() && failed++ == 0) first = d;
  }
  EXPECT_EQ(failed, 0) << "streams differing from time order, the first: " << first;
  EXPECT_GT(inserted, 5000) << "late reports put in place over the streams";
}

}  // namespace
}  // namespace deconflict::robust
