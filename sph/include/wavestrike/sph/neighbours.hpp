#pragma once
// Per-thread neighbour lists of the SPH pair loops. The search is the cell list (cell_list.hpp: the
// candidates of a cell lie in a few contiguous index ranges); neighbour_gather.hpp turns a particle's
// ranges into the list of its neighbours within the kernel support, in index order, into one of these
// buffers. Kept apart from the gathering so that the solver's header needs no intrinsics.

#include <cstdint>
#include <vector>

namespace wavestrike::sph {

/// One neighbour buffer per thread slot (execution::thread_slot()), grown as needed, never shrunk, so
/// that the pair loops allocate nothing once the lists have reached their size.
class NeighbourBuffers {
 public:
  /// Makes room for `slots` threads (call outside the parallel loops).
  void ensure_slots(int slots) {
    if (static_cast<int>(buffers_.size()) < slots) buffers_.resize(static_cast<std::size_t>(slots));
  }
  std::vector<std::uint32_t>& slot(int s) { return buffers_[static_cast<std::size_t>(s)]; }
  std::size_t bytes() const {
    std::size_t b = 0;
    for (const auto& v : buffers_) b += v.capacity() * sizeof(std::uint32_t);
    return b;
  }

 private:
  std::vector<std::vector<std::uint32_t>> buffers_;
};

}  // namespace wavestrike::sph
