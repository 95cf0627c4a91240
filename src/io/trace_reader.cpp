#include <deconflict/io/trace_reader.hpp>

#include <deconflict/io/bands_csv.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace deconflict::io {

const std::array<std::string_view, kNumCols> kColumnNames = {
    "t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps", "speed_mps", "heading_deg", "elevation_deg",
    "bank_deg", "distance_m", "turn_rate_cmd_req_deg_s", "turn_rate_cmd_deg_s", "bank_cmd_req_deg", "bank_cmd_deg",
    "elevation_cmd_req_deg", "elevation_cmd_deg", "speed_cmd_mps", "plan_x_m", "plan_y_m", "plan_z_m", "alert_level"};

const std::array<std::string_view, kNumCats> kCategoryNames = {"phase", "stage", "mode", "status"};

const std::array<std::vector<std::string_view>, kNumCats> kVocabulary = {{
    {"nominal", "avoiding", "holding", "recovering"},
    {"none", "bypass", "approach", "align"},
    {"none", "horizontal", "vertical", "combined"},
    {"ok", "infeasible", "inside"},
}};

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, std::size_t line, const std::string& what) {
  std::ostringstream msg;
  msg << file.string() << ':' << line << ": " << what;
  throw std::runtime_error(msg.str());
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Splits one CSV line; double quotes may wrap a field ("" inside is a quote). Returns false on an unclosed quote.
bool splitLine(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(std::move(field));
  return !quoted;
}

std::optional<double> parseNumber(std::string_view s) {
  s = trim(s);
  if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

// A CSV file read by header name: opens it, reads the header, then gives each non-blank row with as many fields as
// the header, naming the file and line of anything wrong.
class CsvByHeader {
 public:
  explicit CsvByHeader(const std::filesystem::path& csv) : csv_(csv), in_(csv, std::ios::binary) {
    if (!in_) throw std::runtime_error(csv.string() + ": cannot open");
    if (!std::getline(in_, line_)) fail(csv_, 1, "empty file, expected a header line");
    splitLine(line_, fields_);
    for (std::size_t i = 0; i < fields_.size(); ++i) header_.emplace(std::string(trim(fields_[i])), i);
    num_fields_ = fields_.size();
  }
  std::optional<std::size_t> find(std::string_view name) const {
    const auto it = header_.find(name);
    if (it == header_.end()) return std::nullopt;
    return it->second;
  }
  std::size_t require(std::string_view name) const {
    const auto i = find(name);
    if (!i) fail(csv_, 1, "missing required column '" + std::string(name) + "'");
    return *i;
  }
  /// The next non-blank row's fields; false at the end of the file.
  bool next() {
    while (std::getline(in_, line_)) {
      ++line_no_;
      if (trim(line_).empty()) continue;
      if (!splitLine(line_, fields_)) fail(csv_, line_no_, "unclosed double quote");
      if (fields_.size() != num_fields_) {
        fail(csv_, line_no_, "expected " + std::to_string(num_fields_) + " fields as in the header, found " +
                                 std::to_string(fields_.size()));
      }
      return true;
    }
    return false;
  }
  const std::string& field(std::size_t i) const { return fields_[i]; }
  std::size_t line() const { return line_no_; }
  [[noreturn]] void error(const std::string& what) const { fail(csv_, line_no_, what); }

 private:
  std::filesystem::path csv_;
  std::ifstream in_;
  std::string line_;
  std::size_t line_no_ = 1;
  std::vector<std::string> fields_;
  std::map<std::string, std::size_t, std::less<>> header_;
  std::size_t num_fields_ = 0;
};

}  // namespace

Trace readTrace(const std::filesystem::path& csv) {
  CsvByHeader file(csv);
  const std::size_t uav_field = file.require("uav");
  for (const auto name : {"t_s", "x_m", "y_m", "z_m"}) file.require(name);
  const auto id_field = file.find("id");
  std::array<std::optional<std::size_t>, kNumCols> col_field;
  for (std::size_t c = 0; c < kNumCols; ++c) col_field[c] = file.find(kColumnNames[c]);
  std::array<std::optional<std::size_t>, kNumCats> cat_field;
  for (std::size_t c = 0; c < kNumCats; ++c) cat_field[c] = file.find(kCategoryNames[c]);

  std::map<int, Track> by_uav;
  while (file.next()) {
    const auto uav_value = parseNumber(file.field(uav_field));
    if (!uav_value || !std::isfinite(*uav_value) || *uav_value < 0 || *uav_value != std::floor(*uav_value)) {
      file.error("uav: expected a non-negative integer, found '" + file.field(uav_field) + "'");
    }
    const int uav = static_cast<int>(*uav_value);
    auto [it, inserted] = by_uav.try_emplace(uav);
    Track& track = it->second;
    if (inserted) {
      track.uav = uav;
      track.id = id_field ? std::string(trim(file.field(*id_field))) : std::to_string(uav);
    }
    for (std::size_t c = 0; c < kNumCols; ++c) {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (col_field[c]) {
        const auto parsed = parseNumber(file.field(*col_field[c]));
        if (!parsed) file.error(std::string(kColumnNames[c]) + ": not a number: '" + file.field(*col_field[c]) + "'");
        v = *parsed;
      }
      track.col[c].push_back(v);
    }
    if (!std::isfinite(track.col[0].back())) file.error("t_s: expected a finite time");
    for (std::size_t c = 0; c < kNumCats; ++c) {
      std::uint8_t code = 0;
      if (cat_field[c]) {
        const std::string_view word = trim(file.field(*cat_field[c]));
        if (!word.empty()) {
          const auto& vocab = kVocabulary[c];
          const auto w = std::find(vocab.begin(), vocab.end(), word);
          if (w == vocab.end()) {
            std::string allowed;
            for (const auto v : vocab) {
              if (!allowed.empty()) allowed += '|';
              allowed += v;
            }
            file.error(std::string(kCategoryNames[c]) + ": '" + std::string(word) + "' is not one of " + allowed);
          }
          code = static_cast<std::uint8_t>(w - vocab.begin());
        }
      }
      track.cat[c].push_back(code);
    }
  }

  if (by_uav.empty()) file.error("no data rows");
  if (by_uav.begin()->first != 0) fail(csv, 2, "no rows for uav 0 (the ownship)");
  Trace trace;
  for (auto& [uav, track] : by_uav) trace.tracks.push_back(std::move(track));
  return trace;
}

nlohmann::json readJson(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

Run readRun(const std::filesystem::path& dir) {
  Run run;
  run.dir = dir;
  const auto summary_path = dir / "summary.json";
  if (!std::filesystem::exists(summary_path)) {
    throw std::runtime_error(summary_path.string() + ": cannot open (is " + dir.string() + " a run directory?)");
  }
  run.summary = readJson(summary_path);
  if (!run.summary.is_object()) throw std::runtime_error(summary_path.string() + ": expected a JSON object");
  run.trace = readTrace(dir / "trace.csv");
  std::error_code ec;
  if (std::filesystem::exists(dir / "reports.csv", ec)) run.reports = readReports(dir / "reports.csv");
  if (const auto tracks = dir / "tracks.json"; std::filesystem::exists(tracks)) {
    run.tracks = readJson(tracks);
    if (!run.tracks.is_object() || !run.tracks.contains("intruders") || !run.tracks["intruders"].is_array()) {
      throw std::runtime_error(tracks.string() + ": expected an object with an \"intruders\" array");
    }
  }
  return run;
}

void forEachCsvRow(const std::filesystem::path& csv, const std::vector<std::string_view>& columns,
                   const std::function<void(const std::vector<std::string_view>& fields, std::size_t line)>& row) {
  CsvByHeader file(csv);
  std::vector<std::size_t> at;
  for (const std::string_view c : columns) at.push_back(file.require(c));
  std::vector<std::string_view> fields(columns.size());
  while (file.next()) {
    for (std::size_t i = 0; i < at.size(); ++i) fields[i] = trim(file.field(at[i]));
    row(fields, file.line());
  }
}

std::optional<double> parseCsvNumber(std::string_view field) { return parseNumber(field); }

void csvError(const std::filesystem::path& csv, std::size_t line, const std::string& what) { fail(csv, line, what); }

std::vector<ReportTrack> readReports(const std::filesystem::path& csv) {
  CsvByHeader file(csv);
  const std::size_t t = file.require("t_s"), uav = file.require("uav"), x = file.require("x_m"),
                    y = file.require("y_m"), z = file.require("z_m"), when = file.require("report_time_s"),
                    seen = file.require("seen");
  const auto id_field = file.find("id");
  std::map<int, ReportTrack> by_uav;
  auto value = [&](std::size_t field, const char* name) {
    const auto v = parseNumber(file.field(field));
    if (!v) file.error(std::string(name) + ": not a number: '" + file.field(field) + "'");
    return *v;
  };
  while (file.next()) {
    const double u = value(uav, "uav");
    if (!std::isfinite(u) || u < 0 || u != std::floor(u)) file.error("uav: expected a non-negative integer");
    ReportTrack& r = by_uav[static_cast<int>(u)];
    r.uav = static_cast<int>(u);
    if (id_field) r.id = std::string(trim(file.field(*id_field)));
    const double s = value(seen, "seen");
    if (s != 0.0 && s != 1.0) file.error("seen: expected 0 or 1");
    if (s == 0.0) {
      ++r.unseen;
      continue;
    }
    r.t_s.push_back(value(t, "t_s"));
    r.x_m.push_back(value(x, "x_m"));
    r.y_m.push_back(value(y, "y_m"));
    r.z_m.push_back(value(z, "z_m"));
    r.report_time_s.push_back(value(when, "report_time_s"));
  }
  std::vector<ReportTrack> out;
  for (auto& [k, r] : by_uav) out.push_back(std::move(r));
  return out;
}

}  // namespace deconflict::io

// bands.csv (io/bands_csv.hpp), read with the same CSV reader.
namespace deconflict::io {

std::vector<BandsCsvRow> readBandsCsv(const std::filesystem::path& csv) {
  CsvByHeader file(csv);
  const std::size_t t = file.require("t_s"), man = file.require("manoeuvre"), dim = file.require("dimension"),
                    lo = file.require("lower"), hi = file.require("upper"), unit = file.require("unit"),
                    region = file.require("region");
  auto value = [&](std::size_t field, const char* name) {
    const auto v = parseNumber(file.field(field));
    if (!v || !std::isfinite(*v)) file.error(std::string(name) + ": not a finite number: '" + file.field(field) + "'");
    return *v;
  };
  std::vector<BandsCsvRow> rows;
  while (file.next()) {
    BandsCsvRow r;
    r.t_s = value(t, "t_s");
    r.manoeuvre = std::string(trim(file.field(man)));
    r.dimension = std::string(trim(file.field(dim)));
    r.unit = std::string(trim(file.field(unit)));
    r.region = std::string(trim(file.field(region)));
    r.lower = value(lo, "lower");
    r.upper = value(hi, "upper");
    if (r.manoeuvre != "instantaneous" && r.manoeuvre != "kinematic")
      file.error("manoeuvre: expected instantaneous or kinematic, got '" + r.manoeuvre + "'");
    if (r.region != "none" && r.region != "far" && r.region != "mid" && r.region != "near" && r.region != "recovery")
      file.error("region: expected none, far, mid, near or recovery, got '" + r.region + "'");
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace deconflict::io
