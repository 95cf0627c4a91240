// The tracker's storage (docs/swarm.md section 6.5): what it keeps of each track is packed, and every estimate it
// hands out is the one of the unpacked filter, bit for bit: a seeded stream of exact, noisy, held, late and stale
// reports of several intruders, every field of every estimate hashed, against the hash of the tracker before its
// storage was packed (main at 7b2bec1), with the late-report path's fix (test_tracker_late_reports.cpp) applied to it
// in the same way (its hash before the fix: 98086775621021151; these streams put late reports just before the
// oldest held of a full ring, where the fix changes the estimate).
#include <deconflict/model/intruder_motion.hpp>
#include <deconflict/robust/tracker.hpp>

#include "noisy_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace deconflict::robust {
namespace {

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void d(double x) { bytes(&x, sizeof x); }
  void i(long x) { bytes(&x, sizeof x); }
  void v(const Vec3& x) {
    d(x.x());
    d(x.y());
    d(x.z());
  }
};

void hashEstimate(Fnv& f, const MotionEstimate& e) {
  f.i(e.id);
  f.d(e.t_s);
  f.d(e.age_s);
  f.i(e.reports);
  f.v(e.position_m);
  f.v(e.velocity_mps);
  f.d(e.turn_rate_rad_s);
  f.d(e.horizontal_speed_mps);
  f.d(e.heading_rad);
  f.d(e.climb_rate_mps);
  f.v(e.ct_offset_m);
  f.v(e.ca_offset_m);
  f.v(e.ca_velocity_mps);
  f.v(e.acceleration_mps2);
  f.d(e.acceleration_persistence_s);
  for (double w : e.weight) f.d(w);
  f.d(e.position_sigma_m);
  f.d(e.velocity_sigma_mps);
  f.d(e.acceleration_sigma_mps2);
  f.i(e.filtered ? 1 : 0);
  for (const auto& model : e.spread) {
    for (const MotionEstimate::Spread& s : model) {
      for (double x : {s.pp, s.pv, s.vv, s.pa, s.va, s.aa}) f.d(x);
    }
  }
  f.d(e.turn_rate_sigma_rad_s);
  f.d(e.tracked_s);
}

// One seeded stream: 8 intruders (straight, turning, accelerating), reported at 1 Hz with probability 0.75 each;
// every report of a stream exact, or every one noisy (stating its sigmas, or not: the nominal); a report describes
// the update's time (NaN or stated) or up to 2.5 s before it (late, so often older than the newest held), now and
// then 7 s before it (stale), or it is the previous report again (held). Windows 3 and 5, white and correlated
// errors, with and without a navigation sigma.
std::uint64_t streamHash(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  TrackerParams p;
  p.window = seed % 2 == 0 ? 5 : 3;
  const bool exact = seed % 3 == 0;  // every report exact (the windowed fit), or every report noisy (the filter)
  p.position_sigma_m = exact ? 0.0 : 20.0;
  p.velocity_sigma_mps = exact ? 0.0 : 2.0;
  p.position_correlation_s = seed % 4 < 2 ? 0.0 : 10.0;
  p.nav_position_sigma_m = !exact && seed % 5 == 0 ? 3.0 : 0.0;
  constexpr int kIntruders = 8;
  Tracker tracker(p, kIntruders);
  std::vector<model::IntruderMotion> truth(kIntruders);
  for (int i = 0; i < kIntruders; ++i) {
    model::IntruderMotion& m = truth[static_cast<std::size_t>(i)];
    m.position_m = Vec3(4000.0 * u(rng) - 2000.0, 4000.0 * u(rng) - 2000.0, 200.0 * u(rng));
    m.velocity_mps = Vec3(60.0 * u(rng) - 30.0, 60.0 * u(rng) - 30.0, 4.0 * u(rng) - 2.0);
    if (i % 3 == 1) m.heading_rate_rad_s = degToRad(6.0 * u(rng) - 3.0);
    if (i % 3 == 2) m.acceleration_mps2 = Vec3(u(rng) - 0.5, u(rng) - 0.5, 0.0);
  }
  std::vector<core::IntruderState> previous(kIntruders);
  std::vector<bool> has_previous(kIntruders, false);
  Fnv f;
  std::vector<core::IntruderState> reports;
  for (int k = 0; k < 80; ++k) {
    const double t = k + 0.5;
    reports.clear();
    for (int i = 0; i < kIntruders; ++i) {
      if (u(rng) > 0.75) continue;
      const auto ui = static_cast<std::size_t>(i);
      core::IntruderState s;
      const double kind = u(rng);
      if (kind < 0.1 && has_previous[ui]) {
        s = previous[ui];  // held
      } else {
        const double when = kind < 0.2 ? t - 7.0 : (kind < 0.55 ? t - 2.5 * u(rng) : t);
        truth[ui].stateAt(when, s.position_m, s.velocity_mps);
        s.id = 10 + i;
        s.time_s = when == t && u(rng) < 0.5 ? std::numeric_limits<double>::quiet_NaN() : when;
        if (!exact) addReportNoise(rng, u, n, s);
        previous[ui] = s;
        has_previous[ui] = true;
      }
      reports.push_back(s);
    }
    tracker.update(t, reports);
    f.i(static_cast<long>(tracker.estimates().size()));
    for (const MotionEstimate& e : tracker.estimates()) hashEstimate(f, e);
  }
  return f.h;
}

TEST(TrackerStorage, EveryEstimateIsTheUnpackedFiltersBitForBit) {
  Fnv all;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) all.i(static_cast<long>(streamHash(seed)));
  EXPECT_EQ(all.h, 677276779157237258u) << "hash of 60 streams (main at 7b2bec1 with the late-report fix: 677276779157237258)";
}

}  // namespace
}  // namespace deconflict::robust
