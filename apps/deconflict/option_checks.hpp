#pragma once
// The rules of the commands' numeric options, checked on the text as the user typed it, so that a bad value is
// refused naming the option ("--seed: must be a whole number >= 0, got -1") before any library function sees it. CLI11
// alone reads "-1" into an unsigned option as 18446744073709551615, and a 0 thread count or gust time would reach the
// library's preconditions, whose messages name its functions, not the option.
#include <deconflict/bounds.hpp>

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace deconflict::app {

/// `--strategy-param STRATEGY.KEY=VALUE`, repeatable, one entry per occurrence, as every command that flies a
/// strategy takes it (read and checked by io::readStrategyParamOptions once the command has its scenario).
inline CLI::Option* addStrategyParamOption(CLI::App* sub, std::vector<std::string>& texts) {
  return sub
      ->add_option("--strategy-param", texts,
                   "STRATEGY.KEY=VALUE, repeatable: a strategy parameter over the file's strategy_params and the "
                   "strategy's defaults (e.g. es-robust.tube_sigma_scale=1.5; a number, true / false or a word; "
                   "docs/design.md section 7)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

/// A whole number in [minimum, 2^64 - 1]: digits only (no sign, no exponent, no fraction).
inline CLI::Validator wholeNumber(std::uint64_t minimum = 0) {
  const std::string rule = "must be a whole number >= " + std::to_string(minimum);
  return CLI::Validator(
      [minimum, rule](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits) return rule + ", got " + text;
        errno = 0;
        const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
        if (errno == ERANGE) return rule + " and <= 18446744073709551615, got " + text;
        if (value < minimum) return rule + ", got " + text;
        return {};
      },
      "UINT>=" + std::to_string(minimum));
}

/// A thread count: a whole number in [1, 1024].
inline CLI::Validator threadCount() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 4 && text.find_first_not_of("0123456789") == std::string::npos;
        const long value = digits ? std::strtol(text.c_str(), nullptr, 10) : 0;
        if (!digits || value < 1 || value > 1024) return "must be a whole number in [1, 1024], got " + text;
        return {};
      },
      "1..1024");
}

/// A finite number, > 0 when `strictly`, else >= 0, within the physical bound of its quantity (bounds.hpp), as the
/// library would require it.
inline CLI::Validator nonNegativeNumber(bool strictly, const Bound& bound) {
  const std::string rule = strictly ? "must be a finite number > 0" : "must be a finite number >= 0";
  return CLI::Validator(
      [strictly, rule, bound](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool number = !text.empty() && end == text.c_str() + text.size() && std::isfinite(value);
        if (!number || (strictly ? !(value > 0.0) : !(value >= 0.0))) return rule + ", got " + text;
        if (!within(bound, value)) return beyond(bound, value);
        return {};
      },
      strictly ? "POSITIVE" : "NONNEGATIVE");
}

/// A finite number within the physical bound of its quantity.
inline CLI::Validator finiteNumber(const Bound& bound) {
  return CLI::Validator(
      [bound](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value))
          return "must be a finite number, got " + text;
        if (!within(bound, value)) return beyond(bound, std::abs(value));
        return {};
      },
      "NUMBER");
}

}  // namespace deconflict::app
