// The page data of issue 19: the alert level as intervals from the full-resolution trace, and bands.csv per
// decision (the kinematic bands when present), with the ownship's track at each decision.
#include "page_data.hpp"
#include "test_support.hpp"

#include <deconflict/io/daa.hpp>
#include <deconflict/io/summary.hpp>

#include <gtest/gtest.h>

namespace deconflict::report {
namespace {

TEST(BandsPage, AlertLevelsAreTheTracesIntervalsAndBandsFollowTheDecisions) {
  const auto dir = test::scratchDir();
  const io::LoadedScenario loaded = io::loadRunFile(std::filesystem::path(DECONFLICT_SOURCE_DIR) / "scenarios" / "daa" / "head_on.daa");
  (void)io::runScenario(loaded, "es", dir, std::nullopt, true);
  const report::Run run = readRun(dir);
  const nlohmann::json page = runData(run, ReportOptions{});
  // Intervals: contiguous, covering the run, each a level 0..3, neighbours different; the level rises at some point.
  const nlohmann::json& levels = page["alert_levels"];
  ASSERT_FALSE(levels.empty());
  const Track& own = run.trace.tracks.front();
  EXPECT_EQ(levels.front()["start_s"], own[Col::t].front());
  EXPECT_EQ(levels.back()["end_s"], own[Col::t].back());
  int highest = 0;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    highest = std::max(highest, levels[k]["level"].get<int>());
    if (k > 0) {
      EXPECT_EQ(levels[k]["start_s"], levels[k - 1]["end_s"]);
      EXPECT_NE(levels[k]["level"], levels[k - 1]["level"]);
    }
  }
  EXPECT_GE(highest, 1);
  // Bands: one entry per decision, kinematic, each list covering the dimension.
  const nlohmann::json& bands = page["bands"];
  ASSERT_TRUE(bands.is_object());
  EXPECT_EQ(bands["manoeuvre"], "kinematic");
  const std::size_t n = bands["t"].size();
  EXPECT_GE(n, 100u);
  EXPECT_EQ(bands["horizontal_direction_deg"].size(), n);
  EXPECT_EQ(bands["vertical_speed_mps"].size(), n);
  EXPECT_EQ(bands["track_deg"].size(), n);
  for (std::size_t j = 0; j < n; ++j) {
    const nlohmann::json& d = bands["horizontal_direction_deg"][j];
    ASSERT_FALSE(d.empty());
    EXPECT_EQ(d.front()[0], -180.0);
    EXPECT_EQ(d.back()[1], 180.0);
  }
  // Without bands.csv: no bands, nothing else changes.
  std::filesystem::remove(dir / "bands.csv");
  nlohmann::json without = runData(readRun(dir), ReportOptions{});
  EXPECT_FALSE(without.contains("bands"));
  nlohmann::json with = page;
  with.erase("bands");
  EXPECT_EQ(with, without);
}

}  // namespace
}  // namespace deconflict::report
