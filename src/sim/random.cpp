// The counter-based generator (include/deconflict/sim/random.hpp).
#include <deconflict/sim/random.hpp>

#include <deconflict/types.hpp>

#include <cmath>

namespace deconflict::sim {

namespace {

// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix with full avalanche.
constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
// Items of one purpose get indices purpose * kItemsPerPurpose + item; far more items than any flight has.
constexpr std::uint64_t kItemsPerPurpose = 1ULL << 32;

}  // namespace

CounterRng::CounterRng(std::uint64_t seed, std::uint64_t index) noexcept
    : key_(mix64(mix64(seed + kGolden) ^ (index * 0xd1b54a32d192ed03ULL + 0x8cb92ba72f3d8dd7ULL))) {}

CounterRng CounterRng::stream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t item,
                              std::uint64_t counter) noexcept {
  const CounterRng per_item(seed, static_cast<std::uint64_t>(purpose) * kItemsPerPurpose + item);
  return CounterRng(per_item.key(), counter);
}

std::uint64_t CounterRng::next() noexcept { return mix64(key_ + (++counter_) * kGolden); }

double CounterRng::uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double CounterRng::normal() noexcept {
  // 1 - u is in (0, 1]: its logarithm is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

void CounterRng::normalPair(double& a, double& b) noexcept {
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  a = r * std::cos(2.0 * kPi * u2);
  b = r * std::sin(2.0 * kPi * u2);
}

std::size_t CounterRng::pick(const double* weights, std::size_t n) noexcept {
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) total += weights[i];
  const double u = uniform() * total;
  double acc = 0.0;
  std::size_t last_positive = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (weights[i] <= 0.0) continue;
    acc += weights[i];
    last_positive = i;
    if (u < acc) return i;
  }
  return last_positive;  // u == total up to round-off
}

}  // namespace deconflict::sim
