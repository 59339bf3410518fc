// Builds the discrete model of a case: meshes from the primitives, lumped masses, rigid bodies with their
// slaved surface nodes, boundary conditions, loads, springs and the contact interface.

#include <algorithm>
#include <array>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <limits>
#include <numbers>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/fe/model.hpp"

namespace wavestrike::fe {

using common::CaseError;

template <int D>
int Model<D>::add_node(const V& p, int part, bool rotation) {
  x0.push_back(p);
  x.push_back(p);
  v.push_back(V::Zero());
  f_int.push_back(V::Zero());
  f_ext.push_back(V::Zero());
  f_interface.push_back(V::Zero());
  f_work_prev.push_back(V::Zero());
  reaction.push_back(V::Zero());
  rot.push_back(W::Zero());
  omega.push_back(W::Zero());
  m_int.push_back(W::Zero());
  m_ext.push_back(W::Zero());
  m_work_prev.push_back(W::Zero());
  mass.push_back(0.0);
  rot_inertia.push_back(0.0);
  fixed.push_back(0u);
  has_rotation.push_back(rotation ? 1 : 0);
  body.push_back(-1);
  node_part.push_back(part);
  return static_cast<int>(x.size()) - 1;
}

namespace {

/// A node of a contact part joins the interface once: a node that two contact parts share (the keel of a
/// wedge of two beams, the joint of two skins) adds the second part's tributary area to its entry.
/// `index_of`: model node -> its entry in m.interface_nodes.
template <int D>
void add_interface_node(Model<D>& m, std::map<int, std::size_t>& index_of, int node, Real area) {
  const auto [it, added] = index_of.emplace(node, m.interface_nodes.size());
  if (!added) {
    m.interface_area[it->second] += area;
    return;
  }
  m.interface_nodes.push_back(node);
  m.interface_area.push_back(area);
}

template <int D>
Vec<D> to_vec(const Point3& p) {
  Vec<D> v;
  for (int i = 0; i < D; ++i) v[i] = p[i];
  return v;
}

template <int D>
Real tolerance_of(const Model<D>& m) {
  if (m.x0.empty()) return 1e-9;
  Vec<D> lo = m.x0[0], hi = m.x0[0];
  for (const auto& p : m.x0) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 1e-6 * std::max((hi - lo).norm(), Real(1e-3));
}

unsigned dof_bits(const std::vector<std::string>& dofs, int dim) {
  unsigned bits = 0;
  for (const auto& d : dofs) {
    if (d == "x") bits |= 1u << 0;
    if (d == "y") bits |= 1u << 1;
    if (d == "z") bits |= 1u << 2;
    if (dim == 2 && d == "rz") bits |= 1u << 2;
    if (dim == 3 && d == "rx") bits |= 1u << 3;
    if (dim == 3 && d == "ry") bits |= 1u << 4;
    if (dim == 3 && d == "rz") bits |= 1u << 5;
  }
  return bits;
}

[[noreturn]] void fail_at(const NodeSelector& s, const std::string& problem) {
  throw CaseError(s.file, s.line, s.kind == NodeSelector::Kind::part ? "part" : (s.kind == NodeSelector::Kind::at ? "at" : "box"),
                  problem);
}

/// Surface nodes of a rigid shape with a tributary area (3D) or length (2D) each. In 3D also the closed
/// surface's facets (indices into pts, 4 per facet, a triangle repeating its third vertex as the crossing
/// monitor takes it): the box's face cells; the cylinder's side quads between rings and its caps' quads
/// between rings, with triangles to the cap's centre. Every edge is shared by exactly two facets.
template <int D>
void rigid_surface(const RigidShapeSpec& s, std::vector<Vec<D>>& pts, std::vector<Real>& area,
                   std::vector<std::array<int, 4>>& facets) {
  using V = Vec<D>;
  if constexpr (D == 2) {
    if (s.kind == RigidShapeSpec::Kind::circle) {
      const int n = std::max(8, static_cast<int>(std::ceil(2 * std::numbers::pi * s.radius / s.node_spacing)));
      for (int i = 0; i < n; ++i) {
        const Real a = 2 * std::numbers::pi * i / n;
        pts.push_back(V(s.centre[0] + s.radius * std::cos(a), s.centre[1] + s.radius * std::sin(a)));
        area.push_back(2 * std::numbers::pi * s.radius / n);
      }
    } else {
      const std::size_t nv = s.points.size();
      std::vector<std::size_t> start;
      for (std::size_t i = 0; i < nv; ++i) {
        const V a = to_vec<2>(s.points[i]), b = to_vec<2>(s.points[(i + 1) % nv]);
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / s.node_spacing)));
        const Real seg = (b - a).norm() / n;
        for (int k = 0; k < n; ++k) {
          pts.push_back(a + (b - a) * (Real(k) / n));
          area.push_back(0.0);
        }
        // half of each segment to each of its end nodes
        const std::size_t first = pts.size() - n;
        for (int k = 0; k < n; ++k) {
          area[first + k] += 0.5 * seg;
          if (k + 1 < n) area[first + k + 1] += 0.5 * seg;
        }
        start.push_back(first);
        (void)start;
      }
      // the closing half-segment of each edge goes to the next edge's first vertex
      std::size_t idx = 0;
      for (std::size_t i = 0; i < nv; ++i) {
        const V a = to_vec<2>(s.points[i]), b = to_vec<2>(s.points[(i + 1) % nv]);
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / s.node_spacing)));
        idx += n;
        area[idx % pts.size()] += 0.5 * (b - a).norm() / n;
      }
    }
  } else {
    const V c = to_vec<3>(s.centre);
    if (s.kind == RigidShapeSpec::Kind::box) {
      int n[3];
      for (int i = 0; i < 3; ++i) n[i] = std::max(1, static_cast<int>(std::ceil(s.size[i] / s.node_spacing)));
      std::map<std::array<int, 3>, int> id;
      auto node = [&](int i, int j, int k) {
        const std::array<int, 3> key{i, j, k};
        auto it = id.find(key);
        if (it != id.end()) return it->second;
        V p;
        const int ijk[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) p[a] = c[a] - 0.5 * s.size[a] + s.size[a] * ijk[a] / n[a];
        pts.push_back(p);
        area.push_back(0.0);
        id[key] = static_cast<int>(pts.size()) - 1;
        return static_cast<int>(pts.size()) - 1;
      };
      for (int axis = 0; axis < 3; ++axis) {
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        const Real cell = (s.size[a1] / n[a1]) * (s.size[a2] / n[a2]);
        for (int side = 0; side < 2; ++side)
          for (int i = 0; i < n[a1]; ++i)
            for (int j = 0; j < n[a2]; ++j)
              for (int di = 0; di < 2; ++di)
                for (int dj = 0; dj < 2; ++dj) {
                  int ijk[3];
                  ijk[axis] = side * n[axis];
                  ijk[a1] = i + di;
                  ijk[a2] = j + dj;
                  area[node(ijk[0], ijk[1], ijk[2])] += 0.25 * cell;
                }
      }
      // the face cells, corners in order around the cell
      for (int axis = 0; axis < 3; ++axis) {
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        for (int side = 0; side < 2; ++side)
          for (int i = 0; i < n[a1]; ++i)
            for (int j = 0; j < n[a2]; ++j) {
              std::array<int, 4> q{};
              const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
              for (int k = 0; k < 4; ++k) {
                int ijk[3];
                ijk[axis] = side * n[axis];
                ijk[a1] = i + di[k];
                ijk[a2] = j + dj[k];
                q[k] = node(ijk[0], ijk[1], ijk[2]);
              }
              facets.push_back(q);
            }
      }
    } else {
      const Real r = s.radius, len = s.length;
      const int nt = std::max(8, static_cast<int>(std::ceil(2 * std::numbers::pi * r / s.node_spacing)));
      const int nz = std::max(1, static_cast<int>(std::ceil(len / s.node_spacing)));
      const int nr = std::max(1, static_cast<int>(std::ceil(r / s.node_spacing)));
      const Real dz = len / nz, dth = 2 * std::numbers::pi / nt, dr = r / nr;
      for (int k = 0; k <= nz; ++k)
        for (int i = 0; i < nt; ++i) {
          pts.push_back(c + V(r * std::cos(i * dth), r * std::sin(i * dth), -0.5 * len + k * dz));
          Real a = r * dth * dz * ((k == 0 || k == nz) ? 0.5 : 1.0);
          if (k == 0 || k == nz) a += (r * r - std::pow(r - 0.5 * dr, 2)) * 0.5 * dth;  // outer cap annulus
          area.push_back(a);
        }
      for (int side = 0; side < 2; ++side) {
        const Real z = side ? 0.5 * len : -0.5 * len;
        pts.push_back(c + V(0, 0, z));
        area.push_back(std::numbers::pi * std::pow(0.5 * dr, 2));
        for (int ring = 1; ring < nr; ++ring)
          for (int i = 0; i < nt; ++i) {
            const Real rr = ring * dr;
            pts.push_back(c + V(rr * std::cos(i * dth), rr * std::sin(i * dth), z));
            area.push_back((std::pow(rr + 0.5 * dr, 2) - std::pow(rr - 0.5 * dr, 2)) * 0.5 * dth);
          }
      }
      // side: ring k is pts[k nt + i]; cap `side`: its centre, then rings 1 .. nr - 1, its outer ring the
      // side's end ring (k = 0 or nz)
      for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nt; ++i) {
          const int i1 = (i + 1) % nt;
          facets.push_back({k * nt + i, k * nt + i1, (k + 1) * nt + i1, (k + 1) * nt + i});
        }
      for (int side = 0; side < 2; ++side) {
        const int centre = (nz + 1) * nt + side * (1 + (nr - 1) * nt);
        auto ring_node = [&](int ring, int i) {
          i %= nt;
          if (ring == nr) return (side ? nz : 0) * nt + i;
          return centre + 1 + (ring - 1) * nt + i;
        };
        for (int i = 0; i < nt; ++i) {
          const int b = ring_node(1, i), c = ring_node(1, i + 1);
          facets.push_back({centre, b, c, c});
          for (int ring = 1; ring < nr; ++ring)
            facets.push_back({ring_node(ring, i), ring_node(ring + 1, i), ring_node(ring + 1, i + 1), ring_node(ring, i + 1)});
        }
      }
    }
  }
}

