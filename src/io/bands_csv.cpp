// bands.csv (include/deconflict/io/bands_csv.hpp): the writer. The reader shares the CSV reader of
// trace_reader.cpp.
#include <deconflict/io/bands_csv.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace deconflict::io {

namespace {
// Fixed decimals, with "-0.0000" written as "0.0000" so the bytes do not depend on the sign of a round-off.
int fixed(char* buf, std::size_t size, double v, int decimals) {
  const double half = 0.5 * std::pow(10.0, -decimals);
  if (std::abs(v) < half) v = 0.0;
  return std::snprintf(buf, size, "%.*f", decimals, v);
}
}  // namespace

CsvBandsSink::CsvBandsSink(const std::filesystem::path& path) : path_(path) {
  file_ = std::fopen(path.string().c_str(), "wb");
  if (!file_) throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  if (std::fprintf(file_, "%.*s\n", static_cast<int>(kBandsHeader.size()), kBandsHeader.data()) < 0) failed_ = true;
}

CsvBandsSink::~CsvBandsSink() {
  if (file_) std::fclose(file_);
}

void CsvBandsSink::write(double t_s, core::BandDimension dimension, core::Manoeuvre manoeuvre, core::BandList bands) {
  const bool direction = dimension == core::BandDimension::kHorizontalDirection;
  const char* unit = direction ? "deg" : dimension == core::BandDimension::kAltitude ? "m" : "mps";
  const std::string_view man = core::toString(manoeuvre), dim = core::toString(dimension);
  char t[32], lo[32], hi[32];
  fixed(t, sizeof t, t_s, 4);
  for (const core::Band& b : bands) {
    fixed(lo, sizeof lo, direction ? radToDeg(b.lower) : b.lower, 4);
    fixed(hi, sizeof hi, direction ? radToDeg(b.upper) : b.upper, 4);
    const std::string_view region = core::toString(b.region);
    if (std::fprintf(file_, "%s,%.*s,%.*s,%s,%s,%s,%.*s\n", t, static_cast<int>(man.size()), man.data(),
                     static_cast<int>(dim.size()), dim.data(), lo, hi, unit, static_cast<int>(region.size()),
                     region.data()) < 0)
      failed_ = true;
  }
}

void CsvBandsSink::close() {
  if (!file_) return;
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed_ || !flushed || !closed) throw std::runtime_error(path_.string() + ": could not write the bands");
}

}  // namespace deconflict::io
