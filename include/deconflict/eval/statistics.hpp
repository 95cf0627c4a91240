#pragma once
/// @file statistics.hpp
/// The statistics of the Monte Carlo sweep (docs/safety.md): rates with Wilson score intervals, percentiles, means,
/// and the risk ratio against `none` with its Katz interval. Pure functions; deterministic.

#include <cstdint>
#include <optional>
#include <vector>

namespace deconflict::eval {

/// z of a two-sided 95 % interval.
inline constexpr double kZ95 = 1.959963984540054;

/// A closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 1.0;
};

/// 95 % Wilson score interval of k successes in n trials. n = 0 gives [0, 1].
Interval wilsonInterval(std::uint64_t k, std::uint64_t n, double z = kZ95) noexcept;

/// Linear interpolation between order statistics (Hyndman and Fan type 7) of a sorted, non-empty vector, p in [0, 1].
double percentile(const std::vector<double>& sorted, double p) noexcept;

/// The mean, summed in order (deterministic); 0 for an empty vector.
double mean(const std::vector<double>& values) noexcept;

/// The ratio of two rates, (k / n) / (k_ref / n_ref), with the Katz log interval when k > 0.
struct RiskRatio {
  double value = 0.0;
  std::optional<Interval> katz;  ///< none when k = 0 (the log interval is undefined)
};
/// Requires n > 0, n_ref > 0 and k_ref > 0 (PreconditionError otherwise).
RiskRatio riskRatio(std::uint64_t k, std::uint64_t n, std::uint64_t k_ref, std::uint64_t n_ref, double z = kZ95);

}  // namespace deconflict::eval