/// Centroid and inertia tensor of a uniform rigid shape of mass m, about the centroid.
template <int D>
void rigid_mass_properties(const RigidShapeSpec& s, Real m, Vec<D>& centroid, Eigen::Matrix<Real, D == 2 ? 1 : 3, D == 2 ? 1 : 3>& inertia) {
  if constexpr (D == 2) {
    if (s.kind == RigidShapeSpec::Kind::circle) {
      centroid = to_vec<2>(s.centre);
      inertia(0, 0) = 0.5 * m * s.radius * s.radius;  // uniform disc
    } else {
      // polygon area moments (shoelace sums)
      Real a2 = 0, cx = 0, cy = 0, iz = 0;
      const std::size_t n = s.points.size();
      for (std::size_t i = 0; i < n; ++i) {
        const auto& p = s.points[i];
        const auto& q = s.points[(i + 1) % n];
        const Real cr = p[0] * q[1] - q[0] * p[1];
        a2 += cr;
        cx += (p[0] + q[0]) * cr;
        cy += (p[1] + q[1]) * cr;
        iz += cr * (p[0] * p[0] + p[0] * q[0] + q[0] * q[0] + p[1] * p[1] + p[1] * q[1] + q[1] * q[1]);
      }
      const Real area = 0.5 * a2;
      centroid = Vec<2>(cx / (3 * a2), cy / (3 * a2));
      const Real j_origin = iz / 12.0;
      inertia(0, 0) = m * (j_origin / area - centroid.squaredNorm());
    }
  } else {
    centroid = to_vec<3>(s.centre);
    inertia.setZero();
    if (s.kind == RigidShapeSpec::Kind::box) {
      const Real a = s.size[0], b = s.size[1], c = s.size[2];
      inertia(0, 0) = m * (b * b + c * c) / 12;
      inertia(1, 1) = m * (a * a + c * c) / 12;
      inertia(2, 2) = m * (a * a + b * b) / 12;
    } else {
      const Real r = s.radius, l = s.length;
      inertia(0, 0) = inertia(1, 1) = m * (3 * r * r + l * l) / 12;
      inertia(2, 2) = 0.5 * m * r * r;
    }
  }
}

}  // namespace

