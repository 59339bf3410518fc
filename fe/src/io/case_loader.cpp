// Case-file loading for wavestrike-fe: YAML -> CaseSpec, every value validated (DESIGN.md, "Units and
// conventions"). Unknown keys are rejected naming the allowed ones; cross references (materials, curves,
// parts, bodies, probes) are checked here so that a bad case fails before anything is written.

#include <cmath>
#include <numbers>
#include <set>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/io/gmsh.hpp"

namespace wavestrike::fe {

using common::Bounds;
using common::CaseNode;

double CurveSpec::at(double time) const {
  if (t.empty()) return 1.0;
  if (time <= t.front()) return value.front();
  if (time >= t.back()) return value.back();
  std::size_t i = 1;
  while (t[i] < time) ++i;
  const double w = (time - t[i - 1]) / (t[i] - t[i - 1]);
  return value[i - 1] + w * (value[i] - value[i - 1]);
}

const CurveSpec* CaseSpec::curve(const std::string& n) const {
  for (const auto& c : curves)
    if (c.name == n) return &c;
  return nullptr;
}
const MaterialSpec* CaseSpec::material(const std::string& n) const {
  for (const auto& m : materials)
    if (m.name == n) return &m;
  return nullptr;
}

namespace {

std::string where(const CaseNode& n) { return n.file() + ":" + std::to_string(n.line()); }

Point3 point(const CaseNode& n, const std::string& key, int dim, Bounds b = Bounds::any()) {
  const auto v = n.reals(key, static_cast<std::size_t>(dim), b);
  Point3 p{0, 0, 0};
  for (int i = 0; i < dim; ++i) p[i] = v[i];
  return p;
}

Point3 point_item(const CaseNode& item, int dim) {
  const auto& y = item.yaml();
  if (!y.IsSequence() || static_cast<int>(y.size()) != dim)
    item.fail_here("expected a point of " + std::to_string(dim) + " numbers");
  Point3 p{0, 0, 0};
  for (int i = 0; i < dim; ++i) {
    try {
      p[i] = y[i].as<double>();
    } catch (const std::exception&) {
      item.fail_here("expected a number in the point");
    }
    if (!std::isfinite(p[i])) item.fail_here("the point has a non-finite coordinate");
  }
  return p;
}

std::vector<std::string> dof_names(int dim) {
  return dim == 2 ? std::vector<std::string>{"x", "y", "rz"}
                  : std::vector<std::string>{"x", "y", "z", "rx", "ry", "rz"};
}

std::vector<std::string> dof_list(const CaseNode& n, const std::string& key, int dim) {
  const auto allowed = dof_names(dim);
  std::vector<std::string> out;
  for (const auto& item : n.sequence(key)) {
    if (!item.is_scalar()) item.fail_here("expected a dof name");
    const std::string s = item.yaml().Scalar();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == s;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      item.fail_here("unknown dof '" + s + "' (allowed: " + list + ")");
    }
    out.push_back(s);
  }
  if (out.empty()) n.fail(key, "expected at least one dof");
  return out;
}

/// A node selector: one of `at`, `part`, `box` (a mapping with min/max) in node n.
NodeSelector selector(const CaseNode& n, int dim) {
  NodeSelector s;
  s.file = n.file();
  s.line = n.line();
  const int count = int(n.has("at")) + int(n.has("part")) + int(n.has("box"));
  if (count != 1) n.fail_here("give exactly one of 'at' (a point), 'part' (a part name) or 'box' (min/max)");
  if (n.has("at")) {
    s.kind = NodeSelector::Kind::at;
    s.at = point(n, "at", dim);
  } else if (n.has("part")) {
    s.kind = NodeSelector::Kind::part;
    s.part = n.text("part");
  } else {
    s.kind = NodeSelector::Kind::box;
    const auto b = n.map("box");
    b.allow_keys({"min", "max"});
    s.box_min = point(b, "min", dim);
    s.box_max = point(b, "max", dim);
  }
  return s;
}

MaterialSpec material(const CaseNode& n, const std::string& name) {
  MaterialSpec m;
  m.name = name;
  const auto type = n.choice("type", {"elastic", "j2"});
  if (type == "elastic") {
    n.allow_keys({"type", "density", "youngs_modulus", "poisson_ratio"});
  } else {
    n.allow_keys({"type", "density", "youngs_modulus", "poisson_ratio", "yield_stress", "hardening_modulus",
                  "curve", "failure_strain"});
    m.kind = MaterialSpec::Kind::j2;
  }
  m.density = n.real("density", Bounds::positive());
  m.youngs_modulus = n.real("youngs_modulus", Bounds::positive());
  m.poisson_ratio = n.real_or("poisson_ratio", 0.3, {-1.0, 0.5, true, true});
  if (m.kind == MaterialSpec::Kind::j2) {
    if (n.has("failure_strain")) m.failure_strain = n.real("failure_strain", Bounds::positive());
    if (n.has("curve")) {
      if (n.has("yield_stress") || n.has("hardening_modulus"))
        n.fail("curve", "give either 'curve' or 'yield_stress' + 'hardening_modulus', not both");
      const auto c = n.map("curve");
      c.allow_keys({"plastic_strain", "stress"});
      m.curve_plastic_strain = c.real_list("plastic_strain", 2, Bounds::non_negative());
      m.curve_stress = c.real_list("stress", 2, Bounds::positive());
      if (m.curve_stress.size() != m.curve_plastic_strain.size())
        c.fail("stress", "needs as many values as 'plastic_strain'");
      if (m.curve_plastic_strain.front() != 0.0) c.fail("plastic_strain", "must start at 0");
      for (std::size_t i = 1; i < m.curve_stress.size(); ++i) {
        if (!(m.curve_plastic_strain[i] > m.curve_plastic_strain[i - 1]))
          c.fail("plastic_strain", "must increase strictly");
        if (m.curve_stress[i] < m.curve_stress[i - 1])
          c.fail("stress", "must not decrease (softening is not supported by the radial return)");
      }
      m.yield_stress = m.curve_stress.front();
    } else {
      m.yield_stress = n.real("yield_stress", Bounds::positive());
      m.hardening_modulus = n.real_or("hardening_modulus", 0.0, Bounds::non_negative());
    }
  }
  return m;
}

LineMesh line_mesh(const CaseNode& n, int dim) {
  n.allow_keys({"from", "to", "elements", "length"});
  LineMesh l;
  l.from = point(n, "from", dim);
  l.to = point(n, "to", dim);
  l.elements = static_cast<int>(n.integer("elements", Bounds::closed(1, 1e7)));
  double d = 0;
  for (int i = 0; i < 3; ++i) d += (l.to[i] - l.from[i]) * (l.to[i] - l.from[i]);
  d = std::sqrt(d);
  if (d <= 0) n.fail("to", "must differ from 'from'");
  if (n.has("length")) l.length = n.real("length", Bounds::positive());
  return l;
}

RigidShapeSpec rigid_shape(const CaseNode& n, int dim) {
  RigidShapeSpec s;
  const std::vector<std::string> kinds2{"polygon", "circle"}, kinds3{"box", "cylinder"};
  const auto& kinds = dim == 2 ? kinds2 : kinds3;
  int count = 0;
  for (const auto& k : kinds) count += n.has(k);
  if (count != 1) {
    n.allow_keys(kinds);
    n.fail_here(dim == 2 ? "give one of 'polygon' or 'circle'" : "give one of 'box' or 'cylinder'");
  }
  n.allow_keys(kinds);
  if (n.has("polygon")) {
    const auto p = n.map("polygon");
    p.allow_keys({"points", "node_spacing"});
    s.kind = RigidShapeSpec::Kind::polygon;
    for (const auto& item : p.sequence("points")) s.points.push_back(point_item(item, 2));
    if (s.points.size() < 3) p.fail("points", "a polygon needs at least 3 points");
    double area2 = 0;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const auto& a = s.points[i];
      const auto& b = s.points[(i + 1) % s.points.size()];
      area2 += a[0] * b[1] - b[0] * a[1];
    }
    if (!(area2 > 0)) p.fail("points", "the points must go counter-clockwise around a non-zero area");
    s.node_spacing = p.real("node_spacing", Bounds::positive());
  } else if (n.has("circle")) {
    const auto c = n.map("circle");
    c.allow_keys({"centre", "radius", "node_spacing"});
    s.kind = RigidShapeSpec::Kind::circle;
    s.centre = point(c, "centre", 2);
    s.radius = c.real("radius", Bounds::positive());
    s.node_spacing = c.real("node_spacing", Bounds::positive());
  } else if (n.has("box")) {
    const auto b = n.map("box");
    b.allow_keys({"centre", "size", "node_spacing"});
    s.kind = RigidShapeSpec::Kind::box;
    s.centre = point(b, "centre", 3);
    s.size = point(b, "size", 3, Bounds::positive());
    s.node_spacing = b.real("node_spacing", Bounds::positive());
  } else {
    const auto c = n.map("cylinder");
    c.allow_keys({"centre", "radius", "length", "node_spacing"});
    s.kind = RigidShapeSpec::Kind::cylinder;
    s.centre = point(c, "centre", 3);
    s.radius = c.real("radius", Bounds::positive());
    s.length = c.real("length", Bounds::positive());
    s.node_spacing = c.real("node_spacing", Bounds::positive());
  }
  return s;
}

