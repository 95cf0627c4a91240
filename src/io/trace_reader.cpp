#include <deconflict/io/trace_reader.hpp>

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
    "elevation_cmd_req_deg", "elevation_cmd_deg", "speed_cmd_mps", "plan_x_m", "plan_y_m", "plan_z_m"};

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

}  // namespace

Trace readTrace(const std::filesystem::path& csv) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw std::runtime_error(csv.string() + ": cannot open");

  std::string line;
  std::size_t line_no = 1;
  if (!std::getline(in, line)) fail(csv, 1, "empty file, expected a header line");
  std::vector<std::string> fields;
  splitLine(line, fields);
  std::map<std::string, std::size_t, std::less<>> header;
  for (std::size_t i = 0; i < fields.size(); ++i) header.emplace(std::string(trim(fields[i])), i);
  const std::size_t num_fields = fields.size();

  auto find = [&](std::string_view name) -> std::optional<std::size_t> {
    const auto it = header.find(name);
    if (it == header.end()) return std::nullopt;
    return it->second;
  };
  auto require = [&](std::string_view name) {
    const auto i = find(name);
    if (!i) fail(csv, 1, "missing required column '" + std::string(name) + "'");
    return *i;
  };
  const std::size_t uav_field = require("uav");
  for (const auto name : {"t_s", "x_m", "y_m", "z_m"}) require(name);
  const auto id_field = find("id");
  std::array<std::optional<std::size_t>, kNumCols> col_field;
  for (std::size_t c = 0; c < kNumCols; ++c) col_field[c] = find(kColumnNames[c]);
  std::array<std::optional<std::size_t>, kNumCats> cat_field;
  for (std::size_t c = 0; c < kNumCats; ++c) cat_field[c] = find(kCategoryNames[c]);

  std::map<int, Track> by_uav;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    if (!splitLine(line, fields)) fail(csv, line_no, "unclosed double quote");
    if (fields.size() != num_fields) {
      fail(csv, line_no, "expected " + std::to_string(num_fields) + " fields as in the header, found " +
                             std::to_string(fields.size()));
    }
    const auto uav_value = parseNumber(fields[uav_field]);
    if (!uav_value || !std::isfinite(*uav_value) || *uav_value < 0 || *uav_value != std::floor(*uav_value)) {
      fail(csv, line_no, "uav: expected a non-negative integer, found '" + fields[uav_field] + "'");
    }
    const int uav = static_cast<int>(*uav_value);
    auto [it, inserted] = by_uav.try_emplace(uav);
    Track& track = it->second;
    if (inserted) {
      track.uav = uav;
      track.id = id_field ? std::string(trim(fields[*id_field])) : std::to_string(uav);
    }
    for (std::size_t c = 0; c < kNumCols; ++c) {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (col_field[c]) {
        const auto parsed = parseNumber(fields[*col_field[c]]);
        if (!parsed) {
          fail(csv, line_no, std::string(kColumnNames[c]) + ": not a number: '" + fields[*col_field[c]] + "'");
        }
        v = *parsed;
      }
      track.col[c].push_back(v);
    }
    if (!std::isfinite(track.col[0].back())) fail(csv, line_no, "t_s: expected a finite time");
    for (std::size_t c = 0; c < kNumCats; ++c) {
      std::uint8_t code = 0;
      if (cat_field[c]) {
        const std::string_view word = trim(fields[*cat_field[c]]);
        if (!word.empty()) {
          const auto& vocab = kVocabulary[c];
          const auto w = std::find(vocab.begin(), vocab.end(), word);
          if (w == vocab.end()) {
            std::string allowed;
            for (const auto v : vocab) {
              if (!allowed.empty()) allowed += '|';
              allowed += v;
            }
            fail(csv, line_no,
                 std::string(kCategoryNames[c]) + ": '" + std::string(word) + "' is not one of " + allowed);
          }
          code = static_cast<std::uint8_t>(w - vocab.begin());
        }
      }
      track.cat[c].push_back(code);
    }
  }

  if (by_uav.empty()) fail(csv, line_no, "no data rows");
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

std::vector<ReportTrack> readReports(const std::filesystem::path& csv) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw std::runtime_error(csv.string() + ": cannot open");
  std::string line;
  std::size_t line_no = 1;
  if (!std::getline(in, line)) fail(csv, 1, "empty file, expected a header line");
  std::vector<std::string> fields;
  splitLine(line, fields);
  std::map<std::string, std::size_t, std::less<>> header;
  for (std::size_t i = 0; i < fields.size(); ++i) header.emplace(std::string(trim(fields[i])), i);
  const std::size_t num_fields = fields.size();
  auto require = [&](std::string_view name) {
    const auto it = header.find(name);
    if (it == header.end()) fail(csv, 1, "missing required column '" + std::string(name) + "'");
    return it->second;
  };
  const std::size_t t = require("t_s"), uav = require("uav"), x = require("x_m"), y = require("y_m"), z = require("z_m"),
                    when = require("report_time_s"), seen = require("seen");
  const auto id_it = header.find("id");
  std::map<int, ReportTrack> by_uav;
  auto value = [&](std::size_t field, const char* name) {
    const auto v = parseNumber(fields[field]);
    if (!v) fail(csv, line_no, std::string(name) + ": not a number: '" + fields[field] + "'");
    return *v;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    if (!splitLine(line, fields)) fail(csv, line_no, "unclosed double quote");
    if (fields.size() != num_fields) {
      fail(csv, line_no, "expected " + std::to_string(num_fields) + " fields as in the header, found " +
                             std::to_string(fields.size()));
    }
    const double u = value(uav, "uav");
    if (!std::isfinite(u) || u < 0 || u != std::floor(u)) fail(csv, line_no, "uav: expected a non-negative integer");
    ReportTrack& r = by_uav[static_cast<int>(u)];
    r.uav = static_cast<int>(u);
    if (id_it != header.end()) r.id = std::string(trim(fields[id_it->second]));
    const double s = value(seen, "seen");
    if (s != 0.0 && s != 1.0) fail(csv, line_no, "seen: expected 0 or 1");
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
