#pragma once
/// @file scenario.hpp
/// Scenario YAML in (docs/design.md section 6.1), and where the repository's scenario files are found.

#include <deconflict/sim/scenario.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace deconflict::io {

/// A bad scenario file: names the file, the line and the key. Thrown before anything is simulated.
/// what() reads "<file>:<line>: <key>: <what>".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, int line, const std::string& key, const std::string& what);
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  const std::string& key() const noexcept { return key_; }
  /// What is wrong, without the file, line and key.
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string message_;
};

/// Scenario with the strategy name the file asks for ("es" when absent).
struct LoadedScenario {
  sim::Scenario scenario;
  std::string strategy = "es";
  std::string description;
  std::filesystem::path path;
  /// What the file held that is not used (a DAIDALUS file's unmapped keys and skipped columns), one line each:
  /// `run` prints them and summary.json lists them (`warnings`, only when there are some).
  std::vector<std::string> warnings;
  /// The last time of the recording (scenario time) when the flight goes past it (summary.json `recorded_until_s`):
  /// the recorded motion then goes on along its last state. Negative: not past it, or not a recording.
  double recorded_until_s = -1.0;
};

/// Parses and validates a scenario file. Every key must be known; every value is checked as it is read
/// (type, vector length, finiteness, range), so the error names the line of the offending key. Throws
/// ScenarioError.
LoadedScenario loadScenario(const std::filesystem::path& path);
/// The same from YAML text (JSON is YAML too); `source` stands for the file name in errors (the Python bindings pass
/// "<dict>"). The result's path is empty.
LoadedScenario loadScenarioText(const std::string& yaml_text, const std::string& source);

/// scenarios/<relative> of this repository: searched upwards from the current directory, then from the
/// executable's. Empty when not found.
std::filesystem::path findScenarioFile(const std::filesystem::path& relative);
/// The scenarios/paper directory (the one holding case1.yaml), found as findScenarioFile finds files. Empty when
/// not found.
std::filesystem::path findPaperScenarios();
/// The encounter model a command flies: `given` when not empty, else scenarios/encounters/default.yaml as
/// findScenarioFile finds it. Throws std::runtime_error (ending "pass --model") when that is not found.
std::string encounterModelFileOrDefault(const std::string& given);

}  // namespace deconflict::io