int axis_index(const CaseNode& n) {
  const auto a = n.choice("axis", {"x", "y", "z"});
  return a == "x" ? 0 : (a == "y" ? 1 : 2);
}

/// Integer counts given as a sequence of n numbers, each >= lo.
std::vector<int> counts(const CaseNode& n, const std::string& key, std::size_t size, int lo) {
  const auto v = n.reals(key, size, Bounds::closed(lo, 1e6));
  std::vector<int> out;
  for (double x : v) {
    if (x != std::floor(x)) n.fail(key, "expected " + std::to_string(size) + " integers");
    out.push_back(static_cast<int>(x));
  }
  return out;
}

/// A closed ring of `ring.size()` points swept along `axis` over `length` in `n_along` steps: quads
/// (i, k), (i+1, k), (i+1, k+1), (i, k+1) with i wrapping, so that the seam nodes are shared. With the ring
/// counter-clockwise about the axis the quad normals point outwards.
ElementMesh sweep_ring(const std::vector<Point3>& ring, int axis, double length, int n_along) {
  ElementMesh m;
  const int n = static_cast<int>(ring.size());
  for (int k = 0; k <= n_along; ++k)
    for (const auto& p : ring) {
      Point3 q = p;
      q[axis] += length * k / n_along;
      m.nodes.push_back(q);
    }
  for (int k = 0; k < n_along; ++k)
    for (int i = 0; i < n; ++i) {
      const int i1 = (i + 1) % n;
      m.quads.push_back({k * n + i, k * n + i1, (k + 1) * n + i1, (k + 1) * n + i});
    }
  return m;
}