template <int D>
std::vector<int> select_nodes(const Model<D>& m, const NodeSelector& s) {
  std::vector<int> out;
  const Real tol = tolerance_of(m);
  if (s.kind == NodeSelector::Kind::at) {
    const Vec<D> p = to_vec<D>(s.at);
    int best = -1;
    Real best_d = 1e300;
    for (std::size_t i = 0; i < m.x0.size(); ++i) {
      const Real d = (m.x0[i] - p).norm();
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    if (best < 0 || (best_d > tol && !s.nearest))
      fail_at(s, "no node at this point (nearest is " + std::to_string(best_d) + " m away; tolerance " +
                     std::to_string(tol) + " m)");
    out.push_back(best);
  } else if (s.kind == NodeSelector::Kind::part) {
    for (std::size_t i = 0; i < m.x0.size(); ++i)
      if (m.node_part[i] >= 0 && m.part_names[m.node_part[i]] == s.part) out.push_back(static_cast<int>(i));
    if (out.empty()) fail_at(s, "part '" + s.part + "' has no nodes");
  } else {
    const Vec<D> lo = to_vec<D>(s.box_min), hi = to_vec<D>(s.box_max);
    for (std::size_t i = 0; i < m.x0.size(); ++i) {
      const auto& p = m.x0[i];
      bool in = true;
      for (int k = 0; k < D; ++k) in = in && p[k] >= lo[k] - tol && p[k] <= hi[k] + tol;
      if (in) out.push_back(static_cast<int>(i));
    }
    if (out.empty()) fail_at(s, "no node inside this box");
  }
  return out;
}

template <int D>
Model<D> build_model(const CaseSpec& spec) {
  using V = Vec<D>;
  using W = typename Model<D>::W;
  constexpr int R = Model<D>::R;
  if (spec.dimension != D) throw std::logic_error("build_model: dimension mismatch");
  Model<D> m;
  m.curves = spec.curves;
  m.gravity = to_vec<D>(spec.gravity);
  if constexpr (D == 3) m.shells.midstep_strain = spec.shell_midstep_strain;
  std::map<int, std::size_t> interface_index;  // model node -> its interface entry (add_interface_node)
  auto curve_id = [&](const std::string& n) {
    for (std::size_t i = 0; i < spec.curves.size(); ++i)
      if (spec.curves[i].name == n) return static_cast<int>(i);
    return -1;
  };
  std::map<std::string, int> beam_material;
  auto material_of = [&](const std::string& name) -> const MaterialSpec& { return *spec.material(name); };

  // Characteristic size for merging line-mesh end nodes with existing nodes.
  Real size = 1e-3;
  for (const auto& p : spec.parts) {
    if (p.mesh) {
      Point3 lo = p.mesh->nodes[0], hi = lo;
      for (const auto& q : p.mesh->nodes)
        for (int i = 0; i < 3; ++i) {
          lo[i] = std::min(lo[i], q[i]);
          hi[i] = std::max(hi[i], q[i]);
        }
      Real d = 0;
      for (int i = 0; i < 3; ++i) d += std::pow(hi[i] - lo[i], 2);
      size = std::max(size, std::sqrt(d));
      continue;
    }
    if (p.kind == PartSpec::Kind::shell) {
      Real d = 0;
      for (int i = 0; i < 3; ++i) d += std::pow(p.plate_edge1[i], 2) + std::pow(p.plate_edge2[i], 2);
      size = std::max(size, std::sqrt(d));
    }
    if (p.kind == PartSpec::Kind::rigid || p.kind == PartSpec::Kind::shell) continue;
    Real d = 0;
    for (int i = 0; i < 3; ++i) d += std::pow(p.line.to[i] - p.line.from[i], 2);
    size = std::max(size, std::sqrt(d));
  }
  const Real merge_tol = 1e-6 * size;
  // The lowest-numbered node within merge_tol of p, or -1. A hash of the nodes by cells of 2 merge_tol
  // (the neighbouring cells hold every candidate) keeps this O(1) per lookup: the linear scan it replaces
  // made building a 1e5-shell mesh quadratic. Nodes added by any path are indexed lazily.
  const Real merge_cell = merge_tol > 0 ? 2 * merge_tol : 1.0;
  std::map<std::array<long long, 3>, std::vector<int>> node_cells;
  std::size_t indexed = 0;
  auto cell_key = [&](const V& p, int dx, int dy, int dz) {
    std::array<long long, 3> k{0, 0, 0};
    const int off[3] = {dx, dy, dz};
    for (int d = 0; d < D; ++d) k[d] = static_cast<long long>(std::floor(p[d] / merge_cell)) + off[d];
    return k;
  };
  auto find_existing = [&](const V& p) {
    for (; indexed < m.x0.size(); ++indexed) node_cells[cell_key(m.x0[indexed], 0, 0, 0)].push_back(static_cast<int>(indexed));
    int best = -1;
    const int zr = D == 3 ? 1 : 0;
    for (int dz = -zr; dz <= zr; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = node_cells.find(cell_key(p, dx, dy, dz));
          if (it == node_cells.end()) continue;
          for (const int i : it->second)
            if ((m.x0[i] - p).norm() <= merge_tol && (best < 0 || i < best)) best = i;
        }
    return best;
  };
  // Nodes of an explicit mesh: a Gmsh node tag seen before in the same file is that node (parts of one file
  // share their nodes by tag, whatever the distance of other nodes); otherwise, as for the primitives, a node
  // at the same place from another source (a plate, a line, another file) is merged.
  std::map<std::pair<std::string, long long>, int> tag_node;
  std::vector<std::string> node_source;  // per node: the Gmsh file that made it, or empty
  auto mesh_nodes = [&](const ElementMesh& mesh, int part, bool rotation) {
    std::vector<int> ids;
    for (std::size_t k = 0; k < mesh.nodes.size(); ++k) {
      const V pt = to_vec<D>(mesh.nodes[k]);
      int id = -1;
      if (!mesh.source.empty()) {
        auto it = tag_node.find({mesh.source, mesh.tags[k]});
        if (it != tag_node.end()) id = it->second;
      }
      if (id < 0) {
        id = find_existing(pt);
        if (id >= 0 && !mesh.source.empty() && id < static_cast<int>(node_source.size()) &&
            node_source[id] == mesh.source)
          id = -1;  // a distinct tag of the same file at the same place: kept apart (a hinge, a crack)
      }
      if (id < 0) {
        id = m.add_node(pt, part, rotation);
        node_source.resize(m.nodes());
        node_source[id] = mesh.source;
      }
      if (!mesh.source.empty()) tag_node[{mesh.source, mesh.tags[k]}] = id;
      if (rotation) m.has_rotation[id] = 1;
      ids.push_back(id);
    }
    return ids;
  };

  // Rigid bodies first, so that cables can end on their surface nodes (fairleads).
  for (const auto& p : spec.parts) {
    const int part_id = static_cast<int>(m.part_names.size());
    m.part_names.push_back(p.name);
    m.part_kind.push_back(static_cast<int>(p.kind));
    if (p.kind != PartSpec::Kind::rigid) continue;
    RigidBody<D> b;
    b.name = p.name;
    b.mass = p.mass;
    V centroid;
    Eigen::Matrix<Real, R, R> inertia;
    if (p.has_shape) {
      rigid_mass_properties<D>(p.shape, p.mass, centroid, inertia);
    } else {
      centroid.setZero();  // the loader requires centre_of_gravity and inertia without a shape
      inertia.setIdentity();
    }
    if (p.inertia) {
      const auto& in = *p.inertia;
      if constexpr (D == 2) {
        inertia(0, 0) = in[0];
      } else {
        inertia.setZero();
        for (int i = 0; i < 3; ++i) inertia(i, i) = in[i];
        if (in.size() == 6) {
          inertia(0, 1) = inertia(1, 0) = in[3];
          inertia(1, 2) = inertia(2, 1) = in[4];
          inertia(2, 0) = inertia(0, 2) = in[5];
        }
      }
    }
    b.x_cg = p.centre_of_gravity ? to_vec<D>(*p.centre_of_gravity) : centroid;
    Eigen::Matrix<Real, D, D> frame = Eigen::Matrix<Real, D, D>::Identity();
    if constexpr (D == 2) {
      b.principal_inertia[0] = inertia(0, 0);
      if (!(inertia(0, 0) > 0)) throw CaseError(spec.file, 0, "parts." + p.name + ".inertia", "must be > 0");
    } else {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia);
      b.principal_inertia = es.eigenvalues();
      frame = es.eigenvectors();
      if (frame.determinant() < 0) frame.col(2) *= -1;
      if (!(b.principal_inertia.minCoeff() > 0))
        throw CaseError(spec.file, 0, "parts." + p.name + ".inertia", "the inertia tensor must be positive definite");
      b.orientation = Eigen::Quaterniond(Eigen::Matrix3d(frame));
    }
    std::vector<V> pts;
    std::vector<Real> area;
    std::vector<std::array<int, 4>> facets;
    if (p.has_shape) rigid_surface<D>(p.shape, pts, area, facets);
    const int body_id = static_cast<int>(m.bodies.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const int n = m.add_node(pts[i], part_id, false);
      m.body[n] = body_id;
      b.nodes.push_back(n);
      b.offsets.push_back(frame.transpose() * (pts[i] - b.x_cg));
      if (p.contact) {
        add_interface_node(m, interface_index, n, area[i]);
      }
    }
    // 2D outlines are closed loops of consecutive nodes (polygon edges, circle chords)
    if constexpr (D == 2)
      if (p.contact && b.nodes.size() >= 2)
        for (std::size_t i = 0; i < b.nodes.size(); ++i) {
          m.interface_facets.push_back(b.nodes[i]);
          m.interface_facets.push_back(b.nodes[(i + 1) % b.nodes.size()]);
          m.interface_facet_shell.push_back(-1);
        }
    // 3D: the closed surface of the box or cylinder (rigid_surface)
    if constexpr (D == 3)
      if (p.contact)
        for (const auto& q : facets)
          for (int k = 0; k < 4; ++k) m.interface_facets.push_back(b.nodes[q[k]]);
    b.v_cg = to_vec<D>(p.velocity);
    W w;
    if constexpr (D == 2)
      w[0] = p.angular_velocity[2];
    else
      w = Eigen::Vector3d(p.angular_velocity[0], p.angular_velocity[1], p.angular_velocity[2]);
    b.set_angular_velocity(w);
    for (const auto& c : p.constraints) (c.relaxation_only ? b.fixed_relaxation : b.fixed_always) |= dof_bits(c.dofs, D);
    if (p.prescribed_velocity) {
      b.prescribed = true;
      b.prescribed_velocity = to_vec<D>(*p.prescribed_velocity);
      b.prescribed_curve = curve_id(p.prescribed_curve);
    }
    m.bodies.push_back(b);
  }

  // Shell plates (3D).
  std::map<std::string, int> shell_material;
  for (std::size_t pi = 0; pi < spec.parts.size(); ++pi) {
    const auto& p = spec.parts[pi];
    if (p.kind != PartSpec::Kind::shell) continue;
    if constexpr (D == 3) {
      const MaterialSpec& mat = material_of(p.material);
      int mat_id;
      auto it = shell_material.find(p.material);
      if (it != shell_material.end()) {
        mat_id = it->second;
      } else {
        m.shells.materials.push_back(
            mat.kind == MaterialSpec::Kind::elastic
                ? J2Material::elastic(mat.youngs_modulus, mat.poisson_ratio)
                : J2Material::with_hardening(mat.youngs_modulus, mat.poisson_ratio,
                                             mat.curve_stress.empty() ? Hardening(mat.yield_stress, mat.hardening_modulus)
                                                                      : Hardening(mat.curve_plastic_strain, mat.curve_stress)));
        mat_id = static_cast<int>(m.shells.materials.size()) - 1;
        shell_material[p.material] = mat_id;
      }
      // nodes and quads (indices into ids): the plate's grid or the explicit mesh
      std::vector<int> ids;
      std::vector<std::array<int, 4>> quads;
      if (p.mesh) {
        ids = mesh_nodes(*p.mesh, static_cast<int>(pi), true);
        quads = p.mesh->quads;
      } else {
        const V c0 = to_vec<3>(p.plate_corner), d1 = to_vec<3>(p.plate_edge1), d2 = to_vec<3>(p.plate_edge2);
        const int n1 = p.plate_n1, n2 = p.plate_n2;
        ids.resize((n1 + 1) * (n2 + 1));
        for (int j = 0; j <= n2; ++j)
          for (int i = 0; i <= n1; ++i) {
            const V pt = c0 + d1 * (Real(i) / n1) + d2 * (Real(j) / n2);
            int id = find_existing(pt);
            if (id < 0) id = m.add_node(pt, static_cast<int>(pi), true);
            m.has_rotation[id] = 1;
            ids[j * (n1 + 1) + i] = id;
          }
        for (int j = 0; j < n2; ++j)
          for (int i = 0; i < n1; ++i)
            quads.push_back({j * (n1 + 1) + i, j * (n1 + 1) + i + 1, (j + 1) * (n1 + 1) + i + 1, (j + 1) * (n1 + 1) + i});
      }
      std::vector<Real> trib(ids.size(), 0.0);
      for (const auto& corner : quads) {
        const std::array<int, 4> q{ids[corner[0]], ids[corner[1]], ids[corner[2]], ids[corner[3]]};
        const Real area0 = 0.5 * (m.x0[q[2]] - m.x0[q[0]]).cross(m.x0[q[3]] - m.x0[q[1]]).norm();
        if (!(area0 > 0))
          throw CaseError(spec.file, 0, "parts." + p.name, "shell element " + std::to_string(m.shells.size()) +
                                                               " has zero area (a degenerate or repeated quad)");
        m.shells.add(q, mat_id, p.thickness, p.integration_points, mat.density, p.hourglass, static_cast<int>(pi),
                     mat.failure_strain ? *mat.failure_strain : std::numeric_limits<Real>::infinity());
        const std::size_t e = m.shells.size() - 1;
        const Real mn = m.shells.node_mass(e, area0);
        for (int k = 0; k < 4; ++k) {
          m.mass[q[k]] += mn;
          m.rot_inertia[q[k]] += ShellSet::node_rotary_inertia(mn, p.thickness, area0);
        }
        for (int k = 0; k < 4; ++k) trib[corner[k]] += 0.25 * area0;
      }
      if (p.contact) {
        for (std::size_t k = 0; k < ids.size(); ++k) {
          add_interface_node(m, interface_index, ids[k], trib[k]);
        }
        const int first_shell = static_cast<int>(m.shells.size() - quads.size());
        for (std::size_t q = 0; q < quads.size(); ++q) {
          for (int k = 0; k < 4; ++k) m.interface_facets.push_back(ids[quads[q][k]]);
          m.interface_facet_shell.push_back(first_shell + static_cast<int>(q));
        }
      }
    }
  }

  // Line meshes: cables and beams.
  for (std::size_t pi = 0; pi < spec.parts.size(); ++pi) {
    const auto& p = spec.parts[pi];
    if (p.kind == PartSpec::Kind::rigid || p.kind == PartSpec::Kind::shell) continue;
    const int part_id = static_cast<int>(pi);
    const MaterialSpec& mat = material_of(p.material);
    const bool beam = p.kind == PartSpec::Kind::beam;
    // nodes (ids), elements (pairs of indices into ids) and their lengths at rest
    std::vector<int> ids;
    std::vector<std::array<int, 2>> segs;
    std::vector<Real> rest, angle;  // angle: beams' initial direction
    if (p.mesh) {
      ids = mesh_nodes(*p.mesh, part_id, beam);
      segs = p.mesh->lines;
      for (const auto& sg : segs) {
        const V d = m.x0[ids[sg[1]]] - m.x0[ids[sg[0]]];
        rest.push_back(d.norm());
        angle.push_back(std::atan2(d[1], d[0]));
      }
    } else {
      const V a = to_vec<D>(p.line.from), b = to_vec<D>(p.line.to);
      const int ne = p.line.elements;
      // Node positions: on the chord, or -- for a cable longer than its chord -- on a parabola sagging along
      // gravity with equal arc-length spacing, so that every element starts at its rest length (stress free)
      // instead of slack on the chord, which would fall and snap taut during relaxation.
      std::vector<V> where(ne + 1);
      for (int k = 0; k <= ne; ++k) where[k] = a + (b - a) * (Real(k) / ne);
      const Real chord = (b - a).norm();
      if (!beam && p.line.length && *p.line.length > chord * (1 + 1e-9)) {
        const V e = (b - a) / chord;
        V down = m.gravity - m.gravity.dot(e) * e;
        if (down.norm() > 1e-12 * std::max(m.gravity.norm(), Real(1e-300))) {
          down.normalize();
          const int fine = 200 * ne;
          auto curve = [&](Real h, std::vector<V>& pts, std::vector<Real>& arc) {
            pts.resize(fine + 1);
            arc.assign(fine + 1, 0.0);
            for (int i = 0; i <= fine; ++i) {
              const Real xi = Real(i) / fine;
              pts[i] = a + (b - a) * xi + down * (4 * h * xi * (1 - xi));
              if (i) arc[i] = arc[i - 1] + (pts[i] - pts[i - 1]).norm();
            }
          };
          std::vector<V> pts;
          std::vector<Real> arc;
          // equal arc-length nodes on the parabola of sag h; h such that the polyline of the element chords
          // is exactly the unstretched length (every element starts at zero strain, not slightly slack)
          auto place = [&](Real h) {
            curve(h, pts, arc);
            int i = 0;
            Real total = 0;
            for (int k = 1; k <= ne; ++k) {
              if (k < ne) {
                const Real target = arc.back() * k / ne;
                while (arc[i + 1] < target) ++i;
                const Real w = (target - arc[i]) / (arc[i + 1] - arc[i]);
                where[k] = pts[i] + w * (pts[i + 1] - pts[i]);
              }
              total += (where[k] - where[k - 1]).norm();
            }
            return total;
          };
          Real lo = 0, hi = *p.line.length;
          for (int it = 0; it < 100; ++it) {
            const Real h = 0.5 * (lo + hi);
            (place(h) < *p.line.length ? lo : hi) = h;
          }
          place(0.5 * (lo + hi));
        }
      }
      // A mooring line's sag must not start under the seabed: those nodes are lifted onto it (the elements
      // there start slack and the relaxation lays them down taut).
      if (!beam && spec.seabed.enabled)
        for (int k = 1; k < ne; ++k) where[k][D - 1] = std::max(where[k][D - 1], Real(spec.seabed.level));
      for (int k = 0; k <= ne; ++k) {
        const V pt = where[k];
        int id = (k == 0 || k == ne) ? find_existing(pt) : -1;
        if (id < 0) id = m.add_node(pt, part_id, beam);
        if (beam) m.has_rotation[id] = 1;
        ids.push_back(id);
      }
      for (int k = 0; k < ne; ++k) {
        segs.push_back({k, k + 1});
        rest.push_back((p.line.length ? *p.line.length : (b - a).norm()) / ne);
        angle.push_back(std::atan2(b[1] - a[1], b[0] - a[0]));
      }
    }
    if (!beam) {
      const Real rho_a = mat.density * p.area;
      typename Model<D>::CableLine line;
      line.part = part_id;
      for (std::size_t k = 0; k < segs.size(); ++k) {
        const int n0 = ids[segs[k][0]], n1 = ids[segs[k][1]];
        if (line.nodes.empty()) line.nodes.push_back(n0);
        line.nodes.push_back(n1);
        line.elements.push_back(static_cast<int>(m.trusses.size()));
        m.trusses.add(n0, n1, rest[k], mat.youngs_modulus * p.area, rho_a, p.tension_only, p.axial_damping, part_id);
        m.mass[n0] += 0.5 * rho_a * rest[k];
        m.mass[n1] += 0.5 * rho_a * rest[k];
      }
      m.cables.push_back(std::move(line));
    } else if constexpr (D == 2) {
      int mat_id;
      auto it = beam_material.find(p.material);
      if (it != beam_material.end()) {
        mat_id = it->second;
      } else {
        J2Material jm = mat.kind == MaterialSpec::Kind::elastic
                            ? J2Material::elastic(mat.youngs_modulus, mat.poisson_ratio)
                            : J2Material::with_hardening(
                                  mat.youngs_modulus, mat.poisson_ratio,
                                  mat.curve_stress.empty() ? Hardening(mat.yield_stress, mat.hardening_modulus)
                                                           : Hardening(mat.curve_plastic_strain, mat.curve_stress));
        m.beams.materials.push_back(jm);
        mat_id = static_cast<int>(m.beams.materials.size()) - 1;
        beam_material[p.material] = mat_id;
      }
      const int sec = m.beams.add_section(p.integration_points, p.thickness, p.width);
      m.beams.moduli.push_back(p.plane_strain ? mat.youngs_modulus / (1 - mat.poisson_ratio * mat.poisson_ratio)
                                              : mat.youngs_modulus);
      std::vector<Real> trib(ids.size(), 0.0);  // 2D: length per unit depth, as for rigid polygons
      for (std::size_t k = 0; k < segs.size(); ++k) {
        const int n0 = ids[segs[k][0]], n1 = ids[segs[k][1]];
        m.beams.add(n0, n1, rest[k], angle[k], sec, mat_id, mat.density, part_id);
        const std::size_t e = m.beams.size() - 1;
        for (int n : {n0, n1}) {
          m.mass[n] += 0.5 * m.beams.mass[e];
          m.rot_inertia[n] += m.beams.rotary_inertia(e);
        }
        trib[segs[k][0]] += 0.5 * rest[k];
        trib[segs[k][1]] += 0.5 * rest[k];
      }
      if (p.contact) {
        for (std::size_t k = 0; k < ids.size(); ++k) {
          add_interface_node(m, interface_index, ids[k], trib[k]);
        }
        for (const auto& sg : segs) {
          m.interface_facets.push_back(ids[sg[0]]);
          m.interface_facets.push_back(ids[sg[1]]);
          m.interface_facet_shell.push_back(-1);
        }
      }
    }
  }

  // Ties: existing deformable nodes slaved to a rigid body (a trolley carrying a structure). Their mass
  // joins the body's (and leaves the node, so gravity acts once); the body's inertia is what the case gives,
  // so a tying body must keep its rotations fixed (the tied nodes' rotary inertia is not added to it).
  for (const auto& p : spec.parts) {
    if (!p.tie) continue;
    const int bi = static_cast<int>(std::find_if(m.bodies.begin(), m.bodies.end(),
                                                 [&](const RigidBody<D>& b) { return b.name == p.name; }) -
                                    m.bodies.begin());
    auto& b = m.bodies[bi];
    const unsigned rot_all = ((1u << R) - 1u) << D;
    if ((b.fixed_always & rot_all) != rot_all)
      fail_at(*p.tie, "a body tied to deformable nodes must have all its rotations fixed ('constraints': "
                      "rx, ry, rz, phase always): the tied nodes' mass joins its mass but not its inertia");
    const auto frame = b.rotation();
    for (int n : select_nodes(m, *p.tie)) {
      if (m.body[n] >= 0) fail_at(*p.tie, "node " + std::to_string(n) + " is already slaved to rigid body '" +
                                              m.bodies[m.body[n]].name + "'");
      m.body[n] = bi;
      b.nodes.push_back(n);
      b.offsets.push_back(frame.transpose() * (m.x0[n] - b.x_cg));
      b.mass += m.mass[n];
      b.tied_mass += m.mass[n];
      m.mass[n] = 0;
    }
  }
  // Initial velocities of deformable nodes (a later entry wins; nodes slaved to a body move with it: the
  // body's own 'velocity').
  m.v_initial.assign(m.nodes(), V::Zero());
  for (const auto& iv : spec.initial_velocities)
    for (int n : select_nodes(m, iv.nodes))
      if (m.body[n] < 0) m.v_initial[n] = to_vec<D>(iv.velocity);
  for (std::size_t n = 0; n < m.nodes(); ++n)
    if (m.body[n] < 0) m.v[n] = m.v_initial[n];

  // Boundary conditions.
  for (const auto& bc : spec.boundaries) {
    const unsigned bits = dof_bits(bc.fix, D);
    for (int n : select_nodes(m, bc.nodes)) {
      if (m.body[n] >= 0) fail_at(bc.nodes, "a node slaved to rigid body '" + m.bodies[m.body[n]].name +
                                               "': constrain the body with its 'constraints' instead");
      if ((bits >> D) && !m.has_rotation[n] && bc.nodes.kind == NodeSelector::Kind::at)
        fail_at(bc.nodes, "rotations fixed on a node without rotational dofs (a cable node)");
      m.fixed[n] |= bits;
      // `velocity` drives translations only: a rotation listed in `fix` beside it stays fixed (zero angular
      // velocity). Counting it as prescribed released it instead (the prescribed dofs are taken out of the
      // fixed ones below, and the rotation update has no prescribed value), so a clamped, driven end turned
      // like a pinned one (found by the elastic wedge: clamped and pinned ends gave bitwise one history).
      if (bc.velocity)
        m.prescribed.push_back({n, (bc.fix.empty() ? (1u << D) - 1 : bits) & ((1u << D) - 1), to_vec<D>(*bc.velocity),
                                curve_id(bc.curve)});
    }
  }
  // Symmetry planes: the normal translation and the rotations about the two in-plane axes are fixed (the
  // mirror image of a node's motion equals its own only then); nodes within the merge tolerance of the plane.
  for (const auto& sy : spec.symmetry) {
    unsigned bits = 1u << sy.axis;
    if constexpr (D == 3) {
      for (int r = 0; r < 3; ++r)
        if (r != sy.axis) bits |= 1u << (D + r);
    }
    // (2D, plane x: the rotation about z is in-plane-normal: fixed as well)
    if constexpr (D == 2) bits |= 1u << D;
    int count = 0;
    for (std::size_t n = 0; n < m.nodes(); ++n) {
      if (m.body[n] >= 0 || std::abs(m.x0[n][sy.axis] - sy.at) > merge_tol) continue;
      m.fixed[n] |= bits;
      ++count;
    }
    if (count == 0)
      throw CaseError(spec.file, 0, "symmetry", "no node on the symmetry plane " + std::string(sy.axis ? "y" : "x") +
                                                   " = " + std::to_string(sy.at));
  }
  for (auto& pr : m.prescribed) m.fixed[pr.node] &= ~pr.dofs;  // prescribed dofs are driven, not fixed
  // Loads.
  for (const auto& l : spec.loads) {
    for (int n : select_nodes(m, l.nodes)) {
      W mom;
      if constexpr (D == 2)
        mom[0] = l.moment[2];
      else
        mom = Eigen::Vector3d(l.moment[0], l.moment[1], l.moment[2]);
      if (mom.norm() > 0 && !m.has_rotation[n]) fail_at(l.nodes, "a moment on a node without rotational dofs");
      m.loads.push_back({n, to_vec<D>(l.force), mom, curve_id(l.curve), static_cast<int>(l.phase)});
    }
  }
  for (const auto& lm : spec.lumped_masses) {
    for (int n : select_nodes(m, lm.nodes)) {
      if (m.body[n] >= 0) fail_at(lm.nodes, "a lumped mass on a rigid-body node: add it to the body's mass");
      m.mass[n] += lm.mass;
    }
  }
  for (const auto& s : spec.springs) {
    typename Model<D>::Spring sp{};
    const auto na = select_nodes(m, s.a);
    sp.a = na[0];
    sp.b = -1;
    sp.anchor = m.x0[sp.a];
    if (s.b) sp.b = select_nodes(m, *s.b)[0];
    sp.stiffness = s.stiffness;
    sp.damping = s.damping;
    const V other = sp.b >= 0 ? m.x0[sp.b] : sp.anchor;
    sp.rest = (other - m.x0[sp.a]).norm();
    sp.axial = sp.rest > merge_tol;
    sp.offset0 = other - m.x0[sp.a];
    m.springs.push_back(sp);
  }
  // Every free node needs mass.
  for (std::size_t n = 0; n < m.nodes(); ++n) {
    if (m.body[n] < 0 && !(m.mass[n] > 0))
      throw CaseError(spec.file, 0, "parts", "node " + std::to_string(n) + " has no mass");
    if (m.has_rotation[n] && m.body[n] < 0 && !(m.rot_inertia[n] > 0)) m.rot_inertia[n] = 1.0;  // unreachable
  }
  // Node -> element adjacency (fixed order: trusses then beams, by element id).
  std::vector<std::vector<int>> adj(m.nodes());
  for (std::size_t e = 0; e < m.trusses.size(); ++e)
    for (int end = 0; end < 2; ++end) adj[m.trusses.nodes[e][end]].push_back(static_cast<int>(e) * 16 + end * 4 + 0);
  for (std::size_t e = 0; e < m.beams.size(); ++e)
    for (int end = 0; end < 2; ++end) adj[m.beams.nodes[e][end]].push_back(static_cast<int>(e) * 16 + end * 4 + 1);
  for (std::size_t e = 0; e < m.shells.size(); ++e)
    for (int end = 0; end < 4; ++end) adj[m.shells.nodes[e][end]].push_back(static_cast<int>(e) * 16 + end * 4 + 2);
  m.adjacency_start.assign(1, 0);
  for (const auto& a : adj) {
    m.adjacency.insert(m.adjacency.end(), a.begin(), a.end());
    m.adjacency_start.push_back(static_cast<int>(m.adjacency.size()));
  }
  // The seabed acts on the free nodes of the cables. Its penalty stiffness follows each node's fastest
  // truss: k = ratio m (2 / dt_e)^2 with dt_e = L0 / c the element's critical step (seabed.hpp).
  if (spec.seabed.enabled) {
    auto& sb = m.seabed;
    sb.enabled = true;
    sb.level = spec.seabed.level;
    sb.friction = spec.seabed.friction;
    sb.stiffness_ratio = spec.seabed.stiffness_ratio;
    sb.damping_ratio = spec.seabed.damping_ratio;
    std::vector<Real> dt_min(m.nodes(), std::numeric_limits<Real>::infinity());
    for (std::size_t e = 0; e < m.trusses.size(); ++e)
      for (int end = 0; end < 2; ++end) {
        const int n = m.trusses.nodes[e][end];
        dt_min[n] = std::min(dt_min[n], m.trusses.rest_length[e] / m.trusses.wave_speed[e]);
      }
    for (std::size_t n = 0; n < m.nodes(); ++n) {
      if (m.body[n] >= 0 || !std::isfinite(dt_min[n]) || m.part_kind[m.node_part[n]] != static_cast<int>(PartSpec::Kind::cable))
        continue;
      const Real k = sb.stiffness_ratio * m.mass[n] * 4 / (dt_min[n] * dt_min[n]);
      sb.nodes.push_back(static_cast<int>(n));
      sb.stiffness.push_back(k);
      sb.damping.push_back(2 * sb.damping_ratio * std::sqrt(k * m.mass[n]));
    }
    const std::size_t nc = sb.nodes.size();
    sb.normal_force.assign(nc, 0.0);
    sb.dissipative.assign(nc, V::Zero());
    sb.x_last.assign(nc, V::Zero());
    sb.started.assign(nc, 0);
  }
  return m;
}

template struct Model<2>;
template struct Model<3>;
template Model<2> build_model<2>(const CaseSpec&);
template Model<3> build_model<3>(const CaseSpec&);
template std::vector<int> select_nodes<2>(const Model<2>&, const NodeSelector&);
template std::vector<int> select_nodes<3>(const Model<3>&, const NodeSelector&);

}  // namespace wavestrike::fe
