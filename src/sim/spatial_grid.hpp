#pragma once
// The traffic engine's spatial index (private to the sim layer, namespace sim::spatial): a uniform grid of cubic cells hashed into a bucket
// table, rebuilt from scratch at every observed node (cheaper and simpler than updating it, as RVO2-3D's k-d tree).
//
// Build: each aircraft's cell (floor(p / cell)) is hashed to one of B buckets (B a power of two >= 2 N); a counting
// sort puts the aircraft of each bucket together in increasing index order, each as an entry (cell, position,
// number) so that a bucket is one run of memory. O(N), no allocation once sized.
// Query (radius r <= cell): the 27 cells around the query point but those whose face is beyond r (a small radius
// probes 1 to 8), each cell's bucket scanned for the aircraft whose cell it is (two cells sharing a bucket do not
// make duplicates), every aircraft within r visited once, in a fixed order: the same visits on any thread. Why a grid and not a k-d tree (nanoflann): docs/swarm.md section 2.
#include <deconflict/types.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace deconflict::sim::spatial {

class SpatialGrid {
 public:
  /// Sizes the tables for `n` points.
  explicit SpatialGrid(std::size_t n);
  /// Indexes `points` (size n) with cubic cells of side `cell_m` (> 0, finite).
  void build(std::span<const Vec3> points, double cell_m) noexcept;
  double cell() const noexcept { return cell_m_; }

  /// Calls visit(j, d2) for every point j with |points[j] - p|^2 <= r^2 (r <= cell()), in a fixed order.
  template <class Visit>
  void forEachWithin(const Vec3& p, double r_m, Visit&& visit) const noexcept {
    const double r2 = r_m * r_m;
    const Cell c = cellOf(p);
    // Case: a radius well inside the cell (the pair pass's reach among cells sized for the neighbour radius). A
    // neighbouring cell whose face is farther from p than r holds no point within r: it is not probed. The margin
    // covers the cell assignment's rounding (floor of p / cell, about 1e-16 relative), so the points visited are
    // exactly those of a probe of all 27 cells, in the same order.
    std::array<int, 3> lo{-1, -1, -1}, hi{1, 1, 1};
    for (std::size_t i = 0; i < 3; ++i) {
      const double margin = 1e-9 * (std::abs(p[static_cast<Eigen::Index>(i)]) + cell_m_) + 1e-6;
      const double below = p[static_cast<Eigen::Index>(i)] - static_cast<double>(c[i]) * cell_m_;
      if (below > r_m + margin) lo[i] = 0;
      if (cell_m_ - below > r_m + margin) hi[i] = 0;
    }
    for (int dx = lo[0]; dx <= hi[0]; ++dx)
      for (int dy = lo[1]; dy <= hi[1]; ++dy)
        for (int dz = lo[2]; dz <= hi[2]; ++dz) {
          const Cell q{c[0] + dx, c[1] + dy, c[2] + dz};
          const std::size_t b = bucketOf(q);
          // The bucket's entries are contiguous (cell, point, index): a scan reads one run of memory.
          for (std::uint32_t k = start_[b]; k < start_[b + 1]; ++k) {
            const Entry& e = entries_[k];
            if (e.cell[0] != q[0] || e.cell[1] != q[1] || e.cell[2] != q[2]) continue;
            const double d2 = (e.point - p).squaredNorm();
            if (d2 <= r2) visit(e.index, d2);
          }
        }
  }

 private:
  using Cell = std::array<std::int64_t, 3>;
  // A point of the index as its bucket holds it, in bucket order: its cell, a copy of its position, its number.
  struct Entry {
    Cell cell;
    Vec3 point;
    std::uint32_t index;
  };
  // Cell coordinates are clamped here: positions are bounded (far below 1e15 m), so a clamp only guards the cast
  // against a non-finite or absurd coordinate, which then shares the outermost cell.
  static constexpr double kCellCoordinateBound = 1e15;
  Cell cellOf(const Vec3& p) const noexcept {
    Cell c;
    for (int i = 0; i < 3; ++i) {
      double x = std::floor(p[i] / cell_m_);
      if (!(x > -kCellCoordinateBound)) x = -kCellCoordinateBound;  // NaN too
      if (x > kCellCoordinateBound) x = kCellCoordinateBound;
      c[static_cast<std::size_t>(i)] = static_cast<std::int64_t>(x);
    }
    return c;
  }
  std::size_t bucketOf(const Cell& c) const noexcept {
    // The classic spatial hash of Teschner et al. (2003): three large primes, xor.
    const auto h = static_cast<std::uint64_t>(c[0]) * 73856093ULL ^ static_cast<std::uint64_t>(c[1]) * 19349663ULL ^
                   static_cast<std::uint64_t>(c[2]) * 83492791ULL;
    return static_cast<std::size_t>((h ^ (h >> 29)) & mask_);
  }

  double cell_m_ = 1.0;
  std::vector<Cell> cell_;
  std::vector<std::uint32_t> start_;  // bucket b holds entries_[start_[b], start_[b + 1])
  std::vector<Entry> entries_;
  std::size_t mask_ = 0;
};

}  // namespace deconflict::sim::spatial
