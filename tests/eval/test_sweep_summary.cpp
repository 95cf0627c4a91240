// The sweep's statistics (eval::summarizeSweep) on records made by hand, where every count is known: the paired
// comparison with `none` (induced, resolved, closer, the paired risk ratio and its interval), the rule that puts
// `none` beside every sweep's strategies, and the renderings (summary.json, summary.md) of the same struct.
#include <deconflict/eval/sweep_summary.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/types.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace deconflict::eval {
namespace {

SweepSpec specOf(std::vector<std::string> strategies, std::uint64_t encounters) {
  SweepSpec spec;
  spec.model_file = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml";
  spec.model = io::loadEncounterModel(spec.model_file);
  spec.seed = 1;
  spec.encounters = encounters;
  spec.strategies = std::move(strategies);
  return spec;
}

SweepRecord record(std::uint64_t index, std::uint32_t strategy, double d_min_m, double r_safe_m = 400.0) {
  SweepRecord r;
  r.index = index;
  r.strategy = strategy;
  r.intruders = 1;
  r.r_safe_m = r_safe_m;
  r.outcome.d_min_m = d_min_m;
  r.outcome.intruder_d_min_m[0] = d_min_m;
  r.outcome.loss_of_separation = d_min_m < r_safe_m;
  r.outcome.well_clear_ratio = d_min_m / r_safe_m;  // the sphere's, as sim::simulate gives it
  r.outcome.intruder_loss[0] = r.outcome.loss_of_separation;
  return r;
}

// (es d_min, none d_min) per encounter, r_safe 400 m: both lose, es induces a loss, es resolves none's, neither
// loses but es ends closer, neither loses and es ends farther.
std::vector<SweepRecord> fiveEncounters() {
  const double pairs[5][2] = {{100, 200}, {300, 500}, {450, 50}, {410, 420}, {600, 500}};
  std::vector<SweepRecord> records;
  for (std::uint64_t e = 0; e < 5; ++e) {
    records.push_back(record(e, 0, pairs[e][0]));
    records.push_back(record(e, 1, pairs[e][1]));
  }
  return records;
}

TEST(SweepSummary, InducedResolvedAndCloserCountedPairwiseWithNone) {
  const SweepSpec spec = specOf({"es", "none"}, 5);
  const SweepSummary s = summarizeSweep(spec, fiveEncounters());
  ASSERT_EQ(s.none_index, std::optional<std::size_t>(1));
  EXPECT_TRUE(s.complete);
  ASSERT_EQ(s.per_strategy.size(), 2u);
  const StrategySummary& es = s.per_strategy[0];
  EXPECT_EQ(es.loss_of_separation.count, 2u);
  ASSERT_TRUE(es.versus_none);
  const VersusNone& v = *es.versus_none;
  EXPECT_EQ(v.encounters, 5u);
  EXPECT_EQ(v.both_lost, 1u);
  EXPECT_EQ(v.induced.count, 1u);
  EXPECT_EQ(v.resolved.count, 1u);
  EXPECT_EQ(v.closer.count, 3u);  // encounters 0, 1 and 3
  EXPECT_DOUBLE_EQ(*v.induced.rate, 0.2);
  const Interval w = wilsonInterval(1, 5);
  EXPECT_EQ(v.induced.wilson95.lo, w.lo);
  EXPECT_EQ(v.induced.wilson95.hi, w.hi);
  // RR = (1 + 1) / (1 + 1) = 1; Var ln RR = (1 + 1) / (2 * 2).
  ASSERT_TRUE(v.risk_ratio.value && v.risk_ratio.ci95);
  EXPECT_DOUBLE_EQ(*v.risk_ratio.value, 1.0);
  EXPECT_DOUBLE_EQ(v.risk_ratio.ci95->lo, std::exp(-kZ95 * std::sqrt(0.5)));
  EXPECT_DOUBLE_EQ(v.risk_ratio.ci95->hi, std::exp(kZ95 * std::sqrt(0.5)));
  // none against itself: nothing induced or resolved, RR exactly 1 with a zero-width interval.
  const VersusNone& n = *s.per_strategy[1].versus_none;
  EXPECT_EQ(n.induced.count, 0u);
  EXPECT_EQ(n.resolved.count, 0u);
  EXPECT_EQ(n.closer.count, 0u);
  EXPECT_EQ(*n.risk_ratio.value, 1.0);
  EXPECT_EQ(n.risk_ratio.ci95->lo, 1.0);
  EXPECT_EQ(n.risk_ratio.ci95->hi, 1.0);
}

TEST(SweepSummary, CloserThanNoneIsStrictlyBelowNonesDMin) {
  // Encounters 0 (100 < 200), 1 (300 < 500) and 3 (410 < 420): three; a tie is not closer.
  std::vector<SweepRecord> records = fiveEncounters();
  records[9].outcome.d_min_m = 600;  // encounter 4: a tie
  const SweepSummary s = summarizeSweep(specOf({"es", "none"}, 5), records);
  EXPECT_EQ(s.per_strategy[0].versus_none->closer.count, 3u);
}

TEST(PairedRiskRatio, ExactValueAndLogNormalInterval) {
  // 2 lost by both, 1 induced, 3 resolved: RR = 3 / 5, Var ln RR = 4 / 15.
  const PairedRiskRatio rr = pairedRiskRatio(2, 1, 3);
  ASSERT_TRUE(rr.value && rr.ci95);
  EXPECT_DOUBLE_EQ(*rr.value, 0.6);
  const double se = std::sqrt(4.0 / 15.0);
  EXPECT_DOUBLE_EQ(rr.ci95->lo, 0.6 * std::exp(-kZ95 * se));
  EXPECT_DOUBLE_EQ(rr.ci95->hi, 0.6 * std::exp(kZ95 * se));
  // With every loss of none's shared (resolved = 0 = induced), the ratio is 1 with no spread: the paired design.
  const PairedRiskRatio same = pairedRiskRatio(7, 0, 0);
  EXPECT_EQ(*same.value, 1.0);
  EXPECT_EQ(same.ci95->lo, 1.0);
  EXPECT_EQ(same.ci95->hi, 1.0);
}

TEST(PairedRiskRatio, NoLossWithTheStrategyGivesZeroWithAHalfLossUpperBound) {
  const PairedRiskRatio rr = pairedRiskRatio(0, 0, 300);
  ASSERT_TRUE(rr.value && rr.ci95);
  EXPECT_EQ(*rr.value, 0.0);
  EXPECT_EQ(rr.ci95->lo, 0.0);
  EXPECT_DOUBLE_EQ(rr.ci95->hi, 0.5 / 300.0 * std::exp(kZ95 * std::sqrt(300.5 / 150.0)));
}

TEST(PairedRiskRatio, NoLossWithNoneGivesNoRatio) {
  const PairedRiskRatio rr = pairedRiskRatio(0, 4, 0);
  EXPECT_FALSE(rr.value);
  EXPECT_FALSE(rr.ci95);
}

TEST(SweepSummary, WithoutNoneThereIsNoPairedComparison) {
  std::vector<SweepRecord> records;
  for (std::uint64_t e = 0; e < 3; ++e) records.push_back(record(e, 0, 100.0 * static_cast<double>(e + 1)));
  const SweepSummary s = summarizeSweep(specOf({"es"}, 4), records);
  EXPECT_FALSE(s.none_index);
  EXPECT_FALSE(s.complete);
  EXPECT_EQ(s.encounters_done, 3u);
  EXPECT_FALSE(s.per_strategy[0].versus_none);
  EXPECT_FALSE(s.per_strategy[0].risk_ratio_vs_none);
  const auto j = io::sweepSummaryJson(specOf({"es"}, 4), records);
  for (const char* key : {"induced_loss_of_separation", "resolved_loss_of_separation", "risk_ratio", "closer_than_none"})
    EXPECT_TRUE(j["per_strategy"][0][key].is_null()) << key;
}

TEST(SweepSummary, RecordsThatAreNotWholeEncountersOrOutOfOrderAreRefused) {
  std::vector<SweepRecord> records = fiveEncounters();
  records.pop_back();
  EXPECT_THROW((void)summarizeSweep(specOf({"es", "none"}, 5), records), PreconditionError);
  records = fiveEncounters();
  std::swap(records[2], records[3]);
  EXPECT_THROW((void)summarizeSweep(specOf({"es", "none"}, 5), records), PreconditionError);
}

TEST(SweepStrategies, NoneIsAppendedOnceAndTheOrderKept) {
  EXPECT_EQ(withReference({"es", "mvp"}), (std::vector<std::string>{"es", "mvp", "none"}));
  EXPECT_EQ(withReference({"none", "es"}), (std::vector<std::string>{"none", "es"}));
  EXPECT_EQ(withReference({"es", "none", "mvp"}), (std::vector<std::string>{"es", "none", "mvp"}));
  EXPECT_EQ(withReference({}), (std::vector<std::string>{"none"}));
}

// summary.json and summary.md render the struct: the same counts, rates and intervals, rounded to 6 decimals.
TEST(SweepSummary, SummaryJsonAndMarkdownRenderTheStruct) {
  const SweepSpec spec = specOf({"es", "none"}, 5);
  const SweepSummary s = summarizeSweep(spec, fiveEncounters());
  const auto j = io::sweepSummaryJson(spec, fiveEncounters());
  const auto& es = j["per_strategy"][0];
  EXPECT_EQ(es["induced_loss_of_separation"]["count"], 1);
  EXPECT_EQ(es["induced_loss_of_separation"]["rate"], 0.2);
  EXPECT_EQ(es["induced_loss_of_separation"]["wilson95"][1], io::round6(s.per_strategy[0].versus_none->induced.wilson95.hi));
  EXPECT_EQ(es["resolved_loss_of_separation"]["count"], 1);
  EXPECT_EQ(es["closer_than_none"]["count"], 3);
  EXPECT_EQ(es["risk_ratio"]["value"], 1.0);
  EXPECT_EQ(es["risk_ratio"]["lost_by_both"], 1);
  EXPECT_EQ(es["risk_ratio"]["ci95"][0], io::round6(std::exp(-kZ95 * std::sqrt(0.5))));
  EXPECT_EQ(es["risk_ratio_vs_none"]["value"], 1.0);  // the unpaired figure keeps its name and value
  const std::string md = io::sweepSummaryMarkdown(j);
  EXPECT_NE(md.find("| es | 1 (20.00 % [3.62, 62.45]) | 1 (20.00 % [3.62, 62.45]) | 1 | 3 (60.00 % [23.07, 88.24]) | "
                    "1.0000 [0.2501, 3.9984] |"),
            std::string::npos)
      << md;
}

// Against a cylinder or do365 the tables count the volume's losses, its ratio under its own name, and near
// collisions as the NMAC cylinder's, whatever d_min says.
TEST(SweepSummary, AnotherVolumeIsCountedAndNamedAsItself) {
  SweepSpec spec = specOf({"es", "none"}, 2);
  spec.model.well_clear = core::WellClearVolume::do365();
  std::vector<SweepRecord> records;
  for (std::uint64_t e = 0; e < 2; ++e) {
    for (std::uint32_t k = 0; k < 2; ++k) {
      SweepRecord r = record(e, k, 50.0);  // inside r_safe's sphere and 0.1 r_safe: the sphere's loss and near collision
      r.outcome.volume = core::VolumeKind::kDo365;
      r.outcome.well_clear_ratio = k == 0 ? 1.5 : 0.5;  // es well clear of do365, none not
      r.outcome.loss_of_separation = r.outcome.well_clear_ratio < 1.0;
      r.outcome.intruder_loss[0] = r.outcome.loss_of_separation;
      r.outcome.nmac = k == 1 && e == 0;
      records.push_back(r);
    }
  }
  const SweepSummary s = summarizeSweep(spec, records);
  EXPECT_EQ(s.per_strategy[0].loss_of_separation.count, 0u);
  EXPECT_EQ(s.per_strategy[1].loss_of_separation.count, 2u);
  EXPECT_EQ(s.per_strategy[0].near_collision.count, 0u);
  EXPECT_EQ(s.per_strategy[1].near_collision.count, 1u);
  EXPECT_EQ(s.per_strategy[1].by_intruder_motion[0].loss_of_separation.count, 2u);
  const auto j = io::sweepSummaryJson(spec, records);
  const auto& es = j["per_strategy"][0];
  EXPECT_FALSE(es.contains("d_min_over_r_safe"));
  EXPECT_EQ(es["well_clear_ratio"]["p50"], 1.5);
  EXPECT_EQ(es["worst"][0]["well_clear_ratio"], 1.5);
  EXPECT_EQ(es["by_intruder_count"]["1"]["well_clear_ratio_p50"], 1.5);
  EXPECT_EQ(j["model"]["well_clear"]["volume"], "do365");
  EXPECT_EQ(j["r_collision"], "inside the NMAC cylinder: horizontal distance < 152.4 m and vertical < 30.48 m");
  const std::string md = io::sweepSummaryMarkdown(j);
  EXPECT_NE(md.find("well-clear ratio p01"), std::string::npos) << md;
  EXPECT_EQ(md.find("d_min/r_safe"), std::string::npos) << md;
}

}  // namespace
}  // namespace deconflict::eval