/// `cylinder: {centre, axis, radius, length, elements: [n_around, n_along]}`: centre is the base centre.
ElementMesh cylinder_mesh(const CaseNode& c) {
  c.allow_keys({"centre", "axis", "radius", "length", "elements"});
  const Point3 o = point(c, "centre", 3);
  const int a = axis_index(c), e1 = (a + 1) % 3, e2 = (a + 2) % 3;
  const double r = c.real("radius", Bounds::positive()), len = c.real("length", Bounds::positive());
  const auto ne = counts(c, "elements", 2, 1);
  if (ne[0] < 3) c.fail("elements", "n_around must be >= 3 (a closed ring)");
  std::vector<Point3> ring;
  for (int i = 0; i < ne[0]; ++i) {
    const double th = 2 * std::numbers::pi * i / ne[0];
    Point3 p = o;
    p[e1] += r * std::cos(th);
    p[e2] += r * std::sin(th);
    ring.push_back(p);
  }
  return sweep_ring(ring, a, len, ne[1]);
}

/// `box_section: {corner, size, axis, elements: [n_width, n_height, n_along]}`: a thin-walled rectangular
/// tube; width along the axis after `axis` (x -> y, y -> z, z -> x), height along the one after that.
ElementMesh box_section_mesh(const CaseNode& b) {
  b.allow_keys({"corner", "size", "axis", "elements"});
  const Point3 o = point(b, "corner", 3);
  const Point3 size = point(b, "size", 3, Bounds::positive());
  const int a = axis_index(b), e1 = (a + 1) % 3, e2 = (a + 2) % 3;
  const auto ne = counts(b, "elements", 3, 1);
  const int nw = ne[0], nh = ne[1];
  // the cross-section's perimeter counter-clockwise about the axis; each wall's end node is the next
  // wall's first, so the four corner lines are shared
  std::vector<Point3> ring;
  auto at = [&](double u, double w) {
    Point3 p = o;
    p[e1] += u;
    p[e2] += w;
    ring.push_back(p);
  };
  const double w = size[e1], h = size[e2];
  for (int i = 0; i < nw; ++i) at(w * i / nw, 0);
  for (int i = 0; i < nh; ++i) at(w, h * i / nh);
  for (int i = 0; i < nw; ++i) at(w - w * i / nw, h);
  for (int i = 0; i < nh; ++i) at(0, h - h * i / nh);
  return sweep_ring(ring, a, size[a], ne[2]);
}

/// `mesh: {file, physical}`: the elements of a physical group of a Gmsh 4.1 file (relative to the case).
ElementMesh gmsh_mesh(const CaseNode& n, GmshElements want, int dim) {
  n.allow_keys({"file", "physical"});
  const std::string file = n.resolve_path(n.text("file"));
  ElementMesh m = read_gmsh(file, n.text("physical"), want, where(n));
  if (dim == 2)
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      if (m.nodes[i][2] != 0.0)
        n.fail("file", "node tag " + std::to_string(m.tags[i]) + " of '" + file + "' has z = " +
                           std::to_string(m.nodes[i][2]) + "; a 2D case needs z = 0");
  for (const auto& l : m.lines) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += std::pow(m.nodes[l[1]][k] - m.nodes[l[0]][k], 2);
    if (!(d > 0)) n.fail("file", "a line element of '" + file + "' has zero length");
  }
  return m;
}

