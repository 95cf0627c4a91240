// Reports of real runs: flown through the io layer from a fixture scenario and from paper case 6 (600 s), then
// written, read back and checked for what the page needs, determinism, self-containment and size.
#include "page_data.hpp"
#include "render.hpp"
#include "trace.hpp"

#include "test_support.hpp"

#include <deconflict/io/scenario.hpp>
#include <deconflict/io/summary.hpp>
#include <deconflict/report/report.hpp>
#include <deconflict/sim/sensing.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace deconflict::report {
namespace {

namespace fs = std::filesystem;
using test::readFile;
using test::scratchDir;
using test::writeFile;
using ::testing::HasSubstr;

const fs::path kFixture = fs::path(DECONFLICT_REPORT_TEST_DATA) / "encounter.yaml";

fs::path flyFixture(const fs::path& dir, const std::string& strategy = "es") {
  const auto loaded = io::loadScenario(kFixture);
  io::runScenario(loaded, strategy, dir);
  return dir;
}

// Every build of this repository embeds Plotly (scripts/install-deps.sh runs npm ci; CMake only warns when it is
// missing). A build without it is broken, so the tests that need it fail on it rather than skip. (An assertion,
// not a helper: a failure or skip inside a helper returns to a test that keeps running.)
constexpr bool kHavePlotly = DECONFLICT_HAVE_PLOTLY != 0;
constexpr const char* kNoPlotly =
    "this build has no plotly.min.js to embed (run scripts/install-deps.sh, then reconfigure)";

bool containsTime(const nlohmann::json& t, double time) {
  for (const auto& v : t)
    if (v.is_number() && std::abs(v.get<double>() - time) < 1e-6) return true;
  return false;
}

TEST(PageData, ARunIsNamedByItsDirectoryNotByItsPath) {
  const auto dir = flyFixture(scratchDir() / "named-run");
  report::Run run = readRun(dir);
  EXPECT_EQ(runData(run, {})["dir"], "named-run");
  run.dir = dir.string() + "/";  // as a shell completes it
  EXPECT_EQ(runData(run, {})["dir"], "named-run");
  EXPECT_THAT(pageData({run}, {}, nullptr).dump(), ::testing::Not(HasSubstr(dir.parent_path().string())));
}

TEST(PageData, DecimatedRunKeepsPhaseChangesAndTheMinimum) {
  const auto dir = flyFixture(scratchDir() / "run");
  const report::Run run = readRun(dir);
  ReportOptions options;
  options.max_points_per_trace = 200;  // far below the 10001 samples, so decimation has to choose
  const auto data = runData(run, options);

  EXPECT_EQ(data["samples"], 10001);
  EXPECT_LE(data["plotted_samples"].get<std::size_t>(), 200u + 12u);
  const auto& t = data["t"];
  // Every phase interval starts at a plotted sample, so the colouring changes exactly where the phase does.
  ASSERT_GE(data["phases"].size(), 3u);  // nominal, avoiding, ..., nominal
  EXPECT_EQ(data["phases"][0]["phase"], "nominal");
  EXPECT_EQ(data["phases"][1]["phase"], "avoiding");
  for (const auto& p : data["phases"]) EXPECT_TRUE(containsTime(t, p["start_s"].get<double>())) << p.dump();
  // The closest approach is plotted, and agrees with the summary.
  ASSERT_TRUE(data.contains("closest"));
  const double t_min = data["closest"]["t_s"].get<double>();
  EXPECT_NEAR(t_min, run.summary["t_d_min_s"].get<double>(), 0.006);
  EXPECT_TRUE(containsTime(t, t_min));
  ASSERT_EQ(data["minima"].size(), 1u);
  EXPECT_NEAR(data["minima"][0]["d_m"].get<double>(), run.summary["d_min_m"].get<double>(), 0.01);
  double plotted_min = 1e300;
  for (const auto& d : data["intruders"][0]["distance_m"])
    if (d.is_number()) plotted_min = std::min(plotted_min, d.get<double>());
  EXPECT_NEAR(plotted_min, run.summary["d_min_m"].get<double>(), 0.01);  // the plotted curve reaches the minimum
}

TEST(PageData, EventsListFirstAlertStagesAndEnd) {
  const auto dir = flyFixture(scratchDir() / "run");
  const auto data = runData(readRun(dir), {});
  std::string kinds;
  for (const auto& e : data["events"]["list"]) kinds += e["kind"].get<std::string>() + " ";
  EXPECT_THAT(kinds, HasSubstr("start alert"));
  EXPECT_THAT(kinds, HasSubstr("stage"));
  EXPECT_THAT(kinds, HasSubstr("dmin"));
  EXPECT_THAT(kinds, ::testing::EndsWith("end "));
  const auto& first_alert = data["events"]["list"][1];
  EXPECT_EQ(first_alert["kind"], "alert");
  EXPECT_NEAR(first_alert["t_s"].get<double>(), data["summary"]["episodes"][0]["start_s"].get<double>(), 1e-6);
}

TEST(PageData, RunsOfOneScenarioOverlayInOneSection) {
  const auto root = scratchDir();
  flyFixture(root / "es", "es");
  flyFixture(root / "none", "none");
  const auto page = pageData({readRun(root / "es"), readRun(root / "none")}, {}, nullptr);
  ASSERT_EQ(page["sections"].size(), 1u);
  ASSERT_EQ(page["sections"][0]["runs"].size(), 2u);
  EXPECT_EQ(page["sections"][0]["runs"][0]["label"], "es");
  EXPECT_EQ(page["sections"][0]["runs"][1]["label"], "none");
}

TEST(Report, SameInputSameBytesAndSelfContained) {
  ASSERT_TRUE(kHavePlotly) << kNoPlotly;
  const auto root = scratchDir();
  const auto dir = flyFixture(root / "run");
  writeReport({dir}, root / "a.html");
  writeReport({dir}, root / "b.html");
  const std::string a = readFile(root / "a.html"), b = readFile(root / "b.html");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_THAT(a, HasSubstr("plotly.js v"));           // Plotly inlined
  EXPECT_THAT(a, ::testing::Not(HasSubstr("<script src")));  // nothing fetched at view time
  EXPECT_THAT(a, ::testing::Not(HasSubstr("<link")));
  EXPECT_THAT(a, ::testing::Not(HasSubstr("DECONFLICT:")));  // every marker of the template filled
  EXPECT_THAT(a, HasSubstr("<title>deconflict report</title>"));
}

TEST(Report, TitleAndDataAreEscaped) {
  ASSERT_TRUE(kHavePlotly) << kNoPlotly;
  const auto root = scratchDir();
  const auto dir = flyFixture(root / "run");
  ReportOptions options;
  options.title = "</script><b>x & y</b>";
  writeReport({dir}, root / "r.html", options);
  const std::string html = readFile(root / "r.html");
  EXPECT_THAT(html, HasSubstr("&lt;/script&gt;&lt;b&gt;x &amp; y&lt;/b&gt;"));
  EXPECT_THAT(html, ::testing::Not(HasSubstr("</script><b>")));  // the data element cannot be closed by the title
}

// A page's scripts cannot close their element early: every "</script", in any case (the HTML tokenizer matches an
// end tag's name without regard to case), becomes "<\/script"; every other "</" is left as it is.
TEST(Report, EmbeddedScriptsCannotCloseTheirElementInAnyCase) {
  ASSERT_TRUE(kHavePlotly) << kNoPlotly;
  const std::string tpl =
      "<!--DECONFLICT:HEAD-->\n<title><!--DECONFLICT:TITLE--></title><style>/*DECONFLICT:CSS*/</style>"
      "<script>/*DECONFLICT:PLOTLY*/</script><script>/*DECONFLICT:PAGE*/</script>"
      "<script type=\"application/json\">DECONFLICT:DATA</script><script>/*DECONFLICT:SCRIPT*/</script>";
  const std::string script = "a='</script>';b='</SCRIPT >';c='</ScRiPt';d='</scrip';e='<//script';f='</</script';g='</scr";
  const std::string html = renderPage({tpl, "", script}, nlohmann::json::object(), "t");
  const std::size_t at = html.rfind("<script>a=");
  ASSERT_NE(at, std::string::npos);  // (not the whole page in a message: Plotly is 3.6 MB)
  EXPECT_EQ(html.substr(at), "<script>a='<\\/script>';b='<\\/SCRIPT >';c='<\\/ScRiPt';d='</scrip';e='<//script';"
                             "f='</<\\/script';g='</scr</script>");
}

TEST(Report, LongRunStaysUnderTenMegabytes) {
  ASSERT_TRUE(kHavePlotly) << kNoPlotly;
  const fs::path scenario = fs::path(DECONFLICT_SOURCE_DIR) / "scenarios" / "paper" / "case6.yaml";
  ASSERT_TRUE(fs::exists(scenario)) << scenario << " not found";
  const auto root = scratchDir();
  io::runScenario(io::loadScenario(scenario), "es", root / "case6");
  writeReport({root / "case6"}, root / "case6.html");
  const auto bytes = fs::file_size(root / "case6.html");
  EXPECT_LT(bytes, 10u * 1000u * 1000u);
  const auto data = runData(readRun(root / "case6"), {});
  EXPECT_GE(data["samples"].get<std::size_t>(), 60000u);
  EXPECT_LE(data["plotted_samples"].get<std::size_t>(), 3000u + 40u);
}

TEST(Report, PaperDirectoryGivesOneSectionPerCaseAndTheTable) {
  ASSERT_TRUE(kHavePlotly) << kNoPlotly;
  const auto root = scratchDir();
  flyFixture(root / "case1");
  flyFixture(root / "case3");
  writeFile(root / "paper.json",
            R"({"cases":[{"case":1,"paper":{"d_min_minus_r_safe_m":46.2},"measured":{"d_min_minus_r_safe_m":40.0}},)"
            R"({"case":2,"paper":{},"measured":{}},{"case":3,"paper":{},"measured":{}}],"table8":[]})");
  const auto dirs = paperRunDirs(root);
  ASSERT_EQ(dirs.size(), 2u);  // case 2 has no directory
  EXPECT_EQ(dirs[0], root / "case1");
  EXPECT_EQ(dirs[1], root / "case3");
  writePaperReport(root, root / "report.html");
  const std::string html = readFile(root / "report.html");
  EXPECT_THAT(html, HasSubstr("<title>deconflict: the paper's cases</title>"));
  EXPECT_THAT(html, HasSubstr("\"d_min_minus_r_safe_m\":46.2"));
}

TEST(Report, ErrorsNameTheFile) {
  const auto root = scratchDir();
  EXPECT_THAT([&] { writeReport({root / "missing"}, root / "r.html"); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr((root / "missing" / "summary.json").string())));
  EXPECT_THAT([&] { (void)paperRunDirs(root); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr((root / "paper.json").string() + ": cannot open")));
  writeFile(root / "paper.json", R"({"cases": 3})");
  EXPECT_THAT([&] { (void)paperRunDirs(root); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("paper.json: cases: expected a list")));
  EXPECT_THAT([&] { writeReport({}, root / "r.html"); }, ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("no run directory")));
}

