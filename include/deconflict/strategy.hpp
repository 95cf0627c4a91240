#pragma once
/// @file strategy.hpp
/// The one interface every strategy (ES and the baselines) sits behind (docs/design.md section 8). Once per t_sam a
/// strategy sees the ownship state and the intruders' positions and velocities (never accelerations) and
/// returns desired heading, elevation and speed. The same fixed-wing model flies every strategy.

#include <deconflict/guidance.hpp>

#include <span>
#include <string_view>

namespace deconflict::core {

/// Where a strategy's equations come from: taken from a source, reconstructed where the source could not be read,
/// a bound (not deployable), or our own design.
enum class Provenance { kPublished, kReconstructed, kBound, kOurs };
std::string_view toString(Provenance p) noexcept;

struct StrategyInput {
  double t_s = 0.0;
  OwnshipState own;                        ///< Position and velocity.
  double bank_rad = 0.0;                   ///< Current bank angle.
  std::span<const IntruderState> intruders;
};

struct StrategyOutput {
  double heading_rad = 0.0;
  double elevation_rad = 0.0;
  double speed_mps = 0.0;
  // Telemetry for traces and metrics. Strategies without these notions report nominal / avoiding only.
  Phase phase = Phase::kNominal;
  RecoveryStage stage = RecoveryStage::kNone;
  Mode mode = Mode::kNone;
  Status status = Status::kOk;
  bool conflict = false;
  double plan_time_s = 0.0;
};

class Strategy {
 public:
  virtual ~Strategy() = default;
  virtual std::string_view name() const noexcept = 0;
  virtual Provenance provenance() const noexcept = 0;
  /// One decision. Must not allocate; throws PreconditionError on non-finite input.
  virtual StrategyOutput decide(const StrategyInput& input) = 0;
  /// Where the strategy believes the plan puts the UAV at time t (for path-deviation metrics).
  virtual PlanSample plannedAt(double t_s) const noexcept = 0;
};

}  // namespace deconflict::core
