#pragma once
/// @file strategy_io.hpp
/// What every strategy speaks (docs/design.md section 8): once per t_sam it sees the ownship state and the
/// intruders' positions and velocities (never accelerations) and returns desired heading, elevation and speed,
/// with telemetry for traces and metrics. The flight engine (sim::Pilot) and the strategy interface
/// (strategies::Strategy) both use these types.
///
/// Telemetry has a generic part every strategy fills (phase, conflict, mode, status, plan time) and ES's own steps
/// (holding within avoidance, the stages of its recovery), which every other strategy leaves at their defaults.

#include <deconflict/core/avoidance.hpp>

#include <cstdint>
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>

namespace deconflict::core {

/// The phase of a decision. Episodes, recovery times and the time off the plan are measured from it.
enum class Phase : std::uint8_t {
  kNominal,     ///< flying the plan
  kAvoiding,    ///< manoeuvring for an intruder (or, with ES, holding after it)
  kRecovering,  ///< on the way back to the plan
};
std::string_view toString(Phase p) noexcept;

/// ES's recovery stages (docs/design.md section 4.8).
enum class RecoveryStage : std::uint8_t { kNone, kBypass, kApproach, kAlign };
std::string_view toString(RecoveryStage s) noexcept;

/// ES's own steps within the generic phase (core::Guidance). Other strategies leave them as they are.
struct EsSteps {
  bool holding = false;  ///< avoiding, no longer manoeuvring: some avoided intruder is still closing
  RecoveryStage stage = RecoveryStage::kNone;
};

/// The phase as traces, sweep records and summaries name it: the generic phase, with ES's holding named apart.
/// The names are the trace's `phase` column (docs/design.md section 6.2).
enum class ReportedPhase : std::uint8_t { kNominal, kAvoiding, kHolding, kRecovering };
inline constexpr std::size_t kReportedPhaseCount = 4;
std::string_view toString(ReportedPhase p) noexcept;
ReportedPhase reportedPhase(Phase phase, const EsSteps& es) noexcept;

struct StrategyInput {
  double t_s = 0.0;
  OwnshipState own;                        ///< Position and velocity over the ground (the navigation estimate).
  double bank_rad = 0.0;                   ///< Current bank angle.
  std::span<const IntruderState> intruders;  ///< What the ownship's surveillance reports (intruders it sees).
  /// The airframe's velocity through the air (heading, elevation and airspeed, as its attitude and air-data sensors
  /// know them): what a command changes. NaN (the default): the same as own.velocity_mps, as in still air with
  /// exact navigation. Under wind, own.velocity_mps is the air velocity plus the wind.
  Vec3 air_velocity_mps = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  /// air_velocity_mps, or own.velocity_mps when it is not given. What a strategy keeps when it keeps its speed,
  /// heading or elevation, and what its changes of velocity apply to; geometry stays in the ground frame.
  const Vec3& airVelocity() const noexcept { return air_velocity_mps.allFinite() ? air_velocity_mps : own.velocity_mps; }
};

struct StrategyOutput {
  double heading_rad = 0.0;
  double elevation_rad = 0.0;
  double speed_mps = 0.0;
  // Telemetry every strategy fills.
  Phase phase = Phase::kNominal;
  Mode mode = Mode::kNone;
  Status status = Status::kOk;
  bool conflict = false;
  double plan_time_s = 0.0;
  /// ES only.
  EsSteps es;

  ReportedPhase reported() const noexcept { return reportedPhase(phase, es); }
};

}  // namespace deconflict::core