// Paper case 5 avoids from its first sample: the first alert is the start, as summary.json's first_alert_s says,
// and no later change back to avoiding is called the first alert.
TEST(PageData, AvoidingFromTheFirstSampleIsTheFirstAlert) {
  const fs::path scenario = fs::path(DECONFLICT_SOURCE_DIR) / "scenarios" / "paper" / "case5.yaml";
  const auto dir = scratchDir() / "case5";
  io::runScenario(io::loadScenario(scenario), "es", dir);
  report::Run run = readRun(dir);
  ASSERT_EQ(run.summary["flight"]["first_alert_s"], 0.0);
  for (const bool with_summary_field : {true, false}) {
    if (!with_summary_field) run.summary.erase("flight");  // an older summary: the first sample not nominal
    const auto list = runData(run, {})["events"]["list"];
    std::vector<nlohmann::json> alerts;
    for (const auto& e : list) {
      if (e["kind"] == "alert") alerts.push_back(e);
      else EXPECT_THAT(e["text"].get<std::string>(), ::testing::Not(HasSubstr("first alert"))) << e.dump();
    }
    ASSERT_EQ(alerts.size(), 1u) << list.dump();
    EXPECT_EQ(alerts[0]["t_s"], 0.0);
    EXPECT_THAT(alerts[0]["text"].get<std::string>(), HasSubstr("start, phase avoiding; first alert, avoidance starts"));
  }
}

