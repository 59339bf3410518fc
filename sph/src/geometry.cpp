#include "wavestrike/sph/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wavestrike::sph {

bool Shape::contains(const std::array<Real, 3>& x, int dim, Real dp) const {
  switch (kind) {
    case Kind::box: {
      for (int d = 0; d < dim; ++d)
        if (x[d] < min[d] || x[d] > max[d]) return false;
      return true;
    }
    case Kind::sphere: {
      Real r2 = 0;
      for (int d = 0; d < dim; ++d) r2 += (x[d] - center[d]) * (x[d] - center[d]);
      return r2 <= radius * radius;
    }
    case Kind::cylinder: {
      if (dim == 2) {  // a cylinder in 2D is its circular section
        const Real dx = x[0] - center[0], dy = x[1] - center[1];
        return dx * dx + dy * dy <= radius * radius;
      }
      Real r2 = 0;
      for (int d = 0; d < 3; ++d)
        if (d != axis) r2 += (x[d] - center[d]) * (x[d] - center[d]);
      const Real s = x[axis] - center[axis];
      return r2 <= radius * radius && s >= 0 && s <= length;
    }
    case Kind::tank: {
      // Walls of `layers` particle layers outside the inner box; the top is open unless closed.
      const Real t = layers * dp;
      bool in_outer = true, in_inner = true;
      for (int d = 0; d < dim; ++d) {
        const bool up = (d == dim - 1);
        const Real hi_outer = (up && open_top) ? max[d] : max[d] + t;
        if (x[d] < min[d] - t || x[d] > hi_outer) in_outer = false;
        if (x[d] < min[d] || x[d] > max[d]) in_inner = false;
      }
      return in_outer && !in_inner;
    }
    case Kind::polygon: {
      // Crossing-number test (a ray along +x); either orientation of the vertices works.
      bool inside = false;
      const std::size_t n = vertices.size();
      for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const auto& a = vertices[i];
        const auto& b = vertices[j];
        if ((a[1] > x[1]) != (b[1] > x[1]) && x[0] < a[0] + (x[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
          inside = !inside;
      }
      return inside;
    }
    case Kind::union_of:
      for (const Shape& s : parts)
        if (s.contains(x, dim, dp)) return true;
      return false;
    case Kind::difference:
      if (parts.empty() || !parts[0].contains(x, dim, dp)) return false;
      for (std::size_t k = 1; k < parts.size(); ++k)
        if (parts[k].contains(x, dim, dp)) return false;
      return true;
  }
  return false;
}

void Shape::bounds(std::array<Real, 3>& lo, std::array<Real, 3>& hi, int dim, Real dp) const {
  lo.fill(0);
  hi.fill(0);
  switch (kind) {
    case Kind::box:
      lo = min;
      hi = max;
      break;
    case Kind::sphere:
      for (int d = 0; d < dim; ++d) {
        lo[d] = center[d] - radius;
        hi[d] = center[d] + radius;
      }
      break;
    case Kind::cylinder:
      for (int d = 0; d < dim; ++d) {
        lo[d] = center[d] - radius;
        hi[d] = center[d] + radius;
      }
      if (dim == 3) {
        lo[axis] = center[axis];
        hi[axis] = center[axis] + length;
      }
      break;
    case Kind::tank:
      for (int d = 0; d < dim; ++d) {
        lo[d] = min[d] - layers * dp;
        hi[d] = max[d] + layers * dp;
      }
      break;
    case Kind::polygon:
      lo = {std::numeric_limits<Real>::max(), std::numeric_limits<Real>::max(), 0};
      hi = {std::numeric_limits<Real>::lowest(), std::numeric_limits<Real>::lowest(), 0};
      for (const auto& v : vertices)
        for (int d = 0; d < 2; ++d) {
          lo[d] = std::min(lo[d], v[d]);
          hi[d] = std::max(hi[d], v[d]);
        }
      break;
    case Kind::union_of:
    case Kind::difference: {
      lo.fill(std::numeric_limits<Real>::max());
      hi.fill(std::numeric_limits<Real>::lowest());
      const std::size_t n = kind == Kind::difference ? std::min<std::size_t>(1, parts.size()) : parts.size();
      for (std::size_t k = 0; k < n; ++k) {
        std::array<Real, 3> a, b;
        parts[k].bounds(a, b, dim, dp);
        for (int d = 0; d < dim; ++d) {
          lo[d] = std::min(lo[d], a[d]);
          hi[d] = std::max(hi[d], b[d]);
        }
      }
      break;
    }
  }
}

std::vector<std::array<Real, 3>> fill_lattice(const Shape& shape, int dim, Real dp) {
  std::array<Real, 3> lo, hi;
  shape.bounds(lo, hi, dim, dp);
  std::array<long, 3> k0{0, 0, 0}, k1{0, 0, 0};
  for (int d = 0; d < dim; ++d) {
    // Lattice points at (k + 1/2) dp; a tiny tolerance keeps points on a boundary from flickering.
    k0[d] = static_cast<long>(std::floor(lo[d] / dp - 0.5 - 1e-9));
    k1[d] = static_cast<long>(std::ceil(hi[d] / dp - 0.5 + 1e-9));
  }
  std::vector<std::array<Real, 3>> out;
  const Real eps = 1e-9 * dp;
  for (long kz = k0[2]; kz <= k1[2]; ++kz)
    for (long ky = k0[1]; ky <= k1[1]; ++ky)
      for (long kx = k0[0]; kx <= k1[0]; ++kx) {
        std::array<Real, 3> p{(kx + 0.5) * dp, (ky + 0.5) * dp, dim == 3 ? (kz + 0.5) * dp : 0.0};
        // Nudge the test point by eps so that points exactly on a face count on one side only.
        std::array<Real, 3> q{p[0] + eps, p[1] + eps, p[2] + eps};
        if (shape.contains(q, dim, dp)) out.push_back(p);
      }
  return out;
}

}  // namespace wavestrike::sph
