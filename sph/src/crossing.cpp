#include "wavestrike/sph/crossing.hpp"

#include <omp.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wavestrike::sph {

namespace {

/// The root of f on [0, 1] where f(0) and f(1) lie on different sides of zero (f(0) > 0 != f(1) > 0):
/// bisection to round-off (60 halvings of [0, 1] reach 1e-18).
template <class F>
Real bisect(const F& f, bool side0) {
  Real lo = 0, hi = 1;
  for (int it = 0; it < 60; ++it) {
    const Real mid = 0.5 * (lo + hi);
    ((f(mid) > 0) == side0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Real cross2(const Vec<2>& u, const Vec<2>& w) { return u[0] * w[1] - u[1] * w[0]; }

}  // namespace

std::optional<Real> segment_crossing(const Vec<2>& p0, const Vec<2>& p1, const Vec<2>& a0, const Vec<2>& a1,
                                     const Vec<2>& b0, const Vec<2>& b1) {
  auto f = [&](Real t) {
    const Vec<2> a = a0 + t * (a1 - a0), b = b0 + t * (b1 - b0), x = p0 + t * (p1 - p0);
    return cross2(b - a, x - a);
  };
  const bool side0 = f(0) > 0, side1 = f(1) > 0;
  if (side0 == side1) return std::nullopt;
  const Real t = bisect(f, side0);
  const Vec<2> a = a0 + t * (a1 - a0), e = (b0 + t * (b1 - b0)) - a, x = p0 + t * (p1 - p0);
  const Real len2 = e.squaredNorm();
  if (!(len2 > 0)) return std::nullopt;
  const Real s = (x - a).dot(e) / len2;
  if (s < 0 || s > 1) return std::nullopt;
  return t;
}

std::optional<Real> triangle_crossing(const Vec<3>& p0, const Vec<3>& p1, const Vec<3>& a0, const Vec<3>& a1,
                                      const Vec<3>& b0, const Vec<3>& b1, const Vec<3>& c0, const Vec<3>& c1) {
  auto f = [&](Real t) {
    const Vec<3> a = a0 + t * (a1 - a0), b = b0 + t * (b1 - b0), c = c0 + t * (c1 - c0), x = p0 + t * (p1 - p0);
    return (x - a).dot((b - a).cross(c - a));
  };
  const bool side0 = f(0) > 0, side1 = f(1) > 0;
  if (side0 == side1) return std::nullopt;
  const Real t = bisect(f, side0);
  const Vec<3> a = a0 + t * (a1 - a0), u = (b0 + t * (b1 - b0)) - a, w = (c0 + t * (c1 - c0)) - a;
  const Vec<3> r = (p0 + t * (p1 - p0)) - a;
  // barycentric coordinates of r in the triangle (u, w) (the point lies in its plane at the root)
  const Real uu = u.dot(u), uw = u.dot(w), ww = w.dot(w), ru = r.dot(u), rw = r.dot(w);
  const Real det = uu * ww - uw * uw;
  if (!(det > 0)) return std::nullopt;  // a degenerate triangle (a quad's repeated vertex)
  const Real beta = (ww * ru - uw * rw) / det, gamma = (uu * rw - uw * ru) / det;
  if (beta < 0 || gamma < 0 || beta + gamma > 1) return std::nullopt;
  return t;
}

template <int D>
CrossingMonitor<D>::CrossingMonitor(std::vector<std::int32_t> facets) : facets_(std::move(facets)) {
  if (facets_.size() % kFacetVertices != 0)
    throw std::invalid_argument("CrossingMonitor: " + std::to_string(facets_.size()) + " facet indices, not a multiple of " +
                                std::to_string(kFacetVertices));
  for (std::int32_t k : facets_)
    if (k < 0) throw std::invalid_argument("CrossingMonitor: a negative node index in the facets");
}

template <int D>
void CrossingMonitor<D>::begin_window(const ParticleSet<D>& p, const std::vector<Vec<D>>& nodes) {
  if (!active()) return;
  std::int64_t max_id = -1;
  for (std::size_t i = 0; i < p.size(); ++i) max_id = std::max(max_id, p.id[i]);
  if (x_start_.size() < static_cast<std::size_t>(max_id + 1)) {
    x_start_.resize(max_id + 1, Vec<D>::Zero());
    fluid_.resize(max_id + 1, 0);
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    x_start_[p.id[i]] = p.x[i];
    fluid_[p.id[i]] = p.is_fluid(i) ? 1 : 0;
  }
  nodes_start_ = nodes;  // same size every window: no allocation after the first
  open_ = true;
}

template <int D>
std::int64_t CrossingMonitor<D>::cell_key(const Vec<D>& x) const {
  constexpr int bits = D == 2 ? 31 : 21;
  constexpr std::int64_t half = std::int64_t(1) << (bits - 1);
  std::int64_t key = 0;
  for (int d = 0; d < D; ++d) {
    const Real c = std::floor((x[d] - origin_[d]) / cell_);
    if (!(c > -half && c < half - 1)) return -1;  // far from every facet (or NaN): no bin holds it
    key = (key << bits) | (static_cast<std::int64_t>(c) + half);
  }
  return key;
}

template <int D>
std::optional<Real> CrossingMonitor<D>::test(int f, const Vec<D>& p0, const Vec<D>& p1, const std::vector<Vec<D>>& n0,
                                             const std::vector<Vec<D>>& n1) const {
  const std::int32_t* v = &facets_[static_cast<std::size_t>(f) * kFacetVertices];
  if constexpr (D == 2) {
    return segment_crossing(p0, p1, n0[v[0]], n1[v[0]], n0[v[1]], n1[v[1]]);
  } else {
    // the quad as the triangles (a b c) and (a c d); the earlier root if both are crossed
    auto t1 = triangle_crossing(p0, p1, n0[v[0]], n1[v[0]], n0[v[1]], n1[v[1]], n0[v[2]], n1[v[2]]);
    auto t2 = v[3] == v[2] ? std::nullopt
                           : triangle_crossing(p0, p1, n0[v[0]], n1[v[0]], n0[v[2]], n1[v[2]], n0[v[3]], n1[v[3]]);
    if (t1 && t2) return std::min(*t1, *t2);
    return t1 ? t1 : t2;
  }
}

template <int D>
void CrossingMonitor<D>::set_active(const std::vector<std::uint8_t>& active) {
  if (!active.empty() && active.size() != facet_count())
    throw std::invalid_argument("CrossingMonitor: a facet mask of " + std::to_string(active.size()) + " entries for " +
                                std::to_string(facet_count()) + " facets");
  active_.assign(active.begin(), active.end());
}

template <int D>
std::size_t CrossingMonitor<D>::end_window(const ParticleSet<D>& p, const std::vector<Vec<D>>& nodes_now,
                                           const std::vector<std::uint8_t>* counted) {
  if (!active() || !open_) return 0;
  open_ = false;
  if (nodes_now.size() != nodes_start_.size())
    throw std::invalid_argument("CrossingMonitor: the window ended with " + std::to_string(nodes_now.size()) +
                                " nodes, it began with " + std::to_string(nodes_start_.size()));
  for (std::int32_t k : facets_)
    if (static_cast<std::size_t>(k) >= nodes_now.size())
      throw std::invalid_argument("CrossingMonitor: a facet names node " + std::to_string(k) + " of " +
                                  std::to_string(nodes_now.size()));
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  // the largest fluid displacement of the window (a max: the same for every thread count)
  Real max_disp = 0;
#pragma omp parallel for reduction(max : max_disp) schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const auto id = static_cast<std::size_t>(p.id[i]);
    if (!p.is_fluid(i) || id >= x_start_.size() || !fluid_[id]) continue;
    max_disp = std::max(max_disp, (p.x[i] - x_start_[id]).norm());
  }
  // facet boxes over the window, widened by max_disp; the cell is the largest box (each box then spans
  // at most two cells per direction)
  const std::size_t nf = facet_count();
  Vec<D> lo_all = Vec<D>::Constant(1e300);
  Real largest = 0;
  auto facet_box = [&](std::size_t f, Vec<D>& lo, Vec<D>& hi) {
    lo = Vec<D>::Constant(1e300);
    hi = Vec<D>::Constant(-1e300);
    for (int k = 0; k < kFacetVertices; ++k) {
      const std::int32_t j = facets_[f * kFacetVertices + k];
      lo = lo.cwiseMin(nodes_start_[j]).cwiseMin(nodes_now[j]);
      hi = hi.cwiseMax(nodes_start_[j]).cwiseMax(nodes_now[j]);
    }
    lo.array() -= max_disp;
    hi.array() += max_disp;
  };
  for (std::size_t f = 0; f < nf; ++f) {
    Vec<D> lo, hi;
    facet_box(f, lo, hi);
    lo_all = lo_all.cwiseMin(lo);
    largest = std::max(largest, (hi - lo).maxCoeff());
  }
  if (!std::isfinite(largest)) throw std::invalid_argument("CrossingMonitor: a node position is not finite");
  origin_ = lo_all;
  cell_ = largest > 0 ? largest : 1e-12;
  bins_.clear();
  for (std::size_t f = 0; f < nf; ++f) {
    Vec<D> lo, hi;
    facet_box(f, lo, hi);
    std::array<int, D> c0{}, c1{};
    for (int d = 0; d < D; ++d) {
      c0[d] = static_cast<int>(std::floor((lo[d] - origin_[d]) / cell_));
      c1[d] = static_cast<int>(std::floor((hi[d] - origin_[d]) / cell_));
    }
    std::array<int, D> c = c0;
    while (true) {
      Vec<D> centre;
      for (int d = 0; d < D; ++d) centre[d] = origin_[d] + (c[d] + 0.5) * cell_;
      bins_.emplace_back(cell_key(centre), static_cast<std::int32_t>(f));
      int d = 0;
      while (d < D && ++c[d] > c1[d]) c[d] = c0[d], ++d;
      if (d == D) break;
    }
  }
  std::sort(bins_.begin(), bins_.end());

  std::size_t count = 0, openings = 0;
  std::optional<StructureCrossing<D>> best;
#pragma omp parallel
  {
    std::optional<StructureCrossing<D>> mine;
#pragma omp for reduction(+ : count, openings) schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      const auto id = static_cast<std::size_t>(p.id[i]);
      if (!p.is_fluid(i) || id >= x_start_.size() || !fluid_[id]) continue;
      if (counted && !(*counted)[static_cast<std::size_t>(i)]) continue;
      const std::int64_t key = cell_key(p.x[i]);
      if (key < 0) continue;
      auto range = std::equal_range(bins_.begin(), bins_.end(), std::pair<std::int64_t, std::int32_t>(key, 0),
                                    [](const auto& a, const auto& b) { return a.first < b.first; });
      bool through_opening = false;
      for (auto it = range.first; it != range.second; ++it) {
        const auto t = test(it->second, x_start_[id], p.x[i], nodes_start_, nodes_now);
        if (!t) continue;
        if (!active_.empty() && !active_[static_cast<std::size_t>(it->second)]) {
          through_opening = true;  // a failed facet: an opening, unless the path crosses a standing one too
          continue;
        }
        through_opening = false;
        ++count;
        if (!mine || p.id[i] < mine->particle)
          mine = StructureCrossing<D>{p.id[i], it->second, x_start_[id] + *t * (p.x[i] - x_start_[id]), *t};
        break;  // a particle counts once per window
      }
      if (through_opening) ++openings;
    }
#pragma omp critical(wavestrike_crossing_first)
    if (mine && (!best || mine->particle < best->particle)) best = mine;
  }
  total_ += static_cast<std::int64_t>(count);
  through_openings_ += static_cast<std::int64_t>(openings);
  if (best && !first_) first_ = best;
  last_ = best;
  return count;
}

template class CrossingMonitor<2>;
template class CrossingMonitor<3>;

}  // namespace wavestrike::sph
