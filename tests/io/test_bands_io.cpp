// Bands at the edges: decide --bands's JSON shape (a contract), its headings in the project's convention, bands.csv's
// header and rows as read back, run --bands writing it (and nothing else changing without it), and the paper cases'
// bands by the solver's methods against the fixed scan.
#include <deconflict/io/bands_csv.hpp>
#include <deconflict/io/daa.hpp>
#include <deconflict/io/decide.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/io/summary.hpp>
#include <deconflict/eval/flight.hpp>
#include <deconflict/sim/bands_observer.hpp>
#include <deconflict/strategies/registry.hpp>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace deconflict::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kHeadOn =
    R"({"ownship":{"position_m":[0,0,1000],"velocity_mps":[50,0,0]},"intruders":[{"id":"b","position_m":[6000,0,1000],"velocity_mps":[-50,0,0]}]})";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DecideBands, AnswersTheContractsNamesAndCoversEveryDimension) {
  const json out = json::parse(decideLine(kHeadOn, 1, true));
  ASSERT_FALSE(out.contains("error")) << out.dump();
  const std::set<std::string> regions{"none", "far", "mid", "near", "recovery"};
  for (const char* which : {"bands", "kinematic_bands"}) {
    ASSERT_TRUE(out.contains(which)) << which;
    const json& b = out[which];
    ASSERT_EQ(b.size(), 4u);
    for (const auto& [dim, unit] : {std::pair{"horizontal_direction", "rad"}, std::pair{"horizontal_speed", "mps"},
                                    std::pair{"vertical_speed", "mps"}, std::pair{"altitude", "m"}}) {
      ASSERT_TRUE(b.contains(dim)) << dim;
      const json& list = b[dim];
      ASSERT_FALSE(list.empty()) << dim;
      const std::string lo = std::string("lower_") + unit, hi = std::string("upper_") + unit;
      for (std::size_t k = 0; k < list.size(); ++k) {
        EXPECT_EQ(list[k].size(), 3u);
        EXPECT_TRUE(regions.count(list[k]["region"].get<std::string>())) << list[k].dump();
        EXPECT_LT(list[k][lo].get<double>(), list[k][hi].get<double>());
        if (k > 0) {
          EXPECT_EQ(list[k][lo], list[k - 1][hi]);
        }
      }
      if (std::string(dim) == "horizontal_direction") {
        EXPECT_DOUBLE_EQ(list.front()[lo].get<double>(), -kPi);
        EXPECT_DOUBLE_EQ(list.back()[hi].get<double>(), kPi);
      }
    }
  }
  // Without the flag the answer keeps its bytes and has no bands.
  EXPECT_EQ(decideLine(kHeadOn, 1), decideLine(kHeadOn, 1, false));
  EXPECT_FALSE(json::parse(decideLine(kHeadOn, 1)).contains("bands"));
  // The rest of the answer is the same with the flag.
  json with = out;
  with.erase("bands");
  with.erase("kinematic_bands");
  EXPECT_EQ(with, json::parse(decideLine(kHeadOn, 1)));
}

TEST(DecideBands, DirectionsAreHeadingsCounterClockwiseFromX) {
  // A still intruder 4 km along +y (heading +pi/2): the conflicting directions straddle +pi/2.
  const std::string in =
      R"({"ownship":{"position_m":[0,0,1000],"velocity_mps":[50,0,0]},"intruders":[{"id":"b","position_m":[0,4000,1000],"velocity_mps":[0,0,0]}]})";
  const json out = json::parse(decideLine(in, 1, true));
  bool straddles = false;
  for (const json& b : out["bands"]["horizontal_direction"]) {
    if (b["region"] != "none" && b["lower_rad"].get<double>() < kPi / 2 && b["upper_rad"].get<double>() > kPi / 2)
      straddles = true;
    if (b["region"] != "none") {
      EXPECT_GT(b["lower_rad"].get<double>(), 0.0) << b.dump();
    }
  }
  EXPECT_TRUE(straddles) << out["bands"].dump();
}

TEST(DecideBands, ABadLineIsStillAnErrorLine) {
  EXPECT_EQ(decideLine("", 3, true),
            R"x({"error":"line 3: json: blank line, expected an object (every line is answered)"})x");
}

TEST(BandsCsv, HeaderRowsAndReadBack) {
  const fs::path dir = fs::temp_directory_path() / "deconflict_test_bands_csv";
  fs::create_directories(dir);
  const fs::path file = dir / "bands.csv";
  {
    CsvBandsSink sink(file);
    const core::Band direction[2]{{-kPi, 0.0, core::BandRegion::kNone}, {0.0, kPi, core::BandRegion::kNear}};
    sink.write(1.0, core::BandDimension::kHorizontalDirection, core::Manoeuvre::kKinematic, direction);
    const core::Band altitude[1]{{-1e-9, 2000.0, core::BandRegion::kRecovery}};
    sink.write(2.5, core::BandDimension::kAltitude, core::Manoeuvre::kInstantaneous, altitude);
    sink.close();
  }
  EXPECT_EQ(slurp(file),
            "t_s,manoeuvre,dimension,lower,upper,unit,region\n"
            "1.0000,kinematic,horizontal_direction,-180.0000,0.0000,deg,none\n"
            "1.0000,kinematic,horizontal_direction,0.0000,180.0000,deg,near\n"
            "2.5000,instantaneous,altitude,0.0000,2000.0000,m,recovery\n");
  const std::vector<BandsCsvRow> rows = readBandsCsv(file);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].region, "near");
  EXPECT_EQ(rows[1].upper, 180.0);
  EXPECT_EQ(rows[2].manoeuvre, "instantaneous");
  std::ofstream(file, std::ios::app) << "3.0000,kinematic,altitude,0,1,m,nowhere\n";
  try {
    (void)readBandsCsv(file);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":5: region: expected none, far, mid, near or recovery, got 'nowhere'");
  }
}

