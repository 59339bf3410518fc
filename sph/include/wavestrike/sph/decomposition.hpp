#pragma once
// Domain decomposition of the SPH over ranks (issue 15). Each rank owns a cell-aligned slab of the cell
// grid (cells of 2h, cell_list.hpp) along its longest axis and holds, beside its own particles, copies
// ("ghosts") of the fluid particles of the two cell layers beyond each face of its slab, and every wall
// particle of its slab and those layers (static walls: placed once). The neighbour list is rebuilt at
// every step and the ghosts are exchanged at every step, so the halo needs no drift margin beyond the
// cell: one layer (one kernel support, 2h) for the fluid's sums, and a second one because the pressure
// of the wall particles of the first layer (Adami extrapolation) sums the fluid around them.
//
// Determinism (results bitwise the same for any rank count): the solver orders the particles of each cell
// by their global order of the previous step (a 64-bit key: block, cell, rank in the cell), which is
// exactly the order the stable sort of a single process gives; the neighbour cells are visited in the
// fixed order of CellList::neighbour_ranges, so every particle sums the same neighbours in the same order
// on any rank. The time step is a maximum over ranks (exact, order-independent); output gathers the
// owned particles to rank 0 and sorts them by key, which is the single process's array order.
//
// No MPI type here (CONVENTIONS.md): the program implements RankLink with MPI (sph/rank_link_mpi.cpp).

#include <array>
#include <cstdint>
#include <vector>

namespace wavestrike::sph {

/// Messages between the ranks of a decomposed run. Every call is collective over all ranks.
class RankLink {
 public:
  virtual ~RankLink() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Sends send[0] to rank-1 and send[1] to rank+1 (where they exist) and receives what they send into
  /// recv[0] (from rank-1) and recv[1] (from rank+1), resized to fit. Bytes.
  virtual void exchange_neighbours(const std::array<std::vector<char>, 2>& send,
                                   std::array<std::vector<char>, 2>& recv) = 0;
  /// Element-wise maximum over all ranks, in place (exact: the result does not depend on any order).
  virtual void max_all(double* values, int n) = 0;
  /// Concatenates every rank's bytes on rank 0, in rank order (recv is left empty elsewhere).
  virtual void gather_to_root(const std::vector<char>& send, std::vector<char>& recv) = 0;
  /// Rank 0's value on every rank.
  virtual std::int64_t broadcast_from_root(std::int64_t value) = 0;
  /// Every rank's value on every rank, in rank order.
  virtual std::vector<double> all_gather(double value) = 0;
};

/// A split of the cell layers along `axis` into one slab per rank: rank r owns the layers
/// [bounds[r], bounds[r+1]) (padded cell coordinates of CellList, 0 .. layers).
struct SlabSplit {
  static constexpr int kHaloLayers = 2;     ///< cell layers of ghosts beyond each face (see above)
  static constexpr int kMinSlabLayers = 4;  ///< so that a particle is a ghost of at most the two neighbours
  int axis = 0;
  int rank = 0;
  std::vector<int> bounds;
  int ranks() const { return static_cast<int>(bounds.size()) - 1; }
  int lo() const { return bounds[rank]; }
  int hi() const { return bounds[rank + 1]; }
  /// The rank owning layer s.
  int owner(int s) const {
    int r = 0;
    while (r + 1 < ranks() && s >= bounds[r + 1]) ++r;
    return r;
  }
  /// True if layer s is held by this rank (owned or halo).
  bool held(int s) const { return s >= lo() - kHaloLayers && s < hi() + kHaloLayers; }
};

/// Splits `layer_weight` (the cost of each cell layer, padded coordinates) into `ranks` contiguous slabs
/// of near-equal weight, each at least kMinSlabLayers wide. Deterministic (every rank computes the same
/// split from the same data). Throws std::invalid_argument when the grid has too few layers.
SlabSplit split_slabs(const std::vector<double>& layer_weight, int ranks, int rank, int axis);

}  // namespace wavestrike::sph
