// The baselines against the chosen well-clear volume (docs/design.md, "The baselines and the well-clear volume"):
// the surrogate that holds the volume, ORCA's and MVP's exact properties, FFTC's and DAPF's weaker ones. Seeded
// 3-D states (test_support.hpp's randomState), each volume's definition from core::WellClearVolume, never from the
// strategies' own code.
#include "baseline_common.hpp"
#include "test_support.hpp"

#include <deconflict/core/well_clear.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

namespace deconflict::strategies {
namespace {

using testing::RandomState;
using testing::randomState;

constexpr double kInf = std::numeric_limits<double>::infinity();
// The property's tolerance: on or outside the volume's boundary to 1e-6 m.
constexpr double kTolerance = 1e-6;

// The volume with every distance 1e-6 m less: a path that never enters it is on or outside the volume's boundary
// to 1e-6 m.
core::WellClearVolume shrunk(core::WellClearVolume w) {
  w.radius_m -= kTolerance;
  w.dthr_m -= kTolerance;
  w.zthr_m -= kTolerance;
  w.dmod_m -= kTolerance;
  w.hmd_m -= kTolerance;
  return w;
}

const core::WellClearVolume kCylinder = core::WellClearVolume::cylinder(900.0, 150.0);
const core::WellClearVolume kDo365 = core::WellClearVolume::do365();

// How far test_support.hpp's states are stretched per volume, so that most start outside the surrogate.
double scaleFor(const core::WellClearVolume& v) { return v.kind == core::VolumeKind::kDo365 ? 5.0 : 1.0; }

// The velocity a command flies (no wind in these states).
Vec3 flown(const core::StrategyOutput& out) { return velocityFrom(out.speed_mps, out.heading_rad, out.elevation_rad); }

// The lemma the surrogate rests on: every state do365 calls violated, with relative speeds within the bounds, is
// inside the cylinder (D(V_h), max(ZTHR, V_z TCOA)), and the cylinder is inside the ellipsoid, the sphere of T-space.
// TCOA > 0 and TTHR 0 included; the states are drawn about the volume's boundary so that both sides occur.
TEST(BaselineVolume, SurrogateHoldsEveryViolatedState) {
  core::WellClearVolume tcoa = kDo365;
  tcoa.tcoa_s = 20.0;
  const core::WellClearVolume volumes[] = {kCylinder, kDo365, tcoa, core::WellClearVolume::do365NonCooperative()};
  std::mt19937_64 rng(365);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const core::WellClearVolume& volume : volumes) {
    int violated = 0, tight = 0;
    for (int trial = 0; trial < 50000; ++trial) {
      const double own_max = 110.0;
      const Vec3 intruder(150.0 * u(rng), 150.0 * u(rng), 20.0 * u(rng));
      const detail::SurrogateMap m = detail::surrogateAgainst(volume, intruder, own_max);
      // A relative velocity within the bounds: the intruder's less an ownship velocity of at most own_max.
      const Vec3 own = velocityFrom(own_max * 0.5 * (1.0 + u(rng)), kPi * u(rng), 0.5 * u(rng));
      const Vec3 v = intruder - own;
      const Vec3 s(m.horizontal_m * 1.3 * u(rng), m.horizontal_m * 1.3 * u(rng), m.vertical_m * 1.3 * u(rng));
      const bool in_cylinder = std::hypot(s.x(), s.y()) <= m.horizontal_m && std::abs(s.z()) <= m.vertical_m;
      if (volume.violated(s, v)) {
        ++violated;
        EXPECT_TRUE(in_cylinder) << core::toString(volume.kind) << " trial " << trial;
        if (std::hypot(s.x(), s.y()) > 0.9 * m.horizontal_m) ++tight;
      }
      if (in_cylinder) {
        EXPECT_LE(m.to(s).norm(), m.radius_m * (1.0 + 1e-12)) << "trial " << trial;
      }
    }
    EXPECT_GT(violated, 100) << core::toString(volume.kind);  // vacuity guards
    if (volume.kind == core::VolumeKind::kCylinder) {
      EXPECT_GT(tight, 100);
    }
  }
  // The ellipsoid touches the cylinder's rim: the radius is the smallest of its aspect.
  const detail::SurrogateMap m = detail::surrogateAgainst(kCylinder, Vec3::Zero(), 0.0);
  EXPECT_NEAR(m.to(Vec3(900.0, 0.0, 150.0)).norm(), m.radius_m, 1e-9);
  // do365 with TTHR 0 is the cylinder of DMOD; with TTHR, DMOD stretched by the fastest closure.
  EXPECT_DOUBLE_EQ(detail::surrogateAgainst(core::WellClearVolume::do365NonCooperative(), Vec3(50, 0, 0), 60).horizontal_m,
                   core::WellClearVolume::do365NonCooperative().dmod_m);
  const detail::SurrogateMap d = detail::surrogateAgainst(kDo365, Vec3(30, 40, 0), 50);  // V_h = 100 m/s
  EXPECT_NEAR(d.horizontal_m * d.horizontal_m - 35.0 * 100.0 * d.horizontal_m, kDo365.dmod_m * kDo365.dmod_m, 1e-6);
  // And it is tight: head-on at the fastest closure, do365 is violated just inside D(V) and not just outside.
  const Vec3 closing(-100.0, 0.0, 0.0);
  EXPECT_TRUE(kDo365.violated(Vec3(d.horizontal_m - 1e-3, 0.0, 0.0), closing));
  EXPECT_FALSE(kDo365.violated(Vec3(d.horizontal_m + 1e-3, 0.0, 0.0), closing));
}

// Why do365 is not the cylinder of max(DMOD, HMD): a state whose horizontal closest approach comes when the
// altitudes have parted stays outside that cylinder all along, yet DO-365 calls it violated now (tau_mod within
// TTHR, the miss within HMD, the altitudes within ZTHR).
TEST(BaselineVolume, Do365IsNotTheCylinderOfItsHorizontalMissDistance) {
  const Vec3 s(3000.0, 0.0, 0.0), v(-100.0, 0.0, 8.0);  // level now, closing at 100 m/s, climbing apart
  EXPECT_TRUE(kDo365.violated(s, v));
  const core::WellClearVolume naive = core::WellClearVolume::cylinder(std::max(kDo365.dmod_m, kDo365.hmd_m), kDo365.zthr_m);
  EXPECT_FALSE(naive.entryTime(s, v, kInf).has_value());
  const detail::SurrogateMap m = detail::surrogateAgainst(kDo365, Vec3::Zero(), 100.0);
  EXPECT_GE(m.horizontal_m, 3000.0);  // the surrogate holds it
}

// ORCA's exact property: a command answered ok (the LP feasible, no intruder inside), flown at constant velocity,
// keeps every constrained intruder's relative path outside the surrogate ellipsoid over the time horizon, hence on
// or outside the volume to 1e-6 m (its own entry time in closed form). For the sphere too (its code unchanged),
// where a speed raised to the model's minimum is not rechecked: such commands are skipped there.
TEST(BaselineVolume, OrcaOkCommandsKeepEveryNeighbourOutsideTheVolumeOverItsHorizon) {
  const core::WellClearVolume volumes[] = {core::WellClearVolume::sphere(1.0), kCylinder, kDo365};
  for (const core::WellClearVolume& volume : volumes) {
    std::mt19937_64 rng(2468);
    int ok = 0, changed = 0, needed = 0, refused = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      RandomState r = randomState(rng, volume.kind == core::VolumeKind::kDo365 ? 2.5 : 1.0);
      const bool sphere = volume.kind == core::VolumeKind::kSphere;
      r.context.well_clear = sphere ? core::WellClearVolume::sphere(r.context.guidance.avoidance.r_safe_m) : volume;
      r.context.strategy_params["orca"]["neighbor_dist_m"] = 1e6;
      OrcaStrategy orca(r.context);
      core::StrategyOutput out;
      for (const auto& in : r.inputs) out = orca.decide(in);
      if (out.status != core::Status::kOk) {
        ++refused;
        continue;
      }
      if (sphere && (out.speed_mps == r.context.limits.speed_min_mps)) continue;
      ++ok;
      const core::StrategyInput& in = r.inputs.back();
      const core::WellClearVolume judge = shrunk(r.context.well_clear);
      const double tau = orca.params().time_horizon_s;
      bool before = false;
      for (const core::IntruderState& b : in.intruders) {
        const Vec3 s = b.position_m - in.own.position_m;
        const auto entry = judge.entryTime(s, b.velocity_mps - flown(out), tau);
        ASSERT_FALSE(entry.has_value()) << core::toString(volume.kind) << " trial " << trial << " enters at " << *entry;
        before = before || r.context.well_clear.entryTime(s, b.velocity_mps - in.own.velocity_mps, tau).has_value();
      }
      changed += out.phase == core::Phase::kAvoiding ? 1 : 0;
      needed += before ? 1 : 0;
    }
    // Vacuity guards: many commands, and many of them turned a path that entered the volume into one that does not.
    EXPECT_GT(ok, 1000) << core::toString(volume.kind);
    EXPECT_GT(needed, 300) << core::toString(volume.kind);
    std::printf("orca %s: ok %d (changed %d, needed %d), not ok %d\n", std::string(core::toString(volume.kind)).c_str(),
                ok, changed, needed, refused);
  }
}

