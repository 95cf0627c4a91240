#pragma once
// JSON <-> Python: the bindings hand the library's JSON (decide's answers, summaries, sweep lines) to Python as plain
// objects with the same field names, and take Python dicts where the library reads JSON or YAML, so that no field
// list is written twice.
#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include <string>

namespace deconflict::python {

namespace py = pybind11;

/// null -> None, booleans, numbers, strings, arrays -> list, objects -> dict (in their order).
py::object toPython(const nlohmann::ordered_json& j);

/// None, bool, int, float, str, dicts with str keys, lists and tuples, numpy arrays and scalars. Raises TypeError
/// naming `path` (e.g. "ownship.position_m[2]") for anything else.
nlohmann::ordered_json toJson(py::handle object, const std::string& path);

/// A dict as YAML text for the library's YAML readers: JSON laid out one value a line, so that the line of an error
/// ("<dict>:7: avoidance.r_safe_m: ...") points at the key.
std::string yamlText(py::handle dict, const std::string& what);

}  // namespace deconflict::python
