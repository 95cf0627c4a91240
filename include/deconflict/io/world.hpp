#pragma once
/// @file world.hpp
/// The world a flight is flown in, as files write it: the sensing, the wind and the fixed-wing limits as JSON (for
/// summaries: run, sweep, degrade) and as YAML blocks of a scenario file (for replay). docs/sensing.md.

#include <deconflict/core/alerting.hpp>
#include <deconflict/core/well_clear.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/sim/sensing.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace deconflict::io {

/// `preset` (the preset it equals, or "custom"), then every field, SI, rounded to 6 decimals.
nlohmann::ordered_json sensingJson(const sim::Sensing& sensing);
/// velocity_mps, its speed, the gust sigmas, correlation time and step.
nlohmann::ordered_json windJson(const sim::Wind& wind);
/// The model limits, degrees where the key says so (summary.json's `limits`).
nlohmann::ordered_json limitsJson(const model::FixedWingLimits& limits);

/// The `sensing:`, `wind:` and `limits:` blocks of a scenario file holding what differs from the defaults (empty when
/// nothing does), doubles shortest round-trip, so that loading them gives the same values. Degrees in `limits:` are
/// converted as the reader converts them back.
std::string sensingYaml(const sim::Sensing& sensing);
std::string windYaml(const sim::Wind& wind);
std::string limitsYaml(const model::FixedWingLimits& limits);

/// A well-clear volume: `volume` and its kind's thresholds (summary.json's `well_clear`, the alert levels).
nlohmann::ordered_json wellClearJson(const core::WellClearVolume& volume);
/// The alert monitor's parameters (core/alerting.hpp): lookahead (null: unlimited), hysteresis, persistence, M of N
/// and the levels, each a wellClearJson with its alerting times.
nlohmann::ordered_json alertingJson(const core::AlertingParams& alerting);
/// The `well_clear:` block of a scenario file; empty for the sphere with the default NMAC cylinder.
std::string wellClearYaml(const core::WellClearVolume& volume, const core::WellClearVolume& nmac);
/// The `alerting:` block of a scenario file (lookahead 0 for unlimited); empty for DO-365B's default alerting.
std::string alertingYaml(const core::AlertingParams& alerting);

/// The sensing preset of that name; throws std::invalid_argument naming it and the known presets.
sim::Sensing sensingPresetOrThrow(const std::string& name);

/// One line for tables: "adsb-good", "custom (...)", the wind "5.0 m/s + gusts 1.5/0.5 m/s, tau 5 s" or "none".
std::string describeWind(const sim::Wind& wind);

}  // namespace deconflict::io