TEST(PageData, NeverAlertedHasNoAlertEvent) {
  const auto data = runData(readRun(flyFixture(scratchDir() / "none", "none")), {});
  ASSERT_TRUE(data["summary"]["flight"]["first_alert_s"].is_null());
  for (const auto& e : data["events"]["list"]) EXPECT_NE(e["kind"], "alert") << e.dump();
}

// commands_within_limits speaks of the applied commands; what was requested beyond a limit is counted beside it.
TEST(PageData, RequestedCommandsBeyondTheLimitsAreCountedAtTheDecisions) {
  const fs::path scenario = fs::path(DECONFLICT_SOURCE_DIR) / "scenarios" / "paper" / "case1.yaml";
  const auto root = scratchDir();
  io::runScenario(io::loadScenario(scenario), "es", root / "es");
  const report::Run run = readRun(root / "es");
  ASSERT_TRUE(run.summary["commands_within_limits"].get<bool>());
  ASSERT_GT(run.summary["bank_cmd_requested_max_deg"].get<double>(), run.summary["limits"]["bank_max_deg"].get<double>());
  const CommandChecks checks = commandChecks(run);
  EXPECT_EQ(checks.decisions, run.summary["decisions"].get<std::size_t>());
  // Counted independently: the requested bank at every t = k t_sam before the end.
  const Track& own = run.trace.tracks.front();
  const double t_sam = run.summary["t_sam_s"].get<double>(), limit = run.summary["limits"]["bank_max_deg"].get<double>();
  std::size_t beyond = 0, decisions = 0;
  for (std::size_t k = 0; k + 1 < own.size(); ++k) {
    const double t = own[Col::t][k];
    if (std::abs(t / t_sam - std::round(t / t_sam)) > 1e-6) continue;
    ++decisions;
    if (std::abs(own[Col::bank_cmd_req][k]) > limit + 1e-3) ++beyond;
  }
  EXPECT_EQ(checks.decisions, decisions);
  EXPECT_EQ(checks.bank_beyond_limit, beyond);
  EXPECT_GT(beyond, 0u);
  EXPECT_EQ(checks.elevation_beyond_limit, 0u);  // case 1 stays level within its climb and dive limits
  const auto data = runData(run, {});
  EXPECT_EQ(data["requested_beyond_limits"]["bank_cmd"], beyond);
  EXPECT_EQ(data["requested_beyond_limits"]["decisions"], decisions);
  io::runScenario(io::loadScenario(scenario), "none", root / "none");
  const CommandChecks none = commandChecks(readRun(root / "none"));
  EXPECT_EQ(none.bank_beyond_limit + none.elevation_beyond_limit + none.turn_rate_beyond_limit, 0u);
}