// MVP's exact property, as BlueSky's geometry has it: against one intruder ahead of its horizontal closest
// approach, outside the zone and missing by more than the 10 m head-on guard, the velocity MVP sets passes the
// zone's cylinder (the volume's, or the one that holds do365) at exactly resolution_factor times its radius
// horizontally, so flown at constant velocity it stays outside the volume for all time. (With several intruders
// the changes add up and nothing exact remains; speeds outside the model's limits are clamped: both skipped.)
TEST(BaselineVolume, MvpPassesOneIntruderAtItsResolutionRadius) {
  const core::WellClearVolume volumes[] = {kCylinder, kDo365};
  for (const core::WellClearVolume& volume : volumes) {
    std::mt19937_64 rng(1357);
    int exact = 0;
    for (int trial = 0; trial < 4000; ++trial) {
      RandomState r = randomState(rng, scaleFor(volume));
      if (r.inputs.back().intruders.size() != 1) continue;
      r.context.well_clear = volume;
      MvpStrategy mvp(r.context);
      core::StrategyOutput out;
      for (const auto& in : r.inputs) out = mvp.decide(in);
      if (out.phase != core::Phase::kAvoiding) continue;
      const core::StrategyInput& in = r.inputs.back();
      const core::IntruderState& b = in.intruders[0];
      const detail::SurrogateMap m = detail::surrogateAgainst(volume, b.velocity_mps, r.context.limits.speed_max_mps);
      const Vec3 s = b.position_m - in.own.position_m, v = b.velocity_mps - in.own.velocity_mps;
      const double range_h = std::hypot(s.x(), s.y());
      const double t_cpa = -(s.x() * v.x() + s.y() * v.y()) / (v.x() * v.x() + v.y() * v.y());
      const double miss = std::hypot(s.x() + t_cpa * v.x(), s.y() + t_cpa * v.y());
      const double pz = mvp.params().resolution_factor * m.horizontal_m;
      if (!(t_cpa > 1e-2 && pz < range_h && miss > 10.0 && miss < range_h)) continue;
      const Vec3 v_new = in.own.velocity_mps - mvpResolution(mvp.params(), core::WellClearVolume::cylinder(m.horizontal_m, m.vertical_m), in.own, b);
      if (v_new.norm() < r.context.limits.speed_min_mps || v_new.norm() > r.context.limits.speed_max_mps) continue;
      ++exact;
      const Vec3 w = b.velocity_mps - flown(out);
      const double t_new = -(s.x() * w.x() + s.y() * w.y()) / (w.x() * w.x() + w.y() * w.y());
      EXPECT_NEAR(std::hypot(s.x() + t_new * w.x(), s.y() + t_new * w.y()), pz, kTolerance)
          << core::toString(volume.kind) << " trial " << trial;
      EXPECT_FALSE(shrunk(volume).entryTime(s, w, kInf).has_value()) << core::toString(volume.kind) << " trial " << trial;
    }
    EXPECT_GT(exact, 200) << core::toString(volume.kind);
    std::printf("mvp %s: %d single-intruder resolutions checked\n", std::string(core::toString(volume.kind)).c_str(), exact);
  }
}

