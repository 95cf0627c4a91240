#pragma once
/// @file daa.hpp
/// DAIDALUS encounter files (.daa): read one into a scenario that flies the recorded encounter, and write a
/// flown run back as one. The format, the column mapping, the frames and what is lost on the way are in
/// docs/interop.md.

#include <deconflict/core/alerting.hpp>
#include <deconflict/core/guidance.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/sim/scenario.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace deconflict::io {

/// What a .daa file does not say: how to avoid, the ownship's limits and the time steps, and how to fly the file.
/// The defaults are the library's (guidance.avoidance.r_safe_m = 556 m, c_r = 0.01, t_sam 1 s, dt 0.01 s);
/// --r-safe-m and --c-r set guidance.avoidance.r_safe_m and guidance.avoidance.c_r, --settings FILE.yaml or
/// FILE.conf anything here (loadDaaSettings).
struct DaaOptions {
  /// Avoidance and recovery parameters. Its climb / dive limits, turn-rate limit and t_sam follow `limits` and
  /// `t_sam_s` when the scenario is built, as in a scenario YAML.
  core::GuidanceParams guidance;
  model::FixedWingLimits limits;
  double t_sam_s = 1.0;
  double dt_s = 0.01;
  sim::StrategyParams strategy_params;
  /// The alert monitor's levels (sim::Scenario::alerting): DO-365B's unless a .conf gives an alerter.
  core::AlertingParams alerting = core::AlertingParams::do365b();
  /// The loss-of-separation volume (sim::Scenario::well_clear; the sphere of r_safe by default): a settings YAML's
  /// `well_clear:`, or a .conf alerter's corrective level (docs/interop.md has the rule).
  core::WellClearVolume well_clear;
  /// The near mid-air collision cylinder (sim::Scenario::nmac): `well_clear: nmac:`, or horizontal_nmac /
  /// vertical_nmac of a .conf.
  core::WellClearVolume nmac = core::WellClearVolume::nmac();
  /// DAIDALUS's vertical_rate and vertical_accel (a .conf): the climb / dive limit asin(rate / V) and the elevation
  /// rate limit accel / V at the ownship's first recorded airspeed V, set when the file is read.
  std::optional<double> vertical_rate_mps;
  std::optional<double> vertical_accel_mps2;
  /// The aircraft that is the ownship; empty: the file's first (DAIDALUS's rule).
  std::string ownship;
  /// The flight's duration; unset: the file's span. Past the last record the recorded traffic (and the ownship's
  /// plan) goes on along its last state.
  std::optional<double> duration_s;
  /// The ownship flies its recorded track itself (sim::OwnshipSpec::replay_recorded), whatever the strategy says.
  bool replay_ownship = false;
  /// What the settings said that is not used (one line each), passed on to the loaded scenario.
  std::vector<std::string> warnings;
};

/// Reads a settings file into `options`, over the values already there, and leaves `options` unchanged on error.
/// A settings YAML has, all optional, the keys of a scenario YAML: `avoidance` (r_safe_m and c_r optional here),
/// `limits`, `t_sam_s`, `dt_s`, `strategy_params`, `well_clear`, `alerting` (read as a scenario's are). A DAIDALUS configuration (a `.conf` file, or any file other than
/// .yaml / .yml whose first line is `key = value`) sets the keys that map onto ours (docs/interop.md has the table);
/// the others are listed in one line of `options.warnings`. Every value is checked as it is read; throws
/// ScenarioError naming the file, line and key.
void loadDaaSettings(const std::filesystem::path& path, DaaOptions& options);
/// True for a DAIDALUS configuration as loadDaaSettings tells one.
bool isDaidalusConfiguration(const std::filesystem::path& path);

