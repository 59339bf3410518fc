// Cell-linked list: after build() and applying `order`, the pairs within 2h found through
// neighbour_ranges() equal the brute-force O(N^2) set exactly; the sort is stable and deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "wavestrike/sph/cell_list.hpp"

namespace {

using namespace wavestrike;
using wavestrike::sph::CellList;

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

template <int D>
PairSet brute_force(const std::vector<Vec<D>>& x, double support) {
  PairSet out;
  const double s2 = support * support;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = 0; j < x.size(); ++j)
      if (i != j && (x[i] - x[j]).squaredNorm() < s2) out.insert({i, j});
  return out;
}

// Pairs (original index i, original index j) found through the cell list on the sorted set.
// Particles of both blocks (fluid 0, wall 1); each particle looks in the ranges of both blocks.
template <int D>
PairSet cell_pairs(const CellList<D>& cells, const std::vector<Vec<D>>& sorted,
                   const std::vector<std::uint32_t>& order, double support) {
  PairSet out;
  const double s2 = support * support;
  std::size_t visited = 0;
  for (int block = 0; block < CellList<D>::kBlocks; ++block)
    for (const std::uint32_t c : cells.occupied_cells(block)) {
      for (std::uint32_t i = cells.begin(block, c); i < cells.end(block, c); ++i) {
        ++visited;
        EXPECT_EQ(cells.cell_of(sorted[i]), c);
        for (int other = 0; other < CellList<D>::kBlocks; ++other)
          for (const auto& [b, e] : cells.neighbour_ranges(other, c))
            for (std::uint32_t j = b; j < e; ++j)
              if (j != i && (sorted[i] - sorted[j]).squaredNorm() < s2) out.insert({order[i], order[j]});
      }
    }
  EXPECT_EQ(visited, sorted.size());
  return out;
}

// Block of each point: every third one is a wall particle (block 1), so both blocks are exercised.
inline std::vector<std::uint8_t> blocks_for(std::size_t n) {
  std::vector<std::uint8_t> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::uint8_t>(i % 3 == 2);
  return b;
}

template <int D>
void check_against_brute_force(const std::vector<Vec<D>>& x, const Vec<D>& lo, const Vec<D>& hi, double h) {
  CellList<D> cells;
  cells.setup(lo, hi, 2 * h);
  for (const auto& p : x) ASSERT_TRUE(cells.inside(p));
  std::vector<std::uint32_t> order;
  const auto blocks = blocks_for(x.size());
  cells.build(x, blocks, order);
  ASSERT_EQ(order.size(), x.size());
  // order is a permutation
  std::vector<std::uint32_t> sorted_idx(order);
  std::sort(sorted_idx.begin(), sorted_idx.end());
  for (std::uint32_t k = 0; k < sorted_idx.size(); ++k) ASSERT_EQ(sorted_idx[k], k);
  std::vector<Vec<D>> sorted(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) sorted[k] = x[order[k]];
  // Stable: non-decreasing (block, cell); within a cell, increasing original index.
  for (std::size_t k = 1; k < sorted.size(); ++k) {
    const auto key0 = std::pair(blocks[order[k - 1]], cells.cell_of(sorted[k - 1]));
    const auto key1 = std::pair(blocks[order[k]], cells.cell_of(sorted[k]));
    ASSERT_LE(key0, key1);
    if (key0 == key1) {
      ASSERT_LT(order[k - 1], order[k]);
    }
  }
  const PairSet expected = brute_force<D>(x, 2 * h);
  const PairSet found = cell_pairs<D>(cells, sorted, order, 2 * h);
  EXPECT_EQ(found.size(), expected.size());
  EXPECT_TRUE(found == expected);
  // Determinism: a second build on a fresh list gives the same order.
  CellList<D> again;
  again.setup(lo, hi, 2 * h);
  std::vector<std::uint32_t> order2;
  again.build(x, blocks, order2);
  EXPECT_EQ(order, order2);
}

template <int D>
std::vector<Vec<D>> uniform_points(std::mt19937_64& rng, std::size_t n, const Vec<D>& lo, const Vec<D>& hi) {
  std::vector<Vec<D>> x(n);
  for (auto& p : x)
    for (int d = 0; d < D; ++d) p[d] = std::uniform_real_distribution<double>(lo[d], hi[d])(rng);
  return x;
}

