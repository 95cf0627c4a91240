#pragma once
/// @file bands_csv.hpp
/// bands.csv (docs/design.md section 6.7), written by `deconflict run --bands`: one row per band per decision, for
/// each manoeuvre (instantaneous, kinematic) and dimension (horizontal_direction, horizontal_speed, vertical_speed,
/// altitude), lowest value first. Header kBandsHeader. `lower` and `upper` in `unit`: deg for the direction (the
/// heading convention, counter-clockwise from +x, the circle cut at +-180), mps for the speeds, m for the altitude.
/// Fixed precision: times 4 decimals, values 4.

#include <deconflict/sim/bands_observer.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace deconflict::io {

inline constexpr std::string_view kBandsHeader = "t_s,manoeuvre,dimension,lower,upper,unit,region";

class CsvBandsSink final : public sim::BandsSink {
 public:
  /// Opens (truncates) the file and writes the header; throws std::runtime_error naming the file on failure.
  explicit CsvBandsSink(const std::filesystem::path& path);
  ~CsvBandsSink() override;
  CsvBandsSink(const CsvBandsSink&) = delete;
  CsvBandsSink& operator=(const CsvBandsSink&) = delete;
  void write(double t_s, core::BandDimension dimension, core::Manoeuvre manoeuvre, core::BandList bands) override;
  /// Flushes and closes; throws std::runtime_error if anything could not be written.
  void close();

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
};

/// One row of bands.csv as read back (values in the file's units).
struct BandsCsvRow {
  double t_s = 0.0;
  std::string manoeuvre, dimension, unit, region;
  double lower = 0.0, upper = 0.0;
};
/// Reads bands.csv; throws std::runtime_error naming the file, line and field of anything wrong.
std::vector<BandsCsvRow> readBandsCsv(const std::filesystem::path& csv);

}  // namespace deconflict::io
