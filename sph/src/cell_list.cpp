#include "wavestrike/sph/cell_list.hpp"

#include <cmath>
#include <stdexcept>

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
  if (total > 2.0e9) throw std::runtime_error("cell list: domain too large for the smoothing length (" +
                                              std::to_string(total) + " cells)");
  start_.assign(static_cast<std::size_t>(total) + 1, 0);
}

template <int D>
void CellList<D>::build(const std::vector<Vec<D>>& x, std::vector<std::uint32_t>& order) {
  const std::size_t n = x.size();
  cell_.resize(n);
  const std::size_t nc = start_.size() - 1;
  std::fill(start_.begin(), start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = cell_of(x[i]);
    cell_[i] = c;
    ++start_[c + 1];
  }
  occupied_.clear();
  for (std::size_t c = 0; c < nc; ++c) {
    if (start_[c + 1] > 0) occupied_.push_back(static_cast<std::uint32_t>(c));
    start_[c + 1] += start_[c];
  }
  // Stable scatter: particles of one cell keep their previous relative order.
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[start_[cell_[i]]++] = static_cast<std::uint32_t>(i);
  // start_[c] now holds the end of cell c; shift back to starts.
  for (std::size_t c = nc; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

template class CellList<2>;
template class CellList<3>;

}  // namespace wavestrike::sph