// FFTC's and DAPF's weaker property (a guidance law and a potential field choose no velocity that could be checked
// against the volume): neither misses a conflict with the volume. Every state whose constant-velocity path enters
// the volume, from outside the surrogate, makes each of them avoid: FFTC's collision cone and DAPF's field are the
// sphere's of T-space, and the surrogate holds the volume. DAPF within its influence distance (rho_0) of the
// surrogate, FFTC at any range.
TEST(BaselineVolume, FftcAndDapfAvoidEveryConflictWithTheVolume) {
  const core::WellClearVolume volumes[] = {kCylinder, kDo365};
  for (const core::WellClearVolume& volume : volumes) {
    std::mt19937_64 rng(97531);
    int fftc_checked = 0, dapf_checked = 0;
    for (int trial = 0; trial < 4000; ++trial) {
      RandomState r = randomState(rng, scaleFor(volume));
      r.context.well_clear = volume;
      const core::StrategyInput& in = r.inputs.back();
      // FFTC's volume is the chosen one times A_t / r_safe (its cone radius); DAPF's the chosen one.
      const core::AvoidanceParams& a = r.context.guidance.avoidance;
      const core::WellClearVolume fftc_volume = volume.scaled(a.alertThreshold() / a.r_safe_m);
      bool fftc_conflict = false, dapf_conflict = false;
      for (const core::IntruderState& b : in.intruders) {
        const Vec3 s = b.position_m - in.own.position_m, v = b.velocity_mps - in.own.velocity_mps;
        const detail::SurrogateMap mf = detail::surrogateAgainst(fftc_volume, b.velocity_mps, r.context.limits.speed_max_mps);
        if (mf.to(s).norm() > mf.radius_m && fftc_volume.entryTime(s, v, kInf)) fftc_conflict = true;
        const detail::SurrogateMap md = detail::surrogateAgainst(volume, b.velocity_mps, r.context.limits.speed_max_mps);
        const double clearance = md.to(s).norm() - md.radius_m;
        if (clearance > 0.0 && clearance < DapfParams{}.rho_0_m && volume.entryTime(s, v, kInf)) dapf_conflict = true;
      }
      // The phase of a strategy's last decision on the state's reports.
      const auto lastPhase = [&](const char* name) {
        auto strategy = makeStrategy(name, r.context);
        core::StrategyOutput out;
        for (const auto& i : r.inputs) out = strategy->decide(i);
        return out.phase;
      };
      if (fftc_conflict) {
        EXPECT_EQ(lastPhase("fftc"), core::Phase::kAvoiding) << core::toString(volume.kind) << " trial " << trial;
        ++fftc_checked;
      }
      if (dapf_conflict) {
        EXPECT_EQ(lastPhase("dapf"), core::Phase::kAvoiding) << core::toString(volume.kind) << " trial " << trial;
        ++dapf_checked;
      }
    }
    EXPECT_GT(fftc_checked, 300) << core::toString(volume.kind);
    EXPECT_GT(dapf_checked, 100) << core::toString(volume.kind);
    std::printf("%s: fftc %d and dapf %d conflicts checked\n", std::string(core::toString(volume.kind)).c_str(),
                fftc_checked, dapf_checked);
  }
}

// The sphere's surrogate is the sphere: the volume given as a sphere leaves every baseline's command as it was
// without a volume (the default context's sphere of 556 m against a sphere of r_safe), bit for bit.
TEST(BaselineVolume, TheSphereIsTheBaselinesOwnGeometryBitForBit) {
  for (const char* name : {"fftc", "dapf", "orca", "mvp"}) {
    std::mt19937_64 rng(11);
    for (int trial = 0; trial < 300; ++trial) {
      RandomState r = randomState(rng);
      StrategyContext given = r.context;
      given.well_clear = core::WellClearVolume::sphere(r.context.guidance.avoidance.r_safe_m);
      auto a = makeStrategy(name, r.context);
      auto b = makeStrategy(name, given);
      for (const auto& in : r.inputs) {
        const core::StrategyOutput x = a->decide(in), y = b->decide(in);
        ASSERT_EQ(x.heading_rad, y.heading_rad) << name << " trial " << trial;
        ASSERT_EQ(x.elevation_rad, y.elevation_rad) << name;
        ASSERT_EQ(x.speed_mps, y.speed_mps) << name;
        ASSERT_EQ(x.status, y.status) << name;
      }
    }
  }
}

}  // namespace
}  // namespace deconflict::strategies
