#pragma once
// Tables of columns for numpy: a run's trace (from the engine's rows, no CSV in between) and a sweep's records (from
// its JSON lines, so that every scalar of a line is a field under the line's name and nothing lists them twice).
#include <deconflict/io/trace_csv.hpp>
#include <deconflict/sim/simulate.hpp>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace deconflict::python {

namespace py = pybind11;

/// The trace rows of a flight, kept for numpy. Needs no GIL while the flight writes to it.
class TraceColumns final : public sim::TraceSink {
 public:
  void write(const sim::TraceRow& row) override;
  /// One numpy array per column of io::kTraceHeader, under its name, in the file's units (unrounded; NaN and "" where
  /// the file leaves a field empty). `ids[uav]` names the UAVs. Needs the GIL.
  py::dict arrays(const std::vector<std::string>& ids) const;

 private:
  std::vector<int> uav_;
  std::vector<std::array<double, io::kNumCols>> values_;
  std::vector<std::array<std::string_view, io::kNumCats>> words_;
};

/// Columns built from JSON objects, one object a row: every scalar under its key, the scalars of a nested object
/// under key_subkey, an array under its key as its length, an array of objects also as rows of a table of its own (with
/// the parent's `index` and `strategy` and the element's place, named after the key without its final "s").
/// Missing values and nulls read as NaN (numbers) or "" (strings).
class JsonTables {
 public:
  void addRow(const nlohmann::ordered_json& object) { addRow("", object, {}); }
  /// Table name ("" for the top-level rows) -> column name -> numpy array (bool, int64, float64 or str). Needs the GIL.
  py::dict arrays() const;

 private:
  struct Column {
    enum class Kind { kUnknown, kBool, kInt, kFloat, kText };
    Kind kind = Kind::kUnknown;
    bool has_null = false;
    std::size_t size = 0;
    std::vector<double> numbers;
    std::vector<std::string> texts;
    void append(const nlohmann::ordered_json& value);
    py::object array() const;
  };
  struct Table {
    std::vector<std::string> order;
    std::map<std::string, Column, std::less<>> columns;
    std::size_t rows = 0;
    Column& column(const std::string& name);
  };
  using Keys = std::vector<std::pair<std::string, nlohmann::ordered_json>>;
  void addRow(const std::string& table, const nlohmann::ordered_json& object, const Keys& parent);

  std::vector<std::string> order_;
  std::map<std::string, Table, std::less<>> tables_;
};

}  // namespace deconflict::python
