// The sweep's flight of an encounter (against a fine RK4 reference, with a lagged response), the clairvoyant bound
// flown by it, and the sweep driver's determinism.
#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/strategies/clairvoyant.hpp>
#include <deconflict/strategies/registry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace deconflict::eval {
namespace {

using encounters::EncounterModel;

EncounterModel defaultModel() {
  return io::loadEncounterModel(std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml");
}

// ---- the sweep's flight against a fine RK4 reference ---------------------------------------------------------------

// The sweep's flight (2 RK4 steps per sample, continuous closest approach) gives the d_min of RK4 at dt = 1 ms to
// far better than 5 cm. That needs ES's outcome to be well conditioned: moving the start by 1 um must not move
// d_min. Before the conflict test had its tangency tolerance (AvoidanceParams::tangency_tolerance_m), 4 of the
// first 20 encounters failed that (the verdict at an exact tangency was a coin flip on round-off) and no two
// integrators agreed there; now none may.
TEST(EncounterFlight, DMinWithin5CmOfRk4AtOneMillisecond) {
  const EncounterModel model = defaultModel();
  for (const char* name : {"none", "es"}) {
    int conditioned = 0, boundary = 0;
    for (std::uint64_t index = 0; index < 24; ++index) {
      const auto e = encounters::generateEncounter(model, 1, index);
      auto fast = strategies::makeStrategy(name, e.scenario);
      const auto o = eval::flyEncounter(e.scenario, *fast);
      double sensitivity = 0.0;
      for (double eps : {1e-6, -1e-6}) {
        sim::Scenario moved = e.scenario;
        moved.ownship.position_m.x() += eps;
        auto s = strategies::makeStrategy(name, moved);
        sensitivity = std::max(sensitivity, std::abs(eval::flyEncounter(moved, *s).d_min_m - o.d_min_m));
      }
      if (sensitivity > 1e-3) {
        ADD_FAILURE() << name << " index " << index << ": 1 um at the start moves d_min by " << sensitivity << " m";
        ++boundary;
        continue;
      }
      ++conditioned;
      sim::Scenario fine = e.scenario;
      fine.dt_s = 0.001;
      auto reference = strategies::makeStrategy(name, fine);
      const auto r = sim::simulate(fine, *reference);
      EXPECT_NEAR(o.d_min_m, r.metrics.d_min_m, 0.05) << name << " index " << index;
      EXPECT_NEAR(o.t_d_min_s, r.metrics.t_d_min_s, 0.002) << name << " index " << index;
    }
    EXPECT_EQ(boundary, 0) << name;
    std::printf("%s: %d encounters compared, %d on a decision boundary\n", name, conditioned, boundary);
  }
}

// The lagged bank and elevation response (T_phi, T_theta > 0) in the sweep's integration: the policy shortens its
// steps to half the time constant, and d_min stays within 5 cm of RK4 at 1 ms.
TEST(EncounterFlight, LaggedResponseWithin5CmOfRk4AtOneMillisecond) {
  const EncounterModel model = defaultModel();
  int compared = 0;
  for (std::uint64_t index = 0; index < 12; ++index) {
    auto e = encounters::generateEncounter(model, 1, index);
    e.scenario.limits.t_phi_s = 0.5;
    e.scenario.limits.t_theta_s = 0.3;
    const sim::IntegrationPolicy policy = sweepPolicy(e.scenario);
    EXPECT_GE(policy.steps_per_sample, 7);  // steps of at most T_theta / 2
    for (const char* name : {"none", "es"}) {
      auto fast = strategies::makeStrategy(name, e.scenario);
      const auto o = eval::flyEncounter(e.scenario, *fast);
      sim::Scenario fine = e.scenario;
      fine.dt_s = 0.001;
      auto reference = strategies::makeStrategy(name, fine);
      const auto r = sim::simulate(fine, *reference);
      EXPECT_NEAR(o.d_min_m, r.metrics.d_min_m, 0.05) << name << " index " << index;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 24);
}

// ---- clairvoyant ---------------------------------------------------------------------------------------------------

TEST(Clairvoyant, IsABoundAndFliesWhatItPredicted) {
  const EncounterModel model = defaultModel();
  int safe = 0;
  for (std::uint64_t index = 0; index < 40; ++index) {
    const auto e = encounters::generateEncounter(model, 4, index);
    auto s = strategies::makeStrategy("clairvoyant", e.scenario);
    EXPECT_EQ(s->provenance(), strategies::Provenance::kBound);
    const auto o = eval::flyEncounter(e.scenario, *s);
    const auto& c = dynamic_cast<const strategies::ClairvoyantStrategy&>(*s);
    // The prediction is an engine flight with the sweep's policy from the same state (rebuilt from the position and
    // velocity the strategy sees, so equal to a few ulps): the flight is the prediction.
    EXPECT_NEAR(o.d_min_m, c.predictedDMin(), 1e-6) << "index " << index;
    EXPECT_TRUE(o.d_min_m >= e.scenario.guidance.avoidance.r_safe_m || c.candidatesTried() > 100);
    safe += o.loss_of_separation ? 0 : 1;
  }
  EXPECT_GE(safe, 38);
}

TEST(SweepSummary, SameRecordsSameBytes) {
  const EncounterModel model = defaultModel();
  SweepSpec spec;
  spec.model_file = "default.yaml";
  spec.model = model;
  spec.seed = 8;
  spec.encounters = 20;
  spec.strategies = {"es", "none"};
  // One thread and two: the same records and lines, hence the same summary bytes.
  const SweepSlice a = runSweep(spec, 0, 20, 1, io::encounterJsonLines(spec));
  const SweepSlice b = runSweep(spec, 0, 20, 2, io::encounterJsonLines(spec));
  EXPECT_EQ(a.text, b.text);
  const auto sa = io::dumpJson(io::sweepSummaryJson(spec, a.records));
  EXPECT_EQ(sa, io::dumpJson(io::sweepSummaryJson(spec, b.records)));
  const auto j = io::sweepSummaryJson(spec, a.records);
  EXPECT_EQ(j["per_strategy"][1]["loss_of_separation"]["count"].get<int>(), 20);  // none: every one a conflict
  EXPECT_EQ(j["per_strategy"][0]["risk_ratio_vs_none"]["value"].get<double>(),
            j["per_strategy"][0]["loss_of_separation"]["rate"].get<double>());
}

// ---- stopping and resuming -----------------------------------------------------------------------------------------

std::string fileText(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

SweepSpec stopSpec() {
  SweepSpec spec;
  spec.model_file = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml";
  spec.model = defaultModel();
  spec.seed = 4;
  spec.encounters = 2500;  // three blocks
  spec.strategies = {"none"};
  return spec;
}

TEST(SweepStop, AStopLeavesAWholePrefixWhicheverEncounterItComesAt) {
  const SweepSpec spec = stopSpec();
  for (const int threads : {1, 2})
  for (const std::uint64_t at : {0ull, 700ull, 1500ull}) {
    std::atomic<bool> stop{false};
    // Set by a worker while it writes encounter `at`'s text: the encounters after it may be in flight or not.
    const EncounterText lines = [&, inner = io::encounterJsonLines(spec)](const encounters::Encounter& e,
                                                                         std::span<const SweepRecord> r, std::string& out) {
      inner(e, r, out);
      if (e.index == at) stop = true;
    };
    const SweepSlice slice = runSweep(spec, 0, spec.encounters, threads, lines, {}, {.stop = &stop, .commit = {}});
    // On one thread the stop falls right after `at`; on two, the other thread may not have reached encounters
    // before it, and the prefix ends at the first of those.
    if (threads == 1) {
      EXPECT_EQ(slice.done, at + 1);
    }
    EXPECT_LT(slice.done, spec.encounters);
    ASSERT_EQ(slice.records.size(), slice.done);
    for (std::uint64_t i = 0; i < slice.done; ++i) ASSERT_EQ(slice.records[i].index, i);
    EXPECT_EQ(std::count(slice.text.begin(), slice.text.end(), '\n'), static_cast<long>(slice.done));
  }
}

TEST(SweepStop, AStoppedSweepResumedWritesTheBytesOfAnUninterruptedOne) {
  const SweepSpec spec = stopSpec();
  const std::filesystem::path base = std::filesystem::temp_directory_path() / "deconflict_test_sweep_stop";
  std::filesystem::remove_all(base);
  const SweepSlice whole = runSweep(spec, 0, spec.encounters, 1, io::encounterJsonLines(spec));
  io::writeSweep(spec, whole.records, whole.text, base / "whole");

  // Stopped after the first block is written: a summary of what was done, marked incomplete.
  std::atomic<bool> stop{false};
  io::SweepDirectory cut = io::SweepDirectory::create(spec, base / "cut");
  const SweepCommit commit = [&](std::uint64_t, std::uint64_t to, std::span<const SweepRecord> r, const std::string& t) {
    cut.append(to, r, t);
    stop = true;
  };
  runSweep(spec, 0, spec.encounters, 2, io::encounterJsonLines(spec), {}, {.stop = &stop, .commit = commit});
  EXPECT_EQ(cut.done(), 1024u);
  const auto partial = cut.writeSummary();
  EXPECT_FALSE(partial["complete"].get<bool>());
  EXPECT_EQ(partial["encounters_done"].get<std::uint64_t>(), 1024u);
  EXPECT_EQ(partial["per_strategy"][0]["encounters"].get<std::uint64_t>(), 1024u);
  // A kill between two writes leaves more than the checkpoint says: resume cuts it back.
  {
    std::ofstream extra(base / "cut" / "encounters.jsonl", std::ios::app);
    extra << "{\"index\":1024,\"strat";
  }

  io::SweepDirectory resumed = io::SweepDirectory::resume(base / "cut");
  EXPECT_EQ(resumed.done(), 1024u);
  EXPECT_EQ(resumed.spec().model_file, spec.model_file);
  const SweepCommit append = [&](std::uint64_t, std::uint64_t to, std::span<const SweepRecord> r, const std::string& t) {
    resumed.append(to, r, t);
  };
  runSweep(resumed.spec(), resumed.done(), spec.encounters, 2, io::encounterJsonLines(resumed.spec()), {},
           {.stop = nullptr, .commit = append});
  EXPECT_TRUE(resumed.writeSummary()["complete"].get<bool>());
  for (const char* f : {"encounters.jsonl", "summary.json", "summary.md", "encounter_model.yaml"})
    EXPECT_EQ(fileText(base / "cut" / f), fileText(base / "whole" / f)) << f;
  EXPECT_FALSE(std::filesystem::exists(base / "cut" / "checkpoint"));
  EXPECT_THROW(io::SweepDirectory::read(base / "cut"), std::runtime_error);  // complete: nothing to resume
}

}  // namespace
}  // namespace deconflict::eval

// ---- every aircraft equipped (sweep --equipage) ---------------------------------------------------------------------

namespace deconflict::eval {
namespace {

SweepSpec equipageSpec(const std::string& equipage, std::vector<std::string> strategies) {
  SweepSpec spec;
  spec.model_file = "default.yaml";
  spec.model = defaultModel();
  spec.seed = 12;
  spec.encounters = 12;
  spec.strategies = std::move(strategies);
  io::parseEquipage(equipage, spec, "--equipage");
  return spec;
}

// `own` is the default and writes nothing of the equipage: a sweep's bytes as they were.
TEST(SweepEquipage, OwnIsTheDefaultAndWritesNoEquipage) {
  SweepSpec spec = equipageSpec("own", {"es", "none"});
  EXPECT_EQ(spec.equipage, Equipage::kOwn);
  EXPECT_FALSE(spec.with_own);
  const SweepSlice a = runSweep(spec, 0, 6, 1, io::encounterJsonLines(spec));
  EXPECT_EQ(a.text.find("equipage"), std::string::npos);
  const auto j = io::sweepSummaryJson(spec, a.records);
  EXPECT_FALSE(j.contains("equipage"));
  EXPECT_FALSE(j["per_strategy"][0].contains("equipped_pairs"));
  EXPECT_FALSE(io::sweepSettingsJson(spec).contains("equipage"));
  for (const SweepRecord& r : a.records) EXPECT_EQ(r.equipped_pairs, 0u);
}

// With own,all each record carries the own flight of the same encounter, bit for bit what a sweep of `own` records,
// and the equipped pairs of the encounter ((n + 1) n / 2 of them).
TEST(SweepEquipage, OwnBesideAllIsTheOwnSweepEncounterByEncounter) {
  const SweepSpec own = equipageSpec("own", {"es-robust", "none"});
  const SweepSpec both = equipageSpec("own,all", {"es-robust", "none"});
  EXPECT_EQ(both.equipage, Equipage::kAll);
  EXPECT_TRUE(both.with_own);
  const SweepSlice a = runSweep(own, 0, 12, 1);
  const SweepSlice b = runSweep(both, 0, 12, 2, io::encounterJsonLines(both));
  ASSERT_EQ(a.records.size(), b.records.size());
  std::uint64_t all_lost_by_none = 0;
  for (std::size_t k = 0; k < a.records.size(); ++k) {
    const SweepRecord& x = a.records[k];
    const SweepRecord& y = b.records[k];
    EXPECT_TRUE(y.has_own);
    EXPECT_EQ(y.own_d_min_m, x.outcome.d_min_m) << "record " << k;
    EXPECT_EQ(y.own_loss_of_separation, x.outcome.loss_of_separation);
    EXPECT_EQ(y.equipped_pairs, (y.intruders + 1) * y.intruders / 2);
    EXPECT_LE(y.equipped_pair_near_collisions, y.equipped_pair_losses);
    EXPECT_LE(y.equipped_pair_losses, y.equipped_pairs);
    // The ownship's loss is a loss of one of the equipped pairs.
    if (y.outcome.loss_of_separation) {
      EXPECT_GE(y.equipped_pair_losses, 1u);
    }
    if (y.strategy == 1) all_lost_by_none += y.outcome.loss_of_separation ? 1 : 0;
  }
  EXPECT_GT(all_lost_by_none, 6u);  // none flies through its conflicts, equipped or not
  const auto j = io::sweepSummaryJson(both, b.records);
  EXPECT_EQ(j["equipage"], "own,all");
  EXPECT_EQ(io::sweepSettingsJson(both)["equipage"], "own,all");
  const auto& s = j["per_strategy"][0];
  EXPECT_TRUE(s["equipped_pairs"].contains("loss_of_separation"));
  EXPECT_EQ(s["own"]["loss_of_separation"]["count"].get<std::uint64_t>(),
            io::sweepSummaryJson(own, a.records)["per_strategy"][0]["loss_of_separation"]["count"].get<std::uint64_t>());
  const std::string md = io::sweepSummaryMarkdown(j);
  EXPECT_NE(md.find("## `own` against `all` on the same encounters"), std::string::npos);
  EXPECT_NE(b.text.find("\"equipage\":\"all\""), std::string::npos);
}

TEST(SweepEquipage, ClairvoyantRefusesEveryAircraftEquippedAndBadEquipagesAreNamed) {
  const SweepSpec spec = equipageSpec("all", {"clairvoyant"});
  try {
    checkSweepSpec(spec);
    FAIL() << "clairvoyant flew --equipage all";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "sweep --equipage all: clairvoyant cannot fly every aircraft of an encounter: it needs every "
                 "aircraft's future, and equipped aircraft choose theirs as they fly; sweep it with --equipage own");
  }
  SweepSpec bad;
  try {
    io::parseEquipage("everyone", bad, "--equipage");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--equipage: 'everyone' is not own, all or own,all");
  }
}

// An equipped intruder plans its scripted motion (exactly, at the records) within limits that contain it; flown
// with `none` and every intruder at constant velocity in still air, it flies that motion, so the ownship's d_min is
// the scripted sweep's to a millimetre.
TEST(ReciprocalIntruders, PlansTheScriptedMotionWithinLimitsThatContainIt) {
  const EncounterModel model = defaultModel();
  int straight = 0;
  for (std::uint64_t index = 0; index < 200; ++index) {
    const encounters::Encounter e = encounters::generateEncounter(model, 21, index);
    const std::vector<sim::AircraftSpec> equipped = reciprocalIntruders(e.scenario);
    ASSERT_EQ(equipped.size(), e.scenario.intruders.size());
    bool all_straight = true;
    for (std::size_t i = 0; i < equipped.size(); ++i) {
      const core::PlannedPath plan = equipped[i].plan();
      const model::FixedWingLimits& lim = equipped[i].limits;
      for (double t = 0.0; t <= e.scenario.duration_s; t += 7.5) {
        Vec3 p, v;
        e.scenario.intruders[i].motion.stateAt(t, p, v);
        const core::PlanSample s = plan.at(t);
        EXPECT_LT((s.position_m - p).norm(), 1e-9) << index << " intruder " << i << " t " << t;
        EXPECT_LE(v.norm(), lim.speed_max_mps);
        EXPECT_GE(v.norm(), lim.speed_min_mps);
        EXPECT_LE(elevationOf(v), lim.climb_max_rad);
        EXPECT_LE(-elevationOf(v), lim.dive_max_rad);
      }
      all_straight = all_straight && e.draws[i].motion == encounters::MotionType::kNone;
    }
    if (!all_straight) continue;
    ++straight;
    const sim::IntegrationPolicy policy = sweepPolicy(e.scenario);
    const model::WindField wind = e.scenario.windField();
    std::vector<std::unique_ptr<strategies::Strategy>> made;
    std::vector<sim::Pilot*> pilots;
    made.push_back(strategies::makeStrategy("none", e.scenario));
    for (std::size_t i = 0; i < equipped.size(); ++i)
      made.push_back(strategies::makeStrategy("none", intruderScenario(e.scenario, equipped, i)));
    for (const auto& m : made) pilots.push_back(m.get());
    const ReciprocalOutcome r = flyReciprocal(e.scenario, equipped, pilots, policy, wind, 0.1);
    const auto own = strategies::makeStrategy("none", e.scenario);
    const Outcome o = flyEncounter(e.scenario, *own, policy, wind);
    EXPECT_NEAR(r.own.d_min_m, o.d_min_m, 1e-3) << "encounter " << index;
  }
  EXPECT_GT(straight, 3);
  // Every encounter of a block of the default model's stream 1 gets limits that validate: one of them (in
  // 7168 .. 8191) once had its turn rate read off the motion's acceleration at an instant, past the bound.
  for (std::uint64_t index = 7168; index < 8192; ++index) {
    const encounters::Encounter e = encounters::generateEncounter(model, 1, index);
    EXPECT_NO_THROW((void)reciprocalIntruders(e.scenario)) << index;
  }
}

// The equipped pairs are measured against the scenario's volume as the ownship is: with everyone flying `none`, a
// one-intruder encounter's one pair is the ownship's pair, so a cylinder's (or do365's) pair loss is the ownship's
// loss against it and a pair near collision its NMAC; with the sphere, its d_min below r_safe and 0.1 r_safe.
TEST(ReciprocalOutcome, EquippedPairsAreMeasuredAgainstTheChosenVolume) {
  const EncounterModel model = defaultModel();
  int single = 0, cylinder_losses = 0, differ = 0;
  for (std::uint64_t index = 0; index < 300; ++index) {
    encounters::Encounter e = encounters::generateEncounter(model, 5, index);
    const std::vector<sim::AircraftSpec> equipped = reciprocalIntruders(e.scenario);
    const sim::IntegrationPolicy policy = sweepPolicy(e.scenario);
    const model::WindField wind = e.scenario.windField();
    const double r_safe = e.scenario.guidance.avoidance.r_safe_m;
    auto fly = [&](const sim::Scenario& s) {
      std::vector<std::unique_ptr<strategies::Strategy>> made;
      std::vector<sim::Pilot*> pilots;
      made.push_back(strategies::makeStrategy("none", s));
      for (std::size_t i = 0; i < equipped.size(); ++i)
        made.push_back(strategies::makeStrategy("none", intruderScenario(s, equipped, i)));
      for (const auto& m : made) pilots.push_back(m.get());
      return flyReciprocal(s, equipped, pilots, policy, wind, 0.1);
    };
    const ReciprocalOutcome sphere = fly(e.scenario);
    e.scenario.well_clear = core::WellClearVolume::cylinder(1.5 * r_safe, 0.3 * r_safe);
    const ReciprocalOutcome cylinder = fly(e.scenario);
    EXPECT_EQ(cylinder.own.volume, core::VolumeKind::kCylinder);
    EXPECT_EQ(cylinder.pairs, sphere.pairs);
    if (equipped.size() == 1) {
      ++single;
      EXPECT_EQ(sphere.losses, sphere.own.loss_of_separation ? 1u : 0u) << index;
      EXPECT_EQ(sphere.near_collisions, sphere.own.d_min_m < 0.1 * r_safe ? 1u : 0u) << index;
      EXPECT_EQ(cylinder.losses, cylinder.own.loss_of_separation ? 1u : 0u) << index;
      EXPECT_EQ(cylinder.near_collisions, cylinder.own.nmac ? 1u : 0u) << index;
    }
    std::uint32_t own_losses = 0;
    for (std::size_t i = 0; i < equipped.size(); ++i) own_losses += cylinder.own.intruder_loss[i] ? 1 : 0;
    EXPECT_GE(cylinder.losses, own_losses) << index;  // the ownship's pairs are among the equipped pairs
    cylinder_losses += static_cast<int>(cylinder.losses);
    differ += cylinder.losses != sphere.losses ? 1 : 0;
  }
  EXPECT_GT(single, 50);
  EXPECT_GT(cylinder_losses, 10);  // not vacuous
  EXPECT_GT(differ, 0);            // the volume, not the sphere, decided
}

// replay's flight of one record (eval::sweepRecord: the encounter with one strategy of the spec) is the sweep's
// record of it, line for line, for every equipage, with and without a right-of-way rule.
TEST(SweepRecord, OneStrategyFlownAloneIsTheSweepsRecordOfIt) {
  int compared = 0, with_pairs = 0;
  for (const char* equipage : {"own", "all", "own,all"}) {
    for (const char* rule : {"", "rules-of-the-air"}) {
      SweepSpec spec;
      spec.model = defaultModel();
      spec.seed = 8;
      spec.encounters = 6;
      spec.strategies = {"es", "orca", "none"};
      spec.right_of_way = rule;
      io::parseEquipage(equipage, spec, "--equipage");
      const SweepSlice slice = runSweep(spec, 0, spec.encounters, 1);
      for (const SweepRecord& r : slice.records) {
        encounters::Encounter e;
        const SweepRecord again = sweepRecord(spec, r.index, r.strategy, &e);
        EXPECT_EQ(io::sweepLineJson(spec, e, again).dump(),
                  io::sweepLineJson(spec, encounters::generateEncounter(spec.model, spec.seed, r.index), r).dump())
            << equipage << " " << rule << " " << r.index << " " << r.strategy;
        ++compared;
        with_pairs += again.equipped_pair_losses > 0 || again.equipped_pairs > 0 ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(compared, 3 * 2 * 6 * 3);
  EXPECT_GT(with_pairs, 0);
  EXPECT_THROW((void)sweepRecord(SweepSpec{}, 0, 0), std::out_of_range);
}

}  // namespace
}  // namespace deconflict::eval
