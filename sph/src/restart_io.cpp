#include "wavestrike/sph/restart_io.hpp"

#include <algorithm>
#include <stdexcept>

#include "wavestrike/common/restart_file.hpp"

namespace wavestrike::sph {

namespace {
template <int D>
std::vector<double> flatten(const std::vector<Vec<D>>& v) {
  std::vector<double> out(v.size() * D);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int d = 0; d < D; ++d) out[D * i + d] = v[i][d];
  return out;
}
template <int D>
void unflatten(const std::vector<double>& in, std::vector<Vec<D>>& v, const std::string& name,
               const std::string& file) {
  if (in.size() != v.size() * D) throw std::runtime_error(file + ": restart array '" + name + "' has the wrong size");
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int d = 0; d < D; ++d) v[i][d] = in[D * i + d];
}
}  // namespace

template <int D>
void write_restart(const Solver<D>& s, const std::string& path, const std::string& phase) {
  common::RestartData r;
  // Boundary particles of the structure are not stored: they are rebuilt on the interface nodes with
  // the first window of the run that reads the file (a restart holds the case's own particles).
  // (By their motion, not the solver's layout: rank 0's mirror of a decomposed run holds them without one.)
  ParticleSet<D> without_boundary;
  const auto& motion = s.particles().motion;
  const bool has_boundary = std::find(motion.begin(), motion.end(), kInterfaceMotion) != motion.end();
  if (has_boundary) {
    const auto& all = s.particles();
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all.motion[i] == kInterfaceMotion) continue;
      const std::size_t k = without_boundary.size();
      without_boundary.resize(k + 1);
      without_boundary.x[k] = all.x[i];
      without_boundary.v[k] = all.v[i];
      without_boundary.a[k] = all.a[i];
      without_boundary.x0[k] = all.x0[i];
      without_boundary.v_prev[k] = all.v_prev[i];
      without_boundary.rho_prev[k] = all.rho_prev[i];
      without_boundary.rho[k] = all.rho[i];
      without_boundary.drho[k] = all.drho[i];
      without_boundary.p[k] = all.p[i];
      without_boundary.mass[k] = all.mass[i];
      without_boundary.kind[k] = all.kind[i];
      without_boundary.motion[k] = all.motion[i];
      without_boundary.id[k] = all.id[i];
    }
  }
  const auto& p = has_boundary ? without_boundary : s.particles();
  r.texts["program"] = "wavestrike-sph";
  r.texts["case"] = s.config().name;
  r.texts["phase"] = phase;
  r.integers["dimension"] = {D};
  r.integers["ticks"] = {s.clock().ticks()};
  r.integers["step"] = {s.clock().step()};
  r.reals["initial_dt"] = {s.initial_dt()};
  r.reals["particle_spacing"] = {s.config().dp};
  r.reals["x"] = flatten<D>(p.x);
  r.reals["v"] = flatten<D>(p.v);
  r.reals["a"] = flatten<D>(p.a);
  r.reals["x0"] = flatten<D>(p.x0);
  r.reals["v_prev"] = flatten<D>(p.v_prev);
  r.reals["rho_prev"] = p.rho_prev;
  r.reals["dt_prev"] = {s.previous_dt()};
  r.reals["rho"] = p.rho;
  r.reals["drho"] = p.drho;
  r.reals["p"] = p.p;
  r.reals["mass"] = p.mass;
  r.integers["kind"] = std::vector<std::int64_t>(p.kind.begin(), p.kind.end());
  r.integers["motion"] = std::vector<std::int64_t>(p.motion.begin(), p.motion.end());
  r.integers["id"] = p.id;
  r.write(path);
}

int restart_dimension(const std::string& path) {
  const auto r = common::RestartData::read(path);
  if (r.texts.count("program") == 0 || r.text("program") != "wavestrike-sph")
    throw std::runtime_error(path + ": not a wavestrike-sph restart file");
  return static_cast<int>(r.integer_scalar("dimension"));
}

