// Trace CSV sink. Fixed precision so that the same run gives the same bytes.
#include <deconflict/io/trace_csv.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace deconflict::io {

namespace {
// Precision of each kind of column; chosen far below anything the report or a reader resolves.
constexpr const char* kOwnshipFormat =
    "%.4f,%d,%s,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%s,%s,%s,%s,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,"
    "%.4f,%.3f,%.3f,%.3f";
constexpr const char* kIntruderFormat = "%.4f,%d,%s,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,,,,,,,,,,,,,,";

/// Avoids "-0.0000" for tiny negatives so that the bytes do not depend on round-off signs.
double clean(double x, double resolution) { return std::abs(x) < resolution ? 0.0 : x; }

std::string sv(std::string_view s) { return std::string(s); }
}  // namespace

std::string formatTraceRow(const sim::TraceRow& row, const std::string& id) {
  char buf[768];
  const double speed = row.velocity_mps.norm();
  int n = 0;
  if (row.uav == 0) {
    const model::CommandRecord& c = row.command;
    n = std::snprintf(
        buf, sizeof buf, kOwnshipFormat, clean(row.t_s, 5e-5), row.uav, id.c_str(), clean(row.position_m.x(), 5e-4),
        clean(row.position_m.y(), 5e-4), clean(row.position_m.z(), 5e-4), clean(row.velocity_mps.x(), 5e-5),
        clean(row.velocity_mps.y(), 5e-5), clean(row.velocity_mps.z(), 5e-5), clean(speed, 5e-5),
        clean(radToDeg(row.heading_rad), 5e-5), clean(radToDeg(row.elevation_rad), 5e-5),
        clean(radToDeg(row.bank_rad), 5e-5), clean(row.distance_m, 5e-4), sv(core::toString(row.phase)).c_str(),
        sv(core::toString(row.stage)).c_str(), sv(core::toString(row.mode)).c_str(),
        sv(core::toString(row.status)).c_str(), clean(radToDeg(c.turn_rate_requested_rad_s), 5e-6),
        clean(radToDeg(c.turn_rate_applied_rad_s), 5e-6), clean(radToDeg(c.bank_requested_rad), 5e-5),
        clean(radToDeg(c.bank_applied_rad), 5e-5), clean(radToDeg(c.elevation_requested_rad), 5e-5),
        clean(radToDeg(c.elevation_applied_rad), 5e-5), clean(c.speed_applied_mps, 5e-5),
        clean(row.planned_position_m.x(), 5e-4), clean(row.planned_position_m.y(), 5e-4),
        clean(row.planned_position_m.z(), 5e-4));
  } else {
    n = std::snprintf(buf, sizeof buf, kIntruderFormat, clean(row.t_s, 5e-5), row.uav, id.c_str(),
                      clean(row.position_m.x(), 5e-4), clean(row.position_m.y(), 5e-4),
                      clean(row.position_m.z(), 5e-4), clean(row.velocity_mps.x(), 5e-5),
                      clean(row.velocity_mps.y(), 5e-5), clean(row.velocity_mps.z(), 5e-5), clean(speed, 5e-5),
                      clean(radToDeg(row.heading_rad), 5e-5), clean(radToDeg(row.elevation_rad), 5e-5),
                      clean(radToDeg(row.bank_rad), 5e-5), clean(row.distance_m, 5e-4));
  }
  if (n < 0 || n >= static_cast<int>(sizeof buf)) throw std::runtime_error("trace row too long for uav " + id);
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string formatReportRow(const sim::ReportRow& row, const std::string& id) {
  char buf[256];
  int n = 0;
  if (row.seen) {
    n = std::snprintf(buf, sizeof buf, "%.4f,%d,%s,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,1", clean(row.t_s, 5e-5), row.uav,
                      id.c_str(), clean(row.position_m.x(), 5e-4), clean(row.position_m.y(), 5e-4),
                      clean(row.position_m.z(), 5e-4), clean(row.velocity_mps.x(), 5e-5),
                      clean(row.velocity_mps.y(), 5e-5), clean(row.velocity_mps.z(), 5e-5),
                      clean(row.report_time_s, 5e-5));
  } else {
    n = std::snprintf(buf, sizeof buf, "%.4f,%d,%s,,,,,,,,0", clean(row.t_s, 5e-5), row.uav, id.c_str());
  }
  if (n < 0 || n >= static_cast<int>(sizeof buf)) throw std::runtime_error("report row too long for uav " + id);
  return std::string(buf, static_cast<std::size_t>(n));
}

namespace {
std::FILE* openCsv(const std::filesystem::path& path, std::string_view header, bool& failed) {
  std::FILE* f = std::fopen(path.string().c_str(), "wb");
  if (!f) throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
  std::setvbuf(f, nullptr, _IOFBF, 1 << 20);
  if (std::fprintf(f, "%.*s\n", static_cast<int>(header.size()), header.data()) < 0) failed = true;
  return f;
}

bool writeLine(std::FILE* f, const std::string& line) {
  return std::fwrite(line.data(), 1, line.size(), f) == line.size() && std::fputc('\n', f) != EOF;
}

// Flushes and closes; false on any failure.
bool closeFile(std::FILE*& f) {
  if (!f) return true;
  const bool flushed = std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  f = nullptr;
  return flushed && closed;
}
}  // namespace

CsvTraceSink::CsvTraceSink(const std::filesystem::path& path, std::vector<std::string> ids,
                           const std::filesystem::path& reports_path)
    : path_(path), reports_path_(reports_path), ids_(std::move(ids)) {
  file_ = openCsv(path, kTraceHeader, failed_);
  if (!reports_path.empty()) {
    try {
      reports_ = openCsv(reports_path, kReportsHeader, failed_);
    } catch (...) {
      std::fclose(file_);
      file_ = nullptr;
      throw;
    }
  }
}

CsvTraceSink::~CsvTraceSink() {
  if (file_) std::fclose(file_);
  if (reports_) std::fclose(reports_);
}

namespace {
const std::string& idOf(const std::vector<std::string>& ids, int uav, std::string& scratch) {
  if (uav >= 0 && static_cast<std::size_t>(uav) < ids.size()) return ids[static_cast<std::size_t>(uav)];
  scratch = std::to_string(uav);
  return scratch;
}
}  // namespace

void CsvTraceSink::write(const sim::TraceRow& row) {
  if (!file_) return;
  std::string scratch;
  if (!writeLine(file_, formatTraceRow(row, idOf(ids_, row.uav, scratch)))) failed_ = true;
}

void CsvTraceSink::writeReport(const sim::ReportRow& row) {
  if (!reports_) return;
  std::string scratch;
  if (!writeLine(reports_, formatReportRow(row, idOf(ids_, row.uav, scratch)))) failed_ = true;
}

void CsvTraceSink::close() {
  const bool trace_ok = closeFile(file_);
  const bool reports_ok = closeFile(reports_);
  if (failed_ || !trace_ok) throw std::runtime_error(path_.string() + ": could not write the trace");
  if (!reports_ok) throw std::runtime_error(reports_path_.string() + ": could not write the reports");
}

std::vector<std::string> uavIds(const sim::Scenario& scenario) {
  std::vector<std::string> ids{scenario.ownship.id};
  for (const auto& i : scenario.intruders) ids.push_back(i.id);
  return ids;
}

}  // namespace deconflict::io
