#pragma once
// Cell-linked list with cells of the kernel support (2h). Particles are sorted by (block, cell) with a
// stable counting sort (deterministic: the order does not depend on the thread count). Block 0 holds
// the fluid and block 1 the walls, so each pair loop runs over one kind without a branch per pair.
// Within a block, x is the fastest-varying cell coordinate, so the three cells (ix-1, ix, ix+1) of one
// row are one contiguous range of particle indices: the neighbours of a particle in cell c lie in
// 3 (2D) or 9 (3D) ranges per block. Building costs O(N + cells); the search costs O(N) for a fixed
// number of neighbours per particle.

#include <array>
#include <cstdint>
#include <vector>

#include "wavestrike/common/real.hpp"

namespace wavestrike::sph {

template <int D>
class CellList {
 public:
  static constexpr int kBlocks = 2;
  static constexpr int kRanges = D == 2 ? 3 : 9;
  using Range = std::pair<std::uint32_t, std::uint32_t>;

  /// Grid over [lo, hi] with cells of at least `cell_size`, padded by one empty cell on every side so
  /// that neighbour ranges never need bounds checks.
  void setup(const Vec<D>& lo, const Vec<D>& hi, Real cell_size);

  /// True if x lies in an inner (non-padding) cell of the grid. Decided on the cell coordinate itself,
  /// so that a point just below the upper bound cannot round into the padding cell.
  bool inside(const Vec<D>& x) const {
    for (int d = 0; d < D; ++d) {
      const Real s = (x[d] - lo_[d]) * inv_size_;
      if (!(s >= 0.0 && s < static_cast<Real>(n_[d] - 2))) return false;  // also false for NaN
      if (static_cast<int>(s) + 1 > n_[d] - 2) return false;
    }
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

  /// Computes each particle's cell and the stable sorting order by (block[i], cell): order[k] is the
  /// old index of the particle that goes to position k. Every x must be inside().
  void build(const std::vector<Vec<D>>& x, const std::vector<std::uint8_t>& block,
             std::vector<std::uint32_t>& order);

  /// Particles of cell c in block b are [begin(b, c), end(b, c)).
  std::uint32_t begin(int b, std::uint32_t c) const { return start_[b * cells_ + c]; }
  std::uint32_t end(int b, std::uint32_t c) const { return start_[b * cells_ + c + 1]; }
  /// Cells of block b holding at least one particle, ascending.
  const std::vector<std::uint32_t>& occupied_cells(int b) const { return occupied_[b]; }

  /// The contiguous index ranges of block b that hold every neighbour of cell c.
  std::array<Range, kRanges> neighbour_ranges(int b, std::uint32_t c) const {
    std::array<Range, kRanges> r{};
    const std::uint32_t* s = start_.data() + static_cast<std::size_t>(b) * cells_;
    int k = 0;
    if constexpr (D == 2) {
      for (int dy = -1; dy <= 1; ++dy) {
        const std::uint32_t row = c + dy * n_[0];
        r[k++] = {s[row - 1], s[row + 2]};
      }
    } else {
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
          const std::uint32_t row = c + dy * n_[0] + dz * n_[0] * n_[1];
          r[k++] = {s[row - 1], s[row + 2]};
        }
    }
    return r;
  }

  std::size_t cells() const { return cells_; }
  /// Cells along axis d, padding included.
  int dims(int d) const { return n_[d]; }
  Real cell_size() const { return size_; }
  const Vec<D>& lo() const { return lo_; }
  const Vec<D>& hi() const { return hi_; }
  std::size_t bytes() const {
    return (start_.capacity() + occupied_[0].capacity() + occupied_[1].capacity() + key_.capacity()) * 4;
  }

 private:
  Vec<D> lo_, hi_;
  std::array<int, D> n_{};
  std::size_t cells_ = 0;
  Real size_ = 0, inv_size_ = 0;
  std::vector<std::uint32_t> start_, key_;
  std::array<std::vector<std::uint32_t>, kBlocks> occupied_;
};

}  // namespace wavestrike::sph
