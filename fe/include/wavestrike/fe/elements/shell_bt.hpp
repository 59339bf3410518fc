#pragma once
// Belytschko-Tsay 4-node shell (Belytschko, Lin & Tsay 1984, "Explicit algorithms for the nonlinear dynamics
// of shells", CMAME 42; LS-DYNA theory manual, element 2): one-point quadrature in the plane, a co-rotational
// frame per element and step (e3 normal to the diagonals), Mindlin kinematics (fibres along e3), stresses
// stored in that frame and updated in rate form, n Gauss points through the thickness with the plane-stress
// J2 return, elastic transverse shear (kappa = 5/6), and the stiffness-form hourglass control of the paper
// (membrane, transverse and rotational hourglass modes, coefficient r). No warping correction: the elements
// are meant flat or gently curved.

#include <array>
#include <limits>
#include <vector>

#include "wavestrike/common/real.hpp"
#include "wavestrike/fe/elements/truss.hpp"
#include "wavestrike/fe/materials/j2.hpp"

namespace wavestrike::fe {

struct ShellSet {
  static constexpr int kMaxThickness = 9;
  static constexpr int kStress = 5;  ///< xx, yy, xy, xz, yz (co-rotational frame)

  std::vector<J2Material> materials;
  /// The step's strain and hourglass rates in the mid-step geometry x^n - dt/2 v^{n-1/2} instead of x^n
  /// (time.shell_strain_geometry: midstep; compute()).
  bool midstep_strain = false;
  // definition
  std::vector<std::array<int, 4>> nodes;
  std::vector<int> material, points, part;
  std::vector<Real> thickness, density, hourglass_ratio;
  std::vector<Real> wave_speed;  ///< plate wave speed sqrt(E / (rho (1 - nu^2))) [m/s], from the material at add()
  /// Erosion limit on the effective plastic strain, per element (from its material; +inf: none). An element
  /// erodes at the end of the step in which any of its through-thickness points reaches it (LS-DYNA *MAT_024
  /// FAIL with NUMFIP = 1): from then on it gives no force, does not limit the step and its energies are frozen
  /// (the solver books them as `eroded`). Its nodes keep their mass.
  std::vector<Real> failure_strain;
  // state
  /// Per through-thickness point, packed: element e's points are [point_start[e], point_start[e] + points[e])
  /// (stress: kStress values per point). Restart files keep the padded layout (kMaxThickness points).
  std::vector<Real> stress, eps_bar;
  std::vector<std::size_t> point_start;
  std::vector<std::array<Real, 5>> hourglass_force;  ///< generalised hourglass forces (local)
  std::vector<Real> strain_energy, plastic_work, hourglass_energy;
  // results of the last compute()
  std::vector<std::array<Real, 24>> force;  ///< per node (fx, fy, fz, mx, my, mz), global, internal
  std::vector<Real> stable_dt, max_eps_bar, max_von_mises, area;
  std::vector<std::uint8_t> status;  ///< 0 ok, 1 inverted / degenerate
  std::vector<std::uint8_t> eroded;  ///< 1: removed by the erosion criterion (state, kept in restarts)

  std::size_t size() const { return nodes.size(); }
  /// Appends an element; materials[material_id] must exist.
  void add(const std::array<int, 4>& n, int material_id, Real t, int nip, Real rho, Real hourglass, int part_id,
           Real failure_eps = std::numeric_limits<Real>::infinity());
  std::size_t eroded_count() const;
  /// Lumped translational mass and rotary inertia per node of element e at its initial area.
  Real node_mass(std::size_t e, Real area0) const { return 0.25 * density[e] * thickness[e] * area0; }
  static Real node_rotary_inertia(Real node_mass, Real t, Real area0) {
    // scaled so that the rotational modes do not set the step (LS-DYNA scales likewise)
    return node_mass * (t * t + area0) / 12.0;
  }
  /// The point state in the padded restart layout (n * kMaxThickness [* kStress], unused points zero) and back;
  /// set_padded throws std::runtime_error on a size mismatch.
  void padded_state(std::vector<Real>& stress_out, std::vector<Real>& eps_bar_out) const;
  void set_padded_state(const std::vector<Real>& stress_in, const std::vector<Real>& eps_bar_in);
  /// Internal forces at x^n from the velocities v^{n-1/2}, omega^{n-1/2} over the last step dt.
  void compute(const std::vector<Vec<3>>& x, const std::vector<Vec<3>>& v,
               const std::vector<Eigen::Matrix<Real, 3, 1>>& omega, Real dt);
};

}  // namespace wavestrike::fe
