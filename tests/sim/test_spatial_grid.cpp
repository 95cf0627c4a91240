// The traffic engine's neighbour index: every query visits exactly the points within its radius, once each, whatever
// the radius against the cell (the probes a small radius skips hold none of them), on cell boundaries too, and in
// the same order whether the grid lays its cells out in their box or hashes them.
#include "spatial_grid.hpp"

#include <deconflict/sim/random.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace deconflict::sim::spatial {
namespace {

TEST(SpatialGrid, EveryQueryVisitsExactlyThePointsWithinItsRadiusOnceOnCellBoundariesToo) {
  CounterRng rng(31, 7);
  std::size_t checked = 0, visited = 0, small = 0, hashed = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double cell = rng.uniform(50.0, 3000.0);
    const std::size_t n = 400;
    std::vector<Vec3> points;
    for (std::size_t j = 0; j < n; ++j) {
      // A third of the points on cell faces, edges or corners (whole multiples of the cell, where floor(p / cell)
      // rounds either way), the rest anywhere in a box of 6 x 6 x 3 cells about the origin.
      Vec3 p(rng.uniform(-3, 3) * cell, rng.uniform(-3, 3) * cell, rng.uniform(-1.5, 1.5) * cell);
      if (j % 3 == 0)
        for (int i = 0; i < 3; ++i)
          if (rng.uniform(0, 1) < 0.6) p[i] = std::round(p[i] / cell) * cell;
      points.push_back(p);
    }
    // Every third trial, one point far away: the box of the cells no longer fits the table, which is then hashed.
    if (trial % 3 == 0) points.back() = Vec3(1e7, -1e7, 5e4);
    SpatialGrid grid(n);
    grid.build(points, cell);
    EXPECT_EQ(grid.boxed(), trial % 3 != 0);
    hashed += grid.boxed() ? 0 : 1;
    for (std::size_t q = 0; q < 200; ++q) {
      // Queries from the points themselves and from anywhere; radii from a hundredth of the cell to the cell, and a
      // point exactly at the radius along an axis.
      const Vec3 p = q % 2 == 0 ? points[q % n] : Vec3(rng.uniform(-3, 3) * cell, rng.uniform(-3, 3) * cell,
                                                       rng.uniform(-1.5, 1.5) * cell);
      const double r = q % 5 == 0 ? cell : rng.uniform(0.01, 1.0) * cell;
      small += r < 0.5 * cell ? 1 : 0;
      std::vector<std::uint32_t> got, again;
      grid.forEachWithin(p, r, [&](std::uint32_t j, double d2) {
        EXPECT_EQ(d2, (points[j] - p).squaredNorm());
        got.push_back(j);
      });
      grid.forEachWithin(p, r, [&](std::uint32_t j, double) { again.push_back(j); });
      EXPECT_EQ(again, got);  // a fixed order
      std::vector<std::uint32_t> want;
      for (std::size_t j = 0; j < n; ++j)
        if ((points[j] - p).squaredNorm() <= r * r) want.push_back(static_cast<std::uint32_t>(j));
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, want) << "trial " << trial << " query " << q << " r " << r << " cell " << cell;
      visited += want.size();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12000u);
  EXPECT_GT(visited, 20000u);  // not vacuous: queries find points
  EXPECT_GT(small, 4000u);     // radii well inside the cell, whose queries skip cells
  EXPECT_EQ(hashed, 20u);
}

