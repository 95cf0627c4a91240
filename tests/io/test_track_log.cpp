// tracks.json: es-robust's estimates of each intruder against the truth, and its tube at the closest approach,
// written by `run` and read by the report.
#include <deconflict/io/summary.hpp>
#include <deconflict/io/trace_reader.hpp>
#include <deconflict/report/report.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace deconflict::io {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / "deconflict_track_log" / name;
  fs::remove_all(d);
  return d;
}

LoadedScenario case3() { return loadScenario(fs::path(DECONFLICT_SOURCE_DIR) / "scenarios/paper/case3.yaml"); }

// Case 3's intruder flies a constant turn with climb, exactly one of the tracker's models: from its second report on,
// the estimated turn rate is the true one, and the predicted tube at the closest approach holds the true position
// (with one report it is a straight line, and the turn leaves that tube: the first entry says so).
TEST(TrackLog, ConstantTurnIntruderIsEstimatedExactlyAndStaysInsideItsTube) {
  const fs::path dir = freshDir("case3");
  const RunOutputs r = runScenario(case3(), "es-robust", dir);
  const io::Run run = readRun(dir);
  ASSERT_TRUE(run.tracks.is_object());
  const auto& intruders = run.tracks["intruders"];
  ASSERT_EQ(intruders.size(), 1u);
  const auto& b = intruders[0];
  EXPECT_EQ(b["id"], "b");
  EXPECT_DOUBLE_EQ(b["t_cpa_s"].get<double>(), std::round(r.flown.run.metrics.t_d_min_s * 1e6) / 1e6);
  const std::size_t n = b["t_s"].size();
  ASSERT_GT(n, 50u);  // one entry per decision of a 100 s flight
  int checked = 0, predicted = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double truth = b["turn_rate_true_deg_s"][k].get<double>();
    EXPECT_NEAR(truth, -0.0523 * 180.0 / M_PI, 1e-5) << "k " << k;  // the central difference of the true velocity
    if (b["reports"][k].get<int>() >= 2) {
      EXPECT_NEAR(b["turn_rate_est_deg_s"][k].get<double>(), truth, 1e-5) << "k " << k;
      ++checked;
    }
    // With one report the tracker knows only a straight line: the turn is outside that tube, as it should be.
    if (b["cpa_inside"][k].get<int>() < 0 || b["reports"][k].get<int>() < 2) continue;
    ++predicted;
    EXPECT_EQ(b["cpa_inside"][k].get<int>(), 1) << "k " << k;
    EXPECT_LE(b["cpa_error_m"][k].get<double>(), b["cpa_tube_radius_m"][k].get<double>()) << "k " << k;
    EXPECT_NEAR(b["lookahead_s"][k].get<double>() + b["t_s"][k].get<double>(), b["t_cpa_s"].get<double>(), 0.011);
  }
  EXPECT_GT(checked, 50);
  EXPECT_GT(predicted, 10);  // the decisions before the closest approach
  EXPECT_EQ(b["cpa_inside"][0].get<int>(), 0);  // the first decision, one report: a line, and the truth outside
  // After it nothing is predicted for it.
  EXPECT_EQ(b["cpa_inside"][n - 1].get<int>(), -1);
}

TEST(TrackLog, OnlyEsRobustWritesTracks) {
  const fs::path dir = freshDir("case3-es");
  runScenario(case3(), "es", dir);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "tracks.json"));
  EXPECT_TRUE(readRun(dir).tracks.is_null());
}

TEST(TrackLog, ReportCarriesTheEstimates) {
  const fs::path dir = freshDir("case3-report");
  runScenario(case3(), "es-robust", dir);
  report::writeReport({dir}, dir / "report.html", report::ReportOptions{});
  std::ifstream in(dir / "report.html");
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_NE(html.str().find("turn_rate_est_deg_s"), std::string::npos);
  EXPECT_NE(html.str().find("cpa_tube_radius_m"), std::string::npos);
}

TEST(TrackLog, MalformedTracksFileNamesIt) {
  const fs::path dir = freshDir("case3-bad");
  runScenario(case3(), "es-robust", dir);
  std::ofstream(dir / "tracks.json") << "[1, 2]";
  try {
    readRun(dir);
    FAIL() << "a tracks.json without intruders was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tracks.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace deconflict::io
