#pragma once
// Cell-linked list with cells of the kernel support (2h). Particles are sorted by cell index with a
// stable counting sort (deterministic: the order does not depend on the thread count), with x the
// fastest-varying cell coordinate, so the three cells (ix-1, ix, ix+1) of one row are one contiguous
// range of particle indices. Neighbours of a particle in cell c lie in 3 (2D) or 9 (3D) ranges.
// Building costs O(N + cells); the search costs O(N) for a fixed number of neighbours.

#include <array>
#include <cstdint>
#include <vector>

#include "wavestrike/common/real.hpp"

namespace wavestrike::sph {

template <int D>
class CellList {
 public:
  /// Grid over [lo, hi] with cells of at least `cell_size`, padded by one empty cell on every side so
  /// that neighbour ranges never need bounds checks.
  void setup(const Vec<D>& lo, const Vec<D>& hi, Real cell_size);

  /// True if x lies inside the gridded domain.
  bool inside(const Vec<D>& x) const {
    for (int d = 0; d < D; ++d)
      if (!(x[d] >= lo_[d] && x[d] < hi_[d])) return false;
    return true;
  }
  std::uint32_t cell_of(const Vec<D>& x) const {
    std::uint32_t c = 0;
    for (int d = D - 1; d >= 0; --d) {
      const auto i = static_cast<std::uint32_t>((x[d] - lo_[d]) * inv_size_) + 1u;
      c = c * static_cast<std::uint32_t>(n_[d]) + i;
    }
    return c;
  }

  /// Computes each particle's cell and the stable sorting order: order[k] = old index of the particle
  /// that goes to position k. After the caller applies the order, cell_start() indexes the sorted set.
  void build(const std::vector<Vec<D>>& x, std::vector<std::uint32_t>& order);

  /// Particles of cell c are [cell_start()[c], cell_start()[c+1]).
  const std::vector<std::uint32_t>& cell_start() const { return start_; }
  /// Non-empty cells, ascending.
  const std::vector<std::uint32_t>& occupied_cells() const { return occupied_; }

  /// The 3^(D-1) contiguous index ranges [first, second) that hold every neighbour of cell c.
  std::array<std::pair<std::uint32_t, std::uint32_t>, (D == 2 ? 3 : 9)> neighbour_ranges(
      std::uint32_t c) const {
    std::array<std::pair<std::uint32_t, std::uint32_t>, (D == 2 ? 3 : 9)> r{};
    int k = 0;
    if constexpr (D == 2) {
      for (int dy = -1; dy <= 1; ++dy) {
        const std::uint32_t row = c + dy * n_[0];
        r[k++] = {start_[row - 1], start_[row + 2]};
      }
    } else {
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
          const std::uint32_t row = c + dy * n_[0] + dz * n_[0] * n_[1];
          r[k++] = {start_[row - 1], start_[row + 2]};
        }
    }
    return r;
  }

  std::size_t cells() const { return start_.empty() ? 0 : start_.size() - 1; }
  Real cell_size() const { return size_; }
  const Vec<D>& lo() const { return lo_; }
  const Vec<D>& hi() const { return hi_; }
  std::size_t bytes() const { return (start_.capacity() + occupied_.capacity() + cell_.capacity()) * 4; }

 private:
  Vec<D> lo_, hi_;
  std::array<int, D> n_{};
  Real size_ = 0, inv_size_ = 0;
  std::vector<std::uint32_t> start_, occupied_, cell_;
};

}  // namespace wavestrike::sph
