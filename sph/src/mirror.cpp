#include "wavestrike/sph/mirror.hpp"

#include <stdexcept>

#include "wavestrike/sph/boundary_particles.hpp"

namespace wavestrike::sph {

template <int D>
MirrorPlanes<D>::MirrorPlanes(const std::vector<SymmetryPlane>& planes, Real support) : support_(support) {
  if (static_cast<int>(planes.size()) > kMaxPlanes)
    throw std::invalid_argument("symmetry_planes: at most one plane per horizontal axis");
  for (const SymmetryPlane& s : planes) {
    if (s.axis < 0 || s.axis >= D - 1) throw std::invalid_argument("symmetry_planes: the normal must be a horizontal axis");
    for (int k = 0; k < n_; ++k)
      if (planes_[k].axis == s.axis) throw std::invalid_argument("symmetry_planes: one plane per axis");
    planes_[n_++] = s;
  }
}

template <int D>
std::size_t MirrorPlanes<D>::append_ghosts(ParticleSet<D>& p, std::vector<Real>* extra) const {
  if (n_ == 0) return 0;
  const std::size_t n = p.size();
  const bool with_extra = extra != nullptr && extra->size() == n;
  // Count first, resize once, then fill in particle order: the ghosts' order (and so the sort's) does not
  // depend on the thread count.
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.motion[i] == kInterfaceMotion) continue;
    const unsigned m = ghost_mask(p.x[i]);
    // every non-empty subset of the near planes: 2^k - 1 ghosts
    count += static_cast<std::size_t>((1u << __builtin_popcount(m)) - 1);
  }
  if (count == 0) return 0;
  p.resize(n + count);
  if (with_extra) extra->resize(n + count);
  std::size_t g = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.motion[i] == kInterfaceMotion) continue;
    const unsigned near = ghost_mask(p.x[i]);
    for (unsigned s = near; s != 0; s = (s - 1) & near) {  // the non-empty submasks of `near`
      p.x[g] = reflect(p.x[i], s);
      p.x0[g] = reflect(p.x0[i], s);
      p.v[g] = reflect_vector(p.v[i], s);
      p.a[g] = reflect_vector(p.a[i], s);
      p.v_prev[g] = reflect_vector(p.v_prev[i], s);
      p.rho[g] = p.rho[i];
      p.drho[g] = p.drho[i];
      p.rho_prev[g] = p.rho_prev[i];
      p.p[g] = p.p[i];
      p.mass[g] = p.mass[i];
      p.kind[g] = p.kind[i];
      p.motion[g] = kMirrorGhostMotion;
      p.id[g] = p.id[i];
      if (with_extra) (*extra)[g] = (*extra)[i];
      ++g;
    }
  }
  return count;
}

template <int D>
void MirrorPlanes<D>::remove_ghosts(ParticleSet<D>& p, std::vector<Real>* const* extra, int n_extra) const {
  const std::size_t n = p.size();
  std::size_t w = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.motion[i] == kMirrorGhostMotion) continue;
    if (w != i) {
      p.x[w] = p.x[i];
      p.v[w] = p.v[i];
      p.a[w] = p.a[i];
      p.x0[w] = p.x0[i];
      p.v_prev[w] = p.v_prev[i];
      p.rho[w] = p.rho[i];
      p.drho[w] = p.drho[i];
      p.rho_prev[w] = p.rho_prev[i];
      p.p[w] = p.p[i];
      p.mass[w] = p.mass[i];
      p.kind[w] = p.kind[i];
      p.motion[w] = p.motion[i];
      p.id[w] = p.id[i];
      for (int k = 0; k < n_extra; ++k)
        if (extra[k] != nullptr && extra[k]->size() == n) (*extra[k])[w] = (*extra[k])[i];
    }
    ++w;
  }
  for (int k = 0; k < n_extra; ++k)
    if (extra[k] != nullptr && extra[k]->size() == n) extra[k]->resize(w);
  p.resize(w);
}

template <int D>
std::size_t MirrorPlanes<D>::reflect_crossed(ParticleSet<D>& p, std::size_t n) const {
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_fluid(i)) continue;
    unsigned beyond = 0;
    for (int k = 0; k < n_; ++k)
      if (planes_[k].side * (p.x[i][planes_[k].axis] - planes_[k].at) < 0) beyond |= 1u << k;
    if (beyond == 0) continue;
    p.x[i] = reflect(p.x[i], beyond);
    p.v[i] = reflect_vector(p.v[i], beyond);
    p.v_prev[i] = reflect_vector(p.v_prev[i], beyond);
    ++count;
  }
  return count;
}

template <int D>
void MirrorPlanes<D>::widen_domain(Vec<D>& lo, Vec<D>& hi, Real margin) const {
  for (int k = 0; k < n_; ++k) {
    const int a = planes_[k].axis;
    lo[a] = std::min(lo[a], planes_[k].at - support_ - margin);
    hi[a] = std::max(hi[a], planes_[k].at + support_ + margin);
  }
}

template class MirrorPlanes<2>;
template class MirrorPlanes<3>;

}  // namespace wavestrike::sph
