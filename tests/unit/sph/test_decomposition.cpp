// The slab split of the decomposed SPH (decomposition.hpp): contiguous, cell-aligned slabs that cover
// every layer once, of near-equal weight, at least kMinSlabLayers wide, and the halo membership.
#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>
#include <vector>

#include "wavestrike/sph/decomposition.hpp"

namespace {
using wavestrike::sph::SlabSplit;
using wavestrike::sph::split_slabs;

TEST(SlabSplit, UniformWeightGivesEqualSlabsThatCoverTheGrid) {
  const std::vector<double> w(40, 1.0);
  for (int ranks : {1, 2, 4, 5}) {
    const SlabSplit s = split_slabs(w, ranks, 0, 0);
    ASSERT_EQ(s.ranks(), ranks);
    EXPECT_EQ(s.bounds.front(), 0);
    EXPECT_EQ(s.bounds.back(), 40);
    for (int r = 0; r < ranks; ++r) EXPECT_EQ(s.bounds[r + 1] - s.bounds[r], 40 / ranks) << ranks << " ranks";
  }
}

TEST(SlabSplit, WeightedSplitBalancesTheLoadAndKeepsTheMinimumWidth) {
  // A dam break at its start: all the weight in the first 10 of 60 layers.
  std::vector<double> w(60, 0.0);
  for (int s = 0; s < 10; ++s) w[s] = 100.0;
  const SlabSplit s = split_slabs(w, 2, 1, 0);
  EXPECT_EQ(s.bounds[1], 5);  // half the weight on each side
  EXPECT_EQ(s.lo(), 5);
  EXPECT_EQ(s.hi(), 60);
  const SlabSplit t = split_slabs(w, 4, 0, 0);
  for (int r = 0; r < 4; ++r) EXPECT_GE(t.bounds[r + 1] - t.bounds[r], SlabSplit::kMinSlabLayers);
  EXPECT_EQ(t.owner(0), 0);
  EXPECT_EQ(t.owner(59), 3);
}

TEST(SlabSplit, HaloHoldsTwoLayersBeyondEachFace) {
  const SlabSplit s = split_slabs(std::vector<double>(20, 1.0), 2, 1, 0);
  ASSERT_EQ(s.lo(), 10);
  EXPECT_FALSE(s.held(7));
  EXPECT_TRUE(s.held(8));
  EXPECT_TRUE(s.held(19));
  EXPECT_EQ(s.owner(9), 0);
  EXPECT_EQ(s.owner(10), 1);
}

TEST(SlabSplit, TooFewLayersForTheRanksIsAClearError) {
  try {
    split_slabs(std::vector<double>(10, 1.0), 3, 0, 0);
    FAIL() << "10 layers accepted for 3 ranks";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("run on fewer ranks"), std::string::npos) << e.what();
  }
}
}  // namespace