PartSpec part(const CaseNode& n, int dim) {
  PartSpec p;
  p.where = where(n);
  p.name = n.text("name");
  const auto type = n.choice("type", {"rigid", "cable", "beam", "shell"});
  if (type == "rigid") {
    p.kind = PartSpec::Kind::rigid;
    n.allow_keys({"name", "type", "shape", "mass", "inertia", "centre_of_gravity", "velocity",
                  "angular_velocity", "constraints", "prescribed_velocity", "contact", "tie"});
    if (n.has("tie")) {
      const auto tn = n.map("tie");
      tn.allow_keys({"at", "part", "box"});
      p.tie = selector(tn, dim);
    }
    p.has_shape = n.has("shape");
    if (p.has_shape)
      p.shape = rigid_shape(n.map("shape"), dim);
    else if (!p.tie)
      n.fail_here("give 'shape' (and/or 'tie': existing nodes the body carries)");
    else if (!n.has("centre_of_gravity") || !n.has("inertia"))
      n.fail_here("a rigid body without 'shape' needs 'centre_of_gravity' and 'inertia'");
    p.mass = n.real("mass", Bounds::positive());
    if (n.has("inertia")) {
      if (dim == 2) {
        p.inertia = std::vector<double>{n.real("inertia", Bounds::positive())};
      } else {
        const auto v = n.real_list("inertia", 3, Bounds::any());
        if (v.size() != 3 && v.size() != 6)
          n.fail("inertia", "expected 3 principal values [Ixx, Iyy, Izz] or 6 [Ixx, Iyy, Izz, Ixy, Iyz, Izx]");
        for (int i = 0; i < 3; ++i)
          if (!(v[i] > 0)) n.fail("inertia", "the diagonal moments must be > 0");
        p.inertia = v;
      }
    }
    if (n.has("centre_of_gravity")) p.centre_of_gravity = point(n, "centre_of_gravity", dim);
    if (n.has("velocity")) p.velocity = point(n, "velocity", dim);
    if (n.has("angular_velocity")) {
      // degrees per second in the case file (DESIGN.md: angles in degrees)
      const double k = std::numbers::pi / 180.0;
      if (dim == 2) {
        p.angular_velocity = {0, 0, k * n.real("angular_velocity")};
      } else {
        const auto w = point(n, "angular_velocity", 3);
        p.angular_velocity = {k * w[0], k * w[1], k * w[2]};
      }
    }
    if (n.has("constraints")) {
      for (const auto& c : n.sequence("constraints")) {
        c.allow_keys({"dofs", "phase"});
        ConstraintSpec cs;
        cs.dofs = dof_list(c, "dofs", dim);
        cs.relaxation_only = c.choice_or("phase", "always", {"always", "relaxation"}) == "relaxation";
        p.constraints.push_back(cs);
      }
    }
    if (n.has("prescribed_velocity")) {
      const auto pv = n.map("prescribed_velocity");
      pv.allow_keys({"value", "curve"});
      p.prescribed_velocity = point(pv, "value", dim);
      p.prescribed_curve = pv.text_or("curve", "");
    }
    p.contact = n.boolean_or("contact", true);
  } else if (type == "cable") {
    p.kind = PartSpec::Kind::cable;
    n.allow_keys({"name", "type", "material", "line", "mesh", "area", "tension_only", "axial_damping"});
    p.material = n.text("material");
    if (n.has("line") == n.has("mesh")) n.fail_here("give one of 'line' or 'mesh' (a Gmsh file)");
    if (n.has("line"))
      p.line = line_mesh(n.map("line"), dim);
    else
      p.mesh = gmsh_mesh(n.map("mesh"), GmshElements::lines, dim);
    p.area = n.real("area", Bounds::positive());
    p.tension_only = n.boolean_or("tension_only", true);
    p.axial_damping = n.real_or("axial_damping", 0.05, Bounds::closed(0.0, 1.0));
    p.contact = false;  // DESIGN.md: cable nodes are never sent to the water
  } else if (type == "shell") {
    if (dim != 3) n.fail("type", "shells are 3D elements (allowed in 2D: rigid, cable, beam)");
    p.kind = PartSpec::Kind::shell;
    n.allow_keys({"name", "type", "material", "plate", "cylinder", "box_section", "mesh", "thickness",
                  "integration_points", "hourglass", "contact"});
    p.material = n.text("material");
    if (int(n.has("plate")) + int(n.has("cylinder")) + int(n.has("box_section")) + int(n.has("mesh")) != 1)
      n.fail_here("give one of 'plate', 'cylinder', 'box_section' or 'mesh' (a Gmsh file)");
    if (n.has("cylinder")) p.mesh = cylinder_mesh(n.map("cylinder"));
    if (n.has("box_section")) p.mesh = box_section_mesh(n.map("box_section"));
    if (n.has("mesh")) p.mesh = gmsh_mesh(n.map("mesh"), GmshElements::quads, dim);
    if (n.has("plate")) {
      const auto pl = n.map("plate");
      pl.allow_keys({"corner", "edge1", "edge2", "elements"});
      p.plate_corner = point(pl, "corner", 3);
      p.plate_edge1 = point(pl, "edge1", 3);
      p.plate_edge2 = point(pl, "edge2", 3);
      const auto ne = pl.reals("elements", 2, Bounds::closed(1, 1e6));
      if (ne[0] != std::floor(ne[0]) || ne[1] != std::floor(ne[1])) pl.fail("elements", "expected two integers");
      p.plate_n1 = static_cast<int>(ne[0]);
      p.plate_n2 = static_cast<int>(ne[1]);
      const Point3 &a = p.plate_edge1, &b = p.plate_edge2;
      const double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2], cz = a[0] * b[1] - a[1] * b[0];
      if (!(std::sqrt(cx * cx + cy * cy + cz * cz) > 0)) pl.fail("edge2", "the edges must span a non-zero area");
    }
    p.thickness = n.real("thickness", Bounds::positive());
    p.integration_points = static_cast<int>(n.integer_or("integration_points", 5, Bounds::closed(1, 9)));
    p.hourglass = n.real_or("hourglass", 0.1, Bounds::closed(0.0, 1.0));
    p.contact = n.boolean_or("contact", false);
  } else {
    if (dim != 2) n.fail("type", "beams are 2D elements (allowed in 3D: rigid, cable, shell)");
    p.kind = PartSpec::Kind::beam;
    n.allow_keys({"name", "type", "material", "line", "mesh", "thickness", "width", "integration_points",
                  "plane_strain", "contact"});
    p.material = n.text("material");
    if (n.has("line") == n.has("mesh")) n.fail_here("give one of 'line' or 'mesh' (a Gmsh file)");
    if (n.has("line")) {
      p.line = line_mesh(n.map("line"), dim);
      if (p.line.length) n.fail("line", "'length' is for cables only");
    } else {
      p.mesh = gmsh_mesh(n.map("mesh"), GmshElements::lines, dim);
    }
    p.thickness = n.real("thickness", Bounds::positive());
    p.width = n.real_or("width", 1.0, Bounds::positive());
    p.integration_points = static_cast<int>(n.integer_or("integration_points", 5, Bounds::closed(1, 9)));
    p.plane_strain = n.boolean_or("plane_strain", false);
    p.contact = n.boolean_or("contact", false);
  }
  return p;
}

