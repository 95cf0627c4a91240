#pragma once
// What every fuzz target checks beyond "no crash, no hang" (docs/reliability.md): outputs hold no non-finite
// number, rejections are line-numbered errors. A broken property aborts, which libFuzzer (and the corpus replay of
// `make test`) reports as a crash with the input that broke it.
#include <deconflict/io/scenario.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace deconflict::fuzz {

/// Inputs longer than this are ignored: every property is about content, not length, and a cap keeps each run
/// far below libFuzzer's -timeout.
inline constexpr std::size_t kMaxInput = 16 * 1024;

/// Reports the broken property and aborts.
[[noreturn]] inline void fail(const std::string& property, const std::string& detail) {
  std::fprintf(stderr, "\nfuzz property broken: %s\n  %s\n", property.c_str(), detail.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void require(bool ok, const std::string& property, const std::string& detail = {}) {
  if (!ok) fail(property, detail);
}

/// The dotted path of every null and every non-finite number in `j`, passed to `allowed`; the first one it does
/// not allow breaks "no non-finite number in any output". (The services and summaries write a non-finite double
/// as null, so a null where a number belongs is what a NaN or an infinity looks like once written.) A path allowed
/// is allowed with everything below it (an echoed id, which may nest as deep as the input did).
inline void requireFinite(const nlohmann::json& j, const std::function<bool(const std::string& path)>& allowed,
                          const std::string& what, const std::string& path = "") {
  if (!path.empty() && allowed(path)) return;
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      requireFinite(*it, allowed, what, path.empty() ? it.key() : path + "." + it.key());
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) requireFinite(j[i], allowed, what, path + "[" + std::to_string(i) + "]");
  } else if (j.is_null() || (j.is_number_float() && !std::isfinite(j.get<double>()))) {
    fail("no non-finite number in any output", what + ": " + path + " is " + j.dump());
  }
}

/// The last key of a dotted path ("command.velocity_mps[2]" -> "velocity_mps").
inline std::string lastKey(const std::string& path) {
  std::string key = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
  return key.substr(0, key.find('['));
}

/// A service's error line: the only key is "error", and it reads "line N: <field>: <what>".
/// An answer line parsed as the JSON object every answer must be.
inline nlohmann::json parseAnswerObject(const std::string& answer) {
  nlohmann::json out;
  try {
    out = nlohmann::json::parse(answer);
  } catch (const nlohmann::json::exception& e) {
    fail("every answer is JSON", answer + " (" + e.what() + ")");
  }
  require(out.is_object(), "every answer is a JSON object", answer);
  return out;
}

inline void requireLineError(const nlohmann::json& out, int line_number, const std::string& raw) {
  require(out.size() == 1 && out["error"].is_string(), "an error line holds only \"error\"", raw);
  const std::string e = out["error"].get<std::string>();
  const std::string prefix = "line " + std::to_string(line_number) + ": ";
  require(e.rfind(prefix, 0) == 0 && e.find(": ", prefix.size()) != std::string::npos,
          "every rejection is a line-numbered error naming its field", raw);
}

/// A file of this process for the YAML targets (which read files), removed at exit.
class TempFile {
 public:
  explicit TempFile(const char* extension)
      : path_(std::filesystem::temp_directory_path() /
              ("deconflict-fuzz-" + std::to_string(::getpid()) + "." + extension)) {}
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::filesystem::path& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream f(path_, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path_;
  }

 private:
  std::filesystem::path path_;
};

/// A YAML reader's rejection: an io::ScenarioError whose what() reads "<file>:<line>: ..." with line >= 1.
inline void requireFileLineError(const io::ScenarioError& e, const std::filesystem::path& file) {
  const std::string what = e.what();
  const std::string prefix = file.string() + ":";
  require(what.rfind(prefix, 0) == 0 && e.line() >= 1 &&
              what.compare(prefix.size(), std::to_string(e.line()).size() + 1, std::to_string(e.line()) + ":") == 0,
          "every rejection is a line-numbered error (<file>:<line>: ...)", what);
}

}  // namespace deconflict::fuzz