TEST(RunBands, WritesBandsCsvPerDecisionAndLeavesTheTraceAsItWas) {
  const fs::path daa = fs::path(DECONFLICT_SOURCE_DIR) / "scenarios" / "daa" / "head_on.daa";
  const fs::path with = fs::temp_directory_path() / "deconflict_test_run_bands" / "with";
  const fs::path without = fs::temp_directory_path() / "deconflict_test_run_bands" / "without";
  const LoadedScenario loaded = loadRunFile(daa);
  (void)runScenario(loaded, "es", with, std::nullopt, true);
  (void)runScenario(loaded, "es", without, std::nullopt, false);
  EXPECT_EQ(slurp(with / "trace.csv"), slurp(without / "trace.csv"));
  EXPECT_EQ(slurp(with / "summary.json"), slurp(without / "summary.json"));
  EXPECT_FALSE(fs::exists(without / "bands.csv"));
  const std::vector<BandsCsvRow> rows = readBandsCsv(with / "bands.csv");
  // Every decision (t_sam 1 s over 0..100 s, the end excluded) has the four dimensions for both manoeuvres.
  std::set<double> times;
  std::set<std::string> kinds;
  bool alerted = false;
  for (const BandsCsvRow& r : rows) {
    times.insert(r.t_s);
    kinds.insert(r.manoeuvre + "/" + r.dimension);
    alerted = alerted || r.region != "none";
  }
  EXPECT_EQ(kinds.size(), 8u);
  EXPECT_GE(times.size(), 100u);
  EXPECT_TRUE(alerted);
  // A later run without --bands into the same directory removes the stale file.
  (void)runScenario(loaded, "es", with, std::nullopt, false);
  EXPECT_FALSE(fs::exists(with / "bands.csv"));
}


// Every band of every decision of a flight, as written.
struct Recorded {
  double t_s;
  core::BandDimension dimension;
  core::Manoeuvre manoeuvre;
  std::vector<core::Band> bands;
};
class RecordBands final : public sim::BandsSink {
 public:
  void write(double t_s, core::BandDimension d, core::Manoeuvre m, core::BandList b) override {
    rows.push_back({t_s, d, m, std::vector<core::Band>(b.begin(), b.end())});
  }
  std::vector<Recorded> rows;
};

TEST(BandsPaperCase, NewEdgesAgreeWithTheFixedScanOnPaperCases1And3) {
  // run --bands's bands of paper cases 1 and 3 (DO-365B's levels) by the solver's methods (closed forms, the
  // certified kinematic scan where it applies) and by the fixed scan and bisection everywhere (the method before
  // them): the same regions in the same order at every decision, every edge within 1e-9. The largest difference is
  // printed (docs/performance.md quotes it).
  for (const char* name : {"case1", "case3"}) {
    const LoadedScenario loaded = loadScenario(std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/paper/" + name + ".yaml");
    const sim::Scenario& s = loaded.scenario;
    core::BandsParams params = sim::bandsParamsFor(s.alerting, s.limits, s.ownship.velocity_mps.norm());
    RecordBands now, fixed;
    sim::BandsObserver a(params, s.intruders.size(), now);
    params.closed_form_edges = false;
    sim::BandsObserver b(params, s.intruders.size(), fixed);
    auto es = strategies::makeStrategy("es", s);
    sim::Observer* extra[] = {&a, &b};
    eval::flyScenario(s, *es, nullptr, s.fixedStepPolicy(), extra);
    ASSERT_EQ(now.rows.size(), fixed.rows.size());
    ASSERT_GT(now.rows.size(), 100u);
    double largest = 0.0;
    std::size_t edges = 0;
    for (std::size_t i = 0; i < now.rows.size(); ++i) {
      const Recorded& x = now.rows[i];
      const Recorded& y = fixed.rows[i];
      ASSERT_EQ(x.bands.size(), y.bands.size()) << name << " t " << x.t_s << ' ' << core::toString(x.dimension) << ' '
                                                << core::toString(x.manoeuvre);
      for (std::size_t j = 0; j < x.bands.size(); ++j) {
        EXPECT_EQ(x.bands[j].region, y.bands[j].region) << name << " t " << x.t_s;
        largest = std::max({largest, std::abs(x.bands[j].lower - y.bands[j].lower), std::abs(x.bands[j].upper - y.bands[j].upper)});
      }
      edges += x.bands.size() - 1;
    }
    EXPECT_LT(largest, 1e-9) << name;
    EXPECT_GT(edges, 200u) << name;
    std::printf("%s: %zu band lists, %zu edges, largest edge difference %.3g\n", name, now.rows.size(), edges, largest);
  }
}

}  // namespace
}  // namespace deconflict::io