/// What `run FILE.daa` is told on top of the file: a settings file (`--settings`), then r_safe and c_r over it
/// (`--r-safe-m`, `--c-r`), the ownship's name (`--ownship`), the duration (`--duration-s`), and
/// `--replay-ownship`.
struct DaaRunOptions {
  std::filesystem::path settings;   ///< empty: none
  std::optional<double> r_safe_m;
  std::optional<double> c_r;
  std::string ownship;               ///< empty: the file's first aircraft
  std::optional<double> duration_s;
  bool replay_ownship = false;
  bool any() const { return !settings.empty() || r_safe_m || c_r || !ownship.empty() || duration_s || replay_ownship; }
};
/// DaaOptions from them: the library's defaults, the settings file over them, then the rest. Throws ScenarioError
/// from the settings file, std::invalid_argument unless r_safe_m > 0, c_r >= 0 and duration_s > 0 (finite).
DaaOptions daaOptions(const DaaRunOptions& run);

/// True for a DAIDALUS encounter: a path ending in ".daa" (any case), or any other file but .yaml / .yml whose
/// first line (comments aside) is a row of column names with a name and a time column, as the seed .txt files of
/// DAIDALUS's DAAGenerator are.
bool isDaaFile(const std::filesystem::path& path);
/// The file `run` flies: a .daa file with loadDaa under daaOptions(options), anything else a scenario YAML
/// (loadScenario). A scenario YAML holds its own avoidance settings, so `options` must then be empty
/// (std::invalid_argument otherwise). Throws ScenarioError on a bad file.
LoadedScenario loadRunFile(const std::filesystem::path& path, const DaaRunOptions& options = {});

/// Parses a .daa file: parameter lines (`key = value [unit]`, read as loadDaaSettings reads a .conf, over
/// `options`), a row of column names, a row of units, then one row per aircraft and time (comments after '#';
/// fields separated by commas, semicolons, spaces or tabs). The ownship is options.ownship, else the file's first
/// aircraft (DAIDALUS's rule), its recorded path the plan; every other aircraft is an intruder following its records
/// (model::IntruderMotion::records) under its .daa name, present (sim::IntruderSpec::present_s) over the runs of
/// file times that list it. Geodetic positions go to the local east-north-up frame of GeographicLib::LocalCartesian
/// with its origin at the ownship's first latitude and longitude, height 0; Euclidean positions (sx, sy, sz: east,
/// north, up) are kept as they are. The ownship's heading and airspeed columns, or wind_norm with wind_to /
/// wind_from parameters, give the flight's wind. SUM columns become the intruders' record uncertainty. Times start
/// at 0 at the file's first time; the duration is the last time minus the first unless options.duration_s says
/// otherwise. Strategy "es". Keys and columns not used are listed in LoadedScenario::warnings.
/// Throws ScenarioError "file:line: column: what" on any malformed or unsupported input, before anything is
/// simulated.
LoadedScenario loadDaa(const std::filesystem::path& path, const DaaOptions& options = {});

/// Writes the run in `run_dir` (trace.csv and summary.json, as io::runScenario writes them) as a .daa file: Euclidean
/// columns NAME sx sy sz vx vy vz time in [m], [m/s] and [s], one row per UAV at every decision sample (every
/// t_sam), the ownship first, at the trace's precision (positions 3 decimals, velocities and times 4). An empty
/// `out_file` writes run_dir/<scenario>.daa (the scenario's name from summary.json); the file's directory is
/// created. Returns the path written.
/// The run's well-clear volume and alert levels (summary.json's `well_clear` and `alerting`) open the file as
/// comments. Throws std::runtime_error naming the file on a missing or malformed run.
std::filesystem::path writeDaa(const std::filesystem::path& run_dir, const std::filesystem::path& out_file = {});

/// Writes the run's alerting (summary.json's `alerting`) and the ownship's limits as a DAIDALUS configuration
/// (`key = value [unit]`): lookahead_time, hysteresis_time, persistence_time, alerting_m / alerting_n, one alerter
/// `deconflict` whose levels are WCV_TAUMOD detectors (do365; DAIDALUS has one DTHR, written from DMOD, with HMD as a
/// comment when it differs) or CDCylinder ones (cylinder), and turn_rate, bank_angle, horizontal_accel, min_hs,
/// max_hs. loadDaaSettings reads it back to the same values. The file's directory is created. Throws
/// std::runtime_error naming the file on a missing or malformed run, or a level whose volume DAIDALUS has no
/// detector for (a sphere).
std::filesystem::path writeDaaConf(const std::filesystem::path& run_dir, const std::filesystem::path& conf_file);

}  // namespace deconflict::io
