#include "wavestrike/sph/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wavestrike::sph {

template <int D>
void CellList<D>::setup(const Vec<D>& lo, const Vec<D>& hi, Real cell_size) {
  lo_ = lo;
  size_ = cell_size;
  inv_size_ = 1.0 / cell_size;
  double total = 1.0;
  for (int d = 0; d < D; ++d) {
    const int inner = std::max(1, static_cast<int>(std::ceil((hi[d] - lo[d]) * inv_size_)));
    n_[d] = inner + 2;  // one padding cell on each side
    hi_[d] = lo_[d] + inner * size_;
    total *= n_[d];
  }
  if (total * kBlocks > 4.0e9)
    throw std::runtime_error("cell list: the domain holds too many cells of size 2h (" + std::to_string(total) +
                             "); shrink geometry.domain or enlarge the particle spacing");
  cells_ = static_cast<std::size_t>(total);
  start_.assign(cells_ * kBlocks + 1, 0);
}

template <int D>
void CellList<D>::build(const std::vector<Vec<D>>& x, const std::vector<std::uint8_t>& block,
                        std::vector<std::uint32_t>& order) {
  const std::size_t n = x.size();
  key_.resize(n);
  std::fill(start_.begin(), start_.end(), 0u);
  // The keys in parallel; the counting itself is a cheap serial pass.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) key_[i] = static_cast<std::uint32_t>(block[i] * cells_) + cell_of(x[i]);
  for (std::size_t i = 0; i < n; ++i) ++start_[key_[i] + 1];
  const std::size_t nk = cells_ * kBlocks;
  for (int b = 0; b < kBlocks; ++b) occupied_[b].clear();
  for (std::size_t k = 0; k < nk; ++k) {
    if (start_[k + 1] > 0) occupied_[k / cells_].push_back(static_cast<std::uint32_t>(k % cells_));
    start_[k + 1] += start_[k];
  }
  // Stable scatter: particles of one cell keep their previous relative order.
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[start_[key_[i]]++] = static_cast<std::uint32_t>(i);
  // start_[k] now holds the end of key k; shift back to starts.
  for (std::size_t k = nk; k > 0; --k) start_[k] = start_[k - 1];
  start_[0] = 0;
}

template class CellList<2>;
template class CellList<3>;

}  // namespace wavestrike::sph
