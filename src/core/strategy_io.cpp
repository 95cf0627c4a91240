#include <deconflict/core/strategy_io.hpp>

namespace deconflict::core {

std::string_view toString(Phase p) noexcept {
  switch (p) {
    case Phase::kNominal: return "nominal";
    case Phase::kAvoiding: return "avoiding";
    case Phase::kRecovering: return "recovering";
  }
  return "?";
}

std::string_view toString(RecoveryStage s) noexcept {
  switch (s) {
    case RecoveryStage::kNone: return "none";
    case RecoveryStage::kBypass: return "bypass";
    case RecoveryStage::kApproach: return "approach";
    case RecoveryStage::kAlign: return "align";
  }
  return "?";
}

std::string_view toString(ReportedPhase p) noexcept {
  switch (p) {
    case ReportedPhase::kNominal: return "nominal";
    case ReportedPhase::kAvoiding: return "avoiding";
    case ReportedPhase::kHolding: return "holding";
    case ReportedPhase::kRecovering: return "recovering";
  }
  return "?";
}

ReportedPhase reportedPhase(Phase phase, const EsSteps& es) noexcept {
  switch (phase) {
    case Phase::kNominal: return ReportedPhase::kNominal;
    case Phase::kAvoiding: return es.holding ? ReportedPhase::kHolding : ReportedPhase::kAvoiding;
    case Phase::kRecovering: return ReportedPhase::kRecovering;
  }
  return ReportedPhase::kNominal;
}

}  // namespace deconflict::core
