#pragma once
/// @file trace_reader.hpp
/// Saved runs read back: trace.csv (by header name, so column order and extra columns do not matter) and
/// summary.json. The report and the .daa export read runs so; the trace's writer is trace_csv.hpp.

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace deconflict::io {

/// Numeric trace columns the report uses. Missing columns and empty fields read as NaN.
enum class Col : std::size_t {
  t, x, y, z, vx, vy, vz, speed, heading, elevation, bank, distance,
  turn_rate_cmd_req, turn_rate_cmd, bank_cmd_req, bank_cmd, elevation_cmd_req, elevation_cmd, speed_cmd,
  plan_x, plan_y, plan_z,
  alert_level,
  count
};
inline constexpr std::size_t kNumCols = static_cast<std::size_t>(Col::count);
/// CSV header name of each Col, in enum order.
extern const std::array<std::string_view, kNumCols> kColumnNames;

/// Categorical columns, stored as an index into their vocabulary (the first word is the default for empty fields).
enum class Cat : std::size_t { phase, stage, mode, status, count };
inline constexpr std::size_t kNumCats = static_cast<std::size_t>(Cat::count);
extern const std::array<std::string_view, kNumCats> kCategoryNames;
extern const std::array<std::vector<std::string_view>, kNumCats> kVocabulary;

/// One UAV's samples in file order (uav 0 is the ownship).
struct Track {
  int uav = 0;
  std::string id;
  std::array<std::vector<double>, kNumCols> col;
  std::array<std::vector<std::uint8_t>, kNumCats> cat;

  std::size_t size() const { return col[0].size(); }
  const std::vector<double>& operator[](Col c) const { return col[static_cast<std::size_t>(c)]; }
  const std::vector<std::uint8_t>& operator[](Cat c) const { return cat[static_cast<std::size_t>(c)]; }
};

struct Trace {
  std::vector<Track> tracks;  ///< ordered by uav number; tracks[0] is the ownship
};

/// Parses trace.csv by header name. Throws std::runtime_error "FILE:LINE: what" on any malformed line, unknown
/// category word, missing required column (t_s, uav, x_m, y_m, z_m) or an empty trace.
Trace readTrace(const std::filesystem::path& csv);

/// What a UAV's strategy saw of it (reports.csv, written when sensing is not perfect): the rows it was seen in.
struct ReportTrack {
  int uav = 0;
  std::string id;
  std::vector<double> t_s;            ///< the decision
  std::vector<double> x_m, y_m, z_m;  ///< the reported position
  std::vector<double> report_time_s;  ///< the time the report describes
  std::size_t unseen = 0;             ///< decisions at which nothing was seen of it
};

/// Parses reports.csv by header name, ordered by uav. Throws std::runtime_error "FILE:LINE: what" on a malformed
/// line or a missing column (t_s, uav, x_m, y_m, z_m, report_time_s, seen).
std::vector<ReportTrack> readReports(const std::filesystem::path& csv);

/// A saved run: its directory, summary.json as read, trace.csv, and, when the directory has them, reports.csv and
/// tracks.json.
struct Run {
  std::filesystem::path dir;
  nlohmann::json summary;
  Trace trace;
  std::vector<ReportTrack> reports;  ///< empty without reports.csv (perfect sensing)
  nlohmann::json tracks;  ///< null without tracks.json (io/summary.hpp: es-robust's estimates against the truth)
};

/// Parses a JSON file. Throws std::runtime_error "FILE: what" when it cannot be opened or parsed.
nlohmann::json readJson(const std::filesystem::path& path);

/// Reads a CSV file by header name (trace.csv's reader: quoted fields, blank lines skipped), calling
/// row(fields, line) for every row with the fields of `columns`, in that order. Throws std::runtime_error
/// "FILE:LINE: what" on a malformed line or a missing column; row may throw through csvError.
void forEachCsvRow(const std::filesystem::path& csv, const std::vector<std::string_view>& columns,
                   const std::function<void(const std::vector<std::string_view>& fields, std::size_t line)>& row);
/// A CSV field as a number (surrounding blanks ignored, a leading '+' allowed); an empty field is NaN; nullopt when
/// it is not a number.
std::optional<double> parseCsvNumber(std::string_view field);
/// "FILE:LINE: what" as a std::runtime_error.
[[noreturn]] void csvError(const std::filesystem::path& csv, std::size_t line, const std::string& what);

/// Reads DIR/summary.json, DIR/trace.csv, and DIR/reports.csv and DIR/tracks.json if present. Throws
/// std::runtime_error naming the file.
Run readRun(const std::filesystem::path& dir);

}  // namespace deconflict::io
