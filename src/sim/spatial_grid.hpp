#pragma once
// The traffic engine's spatial index (private to the sim layer, namespace sim::spatial): a uniform grid of cubic
// cells, rebuilt from scratch at every observed node (cheaper and simpler than updating it, as RVO2-3D's k-d tree).
//
// Build: each aircraft's cell (floor(p / cell)) gets a slot of a table of S >= 8 N slots (S a power of two); a
// counting sort puts the aircraft of each slot together in increasing index order, each as an entry (position,
// number) so that a slot is one run of memory. When the cells of the points' bounding box fit in the table (the
// usual case: traffic fills its sector), the slot of a cell is its place in the box, x-major then y then z, so a
// slot holds one cell and the cells of a row along z are adjacent; otherwise (a few aircraft far apart) the slot is a
// hash of the cell and a slot may hold several cells, told apart by each entry's cell. O(N), no allocation once
// sized.
// Query (radius r <= cell): the 27 cells around the query point but those whose face is beyond r (a small radius
// probes 1 to 8), in the order x, y, z, each cell's aircraft in increasing index order: every aircraft within r
// visited once, in an order that depends on the points only (not on the table's layout, nor on the thread). Why a
// grid and not a k-d tree (nanoflann): docs/swarm.md section 2.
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
  /// Whether the last build laid the cells out in their box (one cell per slot) rather than hashed them.
  bool boxed() const noexcept { return boxed_; }

  /// Calls visit(j, d2) for every point j with |points[j] - p|^2 <= r^2 (r <= cell()), in a fixed order.
  template <class Visit>
  void forEachWithin(const Vec3& p, double r_m, Visit&& visit) const noexcept {
    const double r2 = r_m * r_m;
    const Cell c = cellOf(p);
    // Case: a radius well inside the cell (the pair pass's reach among cells sized for the neighbour radius). A
    // neighbouring cell whose face is farther from p than r holds no point within r: it is not probed. The margin
    // covers the cell assignment's rounding (floor of p / cell, about 1e-16 relative), so the points visited are
    // exactly those of a probe of all 27 cells, in the same order.
    Cell lo, hi;
    for (std::size_t i = 0; i < 3; ++i) {
      const double margin = 1e-9 * (std::abs(p[static_cast<Eigen::Index>(i)]) + cell_m_) + 1e-6;
      const double below = p[static_cast<Eigen::Index>(i)] - static_cast<double>(c[i]) * cell_m_;
      lo[i] = c[i] - (below > r_m + margin ? 0 : 1);
      hi[i] = c[i] + (cell_m_ - below > r_m + margin ? 0 : 1);
    }
    const auto scan = [&](std::uint32_t from, std::uint32_t to) {
      for (std::uint32_t k = from; k < to; ++k) {
        const double d2 = (entries_[k].point - p).squaredNorm();
        if (d2 <= r2) visit(entries_[k].index, d2);
      }
    };
    if (boxed_) {
      // The cells of the box only (outside it there are none); a row's cells along z are one run of slots, and
      // runs that meet are scanned as one.
      for (std::size_t i = 0; i < 3; ++i) {
        lo[i] = std::max<std::int64_t>(lo[i] - origin_[i], 0);
        hi[i] = std::min<std::int64_t>(hi[i] - origin_[i], extent_[i] - 1);
        if (lo[i] > hi[i]) return;
      }
      std::uint32_t from = 0, to = 0;
      for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
          const auto row = static_cast<std::size_t>((x * extent_[1] + y) * extent_[2]);
          const std::uint32_t a = start_[row + static_cast<std::size_t>(lo[2])];
          const std::uint32_t b = start_[row + static_cast<std::size_t>(hi[2]) + 1];
          if (a != to) {
            scan(from, to);
            from = a;
          }
          to = b;
        }
      scan(from, to);
      return;
    }
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
          const Cell q{x, y, z};
          const std::size_t s = hashOf(q);
          for (std::uint32_t k = start_[s]; k < start_[s + 1]; ++k) {
            const Cell& e = entry_cell_[k];
            if (e[0] != q[0] || e[1] != q[1] || e[2] != q[2]) continue;  // another cell of the same slot
            const double d2 = (entries_[k].point - p).squaredNorm();
            if (d2 <= r2) visit(entries_[k].index, d2);
          }
        }
  }

 private:
  using Cell = std::array<std::int64_t, 3>;
  // A point of the index as its slot holds it, in slot order: a copy of its position, its number.
  struct Entry {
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
  std::size_t hashOf(const Cell& c) const noexcept {
    // The classic spatial hash of Teschner et al. (2003): three large primes, xor.
    const auto h = static_cast<std::uint64_t>(c[0]) * 73856093ULL ^ static_cast<std::uint64_t>(c[1]) * 19349663ULL ^
                   static_cast<std::uint64_t>(c[2]) * 83492791ULL;
    return static_cast<std::size_t>((h ^ (h >> 29)) & mask_);
  }
  std::size_t slotOf(const Cell& c) const noexcept {
    if (!boxed_) return hashOf(c);
    return static_cast<std::size_t>(((c[0] - origin_[0]) * extent_[1] + (c[1] - origin_[1])) * extent_[2] +
                                    (c[2] - origin_[2]));
  }

  double cell_m_ = 1.0;
  bool boxed_ = false;
  Cell origin_{}, extent_{};           // the box's lowest cell and its size in cells (boxed_)
  std::vector<Cell> cell_;             // per point, during a build
  std::vector<std::size_t> slot_;      // per point, during a build
  std::vector<std::uint32_t> start_;   // slot s holds entries_[start_[s], start_[s + 1])
  std::vector<Entry> entries_;
  std::vector<Cell> entry_cell_;       // each entry's cell, in slot order (read when hashed)
  std::size_t mask_ = 0;
};

}  // namespace deconflict::sim::spatial
