#pragma once
// What the CLI tests share: running the real executable and a scratch directory per test.
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace deconflict::cli_test {

namespace fs = std::filesystem;

struct Output {
  int status;
  std::string text;
};

// Runs a shell command line, capturing stdout and stderr together.
inline Output shell(const std::string& command) {
  Output out{0, {}};
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return {-1, "popen failed"};
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) out.text += buf.data();
  out.status = pclose(p);
  return out;
}

inline const std::string kCli = DECONFLICT_CLI;
inline const std::string kScenarios = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/paper";

// An empty directory path for one test (removed first, not created).
inline fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "deconflict_cli_test" / name;
  fs::remove_all(d);
  return d;
}

// A file's bytes ("" when it cannot be read).
inline std::string fileText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A JSON file's value (throws when it cannot be parsed).
inline nlohmann::json jsonFile(const fs::path& p) { return nlohmann::json::parse(fileText(p)); }

// Starts `command` in the background with its stdout and stderr into `log`, sends it SIGINT once the shell test
// `ready` holds (or after 30 s), and returns its exit status (-1 if the shell said nothing). With job control on
// (`set -m`) the command gets SIGINT's default disposition, as a foreground command under a terminal does; off, a
// shell starts it with SIGINT ignored, as scripts start their background commands.
inline int interruptedWhen(const std::string& command, const fs::path& log, const std::string& ready,
                           bool job_control = true) {
  const Output o = shell(std::string("bash -c '") + (job_control ? "set -m; " : "set +m; ") + command + " >" +
                         log.string() + " 2>&1 & pid=$!; for i in $(seq 3000); do " + ready +
                         " && break; sleep 0.01; done; kill -INT $pid; wait $pid; echo status=$?'");
  const auto at = o.text.rfind("status=");
  return at == std::string::npos ? -1 : std::stoi(o.text.substr(at + 7));
}

}  // namespace deconflict::cli_test
