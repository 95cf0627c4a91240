// The uniform-grid spatial index of the traffic engine (spatial_grid.hpp).
#include "spatial_grid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace deconflict::sim::spatial {

SpatialGrid::SpatialGrid(std::size_t n)
    : cell_(n), slot_(n), start_(std::bit_ceil(std::max<std::size_t>(8 * n, 64)) + 1, 0), entries_(n),
      entry_cell_(n) {
  mask_ = start_.size() - 2;
}

void SpatialGrid::build(std::span<const Vec3> points, double cell_m) noexcept {
  cell_m_ = cell_m;
  const std::size_t slots = start_.size() - 1;
  // The box of the points' cells, laid out in the table when its cells fit.
  Cell low{0, 0, 0}, high{-1, -1, -1};
  for (std::size_t j = 0; j < points.size(); ++j) {
    cell_[j] = cellOf(points[j]);
    for (std::size_t i = 0; i < 3; ++i) {
      low[i] = j == 0 ? cell_[j][i] : std::min(low[i], cell_[j][i]);
      high[i] = j == 0 ? cell_[j][i] : std::max(high[i], cell_[j][i]);
    }
  }
  boxed_ = true;
  std::size_t cells = 1;
  for (std::size_t i = 0; i < 3; ++i) {
    origin_[i] = low[i];
    extent_[i] = high[i] - low[i] + 1;  // at most 2e15 + 1: no overflow
    if (extent_[i] < 1 || static_cast<std::uint64_t>(extent_[i]) > slots / cells) {
      boxed_ = false;
      break;
    }
    cells *= static_cast<std::size_t>(extent_[i]);
  }
  std::fill(start_.begin(), start_.end(), 0U);
  for (std::size_t j = 0; j < points.size(); ++j) {
    slot_[j] = slotOf(cell_[j]);
    ++start_[slot_[j] + 1];
  }
  for (std::size_t s = 1; s < start_.size(); ++s) start_[s] += start_[s - 1];
  // Counting sort, stable: within a slot the aircraft stay in index order. start_[s] is used as the fill cursor and
  // ends at slot s + 1's start, so the table is shifted back by one slot afterwards.
  for (std::size_t j = 0; j < points.size(); ++j) {
    const std::uint32_t k = start_[slot_[j]]++;
    entries_[k] = {points[j], static_cast<std::uint32_t>(j)};
    if (!boxed_) entry_cell_[k] = cell_[j];
  }
  for (std::size_t s = start_.size() - 1; s > 0; --s) start_[s] = start_[s - 1];
  start_[0] = 0;
}

}  // namespace deconflict::sim::spatial