ProbeSpec probe(const CaseNode& n, int dim) {
  ProbeSpec p;
  p.name = n.text("name");
  const int count = int(n.has("node")) + int(n.has("body")) + int(n.has("energy")) + int(n.has("cable"));
  if (count != 1) n.fail_here("give exactly one of 'node' (a selector with 'at'), 'body', 'energy' or 'cable'");
  std::vector<std::string> comps = dim == 2 ? std::vector<std::string>{"x", "y", "magnitude"}
                                            : std::vector<std::string>{"x", "y", "z", "magnitude"};
  if (n.has("node")) {
    n.allow_keys({"name", "node", "quantity", "component"});
    p.kind = ProbeSpec::Kind::node;
    const auto s = n.map("node");
    s.allow_keys({"at", "nearest"});
    p.node = selector(s, dim);
    p.node.nearest = s.boolean_or("nearest", false);
    p.quantity = n.choice("quantity", {"displacement", "velocity", "position", "reaction", "rotation", "interface_force"});
  } else if (n.has("body")) {
    n.allow_keys({"name", "body", "quantity", "component"});
    p.kind = ProbeSpec::Kind::body;
    p.body = n.text("body");
    p.quantity = n.choice("quantity", {"position", "velocity", "acceleration", "angle", "angular_velocity",
                                        "angular_momentum", "interface_force", "interface_moment"});
  } else if (n.has("cable")) {
    // a mooring line: the tension at one end (the force the line exerts on its fairlead or anchor), or the
    // touchdown point (the last node on the seabed, counted from the `from` end)
    p.kind = ProbeSpec::Kind::cable;
    p.cable = n.text("cable");
    p.quantity = n.choice("quantity", {"tension", "touchdown"});
    if (p.quantity == "tension") {
      n.allow_keys({"name", "cable", "quantity", "end", "component"});
      p.end = n.choice("end", {"from", "to"});
    } else {
      n.allow_keys({"name", "cable", "quantity", "component"});
    }
  } else {
    n.allow_keys({"name", "energy"});
    p.kind = ProbeSpec::Kind::energy;
    p.quantity = n.choice("energy", {"kinetic", "internal", "external_work", "total"});
    p.component = "magnitude";
    return p;
  }
  const bool rotational = p.quantity == "rotation" || p.quantity == "angle" ||
                          (dim == 2 && (p.quantity == "angular_velocity" || p.quantity == "interface_moment"));
  if (rotational) {
    if (dim == 3 && p.quantity != "rotation") {
      p.component = n.choice("component", {"x", "y", "z", "magnitude"});
    } else {
      n.allow_keys({"name", "node", "body", "quantity"});
      p.component = "z";
    }
  } else {
    std::vector<const char*> c;
    for (const auto& s : comps) c.push_back(s.c_str());
    const auto v = n.text("component");
    bool ok = false;
    for (const auto& s : comps) ok = ok || s == v;
    if (!ok) {
      std::string list;
      for (const auto& s : comps) list += (list.empty() ? "" : ", ") + s;
      n.fail("component", "unknown component '" + v + "' (allowed: " + list + ")");
    }
    p.component = v;
  }
  return p;
}

// A time series from a CSV file named by `key` (path relative to the case file; one header line, '#'
// comments): the first column is t [s], the second the value. Errors name the case file, the key and the
// CSV's own line.
ReferenceSeries reference_series(const CaseNode& n, const std::string& key) {
  ReferenceSeries r;
  r.file = n.resolve_path(n.text(key));
  common::CsvTable table;
  try {
    table = common::CsvTable::read(r.file);
  } catch (const std::exception& e) {
    n.fail(key, e.what());
  }
  for (const auto& row : table.rows) {
    if (row.size() < 2) n.fail(key, r.file + ": every row needs t and a value");
    if (!std::isfinite(row[0]) || !std::isfinite(row[1])) n.fail(key, r.file + ": a non-finite number");
    if (!r.t.empty() && !(row[0] > r.t.back())) n.fail(key, r.file + ": the times must increase strictly");
    r.t.push_back(row[0]);
    r.value.push_back(row[1]);
  }
  if (r.t.empty()) n.fail(key, r.file + ": no data rows");
  return r;
}

