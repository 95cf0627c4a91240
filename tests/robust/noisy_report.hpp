#pragma once
// The tracker tests' noisy report (test_tracker_storage.cpp, test_tracker_late_reports.cpp): sigmas drawn in
// [5, 35] m and [0.5, 2.5] m/s, that noise added to the true state, the sigmas stated with probability 0.7 (vertical
// 0.7 of horizontal), else left to the tracker's nominal. The draws in this order from the caller's distributions
// (a normal_distribution keeps a spare value: the streams' bytes depend on sharing it).
#include <deconflict/core/avoidance.hpp>

#include <random>

namespace deconflict::robust {

inline void addReportNoise(std::mt19937_64& rng, std::uniform_real_distribution<double>& u,
                           std::normal_distribution<double>& n, core::IntruderState& s) {
  const double sp = 5.0 + 30.0 * u(rng), sv = 0.5 + 2.0 * u(rng);
  s.position_m += sp * Vec3(n(rng), n(rng), n(rng));
  s.velocity_mps += sv * Vec3(n(rng), n(rng), n(rng));
  if (u(rng) < 0.7) {
    s.position_sigma_h_m = sp;
    s.position_sigma_v_m = 0.7 * sp;
    s.velocity_sigma_h_mps = sv;
    s.velocity_sigma_v_mps = 0.7 * sv;
  }
}

}  // namespace deconflict::robust
