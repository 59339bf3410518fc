#pragma once
// Boundary particles on the wetted surface of a closed rigid structure (`interface: boundary_particles`,
// issue 11): the alternative to the contact potential (contact.hpp). The structure then takes part in
// the fluid's sums like the tank's dummy walls (Adami, Hu & Adams 2012): its particles enter the
// continuity and momentum equations and the artificial viscosity, their pressure is extrapolated from the
// fluid (with the body's acceleration), and the force the fluid exerts on them goes back to the
// structure's interface nodes.
//
// Layout (2D): the interface nodes of each body form a closed loop (the order the FE sends them: a rigid
// polygon or circle's surface, node after node). Layer k (k = 0 .. layers-1) is the loop's inward offset
// at depth (k + 1/2) dp, as the tank's lattice walls put their first layer dp/2 inside the wall; along
// it the particles sit at the particle spacing (the count rounded, the spacing adjusted), so the FE's
// node spacing need not be dp. Where the offset folds over itself (inside a convex corner) it is cut.
//
// Each boundary particle is an affine combination of three nodes of its loop, x_k = sum_m w_km x_m with
// sum_m w_km = 1: the two ends of the nearest surface segment and the node farthest from that segment's
// line (a well-conditioned triangle). A rigid motion is affine, so the same weights give the particle's
// position, velocity and acceleration exactly for any rigid motion of the nodes, and sending the
// particle's force F_k to the nodes as w_km F_k keeps both the total force and its moment about any
// point (sum w = 1 and sum w x_m = x_k). The weights are fixed when the layout is built: for a body that
// deforms they are an interpolation, not exact (closed rigid bodies are the scope).

#include <array>
#include <cstdint>
#include <vector>

#include "wavestrike/common/real.hpp"

namespace wavestrike::sph {

/// Wall particles of `ParticleSet::motion` == kInterfaceMotion move with the interface nodes.
inline constexpr std::uint16_t kInterfaceMotion = 0xFFFF;

struct BoundaryParticleLayout {
  std::vector<std::array<std::uint32_t, 3>> nodes;  ///< the three interface nodes of each particle
  std::vector<std::array<Real, 3>> weights;         ///< their affine weights (sum 1)
  std::size_t loops = 0;                            ///< closed node loops found
  std::size_t size() const { return nodes.size(); }
};

/// Builds the boundary particles of the closed loops of interface nodes `x` (positions at any pose; the
/// weights do not depend on it). A new loop starts where a node is more than 3x the median node spacing
/// from the previous one; each loop must close (its last node within 3x the median spacing of its
/// first). Throws std::invalid_argument with the reason (open loop, too few nodes, 3D).
template <int D>
BoundaryParticleLayout boundary_particle_layout(const std::vector<Vec<D>>& x, Real dp, int layers);

}  // namespace wavestrike::sph
