#pragma once
/// @file decide.hpp
/// The JSON-lines decision services (docs/design.md section 6.4): one stateless ES decision (core::decide) per
/// line, or a stateful es-robust session whose tracks persist from line to line.

#include <memory>
#include <string>

namespace deconflict::io {

/// Returns the output line (no newline), `{"error":"line N: <field>: <what>"}` for a bad line (a blank one too:
/// every line is answered, so that answers line up with requests). Intruder ids must differ. Doubles are printed
/// round-trip exact.
std::string decideLine(const std::string& line, int line_number);
/// The same; with `bands` the answer also holds `"bands"` (instantaneous manoeuvres) and `"kinematic_bands"` (at the
/// default airframe's limits, sim::bandsParamsFor at the ownship's speed), each
/// `{"horizontal_direction": [{"lower_rad", "upper_rad", "region"}], "horizontal_speed": [{"lower_mps",
/// "upper_mps", "region"}], "vertical_speed": [...], "altitude": [{"lower_m", "upper_m", "region"}]}` under
/// DO-365B's levels with the params' lookahead_s when bounded (else the levels' 180 s) (docs/design.md 6.4).
std::string decideLine(const std::string& line, int line_number, bool bands);

/// `deconflict decide --strategy es-robust`: an es-robust strategy fed one line at a time. Each line carries `t_s`
/// (increasing), the ownship (`position_m`, `velocity_mps`, optional `bank_deg`) and the intruders (string `id`,
/// `position_m`, `velocity_mps`); tracks are keyed by the intruder ids and persist across lines (an intruder may
/// appear late or leave; a track silent for the tracker's drop time is dropped). The first good line opens the
/// session with its `params` (the keys of the stateless service) and `plan` (`position_m`, `velocity_mps`,
/// `heading_rate_rad_s` or `heading_rate_deg_s`; default: the ownship's state then, flown straight on), which later lines may repeat but not
/// change. The answer has the stateless service's command fields plus `speed_mps`, the phase, the way back's
/// margin and each track's estimated motion. A bad line, or one whose time goes backwards or repeats, is answered
/// with `{"error":"line N: <field>: <what>"}` and changes nothing.
class RobustDecideSession {
 public:
  RobustDecideSession();
  ~RobustDecideSession();
  RobustDecideSession(RobustDecideSession&&) noexcept;
  RobustDecideSession& operator=(RobustDecideSession&&) noexcept;
  /// The output line (no newline); an error line for a blank one.
  std::string line(const std::string& text, int line_number);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace deconflict::io
