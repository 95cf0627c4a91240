// Success-condition diagnostics of section IV (eqs 24-29), with A_t in place of r_safe (eq 30).
#include <deconflict/core/diagnostics.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace deconflict::core {

SuccessDiagnostics successDiagnostics(double tau_s, double relative_speed_mps, double previous_relative_speed_mps,
                                      double miss_m, double alert_m, double t_sam_s, bool turned_outward) noexcept {
  SuccessDiagnostics d;
  // Eq 24 (outward): the along-track distance left after one sample minus the half chord of the alert sphere at
  // the miss distance (0 once |R_m| >= A_t: the straight relative path no longer enters the sphere).
  // Eq 25 (inward): minus the full A_t.
  const double along_track_m = (tau_s - t_sam_s) * relative_speed_mps;
  const double reserve_m =
      turned_outward ? std::sqrt(std::max(0.0, alert_m * alert_m - miss_m * miss_m)) : alert_m;
  d.margin_constant_speed_m = along_track_m - reserve_m;

  // The acceleration estimate needs a previous sample and a positive interval; otherwise it is unknown and 0.
  // (t_sam^2 > 0 also excludes an interval so short that its square underflows.)
  const double t2 = t_sam_s * t_sam_s;
  const bool have_interval = t_sam_s > 0.0 && t2 > 0.0 && std::isfinite(t2);
  const bool have_previous = previous_relative_speed_mps >= 0.0 && have_interval;
  d.relative_acceleration_mps2 =
      have_previous ? (relative_speed_mps - previous_relative_speed_mps) / t_sam_s : 0.0;

  // Eq 27 (outward) or 29 (inward).
  d.margin_accelerating_m = d.margin_constant_speed_m - 0.5 * (have_interval ? d.relative_acceleration_mps2 * t2 : 0.0);

  // Eq 28. With t_sam <= 0 the acceleration term vanishes: any acceleration passes when the margin is positive,
  // none otherwise (+/- infinity, never NaN).
  if (have_interval) {
    d.acceleration_max_mps2 = 2.0 * d.margin_constant_speed_m / t2;
  } else {
    constexpr double inf = std::numeric_limits<double>::infinity();
    d.acceleration_max_mps2 = d.margin_constant_speed_m > 0.0 ? inf : -inf;
  }
  return d;
}

}  // namespace deconflict::core
