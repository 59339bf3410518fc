#pragma once
// Mirror walls for symmetry planes (`geometry.symmetry_planes`; issue 12). Where the whole scene is
// symmetric about a plane, the half model's particles near the plane see, in every fluid sum
// (continuity, momentum, viscosity, density diffusion, the Adami wall pressure), the ghosts of the other
// half: each particle within the kernel's support of the plane gives a ghost at the mirrored position
// with the mirrored velocity and acceleration (normal component reversed) and the same density,
// pressure and mass. Near the corner of two planes a particle gives three ghosts: one per plane and the
// doubly mirrored one (the composition of the two reflections). The ghosts are rebuilt at every
// evaluation of the rates from the particles' state of the moment and taken out after it: nothing
// outside the rate evaluation sees them. This is the mirror (symmetry) boundary of SPH codes such as
// Libersky et al. (1993, J. Comput. Phys. 109, sec. 4, "ghost particles" for reflecting boundaries).
//
// The structure's interface nodes are mirrored the same way in the contact pass (Solver::contact_pass):
// a particle feels the nodes of both halves, and a node receives the reaction of its mirror images
// reflected back, which is the force the full model's node gets from the mirrored particles. A node on
// the plane (its image is itself) then receives the tangential force of both halves with the half
// model's half contact volume: the half of the full node's force that belongs to the half model; its
// normal force cancels, as the FE's `symmetry` condition on the plane requires.
//
// A fluid particle that crosses a plane in a step is reflected back (position, velocity and the
// previous velocity of the two-step Verlet): in the full model its mirror crosses the other way, the
// same state with the two names swapped.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "wavestrike/common/real.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/particles.hpp"

namespace wavestrike::sph {

/// The `motion` tag of a ghost (fluid or wall) while it exists; real fluid particles carry 0 and walls
/// their motion's index (below 0xFFFE) or kInterfaceMotion (0xFFFF).
inline constexpr std::uint16_t kMirrorGhostMotion = 0xFFFE;

template <int D>
class MirrorPlanes {
 public:
  static constexpr int kMaxPlanes = D - 1;          ///< one per horizontal axis
  static constexpr int kMaxImages = 1 << kMaxPlanes;  ///< the point itself and its mirror images

  MirrorPlanes() = default;
  /// `support`: the kernel's support radius 2h [m]: particles closer to a plane than this get ghosts.
  MirrorPlanes(const std::vector<SymmetryPlane>& planes, Real support);

  bool empty() const { return n_ == 0; }
  int size() const { return n_; }
  const SymmetryPlane& plane(int k) const { return planes_[k]; }
  Real support() const { return support_; }

  /// Bit k set: x lies within the support of plane k (on either side).
  unsigned near_mask(const Vec<D>& x) const {
    unsigned m = 0;
    for (int k = 0; k < n_; ++k)
      if (std::abs(x[planes_[k].axis] - planes_[k].at) < support_) m |= 1u << k;
    return m;
  }
  /// near_mask without the planes that x lies on (to 1e-9 of the support): a particle on a plane is its
  /// own mirror image and gets no ghost across it.
  unsigned ghost_mask(const Vec<D>& x) const {
    unsigned m = near_mask(x);
    for (int k = 0; k < n_; ++k)
      if (std::abs(x[planes_[k].axis] - planes_[k].at) <= 1e-9 * support_) m &= ~(1u << k);
    return m;
  }
  /// x reflected across the planes of `mask`.
  Vec<D> reflect(const Vec<D>& x, unsigned mask) const {
    Vec<D> y = x;
    for (int k = 0; k < n_; ++k)
      if (mask & (1u << k)) y[planes_[k].axis] = 2 * planes_[k].at - x[planes_[k].axis];
    return y;
  }
  /// The linear part of that reflection applied to a vector (velocity, acceleration, force).
  Vec<D> reflect_vector(const Vec<D>& v, unsigned mask) const {
    Vec<D> y = v;
    for (int k = 0; k < n_; ++k)
      if (mask & (1u << k)) y[planes_[k].axis] = -v[planes_[k].axis];
    return y;
  }

  /// Appends to `p` the ghosts of its particles (fluid and walls, not the interface's boundary particles)
  /// that lie within the support of a plane, in particle order, each with its source's id (ids stay unique
  /// among the real particles: the caller finds a ghost's source by it) and `motion` = kMirrorGhostMotion;
  /// `extra` (may be null, or of another size than p: then untouched) is extended with the sources' values
  /// alongside. Returns the number of ghosts. Allocates only when the set outgrows its capacity.
  std::size_t append_ghosts(ParticleSet<D>& p, std::vector<Real>* extra) const;

  /// Removes the ghosts from `p` and from each of the `n_extra` arrays `extra[k]` indexed as p (null or of
  /// another size: skipped), keeping the order of the rest.
  void remove_ghosts(ParticleSet<D>& p, std::vector<Real>* const* extra, int n_extra) const;

  /// Reflects back the fluid particles of p[0, n) that lie beyond a plane: x, v and v_prev. Returns how many.
  std::size_t reflect_crossed(ParticleSet<D>& p, std::size_t n) const;

  /// Widens a cell-list domain so that every ghost fits in it: [at - support - margin, at + support +
  /// margin] along each plane's axis.
  void widen_domain(Vec<D>& lo, Vec<D>& hi, Real margin) const;

 private:
  std::array<SymmetryPlane, 2> planes_{};
  int n_ = 0;
  Real support_ = 0;
};

}  // namespace wavestrike::sph
