#pragma once
/// @file decide.hpp
/// The JSON-lines decision service (docs/design.md section 6.4): one stateless core::decide per line.

#include <string>

namespace deconflict::io {

/// Returns the output line (no newline), `{"error":"line N: <field>: <what>"}` for a bad line, and an empty string
/// for a blank line (skipped by the caller). Doubles are printed round-trip exact.
std::string decideLine(const std::string& line, int line_number);

}  // namespace deconflict::io
