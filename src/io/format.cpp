// The fixed bytes of every file io writes.
#include <deconflict/io/format.hpp>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <variant>

namespace deconflict::io {

nlohmann::ordered_json parameterJson(const sim::ParameterValue& value, ParameterTypes types) {
  const bool kept = types == ParameterTypes::kKept;
  if (const bool* flag = std::get_if<bool>(&value)) return kept ? nlohmann::ordered_json(*flag) : roundedJson(*flag ? 1.0 : 0.0);
  if (const std::string* word = std::get_if<std::string>(&value)) return *word;
  if (const int* count = std::get_if<int>(&value))
    return kept ? nlohmann::ordered_json(*count) : roundedJson(static_cast<double>(*count));
  return roundedJson(std::get<double>(value));
}

nlohmann::ordered_json parametersJson(const strategies::ParameterList& list, ParameterTypes types) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [key, value] : list) j[key] = parameterJson(value, types);
  return j;
}

std::string tableCell(const nlohmann::ordered_json& j, int decimals) {
  if (!j.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, j.get<double>());
  return buf;
}

std::string percentCell(const nlohmann::ordered_json& rate, const char* sign) {
  if (rate["rate"].is_null()) return "-";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.2f%s [%.2f, %.2f]", 100.0 * rate["rate"].get<double>(), sign,
                100.0 * rate["wilson95"][0].get<double>(), 100.0 * rate["wilson95"][1].get<double>());
  return buf;
}

std::string dumpJson(const nlohmann::ordered_json& j) { return j.dump(2) + "\n"; }

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error(path.string() + ": cannot write");
  f << text;
  f.close();
  if (!f) throw std::runtime_error(path.string() + ": could not write");
}

void createDirectories(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the directory: " + ec.message());
}

}  // namespace deconflict::io