MetricSpec metric(const CaseNode& n) {
  n.allow_keys({"name", "probe", "kind", "reference", "tolerance", "relative_tolerance", "window", "unit", "note",
                "symmetry", "offset", "reference_file"});
  MetricSpec m;
  m.name = n.text("name");
  m.probe = n.text("probe");
  m.kind = n.choice("kind", {"relaxed", "final", "final_magnitude", "final_tilt", "max", "min", "mean", "amplitude",
                             "frequency", "max_relative_drift", "rms_error"});
  if (m.kind == "rms_error") {
    // RMS of (probe - reference) at the reference's own sample times: a measured series against the run
    for (const char* k : {"reference", "relative_tolerance"})
      if (n.has(k)) n.fail(k, "an 'rms_error' metric is compared with 'reference_file'; give 'tolerance' only");
    if (!n.has("tolerance")) n.fail_here("an 'rms_error' metric needs a 'tolerance' (the largest RMS error)");
    m.reference_series = reference_series(n, "reference_file");
  } else if (n.has("reference_file")) {
    n.fail("reference_file", "only an 'rms_error' metric takes a 'reference_file'");
  }
  if (m.kind == "final_tilt") {
    m.symmetry = n.real("symmetry", Bounds::positive());
    m.offset = n.real_or("offset", 0.0);
  } else {
    for (const char* k : {"symmetry", "offset"})
      if (n.has(k)) n.fail(k, "only a 'final_tilt' metric takes '" + std::string(k) + "'");
  }
  if (n.has("reference")) m.reference = n.real("reference");
  if (n.has("tolerance")) m.tolerance = n.real("tolerance", Bounds::non_negative());
  if (n.has("relative_tolerance")) m.relative_tolerance = n.real("relative_tolerance", Bounds::non_negative());
  if (m.tolerance && m.relative_tolerance) n.fail("relative_tolerance", "give 'tolerance' or 'relative_tolerance'");
  if ((m.tolerance || m.relative_tolerance) && !m.reference && m.kind != "max_relative_drift" &&
      m.kind != "rms_error")
    n.fail("tolerance", "a tolerance needs a 'reference'");
  if (n.has("window")) {
    const auto w = n.reals("window", 2, Bounds::non_negative());
    if (!(w[1] > w[0])) n.fail("window", "expected [start, end] with end > start");
    m.window_start = w[0];
    m.window_end = w[1];
  }
  m.unit = n.text_or("unit", "");
  m.note = n.text_or("note", "");
  return m;
}

