#include <deconflict/eval/statistics.hpp>

#include <deconflict/types.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace deconflict::eval {

Interval wilsonInterval(std::uint64_t k, std::uint64_t n, double z) noexcept {
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  // At k = 0 or k = n the exact bound is 0 or 1; the formula gives it up to round-off.
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

double percentile(const std::vector<double>& sorted, double p) noexcept {
  const double x = p * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(x));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (x - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

double mean(const std::vector<double>& values) noexcept {
  // Sequential sum in order: deterministic.
  double s = 0.0;
  for (double x : values) s += x;
  return values.empty() ? 0.0 : s / static_cast<double>(values.size());
}

RiskRatio riskRatio(std::uint64_t k, std::uint64_t n, std::uint64_t k_ref, std::uint64_t n_ref, double z) {
  if (n == 0 || n_ref == 0 || k_ref == 0) {
    detail::throwPrecondition("eval::riskRatio", "n = " + std::to_string(n) + ", k_ref = " + std::to_string(k_ref) +
                                                     ", n_ref = " + std::to_string(n_ref) + " must all be > 0");
  }
  const double kd = static_cast<double>(k), nd = static_cast<double>(n);
  const double kr = static_cast<double>(k_ref), nr = static_cast<double>(n_ref);
  RiskRatio out;
  out.value = (kd / nd) / (kr / nr);
  if (k > 0) {
    const double se = std::sqrt(1.0 / kd - 1.0 / nd + 1.0 / kr - 1.0 / nr);
    out.katz = Interval{out.value * std::exp(-z * se), out.value * std::exp(z * se)};
  }
  return out;
}

}  // namespace deconflict::eval