template <int D>
std::vector<Vec<D>> clustered_points(std::mt19937_64& rng, std::size_t n, const Vec<D>& lo, const Vec<D>& hi,
                                     double spread) {
  std::vector<Vec<D>> x;
  const auto centres = uniform_points<D>(rng, 5, lo, hi);
  std::normal_distribution<double> nd(0.0, spread);
  while (x.size() < n) {
    Vec<D> p = centres[x.size() % centres.size()];
    for (int d = 0; d < D; ++d) p[d] = std::clamp(p[d] + nd(rng), lo[d], std::nextafter(hi[d], lo[d]));
    x.push_back(p);
  }
  return x;
}

// Points on the faces, edges and corners of the box [lo, hi): exactly lo, and the largest double below hi.
template <int D>
std::vector<Vec<D>> edge_points(std::mt19937_64& rng, std::size_t n, const Vec<D>& lo, const Vec<D>& hi) {
  auto x = uniform_points<D>(rng, n, lo, hi);
  std::uniform_int_distribution<int> pick(0, 3);
  for (auto& p : x)
    for (int d = 0; d < D; ++d) {
      const int k = pick(rng);
      if (k == 0) p[d] = lo[d];
      if (k == 1) p[d] = std::nextafter(hi[d], lo[d]);
    }
  return x;
}

template <int D>
Vec<D> vec(double v) {
  return Vec<D>::Constant(v);
}

TEST(CellList, UniformPoints2D) {
  std::mt19937_64 rng(42);
  const Vec<2> lo(-0.3, 0.1), hi(0.7, 0.6);
  check_against_brute_force<2>(uniform_points<2>(rng, 3000, lo, hi), lo, hi, 0.013);
}

TEST(CellList, UniformPoints3D) {
  std::mt19937_64 rng(43);
  const Vec<3> lo(0.0, -0.2, 0.05), hi(0.4, 0.2, 0.35);
  check_against_brute_force<3>(uniform_points<3>(rng, 3000, lo, hi), lo, hi, 0.013);
}

TEST(CellList, ClusteredPoints2D) {
  std::mt19937_64 rng(44);
  const Vec<2> lo = vec<2>(0.0), hi = vec<2>(1.0);
  check_against_brute_force<2>(clustered_points<2>(rng, 3000, lo, hi, 0.02), lo, hi, 0.01);
}

TEST(CellList, ClusteredPoints3D) {
  std::mt19937_64 rng(45);
  const Vec<3> lo = vec<3>(0.0), hi = vec<3>(1.0);
  check_against_brute_force<3>(clustered_points<3>(rng, 3000, lo, hi, 0.03), lo, hi, 0.02);
}

TEST(CellList, EdgeAndCornerPoints2D) {
  std::mt19937_64 rng(46);
  const Vec<2> lo(-1.0, -0.5), hi(1.0, 0.5);
  check_against_brute_force<2>(edge_points<2>(rng, 2000, lo, hi), lo, hi, 0.03);
}

TEST(CellList, EdgeAndCornerPoints3D) {
  std::mt19937_64 rng(47);
  const Vec<3> lo(-0.2, -0.2, 0.0), hi(0.2, 0.2, 0.3);
  // Cell 0.043: the grid top (rounded up to whole cells) lies beyond hi, so that the points at hi are inside
  // the last interior cell (the grid top itself is PointsJustBelowTheTopLandInInteriorCells).
  check_against_brute_force<3>(edge_points<3>(rng, 2000, lo, hi), lo, hi, 0.0215);
}

// Lattice points as the solver holds them, with cells that divide the box exactly (pairs at exactly one
// lattice spacing and points on cell faces).
TEST(CellList, LatticePoints2D) {
  std::vector<Vec<2>> x;
  const double dp = 0.01;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 40; ++j) x.push_back(Vec<2>((i + 0.5) * dp, (j + 0.5) * dp));
  check_against_brute_force<2>(x, Vec<2>(0.0, 0.0), Vec<2>(0.6, 0.4), 1.3 * dp);
  check_against_brute_force<2>(x, Vec<2>(0.0, 0.0), Vec<2>(0.6, 0.4), 0.5 * dp);  // cell = dp: faces hit
}

