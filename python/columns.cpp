#include "columns.hpp"

#include <pybind11/numpy.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace deconflict::python {

using ojson = nlohmann::ordered_json;
using namespace pybind11::literals;

namespace {

py::object numpyArray(py::list values) { return py::module_::import("numpy").attr("array")(values, "dtype"_a = "str"); }

/// A column's cells as Python strings, one Python object per distinct text.
template <class Text>
py::object textArray(const std::vector<Text>& cells) {
  std::map<std::string_view, py::str, std::less<>> distinct;
  py::list list(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string_view text = cells[i];
    auto it = distinct.find(text);
    if (it == distinct.end()) it = distinct.emplace(text, py::str(text.data(), text.size())).first;
    list[i] = it->second;
  }
  return numpyArray(std::move(list));
}

}  // namespace

void TraceColumns::write(const sim::TraceRow& row) {
  uav_.push_back(row.uav);
  values_.push_back(io::traceValues(row));
  words_.push_back(io::traceWords(row));
}

py::dict TraceColumns::arrays(const std::vector<std::string>& ids) const {
  const std::size_t n = uav_.size();
  py::dict out;
  for (const io::TraceColumn& c : io::traceColumns()) {
    const py::str name(c.name.data(), c.name.size());
    switch (c.kind) {
      case io::TraceColumn::Kind::kUav: {
        py::array_t<int> a(static_cast<py::ssize_t>(n));
        std::copy(uav_.begin(), uav_.end(), a.mutable_data());
        out[name] = a;
        break;
      }
      case io::TraceColumn::Kind::kId: {
        std::vector<std::string_view> cells(n);
        for (std::size_t i = 0; i < n; ++i) {
          const auto u = static_cast<std::size_t>(uav_[i]);
          cells[i] = u < ids.size() ? std::string_view(ids[u]) : std::string_view("?");
        }
        out[name] = textArray(cells);
        break;
      }
      case io::TraceColumn::Kind::kNumber: {
        py::array_t<double> a(static_cast<py::ssize_t>(n));
        double* data = a.mutable_data();
        for (std::size_t i = 0; i < n; ++i) data[i] = values_[i][c.index];
        out[name] = a;
        break;
      }
      case io::TraceColumn::Kind::kWord: {
        std::vector<std::string_view> cells(n);
        for (std::size_t i = 0; i < n; ++i) cells[i] = words_[i][c.index];
        out[name] = textArray(cells);
        break;
      }
    }
  }
  return out;
}

void JsonTables::Column::append(const ojson& value) {
  if (value.is_null()) {
    has_null = true;
    if (kind == Kind::kText) texts.emplace_back();
    else numbers.push_back(std::numeric_limits<double>::quiet_NaN());
  } else if (value.is_string()) {
    if (kind == Kind::kUnknown) {
      kind = Kind::kText;
      texts.assign(size, std::string());
      numbers.clear();
    } else if (kind != Kind::kText) {
      throw std::logic_error("a column holds both numbers and strings");
    }
    texts.push_back(value.get<std::string>());
  } else if (value.is_primitive()) {
    if (kind == Kind::kText) throw std::logic_error("a column holds both numbers and strings");
    const Kind mine = value.is_boolean() ? Kind::kBool : value.is_number_float() ? Kind::kFloat : Kind::kInt;
    kind = std::max(kind, mine);
    numbers.push_back(value.is_boolean() ? (value.get<bool>() ? 1.0 : 0.0) : value.get<double>());
  } else {
    throw std::logic_error("a column cell must be a scalar");
  }
  ++size;
}

py::object JsonTables::Column::array() const {
  if (kind == Kind::kText) return textArray(texts);
  py::array_t<double> a(static_cast<py::ssize_t>(numbers.size()));
  std::copy(numbers.begin(), numbers.end(), a.mutable_data());
  // A count or a flag stays one unless some row has none.
  if (kind == Kind::kBool && !has_null) return a.attr("astype")("bool");
  if (kind == Kind::kInt && !has_null) return a.attr("astype")("int64");
  return py::object(std::move(a));
}

JsonTables::Column& JsonTables::Table::column(const std::string& name) {
  auto it = columns.find(name);
  if (it == columns.end()) {
    it = columns.emplace(name, Column{}).first;
    order.push_back(name);
  }
  Column& c = it->second;
  while (c.size < rows) c.append(nullptr);  // absent from the rows before
  return c;
}

void JsonTables::addRow(const std::string& name, const ojson& object, const Keys& parent) {
  if (!object.is_object()) throw std::logic_error("a table row must be a JSON object");
  auto it = tables_.find(name);
  if (it == tables_.end()) {
    it = tables_.emplace(name, Table{}).first;
    order_.push_back(name);
  }
  Table& table = it->second;
  for (const auto& [key, value] : parent) table.column(key).append(value);
  Keys mine = parent;
  for (const char* key : {"index", "strategy"})
    if (object.contains(key)) mine.emplace_back(key, object[key]);
  for (auto field = object.begin(); field != object.end(); ++field) {
    const std::string& key = field.key();
    const ojson& value = field.value();
    if (value.is_object()) {
      for (auto sub = value.begin(); sub != value.end(); ++sub) table.column(key + "_" + sub.key()).append(sub.value());
    } else if (value.is_array()) {
      table.column(key).append(value.size());
      const std::string element = key.size() > 1 && key.back() == 's' ? key.substr(0, key.size() - 1) : key;
      for (std::size_t i = 0; i < value.size(); ++i) {
        if (!value[i].is_object()) continue;
        Keys child = mine;
        child.emplace_back(element, i);
        addRow(key, value[i], child);
      }
    } else {
      table.column(key).append(value);
    }
  }
  ++table.rows;
  for (const std::string& column : table.order) (void)table.column(column);  // absent from this row
}

py::dict JsonTables::arrays() const {
  py::dict out;
  for (const std::string& name : order_) {
    const Table& table = tables_.find(name)->second;
    py::dict columns;
    for (const std::string& column : table.order) columns[py::str(column)] = table.columns.find(column)->second.array();
    out[py::str(name)] = columns;
  }
  return out;
}

}  // namespace deconflict::python
