#include "wavestrike/sph/boundary_particles.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace wavestrike::sph {

namespace {

using V2 = Vec<2>;

Real cross(const V2& a, const V2& b) { return a[0] * b[1] - a[1] * b[0]; }

/// Distance from q to the segment [a, b].
Real segment_distance(const V2& q, const V2& a, const V2& b) {
  const V2 ab = b - a;
  const Real l2 = ab.squaredNorm();
  const Real t = l2 > 0 ? std::clamp((q - a).dot(ab) / l2, Real(0), Real(1)) : Real(0);
  return (q - (a + t * ab)).norm();
}

/// The particles of one closed loop x[b .. e).
void layout_loop(const std::vector<V2>& x, std::size_t b, std::size_t e, Real dp, int layers,
                 BoundaryParticleLayout& out) {
  const std::size_t n = e - b;
  auto node = [&](std::size_t i) -> const V2& { return x[b + i % n]; };
  Real area2 = 0;
  for (std::size_t i = 0; i < n; ++i) area2 += cross(node(i), node(i + 1));
  const Real orient = area2 > 0 ? 1.0 : -1.0;  // counter-clockwise: the inside is on the left
  // Inward unit normal of segment i (node i -> node i+1).
  std::vector<V2> normal(n);
  for (std::size_t i = 0; i < n; ++i) {
    const V2 t = (node(i + 1) - node(i)).normalized();
    normal[i] = orient * V2(-t[1], t[0]);
  }
  // Miter vector at node i: its projection on both adjacent normals is 1, so an offset of d m_i keeps
  // each offset segment parallel to its face at distance d.
  std::vector<V2> miter(n);
  for (std::size_t i = 0; i < n; ++i) {
    const V2& n1 = normal[(i + n - 1) % n];
    const V2& n2 = normal[i];
    miter[i] = (n1 + n2) / std::max<Real>(1.0 + n1.dot(n2), 0.1);
  }
  for (int k = 0; k < layers; ++k) {
    const Real d = (k + 0.5) * dp;
    // Samples of the raw offset polyline, kept where they lie at least d from every face (the parts
    // of the offset that fold over inside a convex corner lie closer to the other face).
    std::vector<V2> kept;
    const Real ds = dp / 16;
    for (std::size_t i = 0; i < n; ++i) {
      const V2 o0 = node(i) + d * miter[i], o1 = node(i + 1) + d * miter[(i + 1) % n];
      const int pieces = std::max(1, static_cast<int>(std::ceil((o1 - o0).norm() / ds)));
      for (int s = 0; s < pieces; ++s) {
        const V2 q = o0 + (o1 - o0) * (Real(s) / pieces);
        Real dmin = std::numeric_limits<Real>::max();
        for (std::size_t j = 0; j < n && dmin >= d * (1 - 1e-6); ++j) dmin = std::min(dmin, segment_distance(q, node(j), node(j + 1)));
        if (dmin >= d * (1 - 1e-6)) kept.push_back(q);
      }
    }
    if (kept.size() < 2) break;
    // Arc length along the kept samples (closed); a removed fold is bridged by the short chord between
    // the samples on either side of it.
    std::vector<Real> s(kept.size() + 1, 0.0);
    for (std::size_t i = 0; i < kept.size(); ++i) s[i + 1] = s[i] + (kept[(i + 1) % kept.size()] - kept[i]).norm();
    const Real length = s.back();
    const int count = static_cast<int>(std::lround(length / dp));
    if (count < 3) break;  // the body's inside is used up
    std::size_t seg = 0;
    for (int j = 0; j < count; ++j) {
      const Real target = (j + 0.5) * length / count;
      while (s[seg + 1] < target) ++seg;
      const Real f = (target - s[seg]) / std::max<Real>(s[seg + 1] - s[seg], 1e-300);
      const V2 q = kept[seg] + f * (kept[(seg + 1) % kept.size()] - kept[seg]);
      // Nearest face (a, a+1) and the loop's node farthest from that face's line.
      std::size_t a = 0;
      Real best = std::numeric_limits<Real>::max();
      for (std::size_t i = 0; i < n; ++i)
        if (const Real dd = segment_distance(q, node(i), node(i + 1)); dd < best) {
          best = dd;
          a = i;
        }
      const V2 pa = node(a), pb = node(a + 1);
      const V2 t = (pb - pa).normalized();
      std::size_t c = 0;
      Real far = -1;
      for (std::size_t i = 0; i < n; ++i)
        if (const Real dd = std::abs(cross(t, node(i) - pa)); dd > far) {
          far = dd;
          c = i;
        }
      Eigen::Matrix2d m;
      m.col(0) = pb - pa;
      m.col(1) = node(c) - pa;
      const V2 bc = m.fullPivLu().solve(q - pa);
      out.nodes.push_back({static_cast<std::uint32_t>(b + a), static_cast<std::uint32_t>(b + (a + 1) % n),
                           static_cast<std::uint32_t>(b + c)});
      out.weights.push_back({1.0 - bc[0] - bc[1], bc[0], bc[1]});
    }
  }
}

}  // namespace

template <int D>
BoundaryParticleLayout boundary_particle_layout(const std::vector<Vec<D>>& x, Real dp, int layers) {
  if constexpr (D != 2) {
    throw std::invalid_argument("interface: boundary_particles is built for 2D bodies only");
  } else {
    const std::size_t n = x.size();
    if (n < 3) throw std::invalid_argument("interface: boundary_particles needs at least 3 interface nodes");
    std::vector<Real> spacing(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) spacing[i] = (x[i + 1] - x[i]).norm();
    std::vector<Real> sorted = spacing;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const Real median = sorted[sorted.size() / 2];
    BoundaryParticleLayout out;
    std::size_t b = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (i + 1 < n && spacing[i] <= 3 * median) continue;
      const std::size_t e = i + 1;
      if (e - b < 3 || (x[e - 1] - x[b]).norm() > 3 * median)
        throw std::invalid_argument("interface: boundary_particles needs closed loops of interface nodes; nodes " +
                                    std::to_string(b) + ".." + std::to_string(e - 1) +
                                    " do not close (a thin or open structure: use interface: contact_potential)");
      layout_loop(x, b, e, dp, layers, out);
      ++out.loops;
      b = e;
    }
    return out;
  }
}

template BoundaryParticleLayout boundary_particle_layout<2>(const std::vector<Vec<2>>&, Real, int);
template BoundaryParticleLayout boundary_particle_layout<3>(const std::vector<Vec<3>>&, Real, int);

}  // namespace wavestrike::sph
