#pragma once
// Fluid particles that pass through a structure (issue 12, metric `particles_through_structure`).
//
// The contact potential holds the water off the interface nodes only as long as its force exceeds what
// pushes a particle on (contact.hpp, ContactCapacity): past that, or when a particle moves more than the
// layer's width in one step, it goes through the structure and nothing in the fluid's sums notices.
// This monitor counts them. Per coupling window [t, t + dt] every fluid particle moves from x_i(t) to
// x_i(t + dt) and every interface facet (a segment in 2D, a quad split into two triangles in 3D) from its
// nodes at t to its nodes at t + dt. Within the window all of them are taken to move linearly in the
// window's fraction tau in [0, 1], and the particle crosses the facet when its signed distance
//   f(tau) = cross(b - a, x - a)            (2D, segment a b)
//   f(tau) = (x - a) . ((b - a) x (c - a))   (3D, triangle a b c)
// changes sign over the window and, at the root tau* of f (bisection: f is a polynomial of degree D in
// tau, with an odd number of roots in [0, 1] when the sign changes), the particle lies on the facet
// (its parameter along the segment, or its barycentric coordinates, in [0, 1]). This is the continuous
// test of a point against a moving segment or triangle; a particle that goes in and out again within
// one window is not counted (two sign changes), nor one that passes beside the facet's end.
//
// Broad phase: the facets' boxes over the window, widened by the largest particle displacement of the
// window, are binned on a grid with cells at least as large as every box (so that a box touches at most
// 2^D cells); a particle looks up the cell of its end position only (a particle that crossed a facet ends
// inside that facet's widened box). The arrays are kept between windows: no allocation per window once
// they have grown. The particle loop is OpenMP-parallel; the count and the reported first crossing (the
// lowest particle id) do not depend on the thread count.

#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "wavestrike/common/real.hpp"
#include "wavestrike/sph/particles.hpp"

namespace wavestrike::sph {

/// Continuous crossing test of a particle moving p0 -> p1 against the segment moving (a0, b0) -> (a1, b1)
/// (2D). Returns the window fraction tau* of the crossing, or nullopt if it does not cross.
std::optional<Real> segment_crossing(const Vec<2>& p0, const Vec<2>& p1, const Vec<2>& a0, const Vec<2>& a1,
                                     const Vec<2>& b0, const Vec<2>& b1);
/// The same against the triangle moving (a0, b0, c0) -> (a1, b1, c1) (3D).
std::optional<Real> triangle_crossing(const Vec<3>& p0, const Vec<3>& p1, const Vec<3>& a0, const Vec<3>& a1,
                                      const Vec<3>& b0, const Vec<3>& b1, const Vec<3>& c0, const Vec<3>& c1);

template <int D>
struct StructureCrossing {
  std::int64_t particle = -1;  ///< particle id (creation index)
  int facet = -1;              ///< facet index (CouplingSetup::facets order)
  Vec<D> where = Vec<D>::Zero();  ///< the particle's position at the crossing [m]
  Real tau = 0;                ///< fraction of the window at the crossing
};

template <int D>
class CrossingMonitor {
 public:
  static constexpr int kFacetVertices = D == 2 ? 2 : 4;
  CrossingMonitor() = default;
  /// facets: kFacetVertices node indices per facet (a 3D triangle repeats its third vertex).
  explicit CrossingMonitor(std::vector<std::int32_t> facets);

  bool active() const { return !facets_.empty(); }
  std::size_t facet_count() const { return facets_.size() / kFacetVertices; }
  bool window_open() const { return open_; }

  /// The window's start: the fluid particles' positions (by id) and the nodes' positions.
  void begin_window(const ParticleSet<D>& p, const std::vector<Vec<D>>& nodes);
  /// The window's end: counts the fluid particles whose path since begin_window() crossed a facet moving
  /// from the nodes given there to `nodes_now` (each particle at most once). Returns the count of this
  /// window; last() holds its crossing of the lowest particle id. `counted` (optional, indexed as p): the
  /// particles to test, 1 each (a decomposed run's owned particles; its ghosts are counted by their owner).
  std::size_t end_window(const ParticleSet<D>& p, const std::vector<Vec<D>>& nodes_now,
                         const std::vector<std::uint8_t>* counted = nullptr);

  /// Which facets stand (InterfaceState::facet_active: one entry per facet, 0 where its element has failed;
  /// empty: all). A fluid particle whose path crosses only failed facets went through an opening of the
  /// structure (a torn skin): it is counted in through_openings(), not in total(). Applies to the windows
  /// checked after the call (end_window).
  void set_active(const std::vector<std::uint8_t>& active);
  std::int64_t total() const { return total_; }
  /// Fluid particles that passed through failed (eroded) facets only, over the run.
  std::int64_t through_openings() const { return through_openings_; }
  /// The run's first crossing (its window's lowest particle id), and that of the last window (if any).
  const std::optional<StructureCrossing<D>>& first() const { return first_; }
  const std::optional<StructureCrossing<D>>& last() const { return last_; }
  const std::vector<std::int32_t>& facets() const { return facets_; }

 private:
  std::optional<Real> test(int facet, const Vec<D>& p0, const Vec<D>& p1, const std::vector<Vec<D>>& n0,
                           const std::vector<Vec<D>>& n1) const;
  std::int64_t cell_key(const Vec<D>& x) const;

  std::vector<std::int32_t> facets_;
  std::vector<std::uint8_t> active_;  ///< empty: every facet stands
  std::vector<Vec<D>> x_start_;      ///< fluid particle positions at the window's start, by id
  std::vector<std::uint8_t> fluid_;  ///< 1 where x_start_ holds a fluid particle
  std::vector<Vec<D>> nodes_start_;
  std::vector<std::pair<std::int64_t, std::int32_t>> bins_;  ///< (cell key, facet), sorted
  Vec<D> origin_ = Vec<D>::Zero();
  Real cell_ = 1;
  bool open_ = false;
  std::int64_t total_ = 0, through_openings_ = 0;
  std::optional<StructureCrossing<D>> first_, last_;
};

}  // namespace wavestrike::sph
