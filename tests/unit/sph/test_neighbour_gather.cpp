// gather_neighbours (whichever of its AVX-512, AVX2 or scalar paths this build compiles) returns, for
// every particle, exactly the brute-force list of the particles within the support (self excluded), in
// ascending index order. Reference: the O(N^2) distance test on the same sorted coordinates.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "wavestrike/sph/cell_list.hpp"
#include "wavestrike/sph/neighbour_gather.hpp"

namespace {

using namespace wavestrike;

template <int D>
void gather_equals_brute_force(std::size_t n, double support) {
  std::mt19937 rng(12345 + D);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec<D>> x(n);
  std::vector<std::uint8_t> block(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) x[i][d] = u(rng);
    block[i] = static_cast<std::uint8_t>(i % 5 == 0);  // a fifth in block 1 (walls)
  }
  // A point at (about) the support distance from particle 0: the strict r^2 < support^2 test decides.
  x[0] = Vec<D>::Constant(0.5);
  x[1] = x[0];
  x[1][0] += support;
  sph::CellList<D> cells;
  cells.setup(Vec<D>::Zero(), Vec<D>::Ones(), support);
  std::vector<std::uint32_t> order;
  cells.build(x, block, order);
  std::array<std::vector<Real>, D> soa;
  for (int d = 0; d < D; ++d) {
    soa[d].resize(n);
    for (std::size_t k = 0; k < n; ++k) soa[d][k] = x[order[k]][d];
  }
  std::array<const Real*, D> X;
  for (int d = 0; d < D; ++d) X[d] = soa[d].data();
  const double s2 = support * support;
  std::vector<std::uint32_t> buf;
  std::size_t pairs = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    Real xi[D];
    Vec<D> p;
    for (int d = 0; d < D; ++d) p[d] = xi[d] = X[d][i];
    for (int b = 0; b < sph::CellList<D>::kBlocks; ++b) {
      const std::size_t cnt = sph::gather_neighbours<D>(cells.neighbour_ranges(b, cells.cell_of(p)), X, xi, i, s2, buf);
      std::vector<std::uint32_t> expected;
      const std::uint32_t lo = b == 0 ? 0 : cells.begin(1, 0), hi = b == 0 ? cells.begin(1, 0) : static_cast<std::uint32_t>(n);
      for (std::uint32_t j = lo; j < hi; ++j) {
        Real r2 = 0;
        for (int d = 0; d < D; ++d) r2 += (xi[d] - X[d][j]) * (xi[d] - X[d][j]);
        if (j != i && r2 < s2) expected.push_back(j);
      }
      ASSERT_EQ(std::vector<std::uint32_t>(buf.begin(), buf.begin() + cnt), expected) << "particle " << i << ", block " << b;
      pairs += cnt;
    }
  }
  EXPECT_GT(pairs, 10 * n);  // the test saw real lists, not empty ones
}

TEST(NeighbourGather, EqualsBruteForce2D) { gather_equals_brute_force<2>(3000, 0.06); }
TEST(NeighbourGather, EqualsBruteForce3D) { gather_equals_brute_force<3>(4000, 0.15); }

}  // namespace
