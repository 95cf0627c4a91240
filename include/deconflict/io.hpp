#pragma once
/// @file io.hpp
/// The edges: scenario YAML in, trace CSV and summary JSON out. The only place where degrees appear.

#include <deconflict/sim.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace deconflict::io {

/// A bad scenario file: names the file, the line and the key. Thrown before anything is simulated.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, int line, const std::string& key, const std::string& what);
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  const std::string& key() const noexcept { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// Scenario with the strategy name the file asks for ("es" when absent).
struct LoadedScenario {
  sim::Scenario scenario;
  std::string strategy = "es";
  std::filesystem::path path;
};

/// Parses and validates a scenario file. Throws ScenarioError.
LoadedScenario loadScenario(const std::filesystem::path& path);

}  // namespace deconflict::io