// With imperfect sensing, run writes what the strategy saw (reports.csv), and the page carries it for its dots and
// its snapshot view. (io's TeeSink once dropped every report, leaving a header alone.)
TEST(PageData, ImperfectSensingRunCarriesWhatTheStrategySaw) {
  auto loaded = io::loadScenario(kFixture);
  loaded.scenario.sensing = *sim::sensingPreset("adsb-poor");
  const auto dir = scratchDir() / "sensed";
  io::runScenario(loaded, "es", dir);
  const report::Run run = readRun(dir);
  ASSERT_EQ(run.reports.size(), 2u);  // the ownship's navigation estimate and intruder b
  const auto decisions = run.summary["decisions"].get<std::size_t>();
  EXPECT_EQ(run.reports[0].t_s.size(), decisions);  // the navigation estimate, at every decision
  EXPECT_LE(run.reports[1].t_s.size(), decisions);  // the intruder, where a report was seen (dropouts)
  EXPECT_GT(run.reports[1].t_s.size(), decisions / 2);
  const auto data = runData(run, {});
  ASSERT_EQ(data["reports"].size(), 2u);
  EXPECT_EQ(data["reports"][1]["id"], "b");
}

// A browser reads every JSON number as a double: seeds, and any integer beyond 2^53, go into the page as strings.
TEST(Report, SeedsBeyondTwoToThe53AreWrittenExactly) {
  nlohmann::json j = {{"seed", 12805174699507327414ull},
                      {"runs", {{{"seed", 3}, {"count", 9007199254740993ull}, {"small", 9007199254740992ull}}}},
                      {"negative", -9007199254740993ll}, {"x", 1.5}};
  exactInBrowser(j);
  EXPECT_EQ(j["seed"], "12805174699507327414");
  EXPECT_EQ(j["runs"][0]["seed"], "3");
  EXPECT_EQ(j["runs"][0]["count"], "9007199254740993");
  EXPECT_EQ(j["runs"][0]["small"], 9007199254740992ull);  // 2^53 itself is exact
  EXPECT_EQ(j["negative"], "-9007199254740993");
  EXPECT_EQ(j["x"], 1.5);

  ASSERT_TRUE(kHavePlotly) << kNoPlotly;
  auto loaded = io::loadScenario(kFixture);
  loaded.scenario.seed = 12805174699507327414ull;
  const auto root = scratchDir();
  io::runScenario(loaded, "es", root / "run");
  writeReport({root / "run"}, root / "r.html");
  const std::string html = readFile(root / "r.html");
  EXPECT_THAT(html, HasSubstr("\"seed\":\"12805174699507327414\""));
  EXPECT_THAT(html, ::testing::Not(HasSubstr("\"seed\":12805174699507327414")));
}

}  // namespace
}  // namespace deconflict::report
