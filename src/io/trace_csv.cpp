// Trace CSV sink. Fixed precision so that the same run gives the same bytes.
#include <deconflict/io/trace_csv.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace deconflict::io {

namespace {

using Kind = TraceColumn::Kind;

/// Printed decimals of each Col: chosen far below anything the report or a reader resolves (times 4, positions and
/// distances 3, velocities 4, angles 4, rates 5).
constexpr std::array<int, kNumCols> kDecimals = {4, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 3, 5, 5, 4, 4, 4, 4, 4, 3, 3, 3};

std::vector<TraceColumn> columnsOfHeader() {
  std::vector<TraceColumn> columns;
  std::string_view rest = kTraceHeader;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view name = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    TraceColumn c;
    c.name = name;
    const auto number = std::find(kColumnNames.begin(), kColumnNames.end(), name);
    const auto word = std::find(kCategoryNames.begin(), kCategoryNames.end(), name);
    if (name == "uav") {
      c.kind = Kind::kUav;
    } else if (name == "id") {
      c.kind = Kind::kId;
    } else if (number != kColumnNames.end()) {
      c.index = static_cast<std::size_t>(number - kColumnNames.begin());
      c.decimals = kDecimals[c.index];
    } else if (word != kCategoryNames.end()) {
      c.kind = Kind::kWord;
      c.index = static_cast<std::size_t>(word - kCategoryNames.begin());
    } else {
      throw std::logic_error("trace column " + std::string(name) + " is neither a Col nor a Cat");
    }
    columns.push_back(c);
  }
  return columns;
}

/// Avoids "-0.0000" for tiny negatives so that the bytes do not depend on round-off signs: below half the last
/// printed digit, a value prints as 0.
double clean(double x, int decimals) {
  static constexpr std::array<double, 6> kHalfLastDigit = {0.5, 5e-2, 5e-3, 5e-4, 5e-5, 5e-6};
  return std::abs(x) < kHalfLastDigit[static_cast<std::size_t>(decimals)] ? 0.0 : x;
}

}  // namespace

std::span<const TraceColumn> traceColumns() {
  static const std::vector<TraceColumn> columns = columnsOfHeader();
  return columns;
}

std::array<double, kNumCols> traceValues(const sim::TraceRow& row) {
  std::array<double, kNumCols> v;
  v.fill(std::numeric_limits<double>::quiet_NaN());
  auto set = [&v](Col c, double x) { v[static_cast<std::size_t>(c)] = x; };
  set(Col::t, row.t_s);
  set(Col::x, row.position_m.x());
  set(Col::y, row.position_m.y());
  set(Col::z, row.position_m.z());
  set(Col::vx, row.velocity_mps.x());
  set(Col::vy, row.velocity_mps.y());
  set(Col::vz, row.velocity_mps.z());
  set(Col::speed, row.velocity_mps.norm());
  set(Col::heading, radToDeg(row.heading_rad));
  set(Col::elevation, radToDeg(row.elevation_rad));
  set(Col::bank, radToDeg(row.bank_rad));
  set(Col::distance, row.distance_m);
  if (row.uav != 0) return v;  // an intruder has no guidance: its commands and plan stay empty
  const model::CommandRecord& c = row.command;
  set(Col::turn_rate_cmd_req, radToDeg(c.turn_rate_requested_rad_s));
  set(Col::turn_rate_cmd, radToDeg(c.turn_rate_applied_rad_s));
  set(Col::bank_cmd_req, radToDeg(c.bank_requested_rad));
  set(Col::bank_cmd, radToDeg(c.bank_applied_rad));
  set(Col::elevation_cmd_req, radToDeg(c.elevation_requested_rad));
  set(Col::elevation_cmd, radToDeg(c.elevation_applied_rad));
  set(Col::speed_cmd, c.speed_applied_mps);
  set(Col::plan_x, row.planned_position_m.x());
  set(Col::plan_y, row.planned_position_m.y());
  set(Col::plan_z, row.planned_position_m.z());
  return v;
}

std::array<std::string_view, kNumCats> traceWords(const sim::TraceRow& row) {
  if (row.uav != 0) return {};
  std::array<std::string_view, kNumCats> w;
  w[static_cast<std::size_t>(Cat::phase)] = core::toString(row.phase);
  w[static_cast<std::size_t>(Cat::stage)] = core::toString(row.stage);
  w[static_cast<std::size_t>(Cat::mode)] = core::toString(row.mode);
  w[static_cast<std::size_t>(Cat::status)] = core::toString(row.status);
  return w;
}

std::string formatTraceRow(const sim::TraceRow& row, const std::string& id) {
  const std::array<double, kNumCols> values = traceValues(row);
  const std::array<std::string_view, kNumCats> words = traceWords(row);
  std::string line;
  line.reserve(256);
  char buf[64];
  const std::span<const TraceColumn> columns = traceColumns();
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const TraceColumn& c = columns[k];
    if (k > 0) line += ',';
    switch (c.kind) {
      case Kind::kUav: line += std::to_string(row.uav); break;
      case Kind::kId: line += id; break;
      case Kind::kWord: line += words[c.index]; break;
      case Kind::kNumber: {
        const double x = values[c.index];
        if (std::isnan(x)) break;  // an empty field
        const int n = std::snprintf(buf, sizeof buf, "%.*f", c.decimals, clean(x, c.decimals));
        if (n < 0 || n >= static_cast<int>(sizeof buf)) throw std::runtime_error("trace value too long for uav " + id);
        line.append(buf, static_cast<std::size_t>(n));
        break;
      }
    }
  }
  return line;
}

CsvTraceSink::CsvTraceSink(const std::filesystem::path& path, std::vector<std::string> ids)
    : path_(path), ids_(std::move(ids)) {
  file_ = std::fopen(path.string().c_str(), "wb");
  if (!file_) throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  if (std::fprintf(file_, "%.*s\n", static_cast<int>(kTraceHeader.size()), kTraceHeader.data()) < 0) failed_ = true;
}

CsvTraceSink::~CsvTraceSink() {
  if (file_) std::fclose(file_);
}

void CsvTraceSink::write(const sim::TraceRow& row) {
  if (!file_) return;
  const std::string& id =
      row.uav >= 0 && static_cast<std::size_t>(row.uav) < ids_.size() ? ids_[static_cast<std::size_t>(row.uav)]
                                                                       : std::to_string(row.uav);
  const std::string line = formatTraceRow(row, id);
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fputc('\n', file_) == EOF)
    failed_ = true;
}

void CsvTraceSink::close() {
  if (!file_) return;
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed_ || !flushed || !closed) throw std::runtime_error(path_.string() + ": could not write the trace");
}

std::vector<std::string> uavIds(const sim::Scenario& scenario) {
  std::vector<std::string> ids{scenario.ownship.id};
  for (const auto& i : scenario.intruders) ids.push_back(i.id);
  return ids;
}

}  // namespace deconflict::io
