#pragma once
// 2D co-rotational Euler-Bernoulli beam (Crisfield 1991, "Non-linear finite element analysis of solids and
// structures", vol. 1, ch. 7): the rigid rotation of the chord is removed, and the local deformations
// (u = l - l0, theta1 - alpha, theta2 - alpha) are small, so a linear beam in the local frame gives exact
// large-rotation kinematics (elastica). The section is integrated numerically: 2 Gauss points along the
// element times n Gauss points through the thickness, each fibre in uniaxial stress with the J2 law, so
// elastic and elastic-plastic beams share one code path.

#include <array>
#include <vector>

#include "wavestrike/common/real.hpp"
#include "wavestrike/fe/elements/truss.hpp"
#include "wavestrike/fe/materials/j2.hpp"

namespace wavestrike::fe {

struct BeamSet {
  static constexpr int kMaxThickness = 9;
  static constexpr int kAlong = 2;

  struct Section {
    int points = 5;
    std::array<Real, kMaxThickness> y{}, w{};  ///< fibre offset [m] and area weight [m^2]
    Real area = 0, thickness = 0, width = 0;
  };
  std::vector<J2Material> materials;
  std::vector<Section> sections;
  std::vector<Real> moduli;  ///< the fibre modulus of each section (E or E/(1 - nu^2))

  // definition
  std::vector<std::array<int, 2>> nodes;
  std::vector<int> section, material, part;
  std::vector<Real> rest_length, rest_angle, wave_speed, mass, bending_dt;
  // state per element: chord rotation (unwrapped), per fibre point: stress, strain, plastic strain, eps_bar
  std::vector<Real> chord_rotation;
  std::vector<Real> fibre_stress, fibre_strain, fibre_plastic, fibre_eps_bar;  ///< size n * kAlong * kMaxThickness
  std::vector<Real> strain_energy, plastic_work;
  // per-element results of the last compute()
  std::vector<std::array<Real, 6>> force;  ///< internal (fx1, fy1, m1, fx2, fy2, m2)
  std::vector<Real> axial_force, stable_dt, max_eps_bar, max_stress;

  std::size_t size() const { return nodes.size(); }
  int add_section(int points, Real thickness, Real width);
  void add(int a, int b, Real l0, Real angle0, int section_id, int material_id, Real density, int part_id);
  /// x, theta: nodal positions and rotations. Updates fibre states and energies.
  void compute(const std::vector<Vec<2>>& x, const std::vector<Eigen::Matrix<Real, 1, 1>>& theta);
  /// Lumped rotary inertia at each end (see beam2d.cpp for why it is scaled).
  Real rotary_inertia(std::size_t e) const;
};

}  // namespace wavestrike::fe