template <int D>
RestartState<D> read_restart_state(const SphCase& c, const std::string& path) {
  const auto r = common::RestartData::read(path);
  if (r.texts.count("program") == 0 || r.text("program") != "wavestrike-sph")
    throw std::runtime_error(path + ": not a wavestrike-sph restart file");
  if (r.integer_scalar("dimension") != D)
    throw std::runtime_error(path + ": restart file is " + std::to_string(r.integer_scalar("dimension")) +
                             "D but the case is " + std::to_string(D) + "D");
  // A restart belongs to one case: the same name and particle spacing (the particles of another case
  // would run under this case's walls, motions and checks).
  if (r.text("case") != c.name)
    throw std::runtime_error(path + ": restart file is of case '" + r.text("case") + "', not of '" + c.name + "'");
  if (r.real_scalar("particle_spacing") != c.dp)
    throw std::runtime_error(path + ": restart file has particle spacing " + std::to_string(r.real_scalar("particle_spacing")) +
                             " m but the case has " + std::to_string(c.dp) + " m");
  ParticleSet<D> p;
  const std::size_t n = r.real_array("rho").size();
  if (const std::size_t expected = build_particles<D>(c).size(); n != expected)
    throw std::runtime_error(path + ": restart file holds " + std::to_string(n) + " particles but the case builds " +
                             std::to_string(expected));
  p.resize(n);
  unflatten<D>(r.real_array("x"), p.x, "x", path);
  unflatten<D>(r.real_array("v"), p.v, "v", path);
  unflatten<D>(r.real_array("a"), p.a, "a", path);
  unflatten<D>(r.real_array("x0"), p.x0, "x0", path);
  unflatten<D>(r.real_array("v_prev"), p.v_prev, "v_prev", path);
  p.rho_prev = r.real_array("rho_prev");
  p.rho = r.real_array("rho");
  p.drho = r.real_array("drho");
  p.p = r.real_array("p");
  p.mass = r.real_array("mass");
  const auto& kind = r.integer_array("kind");
  const auto& motion = r.integer_array("motion");
  if (kind.size() != n || motion.size() != n || r.integer_array("id").size() != n)
    throw std::runtime_error(path + ": restart arrays have inconsistent sizes");
  for (std::size_t i = 0; i < n; ++i) {
    p.kind[i] = static_cast<std::uint8_t>(kind[i]);
    if (motion[i] < 0 || motion[i] >= static_cast<std::int64_t>(c.motions.size()))
      throw std::runtime_error(path + ": restart refers to wall motion " + std::to_string(motion[i]) +
                               " that the case does not define");
    p.motion[i] = static_cast<std::uint16_t>(motion[i]);
  }
  p.id = r.integer_array("id");
  RestartState<D> st;
  st.particles = std::move(p);
  st.ticks = r.integer_scalar("ticks");
  st.step = r.integer_scalar("step");
  st.initial_dt = r.real_scalar("initial_dt");
  st.dt_prev = r.real_scalar("dt_prev");
  return st;
}

template <int D>
Solver<D> read_restart(const SphCase& c, const std::string& path) {
  RestartState<D> st = read_restart_state<D>(c, path);
  Solver<D> s(c, std::move(st.particles), /*restored=*/true);
  s.mutable_clock().set(st.ticks, st.step);
  s.set_initial_dt(st.initial_dt);
  s.set_previous_dt(st.dt_prev);
  return s;
}

template void write_restart<2>(const Solver<2>&, const std::string&, const std::string&);
template void write_restart<3>(const Solver<3>&, const std::string&, const std::string&);
template RestartState<2> read_restart_state<2>(const SphCase&, const std::string&);
template RestartState<3> read_restart_state<3>(const SphCase&, const std::string&);
template Solver<2> read_restart<2>(const SphCase&, const std::string&);
template Solver<3> read_restart<3>(const SphCase&, const std::string&);

}  // namespace wavestrike::sph