// `embedded`: the `structure:` section of a coupled case, which also names its back end.
CaseSpec parse(const CaseNode& root, bool embedded = false) {
  std::vector<std::string> keys{"case", "description", "dimension", "time", "gravity", "relaxation", "curves",
                                "materials", "parts", "boundary", "loads", "lumped_masses", "springs", "seabed",
                                "probes", "metrics", "plots", "output", "initial_velocities", "symmetry"};
  if (embedded) keys.push_back("backend");
  root.allow_keys(keys);
  CaseSpec c;
  c.file = root.file();
  c.name = root.text("case");
  c.description = root.text_or("description", "");
  const auto dim = root.integer("dimension", Bounds::closed(2, 3));
  c.dimension = static_cast<int>(dim);
  const int d = c.dimension;

  const auto t = root.map("time");
  t.allow_keys({"end", "output_interval", "restart_interval", "safety_factor", "max_step", "min_step_ratio",
                "shell_strain_geometry"});
  c.end_time = t.real("end", Bounds::non_negative());
  c.output_interval = t.real("output_interval", Bounds::positive());
  // Stand-alone runs only: a coupled job's restarts follow the coupler's coupling.restart_interval.
  if (t.has("restart_interval")) c.restart_interval = t.real("restart_interval", Bounds::positive());
  c.safety_factor = t.real_or("safety_factor", 0.9, {0.0, 1.0, true, false});
  if (t.has("max_step")) c.max_step = t.real("max_step", Bounds::positive());
  c.min_step_ratio = t.real_or("min_step_ratio", 1e-3, {0.0, 1.0, true, true});
  if (t.has("shell_strain_geometry")) c.shell_midstep_strain = t.choice("shell_strain_geometry", {"current", "midstep"}) == "midstep";

  if (root.has("output")) {
    const auto o = root.map("output");
    o.allow_keys({"fields", "field_interval"});
    c.write_fields = o.boolean_or("fields", true);
    c.field_interval = o.real_or("field_interval", 0.0, Bounds::non_negative());
  }
  if (root.has("gravity")) c.gravity = point(root, "gravity", d);

  if (auto r = root.optional_map("relaxation")) {
    r->allow_keys({"damping", "tolerance", "hold_steps", "min_time", "max_time"});
    c.relaxation.enabled = true;
    c.relaxation.damping = r->real("damping", Bounds::positive());
    c.relaxation.tolerance = r->real_or("tolerance", 1e-8, {0.0, 1.0, true, true});
    c.relaxation.hold_steps = static_cast<int>(r->integer_or("hold_steps", 20, Bounds::closed(1, 1e9)));
    c.relaxation.min_time = r->real_or("min_time", 0.0, Bounds::non_negative());
    c.relaxation.max_time = r->real("max_time", Bounds::positive());
  }

  if (auto cs = root.optional_map("curves")) {
    for (auto it = cs->yaml().begin(); it != cs->yaml().end(); ++it) {
      const std::string name = it->first.as<std::string>();
      const auto cn = cs->map(name);
      cn.allow_keys({"t", "value"});
      CurveSpec cv;
      cv.name = name;
      cv.t = cn.real_list("t", 1, Bounds::non_negative());
      cv.value = cn.real_list("value", 1);
      if (cv.t.size() != cv.value.size()) cn.fail("value", "needs as many values as 't'");
      for (std::size_t i = 1; i < cv.t.size(); ++i)
        if (!(cv.t[i] > cv.t[i - 1])) cn.fail("t", "times must increase strictly");
      c.curves.push_back(cv);
    }
  }
  auto check_curve = [&](const CaseNode& n, const std::string& key, const std::string& name) {
    if (!name.empty() && !c.curve(name)) {
      std::string list;
      for (const auto& cv : c.curves) list += (list.empty() ? "" : ", ") + cv.name;
      n.fail(key, "unknown curve '" + name + "' (defined: " + (list.empty() ? "none" : list) + ")");
    }
  };

  if (auto ms = root.optional_map("materials")) {
    for (auto it = ms->yaml().begin(); it != ms->yaml().end(); ++it) {
      const std::string name = it->first.as<std::string>();
      c.materials.push_back(material(ms->map(name), name));
    }
  }

  std::set<std::string> part_names;
  for (const auto& pn : root.sequence("parts")) {
    auto p = part(pn, d);
    if (!part_names.insert(p.name).second) pn.fail("name", "duplicate part name '" + p.name + "'");
    if (p.kind != PartSpec::Kind::rigid && !c.material(p.material)) {
      std::string list;
      for (const auto& m : c.materials) list += (list.empty() ? "" : ", ") + m.name;
      pn.fail("material", "unknown material '" + p.material + "' (defined: " + (list.empty() ? "none" : list) + ")");
    }
    if (p.kind == PartSpec::Kind::beam && p.plane_strain &&
        c.material(p.material)->kind != MaterialSpec::Kind::elastic)
      pn.fail("plane_strain", "plane strain beams are elastic only (the J2 beam is in uniaxial stress)");
    if (p.kind == PartSpec::Kind::rigid && pn.has("prescribed_velocity"))
      check_curve(pn.map("prescribed_velocity"), "curve", p.prescribed_curve);
    c.parts.push_back(std::move(p));
  }
  if (c.parts.empty()) root.fail("parts", "expected at least one part");

  auto check_selector = [&](const CaseNode& n, const NodeSelector& s) {
    if (s.kind == NodeSelector::Kind::part && !part_names.count(s.part)) n.fail("part", "unknown part '" + s.part + "'");
  };

  if (root.has("boundary")) {
    for (const auto& bn : root.sequence("boundary")) {
      bn.allow_keys({"at", "part", "box", "fix", "velocity", "curve"});
      BoundarySpec b;
      b.nodes = selector(bn, d);
      check_selector(bn, b.nodes);
      if (bn.has("fix")) b.fix = dof_list(bn, "fix", d);
      if (bn.has("velocity")) b.velocity = point(bn, "velocity", d);
      b.curve = bn.text_or("curve", "");
      check_curve(bn, "curve", b.curve);
      if (b.fix.empty() && !b.velocity) bn.fail_here("give 'fix' (dofs) and/or 'velocity'");
      c.boundaries.push_back(b);
    }
  }
  if (root.has("loads")) {
    for (const auto& ln : root.sequence("loads")) {
      ln.allow_keys({"at", "part", "box", "force", "moment", "curve", "phase"});
      LoadSpec l;
      l.nodes = selector(ln, d);
      check_selector(ln, l.nodes);
      if (!ln.has("force") && !ln.has("moment")) ln.fail_here("give 'force' and/or 'moment'");
      if (ln.has("force")) l.force = point(ln, "force", d);
      if (ln.has("moment")) {
        if (d == 2)
          l.moment = {0, 0, ln.real("moment")};
        else
          l.moment = point(ln, "moment", 3);
      }
      l.curve = ln.text_or("curve", "");
      check_curve(ln, "curve", l.curve);
      const auto ph = ln.choice_or("phase", "always", {"always", "relaxation", "transient"});
      l.phase = ph == "always" ? LoadSpec::Phase::always
                               : (ph == "relaxation" ? LoadSpec::Phase::relaxation : LoadSpec::Phase::transient);
      if (l.phase == LoadSpec::Phase::relaxation && !root.has("relaxation"))
        ln.fail("phase", "'relaxation' needs a 'relaxation' section");
      c.loads.push_back(l);
    }
  }
  if (root.has("lumped_masses")) {
    for (const auto& mn : root.sequence("lumped_masses")) {
      mn.allow_keys({"at", "part", "box", "mass"});
      LumpedMassSpec m;
      m.nodes = selector(mn, d);
      check_selector(mn, m.nodes);
      m.mass = mn.real("mass", Bounds::positive());
      c.lumped_masses.push_back(m);
    }
  }
  if (root.has("initial_velocities")) {
    for (const auto& vn : root.sequence("initial_velocities")) {
      vn.allow_keys({"at", "part", "box", "velocity"});
      InitialVelocitySpec v;
      v.nodes = selector(vn, d);
      check_selector(vn, v.nodes);
      v.velocity = point(vn, "velocity", d);
      c.initial_velocities.push_back(v);
    }
  }
  if (root.has("symmetry")) {
    for (const auto& sn : root.sequence("symmetry")) {
      sn.allow_keys({"plane", "at"});
      SymmetrySpec sy;
      // vertical planes only (gravity is along the last axis)
      const auto ax = d == 2 ? sn.choice("plane", {"x"}) : sn.choice("plane", {"x", "y"});
      sy.axis = ax == "x" ? 0 : 1;
      sy.at = sn.real("at");
      c.symmetry.push_back(sy);
    }
  }
  for (const auto& pn : root.sequence("parts")) {
    if (!pn.has("tie")) continue;
    const auto tn = pn.map("tie");
    check_selector(tn, selector(tn, d));
  }
  if (root.has("springs")) {
    for (const auto& sn : root.sequence("springs")) {
      sn.allow_keys({"from", "to", "stiffness", "damping"});
      SpringSpec s;
      const auto a = sn.map("from");
      a.allow_keys({"at"});
      s.a = selector(a, d);
      if (sn.has("to")) {
        const auto b = sn.map("to");
        b.allow_keys({"at"});
        s.b = selector(b, d);
      }
      s.stiffness = sn.real_or("stiffness", 0.0, Bounds::non_negative());
      s.damping = sn.real_or("damping", 0.0, Bounds::non_negative());
      if (s.stiffness == 0 && s.damping == 0) sn.fail_here("give 'stiffness' and/or 'damping' > 0");
      c.springs.push_back(s);
    }
  }
  if (auto sb = root.optional_map("seabed")) {
    // a flat seabed under the cable parts (mooring lines); `level` along the up axis (y in 2D, z in 3D)
    sb->allow_keys({"level", "friction", "stiffness_ratio", "damping_ratio"});
    c.seabed.enabled = true;
    c.seabed.level = sb->real("level");
    c.seabed.friction = sb->real_or("friction", 0.0, Bounds::non_negative());
    c.seabed.stiffness_ratio = sb->real_or("stiffness_ratio", 0.1, {0.0, 0.5, true, false});
    c.seabed.damping_ratio = sb->real_or("damping_ratio", 0.2, Bounds::closed(0.0, 1.0));
    bool cable = false;
    for (const auto& part : c.parts) cable = cable || part.kind == PartSpec::Kind::cable;
    if (!cable) sb->fail_here("a seabed acts on cable parts, and the case has none");
  }
  std::set<std::string> probe_names;
  if (root.has("probes")) {
    for (const auto& pn : root.sequence("probes")) {
      auto p = probe(pn, d);
      if (!probe_names.insert(p.name).second) pn.fail("name", "duplicate probe name '" + p.name + "'");
      if (p.kind == ProbeSpec::Kind::body) {
        bool ok = false;
        for (const auto& part : c.parts) ok = ok || (part.name == p.body && part.kind == PartSpec::Kind::rigid);
        if (!ok) pn.fail("body", "no rigid part named '" + p.body + "'");
      }
      if (p.kind == ProbeSpec::Kind::cable) {
        bool ok = false;
        for (const auto& part : c.parts) ok = ok || (part.name == p.cable && part.kind == PartSpec::Kind::cable);
        if (!ok) pn.fail("cable", "no cable part named '" + p.cable + "'");
        if (p.quantity == "touchdown" && !c.seabed.enabled)
          pn.fail("quantity", "a touchdown point needs a 'seabed' section");
      }
      c.probes.push_back(p);
    }
  }
  if (root.has("metrics")) {
    for (const auto& mn : root.sequence("metrics")) {
      auto m = metric(mn);
      if (!probe_names.count(m.probe)) mn.fail("probe", "unknown probe '" + m.probe + "'");
      if (m.kind == "relaxed" && !c.relaxation.enabled)
        mn.fail("kind", "'relaxed' needs a 'relaxation' section");
      c.metrics.push_back(m);
    }
  }
  if (root.has("plots")) {
    for (const auto& pn : root.sequence("plots")) {
      pn.allow_keys({"file", "title", "ylabel", "probes", "references"});
      PlotSpec p;
      p.file = pn.text("file");
      if (p.file.size() < 5 || p.file.substr(p.file.size() - 4) != ".png" || p.file.find('/') != std::string::npos)
        pn.fail("file", "expected a file name ending in .png (written in the run's output folder)");
      p.title = pn.text_or("title", "");
      p.ylabel = pn.text_or("ylabel", "");
      const auto list = pn.child("probes");
      if (!list.is_sequence() || list.yaml().size() == 0) pn.fail("probes", "expected a list of probe names");
      for (const auto& q : list.yaml()) {
        const auto name = q.IsScalar() ? q.as<std::string>() : std::string();
        if (!probe_names.count(name)) pn.fail("probes", "unknown probe '" + name + "'");
        p.probes.push_back(name);
      }
      if (pn.has("references"))
        for (const auto& rn : pn.sequence("references")) {
          rn.allow_keys({"file", "label", "style"});
          PlotSpec::Reference r;
          r.series = reference_series(rn, "file");
          r.label = rn.text("label");
          r.style = rn.choice_or("style", "points", {"points", "line", "dashed"});
          p.references.push_back(std::move(r));
        }
      c.plots.push_back(std::move(p));
    }
  }
  if (c.end_time == 0 && !c.relaxation.enabled) t.fail("end", "must be > 0 unless the case relaxes");
  return c;
}

}  // namespace

CaseSpec load_case(const std::string& path) { return parse(CaseNode::load_file(path)); }
CaseSpec load_structure_case(const std::string& path) {
  const CaseNode root = CaseNode::load_file(path);
  const CaseNode structure = root.map("structure");
  // The keys the fluid and the structure share are written once, at the top of a coupled case; the
  // structure takes them from there, and a repeated one must agree (an error naming both lines).
  structure.inherit("dimension", root, "dimension");
  if (root.has("gravity"))
    structure.inherit("gravity", root, "gravity");
  else if (auto fluid = root.optional_map("fluid"))
    structure.inherit("gravity", *fluid, "gravity");
  if (auto time = root.optional_map("time")) {
    const CaseNode own = structure.map_or_empty("time");
    own.inherit("end", *time, "end");
    own.inherit("output_interval", *time, "output_interval");
  }
  return parse(structure, /*embedded=*/true);
}
CaseSpec load_case_string(const std::string& text, const std::string& file) {
  return parse(CaseNode::load_string(text, file));
}

}  // namespace wavestrike::fe
