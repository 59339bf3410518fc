#include "wavestrike/sph/decomposition.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace wavestrike::sph {

SlabSplit split_slabs(const std::vector<double>& layer_weight, int ranks, int rank, int axis) {
  const int layers = static_cast<int>(layer_weight.size());
  if (ranks < 1 || rank < 0 || rank >= ranks) throw std::invalid_argument("split_slabs: bad rank count or rank");
  if (layers < ranks * SlabSplit::kMinSlabLayers)
    throw std::invalid_argument("the cell grid has " + std::to_string(layers) + " layers of 2h along its longest axis: " +
                                std::to_string(ranks) + " ranks need at least " +
                                std::to_string(ranks * SlabSplit::kMinSlabLayers) + " (" +
                                std::to_string(SlabSplit::kMinSlabLayers) + " per rank); run on fewer ranks");
  std::vector<double> cumulative(layers + 1, 0.0);
  for (int s = 0; s < layers; ++s) cumulative[s + 1] = cumulative[s] + layer_weight[s];
  const double total = cumulative[layers];
  SlabSplit split;
  split.axis = axis;
  split.rank = rank;
  split.bounds.assign(ranks + 1, 0);
  split.bounds[ranks] = layers;
  for (int r = 1; r < ranks; ++r) {
    // The first layer boundary at or past an equal share of the weight, kept wide enough on both sides.
    const double target = total * r / ranks;
    int b = static_cast<int>(std::lower_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin());
    b = std::max(b, split.bounds[r - 1] + SlabSplit::kMinSlabLayers);
    b = std::min(b, layers - (ranks - r) * SlabSplit::kMinSlabLayers);
    split.bounds[r] = b;
  }
  return split;
}

}  // namespace wavestrike::sph
