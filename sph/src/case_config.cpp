#include "wavestrike/sph/case_config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <set>

#include "wavestrike/common/run_output.hpp"

namespace wavestrike::sph {

using common::Bounds;
using common::CaseNode;

namespace {

std::array<Real, 3> vec3(const CaseNode& n, const std::string& key, int dim, Bounds b = Bounds::any()) {
  const auto v = n.reals(key, static_cast<std::size_t>(dim), b);
  std::array<Real, 3> out{0, 0, 0};
  for (int d = 0; d < dim; ++d) out[d] = v[d];
  return out;
}

int parse_axis(const CaseNode& n, const std::string& key) {
  const std::string a = n.choice_or(key, "z", {"x", "y", "z"});
  return a == "x" ? 0 : (a == "y" ? 1 : 2);
}

Shape parse_shape(const CaseNode& item, int dim, std::initializer_list<const char*> extra_keys);

/// A tank wall must be as deep as the kernel's support 2h, or a particle at the wall sums over a truncated
/// kernel there (the wall pressure and the wall's share of the density sums come out short). Not given: the
/// fewest layers that reach 2h (3 at least, the value the 2D validation cases were run with). Given and
/// too thin: a warning, kept because a thin wall is a legitimate choice for a cheap test.
void resolve_tank_layers(Shape& s, SphCase& c, const std::string& where) {
  for (Shape& part : s.parts) resolve_tank_layers(part, c, where);
  if (s.kind != Shape::Kind::tank) return;
  if (s.layers == 0) {
    s.layers = c.default_wall_layers();
  } else if (s.layers < c.support_layers()) {
    c.warnings.push_back(fmt::format("{}: tank layers {} make the wall {} dp deep, less than the kernel support "
                                     "2h = {:g} dp: particles at the wall see a truncated kernel",
                                     where, s.layers, s.layers, 2 * c.h_over_dp));
  }
}

std::vector<Shape> parse_shape_list(const CaseNode& parent, const std::string& key, int dim) {
  std::vector<Shape> out;
  for (const CaseNode& it : parent.sequence(key)) out.push_back(parse_shape(it, dim, {}));
  if (out.empty()) parent.fail(key, "expected at least one shape");
  return out;
}

// One list item: a mapping with exactly one shape key (box, circle, sphere, cylinder, tank, union,
// difference) plus the caller's extra keys (e.g. motion).
Shape parse_shape(const CaseNode& item, int dim, std::initializer_list<const char*> extra_keys) {
  if (!item.is_map()) item.fail_here("expected a shape: one of box, circle, sphere, cylinder, tank, polygon, union, difference");
  std::vector<std::string> allowed{"box", "circle", "sphere", "cylinder", "tank", "polygon", "union", "difference"};
  for (const char* k : extra_keys) allowed.emplace_back(k);
  item.allow_keys(allowed);
  int found = 0;
  for (const char* k : {"box", "circle", "sphere", "cylinder", "tank", "polygon", "union", "difference"}) found += item.has(k);
  if (found != 1)
    item.fail_here("each shape item needs exactly one of: box, circle, sphere, cylinder, tank, polygon, union, difference");
  Shape s;
  if (item.has("box") || item.has("tank")) {
    const bool tank = item.has("tank");
    const CaseNode b = item.map(tank ? "tank" : "box");
    if (tank)
      b.allow_keys({"min", "max", "layers", "open_top"});
    else
      b.allow_keys({"min", "max"});
    s.kind = tank ? Shape::Kind::tank : Shape::Kind::box;
    s.min = vec3(b, "min", dim);
    s.max = vec3(b, "max", dim);
    for (int d = 0; d < dim; ++d)
      if (!(s.max[d] > s.min[d])) b.fail("max", "every component of max must exceed the one of min");
    if (tank) {
      // 0: not given; resolve_tank_layers() makes the wall as deep as the kernel's support once h is known.
      s.layers = b.has("layers") ? static_cast<int>(b.integer("layers", Bounds::closed(1, 10))) : 0;
      s.open_top = b.boolean_or("open_top", true);
    }
  } else if (item.has("circle") || item.has("sphere")) {
    const std::string key = item.has("circle") ? "circle" : "sphere";
    if (key == "circle" && dim != 2) item.fail(key, "'circle' is a 2D shape; use 'sphere' or 'cylinder' in 3D");
    if (key == "sphere" && dim != 3) item.fail(key, "'sphere' is a 3D shape; use 'circle' in 2D");
    const CaseNode c = item.map(key);
    c.allow_keys({"center", "radius"});
    s.kind = Shape::Kind::sphere;
    s.center = vec3(c, "center", dim);
    s.radius = c.real("radius", Bounds::positive());
  } else if (item.has("polygon")) {
    if (dim != 2) item.fail("polygon", "'polygon' is a 2D shape");
    const CaseNode p = item.map("polygon");
    p.allow_keys({"points"});
    s.kind = Shape::Kind::polygon;
    for (const CaseNode& pt : p.sequence("points")) {
      if (!pt.is_sequence() || pt.yaml().size() != 2) pt.fail_here("expected a point [x, y]");
      std::array<Real, 2> v{};
      for (int d = 0; d < 2; ++d) {
        try {
          v[d] = pt.yaml()[d].as<double>();
        } catch (const std::exception&) {
          pt.fail_here("expected a number in the point");
        }
        if (!std::isfinite(v[d])) pt.fail_here("the point has a non-finite coordinate");
      }
      s.vertices.push_back(v);
    }
    if (s.vertices.size() < 3) p.fail("points", "a polygon needs at least 3 points");
  } else if (item.has("cylinder")) {
    const CaseNode c = item.map("cylinder");
    s.kind = Shape::Kind::cylinder;
    if (dim == 2) {
      c.allow_keys({"center", "radius"});
    } else {
      c.allow_keys({"center", "radius", "axis", "length"});
      s.axis = parse_axis(c, "axis");
      s.length = c.real("length", Bounds::positive());
    }
    s.center = vec3(c, "center", dim);
    s.radius = c.real("radius", Bounds::positive());
  } else {
    const bool uni = item.has("union");
    s.kind = uni ? Shape::Kind::union_of : Shape::Kind::difference;
    s.parts = parse_shape_list(item, uni ? "union" : "difference", dim);
    if (!uni && s.parts.size() < 2) item.fail("difference", "expected at least two shapes (the first minus the rest)");
  }
  return s;
}

// A piston wave maker: `wave: regular` (height, period, order 1 or 2) or `wave: focused` (crest_amplitude,
// f_min, f_max, components, x_focus, t_focus); `depth` the still-water depth at the paddle; `ramp` [s]
// (default two periods of the wave, or of the group's middle frequency); `direction` the paddle's axis.
PistonWave parse_piston_wave(const CaseNode& m, int dim, Real g) {
  const std::string kind = m.choice("wave", {"regular", "focused"});
  const Real depth = m.real("depth", Bounds::positive());
  PistonWave w;
  try {
    if (kind == "regular") {
      m.allow_keys({"type", "wave", "depth", "height", "period", "order", "ramp", "direction", "start"});
      const Real period = m.real("period", Bounds::positive());
      const int order = static_cast<int>(m.integer_or("order", 1, Bounds::closed(1, 2)));
      w = regular_piston_wave(m.real("height", Bounds::positive()), period, depth, g, order,
                              m.real_or("ramp", 2 * period, Bounds::non_negative()));
    } else {
      m.allow_keys({"type", "wave", "depth", "crest_amplitude", "f_min", "f_max", "components", "x_focus",
                    "t_focus", "ramp", "direction", "start"});
      const Real f_min = m.real("f_min", Bounds::positive());
      const Real f_max = m.real("f_max", Bounds::positive());
      if (f_max < f_min) m.fail("f_max", "must not be below f_min");
      w = focused_piston_group(m.real("crest_amplitude", Bounds::positive()), f_min, f_max,
                               static_cast<int>(m.integer_or("components", 20, Bounds::closed(1, 1000))),
                               m.real("x_focus", Bounds::non_negative()), m.real("t_focus", Bounds::positive()),
                               depth, g, m.real_or("ramp", 4 / (f_min + f_max), Bounds::non_negative()));
    }
  } catch (const std::invalid_argument& e) {
    m.fail(kind == "regular" ? "order" : "wave", e.what());
  }
  std::array<Real, 3> dir{1, 0, 0};
  if (m.has("direction")) dir = vec3(m, "direction", dim);
  const Real n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  if (!(n > 0)) m.fail("direction", "must not be the zero vector");
  for (auto& d : dir) d /= n;
  w.direction = dir;
  return w;
}

WallMotion parse_motion(const CaseNode& m, const std::string& name, int dim, Real g) {
  WallMotion w;
  w.name = name;
  const std::string type = m.choice("type", {"fixed", "linear", "sinusoidal", "piston_wave"});
  if (type == "linear") {
    m.allow_keys({"type", "velocity", "start"});
    w.type = WallMotion::Type::linear;
    w.velocity = vec3(m, "velocity", dim);
  } else if (type == "sinusoidal") {
    m.allow_keys({"type", "amplitude", "period", "phase", "start"});
    w.type = WallMotion::Type::sinusoidal;
    w.amplitude = vec3(m, "amplitude", dim);
    w.period = m.real("period", Bounds::positive());
    w.phase = m.real_or("phase", 0.0) * std::numbers::pi / 180.0;  // degrees in the case file
  } else if (type == "piston_wave") {
    if (!(g > 0)) m.fail("type", "a piston wave maker needs gravity (fluid.gravity)");
    w.type = WallMotion::Type::piston_wave;
    w.wave = parse_piston_wave(m, dim, g);
  } else {
    m.allow_keys({"type"});
  }
  w.start = m.real_or("start", 0.0, Bounds::non_negative());
  w.wave.start = w.start;
  return w;
}

std::string parse_component(const CaseNode& n, int dim) {
  const std::string comp = n.choice_or("component", "magnitude", {"x", "y", "z", "magnitude"});
  if (comp == "z" && dim == 2) n.fail("component", "'z' is not a component in 2D (y points up)");
  return comp;
}

ProbeSpec parse_probe(const CaseNode& n, const SphCase& c) {
  const int dim = c.dim;
  if (!n.is_map()) n.fail_here("expected a probe: {name, type, ...}");
  ProbeSpec p;
  p.name = n.text("name");
  if (p.name.empty() || p.name == "t" || p.name.find_first_of(" ,[]\"") != std::string::npos)
    n.fail("name", "a probe name is a non-empty word without spaces, commas or brackets, and not 't'");
  const std::string type = n.choice("type", {"pressure", "wave_gauge", "velocity", "force"});
  std::vector<std::string> keys{"name", "type", "interval", "every_step"};
  if (type == "pressure") {
    p.type = ProbeSpec::Type::pressure;
    keys.insert(keys.end(), {"position", "sensor"});
  } else if (type == "velocity") {
    p.type = ProbeSpec::Type::velocity;
    keys.insert(keys.end(), {"position", "component"});
  } else if (type == "wave_gauge") {
    p.type = ProbeSpec::Type::wave_gauge;
    keys.insert(keys.end(), {"position", "z_min", "z_max", "still_water_level"});
  } else {
    p.type = ProbeSpec::Type::force;
    keys.insert(keys.end(), {"wall", "component"});
  }
  n.allow_keys(keys);
  if (p.type == ProbeSpec::Type::pressure || p.type == ProbeSpec::Type::velocity) p.position = vec3(n, "position", dim);
  if (p.type == ProbeSpec::Type::velocity || p.type == ProbeSpec::Type::force) p.component = parse_component(n, dim);
  if (p.type == ProbeSpec::Type::pressure) {
    if (auto sn = n.optional_map("sensor")) {
      sn->allow_keys({"diameter", "normal"});
      p.sensor_diameter = sn->real("diameter", Bounds::positive());
      p.normal = vec3(*sn, "normal", dim);
      Real len = 0;
      for (int d = 0; d < dim; ++d) len += p.normal[d] * p.normal[d];
      if (!(len > 0)) sn->fail("normal", "the sensor normal must not be zero");
      for (int d = 0; d < dim; ++d) p.normal[d] /= std::sqrt(len);
    }
  }
  if (p.type == ProbeSpec::Type::wave_gauge) {
    // The vertical line at x (2D) or (x, y) (3D).
    const auto v = n.reals("position", static_cast<std::size_t>(dim - 1));
    for (int d = 0; d < dim - 1; ++d) p.position[d] = v[d];
    if (n.has("z_min")) p.z_min = n.real("z_min");
    if (n.has("z_max")) p.z_max = n.real("z_max");
    if (p.z_min && p.z_max && !(*p.z_max > *p.z_min)) n.fail("z_max", "must exceed z_min");
    p.still_water_level = n.real_or("still_water_level", 0.0);
  }
  if (p.type == ProbeSpec::Type::force) {
    const std::string wall = n.text("wall");
    std::string names;
    for (std::size_t k = 0; k < c.walls.size(); ++k) {
      if (c.walls[k].name == wall) p.wall = static_cast<int>(k);
      if (!c.walls[k].name.empty()) names += (names.empty() ? "" : ", ") + c.walls[k].name;
    }
    if (p.wall < 0)
      n.fail("wall", "no wall shape named '" + wall + "' (named walls: " + (names.empty() ? "none; give a wall `name:`" : names) + ")");
  }
  if (n.has("interval") && n.has("every_step")) n.fail("every_step", "give 'interval' or 'every_step', not both");
  p.every_step = n.boolean_or("every_step", false);
  p.interval = n.real_or("interval", c.output_interval, Bounds::non_negative());
  if (p.interval == 0) p.every_step = true;
  if (p.interval > c.t_end) n.fail("interval", "must not exceed time.end");
  return p;
}

ProbeMetricSpec parse_probe_metric(const CaseNode& n, const SphCase& c) {
  if (!n.is_map()) n.fail_here("expected a metric: {name, probe, kind, ...}");
  n.allow_keys({"name", "probe", "kind", "time_scale", "value_scale", "window", "threshold", "peak_window", "smoothing",
                "reference_data", "error", "reference", "tolerance", "relative_tolerance", "unit", "note"});
  ProbeMetricSpec m;
  m.name = n.text("name");
  m.probe = n.text("probe");
  for (std::size_t k = 0; k < c.probes.size(); ++k)
    if (c.probes[k].name == m.probe) m.probe_index = static_cast<int>(k);
  if (m.probe_index < 0) n.fail("probe", "unknown probe '" + m.probe + "' (defined under probes:)");
  m.kind = n.choice("kind", {"final", "max", "min", "mean", "first_peak", "arrival_time", "rms_error"});
  m.time_scale = n.real_or("time_scale", 1.0, Bounds::positive());
  m.value_scale = n.real_or("value_scale", 1.0, Bounds::positive());
  if (n.has("window")) {
    const auto w = n.reals("window", 2);
    if (!(w[1] > w[0])) n.fail("window", "expected [start, end] with end > start");
    m.window_start = w[0];
    m.window_end = w[1];
  }
  const bool needs_threshold = m.kind == "first_peak" || m.kind == "arrival_time";
  if (needs_threshold) m.threshold = n.real("threshold");
  else if (n.has("threshold")) n.fail("threshold", "only 'first_peak' and 'arrival_time' take a threshold");
  if (n.has("peak_window") && m.kind != "first_peak") n.fail("peak_window", "only 'first_peak' takes a peak_window");
  m.peak_window = n.real_or("peak_window", 0.0, Bounds::non_negative());
  m.smoothing = n.real_or("smoothing", 0.0, Bounds::non_negative());
  if (auto r = n.optional_map("reference_data")) {
    r->allow_keys({"file", "time", "value"});
    ReferenceSeries ref;
    ref.file = r->resolve_path(r->text("file"));
    if (!std::filesystem::exists(ref.file)) r->fail("file", "file not found: " + ref.file);
    ref.time_column = r->text("time");
    ref.value_column = r->text("value");
    common::CsvTable table;
    try {
      table = common::CsvTable::read(ref.file);
    } catch (const std::exception& e) {
      r->fail("file", e.what());
    }
    std::vector<double> t;
    try {
      t = table.column(ref.time_column);
    } catch (const std::exception& e) {
      r->fail("time", e.what());
    }
    try {
      (void)table.column(ref.value_column);
    } catch (const std::exception& e) {
      r->fail("value", e.what());
    }
    if (t.size() < 2) r->fail("file", "needs at least two rows");
    for (std::size_t k = 1; k < t.size(); ++k)
      if (!(t[k] > t[k - 1])) r->fail("time", "the time column of " + ref.file + " must increase strictly");
    m.reference_data = ref;
    m.error = n.choice_or("error", "absolute", {"absolute", "relative"});
    if (n.has("reference")) n.fail("reference", "a metric with reference_data compares against it (its reference is 0)");
    if (n.has("relative_tolerance")) n.fail("relative_tolerance", "with reference_data give 'tolerance' (of the error)");
    m.reference = 0.0;
  } else {
    if (m.kind == "rms_error") n.fail("kind", "'rms_error' needs 'reference_data'");
    if (n.has("error")) n.fail("error", "'error' needs 'reference_data'");
    if (n.has("reference")) m.reference = n.real("reference");
  }
  if (n.has("tolerance")) m.tolerance = n.real("tolerance", Bounds::non_negative());
  if (n.has("relative_tolerance")) m.relative_tolerance = n.real("relative_tolerance", Bounds::non_negative());
  if (m.tolerance && m.relative_tolerance) n.fail("relative_tolerance", "give 'tolerance' or 'relative_tolerance'");
  if ((m.tolerance || m.relative_tolerance) && !m.reference) n.fail("tolerance", "a tolerance needs a 'reference'");
  m.unit = n.text_or("unit", "");
  m.note = n.text_or("note", "");
  return m;
}

}  // namespace

std::array<Real, 3> WallMotion::displacement(Real t) const {
  const Real s = t - start;
  std::array<Real, 3> d{0, 0, 0};
  if (s <= 0) return d;
  if (type == Type::piston_wave)
    for (int k = 0; k < 3; ++k) d[k] = wave.stroke(t) * wave.direction[k];
  if (type == Type::linear)
    for (int k = 0; k < 3; ++k) d[k] = velocity[k] * s;
  if (type == Type::sinusoidal) {
    const Real w = 2 * std::numbers::pi / period;
    for (int k = 0; k < 3; ++k) d[k] = amplitude[k] * (std::sin(w * s + phase) - std::sin(phase));
  }
  return d;
}

std::array<Real, 3> WallMotion::velocity_at(Real t) const {
  const Real s = t - start;
  std::array<Real, 3> v{0, 0, 0};
  if (s <= 0) return v;
  if (type == Type::linear) v = velocity;
  if (type == Type::piston_wave)
    for (int k = 0; k < 3; ++k) v[k] = wave.stroke_rate(t) * wave.direction[k];
  if (type == Type::sinusoidal) {
    const Real w = 2 * std::numbers::pi / period;
    for (int k = 0; k < 3; ++k) v[k] = amplitude[k] * w * std::cos(w * s + phase);
  }
  return v;
}

std::array<Real, 3> WallMotion::acceleration_at(Real t) const {
  const Real s = t - start;
  std::array<Real, 3> a{0, 0, 0};
  if (s > 0 && type == Type::piston_wave)
    for (int k = 0; k < 3; ++k) a[k] = wave.stroke_accel(t) * wave.direction[k];
  if (s <= 0 || type != Type::sinusoidal) return a;
  const Real w = 2 * std::numbers::pi / period;
  for (int k = 0; k < 3; ++k) a[k] = -amplitude[k] * w * w * std::sin(w * s + phase);
  return a;
}

Real SphCase::gravity_magnitude() const {
  return std::sqrt(gravity[0] * gravity[0] + gravity[1] * gravity[1] + gravity[2] * gravity[2]);
}

const std::vector<std::string>& foreign_top_level_keys() {
  static const std::vector<std::string> keys{"structure", "coupling"};
  return keys;
}

namespace {
/// `geometry.symmetry_planes`: the mirror walls (mirror.hpp). Each plane's normal is a horizontal axis, one
/// plane per axis (two parallel mirrors would make the scene periodic), and every fluid and wall shape lies
/// on one side of it, the same for all: that side is the case's half.
void parse_symmetry_planes(const CaseNode& geo, SphCase& c) {
  const int dim = c.dim;
  for (const CaseNode& s : geo.sequence("symmetry_planes")) {
    s.allow_keys({"axis", "at"});
    SymmetryPlane plane;
    const std::string axis = dim == 3 ? s.choice("axis", {"x", "y"}) : s.choice("axis", {"x"});
    plane.axis = axis == "x" ? 0 : 1;
    plane.at = s.real("at");
    for (const auto& other : c.symmetry_planes)
      if (other.axis == plane.axis)
        s.fail("axis", "a second symmetry plane normal to " + axis +
                           ": one mirror per axis (two parallel mirrors would make the scene periodic)");
    // Which side the scene is on, from its shapes' bounds (a shape may touch the plane, not cross it).
    const Real tol = 0.25 * c.dp;
    int side = 0;
    auto check = [&](const Shape& shape, const std::string& what) {
      std::array<Real, 3> lo{}, hi{};
      shape.bounds(lo, hi, dim, c.dp);
      const bool above = hi[plane.axis] > plane.at + tol, below = lo[plane.axis] < plane.at - tol;
      if (above && below)
        s.fail("at", fmt::format("{} crosses the symmetry plane {} = {:g} (it spans {:g} to {:g}): model one side only, "
                                 "the mirror supplies the other",
                                 what, axis, plane.at, lo[plane.axis], hi[plane.axis]));
      const int sd = above ? 1 : (below ? -1 : 0);
      if (sd != 0 && side != 0 && sd != side)
        s.fail("at", fmt::format("{} lies on the other side of the symmetry plane {} = {:g} than the fluid", what, axis,
                                 plane.at));
      if (side == 0) side = sd;
    };
    for (std::size_t k = 0; k < c.fluid.size(); ++k) check(c.fluid[k], fmt::format("geometry.fluid[{}]", k));
    for (std::size_t k = 0; k < c.walls.size(); ++k) check(c.walls[k].shape, fmt::format("geometry.walls[{}]", k));
    plane.side = side >= 0 ? 1 : -1;
    c.symmetry_planes.push_back(plane);
  }
}
}  // namespace

SphCase load_sph_case(const std::string& path) { return parse_sph_case(CaseNode::load_file(path)); }

SphCase parse_sph_case(const CaseNode& root) {
  std::vector<std::string> top{"name",  "dimension", "gravity", "time",   "fluid",  "numerics",
                               "geometry", "motions", "relaxation", "checks", "analysis", "contact",
                               "interface", "probes", "metrics", "damping_zones"};
  for (const auto& k : foreign_top_level_keys()) top.push_back(k);
  root.allow_keys(top);

  SphCase c;
  c.file = root.file();
  c.name = root.text("name");
  c.dim = static_cast<int>(root.integer("dimension", Bounds::closed(2, 3)));
  const int dim = c.dim;

  const CaseNode time = root.map("time");
  time.allow_keys({"end", "output_interval", "fields_interval", "restart_interval"});
  c.t_end = time.real("end", Bounds::positive());
  c.output_interval = time.real("output_interval", Bounds::positive());
  c.fields_interval = time.real_or("fields_interval", c.t_end / 10, Bounds::positive());
  c.restart_interval = time.real_or("restart_interval", c.t_end / 4, Bounds::positive());
  if (c.output_interval > c.t_end) time.fail("output_interval", "must not exceed time.end");

  const CaseNode fluid = root.map("fluid");
  fluid.allow_keys({"density", "sound_speed", "gamma", "gravity", "artificial_viscosity", "density_diffusion"});
  c.rho0 = fluid.real("density", Bounds::positive());
  c.c0 = fluid.real("sound_speed", Bounds::positive());
  c.gamma = fluid.real_or("gamma", 7.0, {1.0, 20.0, true, false});
  fluid.inherit("gravity", root, "gravity");  // a coupled case writes gravity once, at the top
  c.gravity = vec3(fluid, "gravity", dim);
  c.alpha = fluid.real_or("artificial_viscosity", 0.02, Bounds::closed(0, 2));
  c.delta = fluid.real_or("density_diffusion", 0.1, Bounds::closed(0, 1));

  const CaseNode num = root.map("numerics");
  num.allow_keys({"kernel", "particle_spacing", "h_over_dp", "cfl", "wall_viscosity"});
  const std::string k = num.choice_or("kernel", "cubic_spline", {"cubic_spline", "wendland_c2"});
  c.kernel = k == "wendland_c2" ? KernelType::wendland_c2 : KernelType::cubic_spline;
  c.dp = num.real("particle_spacing", Bounds::positive());
  c.h_over_dp = num.real_or("h_over_dp", 1.3, Bounds::closed(1.0, 2.5));
  // Stability limit of the time step dt = cfl min(h / (c0 + |v|max), sqrt(h / |a|max)) (Solver::stable_time_step).
  // Monaghan (1992, ARA&A 30, sec. 10) bounds the force criterion at 0.25 sqrt(h/|f|) and the Courant one at
  // 0.4 h/(c + ...); one cfl scales both here, so 0.25 is where both hold. Measured with this scheme (two-step
  // Verlet, delta-SPH, h = 1.3 dp): cases/dambreak_2d (a/40) runs at 0.25 and goes unstable at 0.27 and 0.3
  // (density out of band within 0.013 s; coupler/README.md "Sweeps" has the grid).
  c.cfl = num.real_or("cfl", 0.2, Bounds::positive());
  if (c.cfl > kCflStabilityLimit)
    num.fail("cfl", fmt::format("{:g} is above the stability limit {:g} of the time step (dt = cfl min(h/(c0+|v|), "
                                "sqrt(h/|a|)); Monaghan 1992's force criterion is 0.25 sqrt(h/|a|); the dam break "
                                "goes unstable at 0.27)",
                                c.cfl, kCflStabilityLimit));
  c.wall_viscosity = num.real_or("wall_viscosity", 1.0, Bounds::closed(0, 1));

  // Motions first, so that walls can refer to them by name.
  c.motions.push_back(WallMotion{});
  c.motions[0].name = "fixed";
  if (auto m = root.optional_map("motions")) {
    for (const auto& kv : m->yaml()) {
      const std::string name = kv.first.as<std::string>();
      if (name == "fixed") m->fail(name, "'fixed' is reserved for walls that do not move");
      c.motions.push_back(parse_motion(m->map(name), name, dim, c.gravity_magnitude()));
    }
  }

  if (root.has("damping_zones")) {
    for (const CaseNode& z : root.sequence("damping_zones")) {
      z.allow_keys({"from", "to", "strength"});
      DampingZone dz;
      dz.from = vec3(z, "from", dim);
      dz.to = vec3(z, "to", dim);
      Real len2 = 0;
      for (int q = 0; q < 3; ++q) len2 += (dz.to[q] - dz.from[q]) * (dz.to[q] - dz.from[q]);
      if (!(len2 > 0)) z.fail("to", "must differ from `from` (the zone runs from `from` to `to`)");
      dz.strength = z.real_or("strength", 10.0, Bounds::positive());
      c.damping_zones.push_back(dz);
    }
  }

  const CaseNode geo = root.map("geometry");
  geo.allow_keys({"domain", "fluid", "walls", "symmetry_planes"});
  if (auto d = geo.optional_map("domain")) {
    d->allow_keys({"min", "max"});
    c.domain_min = vec3(*d, "min", dim);
    c.domain_max = vec3(*d, "max", dim);
    for (int q = 0; q < dim; ++q)
      if (!(c.domain_max[q] > c.domain_min[q])) d->fail("max", "every component of max must exceed the one of min");
    c.domain_given = true;
  }
  c.fluid = parse_shape_list(geo, "fluid", dim);
  for (Shape& f : c.fluid) resolve_tank_layers(f, c, fmt::format("{}:{}: geometry.fluid", geo.file(), geo.line()));
  if (geo.has("walls")) {
    for (const CaseNode& w : geo.sequence("walls")) {
      WallRegion r;
      r.shape = parse_shape(w, dim, {"motion", "name"});
      resolve_tank_layers(r.shape, c, fmt::format("{}:{}: {}", w.file(), w.line(), w.path()));
      if (w.has("name")) {
        r.name = w.text("name");
        if (r.name.empty()) w.fail("name", "must not be empty");
        for (const auto& other : c.walls)
          if (other.name == r.name) w.fail("name", "duplicate wall name '" + r.name + "'");
      }
      if (w.has("motion")) {
        const std::string name = w.text("motion");
        int idx = -1;
        for (std::size_t q = 0; q < c.motions.size(); ++q)
          if (c.motions[q].name == name) idx = static_cast<int>(q);
        if (idx < 0) {
          std::string names;
          for (const auto& mm : c.motions) names += (names.empty() ? "" : ", ") + mm.name;
          w.fail("motion", "unknown motion '" + name + "' (defined under motions: " + names + ")");
        }
        r.motion = idx;
      }
      c.walls.push_back(r);
    }
  }

  if (geo.has("symmetry_planes")) parse_symmetry_planes(geo, c);

  if (auto r = root.optional_map("relaxation")) {
    r->allow_keys({"max_time", "damping", "kinetic_energy_tolerance"});
    c.relaxation.enabled = true;
    c.relaxation.max_time = r->real_or("max_time", 1.0, Bounds::positive());
    c.relaxation.damping = r->real_or("damping", 10.0, Bounds::positive());
    c.relaxation.kinetic_energy_tolerance = r->real_or("kinetic_energy_tolerance", 1e-6, Bounds::positive());
  }
  if (auto ch = root.optional_map("checks")) {
    ch->allow_keys({"density_band", "min_dt_ratio", "structure_crossing"});
    c.checks.density_band = ch->real_or("density_band", 0.15, {0.0, 1.0, true, true});
    c.checks.min_dt_ratio = ch->real_or("min_dt_ratio", 1e-3, {0.0, 1.0, true, true});
    c.checks.structure_crossing_fatal = ch->choice_or("structure_crossing", "count", {"count", "fatal"}) == "fatal";
  }
  if (auto an = root.optional_map("analysis")) {
    an->allow_keys({"hydrostatic", "surge_front"});
    if (auto h = an->optional_map("hydrostatic")) {
      h->allow_keys({"l2_tolerance", "max_tolerance", "drift_tolerance_dp", "average_from", "probe_l2_tolerance"});
      c.hydrostatic.enabled = true;
      c.hydrostatic.l2_tolerance = h->real_or("l2_tolerance", 0.01, Bounds::positive());
      c.hydrostatic.max_tolerance = h->real_or("max_tolerance", 0.02, Bounds::positive());
      c.hydrostatic.drift_tolerance_dp = h->real_or("drift_tolerance_dp", 0.5, Bounds::positive());
      c.hydrostatic.probe_l2_tolerance = h->real_or("probe_l2_tolerance", 0.01, Bounds::positive());
      c.hydrostatic.average_from = h->real_or("average_from", 0.8 * c.t_end, Bounds::non_negative());
      if (c.hydrostatic.average_from > c.t_end) h->fail("average_from", "must not exceed time.end");
    }
    if (auto s = an->optional_map("surge_front")) {
      s->allow_keys({"column_width", "back_wall", "reference", "t_max", "error_low", "error_high",
                     "rms_tolerance", "z_at_t2_low", "z_at_t2_high"});
      auto& f = c.surge_front;
      f.enabled = true;
      f.column_width = s->real("column_width", Bounds::positive());
      f.back_wall = s->real_or("back_wall", 0.0);
      f.reference = s->resolve_path(s->text("reference"));
      if (!std::filesystem::exists(f.reference)) s->fail("reference", "file not found: " + f.reference);
      f.t_max = s->real_or("t_max", 2.5, Bounds::positive());
      f.error_low = s->real_or("error_low", -0.10);
      f.error_high = s->real_or("error_high", 0.45);
      f.rms_tolerance = s->real_or("rms_tolerance", 0.30, Bounds::positive());
      f.z_at_t2_low = s->real_or("z_at_t2_low", 2.45);
      f.z_at_t2_high = s->real_or("z_at_t2_high", 2.70);
    }
  }

  if (root.has("probes")) {
    std::set<std::string> names;
    for (const CaseNode& pn : root.sequence("probes")) {
      c.probes.push_back(parse_probe(pn, c));
      if (!names.insert(c.probes.back().name).second) pn.fail("name", "duplicate probe name '" + c.probes.back().name + "'");
    }
  }
  if (root.has("metrics")) {
    std::set<std::string> names;
    for (const CaseNode& mn : root.sequence("metrics")) {
      c.probe_metrics.push_back(parse_probe_metric(mn, c));
      if (!names.insert(c.probe_metrics.back().name).second)
        mn.fail("name", "duplicate metric name '" + c.probe_metrics.back().name + "'");
    }
  }

  c.contact = parse_contact(root, c.dp);
  c.coupled = root.has("structure");
  // The contact potential stays the default (the paper's model); the contact section is still read, for
  // the FE's node volumes and so that a copy of a case differing only in this key runs.
  c.interface_model = root.choice_or("interface", "contact_potential", {"contact_potential", "boundary_particles"}) ==
                              "boundary_particles"
                          ? InterfaceModel::boundary_particles
                          : InterfaceModel::contact_potential;
  if (c.interface_model == InterfaceModel::boundary_particles && dim != 2)
    root.fail("interface", "boundary_particles is built for 2D closed bodies only; a 3D case uses contact_potential");
  if (c.interface_model == InterfaceModel::boundary_particles && !c.symmetry_planes.empty())
    root.fail("interface", "boundary_particles do not take part in the mirror of geometry.symmetry_planes; use "
                           "contact_potential (its nodes are mirrored) or model the whole scene");
  if (c.interface_model == InterfaceModel::boundary_particles && !c.coupled)
    root.fail("interface", "boundary_particles needs a coupled structure (a structure: section)");
  if (c.coupled && !c.contact.enabled)
    root.fail("contact", "a case with a structure needs a contact section (stiffness, exponent, dp_avg)");
  if (c.contact.enabled && c.contact.dp_avg >= 2 * c.h())
    root.map("contact").fail("dp_avg", "must be below the kernel support 2h = " + std::to_string(2 * c.h()) + " m");
  if (c.contact.enabled && c.contact.stiffness_from_gap()) {
    if (c.contact.gap * c.dp >= 2 * c.h())
      root.map("contact").fail("gap", "must be below the kernel support 2h / dp = " + std::to_string(2 * c.h() / c.dp));
    c.contact.stiffness = contact_stiffness_for_gap(c.kernel, c.dim, c.h(), c.dp, c.contact);
  }
  if (c.contact.enabled) {
    // A layer too soft for the pressure lets particles through the structure (contact_layer_capacity).
    const ContactCapacity cap = contact_layer_capacity(c.kernel, c.dim, c.h(), c.dp, c.contact);
    c.contact_capacity = cap;
    c.contact.guard_distance = c.contact.scale_with_pressure ? cap.peak_distance : 0;
    if (c.contact.scale_with_pressure && !(c.contact.pressure_filter > 0)) c.contact.pressure_filter = 100 * c.h() / c.c0;
    if (c.contact.stiffness_from_gap() && c.contact.gap * c.dp <= cap.peak_distance)
      root.map("contact").fail(
          "gap", fmt::format("{:g} dp is not beyond the peak of the contact force at {:.3g} dp (exponent {:g}, h = {:g} "
                             "dp): a particle pushed closer than the gap feels less force and passes through the "
                             "structure; give a gap above {:.3g}",
                             c.contact.gap, cap.peak_distance / c.dp, c.contact.exponent, c.h_over_dp,
                             cap.peak_distance / c.dp));
    Real lo = std::numeric_limits<Real>::max(), hi = std::numeric_limits<Real>::lowest();
    for (const Shape& s : c.fluid) {
      std::array<Real, 3> a, b;
      s.bounds(a, b, dim, c.dp);
      lo = std::min(lo, a[dim - 1]);
      hi = std::max(hi, b[dim - 1]);
    }
    const Real p_bottom = c.rho0 * c.gravity_magnitude() * std::max<Real>(0, hi - lo);
    if (p_bottom > cap.max_pressure && !c.contact.scale_with_pressure)  // scaled: the capacity grows with p
      c.warnings.push_back(fmt::format(
          "contact: the layer holds at most {:.4g} Pa (the peak of the contact force, at {:.3g} dp), less than the "
          "hydrostatic pressure rho0 g H = {:.4g} Pa at the bottom of the water: particles pass through any part of "
          "the structure deeper than {:.3g} m below the surface (raise contact.design_pressure or the exponent, or "
          "widen contact.gap)",
          cap.max_pressure, cap.peak_distance / c.dp, p_bottom, cap.max_pressure / (c.rho0 * c.gravity_magnitude())));
  }

  // Consistency checks that need several keys.
  const Real g = c.gravity_magnitude();
  if (c.dp * 4 > c.t_end * c.c0 * 1e6) root.fail("numerics", "particle_spacing is implausibly large");
  if (g > 0) {
    // A weakly compressible fluid needs c0 well above the flow speeds; sqrt(2 g H) bounds a free fall.
    std::array<Real, 3> lo, hi;
    Real height = 0;
    for (const Shape& s : c.fluid) {
      s.bounds(lo, hi, dim, c.dp);
      height = std::max(height, hi[dim - 1] - lo[dim - 1]);
    }
    const Real v_max = std::sqrt(2 * g * height);
    if (c.c0 < 5 * v_max)
      fluid.fail("sound_speed", "c0 = " + std::to_string(c.c0) + " m/s is below 5x the free-fall speed sqrt(2 g H) = " +
                                    std::to_string(v_max) + " m/s of the fluid column; use at least " +
                                    std::to_string(10 * v_max) + " m/s (10x)");
  }
  return c;
}

}  // namespace wavestrike::sph
