#pragma once
// Contact between SPH particles and structural interface nodes: the Cranfield contact potential
// (Campbell & Vignjevic; DESIGN.md "Numerics"). The potential of a particle-node pair is
//   phi_ij = K (W(r_ij, h) / W(dp_avg, h))^n,
// and the force on particle i is the part of -V_i V_j grad_i phi_ij that pushes the pair apart:
//   f_i = -V_i sum_j V_j K n W^(n-1) / W(dp_avg)^n grad_i W(x_i - x_j, h),
// over the nodes j within 2h (grad_i W points from i towards j, so -grad_i W pushes i away from j).
// The node receives -f_i from each particle: forces are equal and opposite, so momentum is conserved.

#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/real.hpp"

namespace wavestrike::sph {

struct ContactSettings {
  bool enabled = false;
  Real stiffness = 0;   ///< K [Pa]
  Real exponent = 4;    ///< n (>= 1)
  Real dp_avg = 0;      ///< average particle-node spacing [m]; default the particle spacing
};

/// Parses the top-level `contact:` section (K, n, dp_avg) if present.
ContactSettings parse_contact(const common::CaseNode& root, Real dp);

/// Interface nodes as the coupler sends them (positions, velocities, volumes), and the contact force
/// the fluid exerts on each (the output of the SPH step).
template <int D>
struct InterfaceNodes {
  std::vector<Vec<D>> x, v;
  std::vector<Real> volume;
  std::vector<Vec<D>> force;  ///< [N] (2D: per metre), filled by the solver
  std::size_t size() const { return x.size(); }
};

}  // namespace wavestrike::sph
