#pragma once
/// @file io.hpp
/// The edges: scenario YAML in, trace CSV and summary JSON out, the JSON-lines decision service and the
/// paper-reproduction runner. The only place where degrees appear.

#include <deconflict/sim.hpp>
#include <deconflict/strategies.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace deconflict::io {

/// Six decimals (micrometres, microseconds): every double written to a summary, table or record is rounded so,
/// far below what any metric resolves, which keeps the bytes independent of the last bits of round-off.
inline double round6(double x) noexcept { return std::round(x * 1e6) / 1e6; }
/// A number of a printed table with `decimals` fixed decimals; "-" for null or anything that is not a number.
std::string tableCell(const nlohmann::ordered_json& j, int decimals);

/// Writes a whole file (truncating it); throws std::runtime_error naming it on failure.
void writeText(const std::filesystem::path& path, const std::string& text);

/// round6 as JSON: null when not finite, and never "-0.0".
inline nlohmann::ordered_json roundedJson(double x) {
  if (!std::isfinite(x)) return nullptr;
  const double r = round6(x);
  return r == 0.0 ? 0.0 : r;
}

/// A bad scenario file: names the file, the line and the key. Thrown before anything is simulated.
/// what() reads "<file>:<line>: <key>: <what>".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, int line, const std::string& key, const std::string& what);
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  const std::string& key() const noexcept { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// Scenario with the strategy name the file asks for ("es" when absent).
struct LoadedScenario {
  sim::Scenario scenario;
  std::string strategy = "es";
  std::string description;
  std::filesystem::path path;
};

/// Parses and validates a scenario file. Every key must be known; every value is checked as it is read
/// (type, vector length, finiteness, range), so the error names the line of the offending key. Throws
/// ScenarioError.
LoadedScenario loadScenario(const std::filesystem::path& path);

/// Trace CSV (docs/design.md section 6.2): one row per dt sample per UAV, header kTraceHeader. Fixed precision: times 4
/// decimals, positions / distances 3 (mm), velocities 4, angles 4 (deg), rates 5 (deg/s).
/// Intruder rows leave every ownship-only column empty (phase, stage, mode, status, the commands and the
/// plan): they have no guidance, and an empty field cannot be mistaken for a zero command.
inline constexpr std::string_view kTraceHeader =
    "t_s,uav,id,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,speed_mps,heading_deg,elevation_deg,bank_deg,distance_m,phase,"
    "stage,mode,status,turn_rate_cmd_req_deg_s,turn_rate_cmd_deg_s,bank_cmd_req_deg,bank_cmd_deg,"
    "elevation_cmd_req_deg,elevation_cmd_deg,speed_cmd_mps,plan_x_m,plan_y_m,plan_z_m";

class CsvTraceSink final : public sim::TraceSink {
 public:
  /// `ids[uav]` is the id written for TraceRow::uav (0 = ownship, then the intruders in scenario order).
  /// Opens (truncates) the file and writes the header; throws std::runtime_error naming the file on failure.
  CsvTraceSink(const std::filesystem::path& path, std::vector<std::string> ids);
  ~CsvTraceSink() override;
  CsvTraceSink(const CsvTraceSink&) = delete;
  CsvTraceSink& operator=(const CsvTraceSink&) = delete;
  void write(const sim::TraceRow& row) override;
  /// Flushes and closes; throws std::runtime_error if anything could not be written.
  void close();

 private:
  std::filesystem::path path_;
  std::vector<std::string> ids_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
};

/// Formats one trace row (no newline); the sink's row format, exposed for tests.
std::string formatTraceRow(const sim::TraceRow& row, const std::string& id);

/// The ids of a scenario's UAVs in trace order (ownship first).
std::vector<std::string> uavIds(const sim::Scenario& scenario);

/// The context a strategy of this scenario is built from.
strategies::StrategyContext strategyContext(const sim::Scenario& scenario);

/// summary.json (docs/design.md section 6.3). Fixed key order; every double rounded to 6 decimals; null for what never happened
/// (recovery never started or completed, no intruder). `no_avoidance` is the same scenario flown with `none`.
nlohmann::ordered_json summaryJson(const LoadedScenario& loaded, const sim::RunResult& run,
                                   std::string_view strategy_provenance, const sim::RunResult& no_avoidance);

/// One scenario flown with a strategy and with `none`, as written to a run directory.
struct RunOutputs {
  sim::RunResult run;
  sim::RunResult no_avoidance;
  nlohmann::ordered_json summary;
};

/// Builds both strategies first (std::invalid_argument on an unknown name or parameter, before anything is
/// written), then creates `out_dir`, flies the scenario into out_dir/trace.csv and writes out_dir/summary.json.
/// `integration`: the engine's policy, by default the scenario's fixed step (RK4 at dt_s, every step observed).
RunOutputs runScenario(const LoadedScenario& loaded, const std::string& strategy, const std::filesystem::path& out_dir,
                       std::optional<sim::IntegrationPolicy> integration = std::nullopt);

/// Serialises JSON with the bytes fixed (2-space indent, trailing newline).
std::string dumpJson(const nlohmann::ordered_json& j);

/// The JSON-lines decision service (docs/design.md section 6.4): one stateless core::decide per line. Returns the output line
/// (no newline), `{"error":"line N: <field>: <what>"}` for a bad line, and an empty string for a blank line
/// (skipped by the caller). Doubles are printed round-trip exact.
std::string decideLine(const std::string& line, int line_number);

/// Paper figures of one case (section VIII); nullopt where the paper gives none.
struct PaperFigures {
  std::optional<double> d_min_minus_r_safe_m;
  std::optional<double> t_d_min_s;
  std::optional<double> avoidance_duration_s;
  std::optional<double> recovery_duration_s;
};

struct PaperCase {
  int number = 0;
  std::string file;  ///< e.g. "case1.yaml" in the scenarios directory
  PaperFigures paper;
};

struct Table8Row {
  double r_safe_m = 0.0;
  double c_r = 0.0;
  double paper_m = 0.0;  ///< d_min - r_safe reported by the paper
};

/// The seven cases and the ten rows of Table 8 (case 2 with r_safe and c_r overridden).
const std::vector<PaperCase>& paperCases();
const std::vector<Table8Row>& table8Rows();

struct PaperResult {
  nlohmann::ordered_json json;  ///< paper.json
  std::string markdown;         ///< paper.md
};

/// Flies every case (with ES and with `none`) from `scenarios_dir`, writing out_dir/caseN/{trace.csv,summary.json},
/// then Table 8 (metrics only). Measured values come from the simulation: the first episode of each run.
PaperResult runPaper(const std::filesystem::path& scenarios_dir, const std::filesystem::path& out_dir);

/// Writes out_dir/paper.json and out_dir/paper.md.
void writePaperOutputs(const PaperResult& result, const std::filesystem::path& out_dir);

/// The scenarios/paper directory: searched upwards from the current directory, then from the executable's.
/// Empty when not found.
std::filesystem::path findPaperScenarios();

}  // namespace deconflict::io
