// The uniform-grid spatial index of the traffic engine (spatial_grid.hpp).
#include "spatial_grid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace deconflict::sim::spatial {

SpatialGrid::SpatialGrid(std::size_t n)
    : cell_(n), start_(std::bit_ceil(std::max<std::size_t>(2 * n, 2)) + 1, 0), entries_(n) {
  mask_ = start_.size() - 2;
}

void SpatialGrid::build(std::span<const Vec3> points, double cell_m) noexcept {
  cell_m_ = cell_m;
  std::fill(start_.begin(), start_.end(), 0U);
  for (std::size_t j = 0; j < points.size(); ++j) {
    cell_[j] = cellOf(points[j]);
    ++start_[bucketOf(cell_[j]) + 1];
  }
  for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
  // Counting sort, stable: within a bucket the aircraft stay in index order. start_[b] is used as the fill cursor
  // and ends at bucket b + 1's start, so the table is shifted back by one bucket afterwards.
  for (std::size_t j = 0; j < points.size(); ++j)
    entries_[start_[bucketOf(cell_[j])]++] = {cell_[j], points[j], static_cast<std::uint32_t>(j)};
  for (std::size_t b = start_.size() - 1; b > 0; --b) start_[b] = start_[b - 1];
  start_[0] = 0;
}

}  // namespace deconflict::sim::spatial
