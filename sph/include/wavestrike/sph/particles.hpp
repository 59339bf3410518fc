#pragma once
// Particle storage: structure of arrays, one array per quantity, kept sorted by cell so that the
// neighbours of a particle lie in a few contiguous index ranges (cache locality; see cell_list.hpp).

#include <cstdint>
#include <vector>

#include "wavestrike/common/real.hpp"

namespace wavestrike::sph {

enum class ParticleKind : std::uint8_t { fluid = 0, wall = 1 };

template <int D>
struct ParticleSet {
  std::vector<Vec<D>> x;     ///< position [m]
  std::vector<Vec<D>> v;     ///< velocity [m/s]
  std::vector<Vec<D>> a;     ///< acceleration [m/s^2] (fluid); prescribed (wall)
  std::vector<Vec<D>> x0;    ///< initial position [m]: moving walls follow x0 + displacement(t)
  std::vector<Vec<D>> v_prev;  ///< velocity of the previous step (two-step Verlet)
  std::vector<Real> rho;     ///< density [kg/m^3]
  std::vector<Real> drho;    ///< density rate [kg/m^3/s]
  std::vector<Real> rho_prev;  ///< density of the previous step (two-step Verlet)
  std::vector<Real> p;       ///< pressure [Pa]
  std::vector<Real> mass;    ///< mass [kg]; walls carry rho_w * dp^D, updated with rho_w
  std::vector<std::uint8_t> kind;     ///< ParticleKind
  std::vector<std::uint16_t> motion;  ///< index of the wall's motion (0 = fixed)
  std::vector<std::int64_t> id;       ///< creation index: stable through the sorting

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    x.resize(n, Vec<D>::Zero());
    v.resize(n, Vec<D>::Zero());
    a.resize(n, Vec<D>::Zero());
    x0.resize(n, Vec<D>::Zero());
    v_prev.resize(n, Vec<D>::Zero());
    rho_prev.resize(n, 0.0);
    rho.resize(n, 0.0);
    drho.resize(n, 0.0);
    p.resize(n, 0.0);
    mass.resize(n, 0.0);
    kind.resize(n, 0);
    motion.resize(n, 0);
    id.resize(n, 0);
  }
  /// Bytes held per particle by the arrays (capacity based).
  std::size_t bytes() const {
    return (x.capacity() + v.capacity() + a.capacity() + x0.capacity() + v_prev.capacity()) * sizeof(Vec<D>) +
           (rho.capacity() + drho.capacity() + p.capacity() + mass.capacity() + rho_prev.capacity()) * sizeof(Real) +
           kind.capacity() + motion.capacity() * 2 + id.capacity() * 8;
  }
  bool is_fluid(std::size_t i) const { return kind[i] == static_cast<std::uint8_t>(ParticleKind::fluid); }
};

}  // namespace wavestrike::sph