TEST(CellList, LatticePoints3D) {
  std::vector<Vec<3>> x;
  const double dp = 0.02;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 14; ++j)
      for (int k = 0; k < 13; ++k) x.push_back(Vec<3>((i + 0.5) * dp, (j + 0.5) * dp, (k + 0.5) * dp));
  check_against_brute_force<3>(x, Vec<3>(0, 0, 0), Vec<3>(0.3, 0.28, 0.26), 1.5 * dp);
}

// Stability of the counting sort: particles sharing a cell keep their relative order, whatever it was.
TEST(CellList, SortIsStableWithinACell) {
  CellList<2> cells;
  cells.setup(Vec<2>(0, 0), Vec<2>(1, 1), 0.25);
  std::vector<Vec<2>> x{{0.9, 0.9}, {0.1, 0.1}, {0.91, 0.9}, {0.12, 0.1}, {0.11, 0.13}, {0.92, 0.93}};
  std::vector<std::uint32_t> order;
  cells.build(x, std::vector<std::uint8_t>(x.size(), 0), order);
  EXPECT_EQ(order, (std::vector<std::uint32_t>{1, 3, 4, 0, 2, 5}));
}

}  // namespace

namespace {

// Every point that inside() accepts must land in an interior cell: neighbour_ranges() reads the cells
// around it without bounds checks, so a point in a padding cell of the last row/layer would read past
// the end of cell_start(). The grid size is recomputed here from setup()'s documented rule.
template <int D>
void check_interior_cells(const Vec<D>& lo, const Vec<D>& hi, double size) {
  CellList<D> cells;
  cells.setup(lo, hi, size);
  std::array<long, D> n{};
  std::size_t total = 1;
  for (int d = 0; d < D; ++d) {
    n[d] = std::max(1L, static_cast<long>(std::ceil((hi[d] - lo[d]) / size))) + 2;
    total *= n[d];
  }
  ASSERT_EQ(cells.cells(), total);
  // The largest coordinates still inside, per dimension.
  Vec<D> x = cells.hi();
  for (int d = 0; d < D; ++d) x[d] = std::nextafter(cells.hi()[d], lo[d]);
  for (int d = 0; d < D; ++d) {
    Vec<D> p = cells.lo() + 0.5 * (cells.hi() - cells.lo());
    p[d] = x[d];
    if (!cells.inside(p)) continue;  // a fix may also make inside() reject it: then it is simply outside
    std::uint32_t c = cells.cell_of(p);
    for (int q = 0; q < D; ++q) {
      const long i = c % n[q];
      c /= n[q];
      EXPECT_GE(i, 1) << "dimension " << q;
      EXPECT_LE(i, n[q] - 2) << "point at the top of dimension " << d << " falls in a padding cell of dimension " << q;
    }
  }
}

// BUG (sph/include/wavestrike/sph/cell_list.hpp, cell_of() and inside()): inside() accepts x < hi_, but
// cell_of() computes floor((x - lo) * inv_size) + 1 with the rounded reciprocal, which for x within a few
// ulp of hi_ gives inner + 1, the padding cell. In the last dimension neighbour_ranges() of that cell
// then reads cell_start()[row - 1 .. row + 2] with row >= cells(): past the end of the array (undefined
// behaviour in wall_pressure_pass / fluid_rate_pass / mean_neighbours). It happens for the dam-break grid
// (x: lo -0.02, hi 0.32, cell 2 x 1.3 x 0.00142875) and for y with cell 0.0026 over [-0.02, 0.2].
// (The 2D edge test below uses cells that do not divide its box, so that its points stay clear of this.)
// Fix (either): in cell_of(), clamp each index: `std::min<std::uint32_t>(i, n_[d] - 2)`; or make inside()
// use the same arithmetic: `static_cast<int>((x[d] - lo_[d]) * inv_size_) < n_[d] - 2`.
TEST(CellList, PointsJustBelowTheTopLandInInteriorCells) {
  check_interior_cells<2>(Vec<2>(-0.02, -0.02), Vec<2>(0.32, 0.2), 0.0026);  // y: the last dimension
  // Sizes and boxes whose extents are not exact multiples of the cell, as in the cases (dp = a/40...).
  for (double size : {2 * 1.3 * 0.00142875, 0.026, 0.1 / 3.0, 0.052}) {
    check_interior_cells<2>(Vec<2>(-0.02, -0.02), Vec<2>(0.32, 0.2), size);
    check_interior_cells<3>(Vec<3>(-0.1, -0.1, 0.0), Vec<3>(1.1, 0.7, 0.9), size);
  }
}

}  // namespace
