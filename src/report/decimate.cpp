#include "decimate.hpp"

#include <algorithm>

namespace deconflict::report {

namespace {
void sortUnique(std::vector<std::size_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

// `count` indices spread evenly over `from` (first and last included when count >= 2).
std::vector<std::size_t> evenSubset(const std::vector<std::size_t>& from, std::size_t count) {
  std::vector<std::size_t> out;
  if (count == 0 || from.empty()) return out;
  if (count >= from.size()) return from;
  if (count == 1) return {from[from.size() / 2]};
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) out.push_back(from[k * (from.size() - 1) / (count - 1)]);
  return out;
}
}  // namespace

std::vector<std::size_t> decimateIndices(std::size_t n, const std::vector<std::size_t>& must,
                                         const std::vector<std::size_t>& changes, std::size_t max_points) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  if (n <= max_points) {
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = i;
    return out;
  }

  std::vector<std::size_t> required{0, n - 1};
  for (const auto i : must)
    if (i < n) required.push_back(i);
  sortUnique(required);
  const std::size_t cap = std::max(max_points, required.size());

  std::vector<std::size_t> kept_changes;
  for (const auto i : changes)
    if (i < n && !std::binary_search(required.begin(), required.end(), i)) kept_changes.push_back(i);
  sortUnique(kept_changes);
  const std::size_t free_budget = cap - required.size();
  // A run that chatters between modes must not crowd out the even samples that draw the curves.
  kept_changes = evenSubset(kept_changes, std::min(kept_changes.size(), free_budget / 2));

  out = required;
  out.insert(out.end(), kept_changes.begin(), kept_changes.end());
  sortUnique(out);

  // Fill the rest evenly; duplicates with kept indices are dropped, so the count can only fall below the cap.
  const std::size_t even = cap - out.size();
  if (even > 0) {
    std::vector<std::size_t> merged;
    merged.reserve(out.size() + even);
    for (std::size_t k = 0; k < even; ++k) merged.push_back((k + 1) * (n - 1) / (even + 1));
    merged.insert(merged.end(), out.begin(), out.end());
    sortUnique(merged);
    out = std::move(merged);
  }
  return out;
}

}  // namespace deconflict::report
