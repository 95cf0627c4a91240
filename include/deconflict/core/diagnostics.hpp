#pragma once
/// @file diagnostics.hpp
/// Success-condition diagnostics of section IV (eqs 24-29), recorded every sample during avoidance.
/// They forecast, from the state at sample k, whether the separation survives the next sample interval.

namespace deconflict::core {

struct SuccessDiagnostics {
  /// Eq 24 (V_ab turned outward): (tau_k - t_sam)|V_ab(k)| - sqrt(A_t^2 - |R_m|^2), or eq 25 (inward):
  /// (tau_k - t_sam)|V_ab(k)| - A_t. Positive forecasts success. sqrt argument clamped at 0 when |R_m| > A_t.
  double margin_constant_speed_m = 0.0;
  /// a = (|V_ab(k)| - |V_ab(k-1)|) / t_sam; 0 on the first sample.
  double relative_acceleration_mps2 = 0.0;
  /// Eq 27 (or 29 inward): the margin above minus a t_sam^2 / 2.
  double margin_accelerating_m = 0.0;
  /// Eq 28: a_max = 2 / t_sam^2 * margin_constant_speed_m.
  double acceleration_max_mps2 = 0.0;
};

/// Computes the diagnostics. `turned_outward` selects eqs 24/27 (true) or 25/29 (false).
/// `previous_relative_speed_mps` < 0 means no previous sample.
SuccessDiagnostics successDiagnostics(double tau_s, double relative_speed_mps, double previous_relative_speed_mps,
                                      double miss_m, double alert_m, double t_sam_s, bool turned_outward) noexcept;

}  // namespace deconflict::core