TEST(SpatialGrid, TheVisitOrderIsTheSameWhetherTheCellsAreLaidOutOrHashed) {
  // The same points indexed twice, the second time with one more point far away (so that the cells are hashed):
  // every query near the others visits the same points in the same order (the engine's events follow that order).
  CounterRng rng(5, 11);
  std::size_t compared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const double cell = rng.uniform(100.0, 2000.0);
    std::vector<Vec3> points;
    for (std::size_t j = 0; j < 600; ++j)
      points.emplace_back(rng.uniform(-8, 8) * cell, rng.uniform(-8, 8) * cell, rng.uniform(-0.5, 0.5) * cell);
    SpatialGrid boxed(points.size());
    boxed.build(points, cell);
    std::vector<Vec3> with_far = points;
    with_far.emplace_back(-9e6, 9e6, -3e4);
    SpatialGrid hashed(with_far.size());
    hashed.build(with_far, cell);
    ASSERT_TRUE(boxed.boxed());
    ASSERT_FALSE(hashed.boxed());
    for (std::size_t q = 0; q < points.size(); ++q) {
      const double r = q % 4 == 0 ? cell : rng.uniform(0.05, 1.0) * cell;
      std::vector<std::uint32_t> a, b;
      boxed.forEachWithin(points[q], r, [&](std::uint32_t j, double) { a.push_back(j); });
      hashed.forEachWithin(points[q], r, [&](std::uint32_t j, double) { b.push_back(j); });
      EXPECT_EQ(a, b) << "trial " << trial << " query " << q;
      compared += a.size();
    }
  }
  EXPECT_GT(compared, 20000u);
}

TEST(SpatialGrid, QueriesOutsideTheBoxAndNonFinitePointsAreAnswered) {
  // A query from outside the box of the points finds those within its radius (the box's edge cells), none beyond;
  // a non-finite point is never within any radius, and its cell makes the grid hash.
  const double cell = 500.0;
  const std::vector<Vec3> points{Vec3(0.0, 0.0, 0.0), Vec3(499.0, 0.0, 0.0), Vec3(1200.0, 300.0, 0.0)};
  SpatialGrid grid(points.size());
  grid.build(points, cell);
  ASSERT_TRUE(grid.boxed());
  std::vector<std::uint32_t> got;
  grid.forEachWithin(Vec3(-400.0, 0.0, 0.0), 450.0, [&](std::uint32_t j, double) { got.push_back(j); });
  EXPECT_EQ(got, (std::vector<std::uint32_t>{0}));
  got.clear();
  grid.forEachWithin(Vec3(1500.0, 300.0, 200.0), 500.0, [&](std::uint32_t j, double) { got.push_back(j); });
  EXPECT_EQ(got, (std::vector<std::uint32_t>{2}));
  got.clear();
  grid.forEachWithin(Vec3(5e6, 0.0, 0.0), 500.0, [&](std::uint32_t j, double) { got.push_back(j); });
  EXPECT_TRUE(got.empty());
  const std::vector<Vec3> with_nan{points[0], Vec3(std::nan(""), 0.0, 0.0), points[1]};
  SpatialGrid g2(with_nan.size());
  g2.build(with_nan, cell);
  EXPECT_FALSE(g2.boxed());
  got.clear();
  g2.forEachWithin(Vec3(10.0, 0.0, 0.0), 500.0, [&](std::uint32_t j, double) { got.push_back(j); });
  EXPECT_EQ(got, (std::vector<std::uint32_t>{0, 2}));
}

TEST(SpatialGrid, APointAtExactlyTheRadiusAcrossACellFaceIsVisited) {
  // p 10 m inside its cell's lower face, r = 20 m: the point 10 m into the cell below, exactly r away, is within
  // (|d|^2 <= r^2), so that cell is probed.
  const double cell = 1000.0;
  const std::vector<Vec3> points{Vec3(990.0, 500.0, 500.0), Vec3(1000.0, 500.0, 500.0), Vec3(1989.0, 500.0, 500.0)};
  SpatialGrid grid(points.size());
  grid.build(points, cell);
  std::vector<std::uint32_t> got;
  grid.forEachWithin(Vec3(1010.0, 500.0, 500.0), 20.0, [&](std::uint32_t j, double) { got.push_back(j); });
  EXPECT_EQ(got, (std::vector<std::uint32_t>{0, 1}));
  got.clear();
  grid.forEachWithin(Vec3(1010.0, 500.0, 500.0), 20.0 - 1e-9, [&](std::uint32_t j, double) { got.push_back(j); });
  EXPECT_EQ(got, (std::vector<std::uint32_t>{1}));  // 990 is 20 m away: just outside
}

}  // namespace
}  // namespace deconflict::sim::spatial
