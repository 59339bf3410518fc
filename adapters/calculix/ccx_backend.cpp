// wavestrike-ccx: CalculiX ccx 2.20 as a structure back end (`structure: {backend: calculix, deck: X.inp,
// interface: NSET}`), through the project's seam (adapters/structure/backend.hpp).
//
// CalculiX owns its increment loop and the runner owns the window loop, so ccx's main runs on a thread of
// its own and the two hand control to each other at the hooks the project's patch puts into ccx's
// nonlinear dynamic loop (nonlingeo.patch, wavestrike_ccx_hooks.h): only one of the two threads runs at a
// time (a mutex and a condition variable), so CalculiX's arrays are read and written here only while ccx
// waits in a hook. Per window: advance() stores the held forces and the sub-step ends and lets ccx run;
// each increment ends on the next sub-step end (explicit dynamics: one increment per sub-step; implicit:
// ccx's own increments, bounded by the sub-step ends, cut-backs repeated by ccx); the forces enter as the
// deck's concentrated loads (*CLOAD) on the interface nodes; after the window's last increment ccx waits
// and the runner sends the state.
//
// The deck: one *STEP, NLGEOM with *DYNAMIC (EXPLICIT the target) whose period covers time.end, a node set
// (the `interface`) with *CLOAD entries of 0 on it in directions 1..3, elements C3D8/C3D8R/C3D8I (their
// faces on the set give the tributary areas). Or shells (S4, S8R, ...; CalculiX expands each into a solid
// through the thickness, gen3dfrom2d.f): the set holds shell nodes, which carry no *CLOAD (a *CLOAD on a
// shell node makes gen3dforc.f tie the node, massless, to its expanded nodes by an MPC, which spoils
// ccx's explicit dynamics: docs/notes/issue-14.md, Session 4); their forces go half to each of the two
// expanded nodes through the face (wavestrike_ccx_fext), their position and velocity are those two
// nodes' mean (the mid-surface), their areas come from the shell elements. A 2D case (dimension: 2) is a plane-strain slab: one layer of
// C3D8 elements across z with u_z = 0 (*BOUNDARY) on every node; its interface nodes are the twins (x, y)
// of both faces, one 2D node each (the force per metre split over the twins times the slab thickness).
#include <fmt/format.h>
#include <pthread.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/restart_file.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/structure/backend.hpp"

using ITG = int;  // CalculiX's integer in the Debian build (no -DINTSIZE64)
#include "wavestrike_ccx_hooks.h"

extern "C" int ccx_main(int argc, char** argv);  // ccx_2.20.c compiled with -Dmain=ccx_main

namespace {
using namespace wavestrike;
namespace fs = std::filesystem;

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// The structure section of a calculix case.
struct CcxCase {
  std::string deck;       ///< absolute path of the .inp
  std::string interface;  ///< the node set's name, upper case (CalculiX's names are)
  int dim = 3;
  bool energies = false;  ///< the deck asks for energy output (*EL PRINT / *EL FILE with ELSE, ELKE or ENER)
  /// The coupled relaxation (structure.relaxation): ccx has no dynamic relaxation of its own, so wavestrike-ccx
  /// damps every node's velocities by exp(-c dt) after each increment of a relaxation window (v' = -c v,
  /// wavestrike-fe's relaxation damping; for a rigid body a uniform scaling keeps the velocity field rigid)
  /// and, while the coupler's relaxation constraints act (coupling.relaxation.constraints), holds the
  /// displacements of the node set `hold` where they were (velocities zero): for a
  /// *RIGID BODY its ROT NODE, i.e. no rotation.
  double relaxation_damping = 10.0;  ///< 1/s (wavestrike-fe's default)
  std::string hold;                  ///< node set, upper case; empty: none

  static CcxCase load(const std::string& file) {
    const auto root = common::CaseNode::load_file(file);
    const auto s = root.map("structure");
    s.allow_keys({"backend", "deck", "interface", "relaxation"});
    CcxCase c;
    if (const auto r = s.optional_map("relaxation")) {
      r->allow_keys({"damping", "hold"});
      c.relaxation_damping = r->real_or("damping", c.relaxation_damping, common::Bounds::positive());
      c.hold = upper(r->text_or("hold", ""));
    }
    // The coupler's relaxation constraints must mean something here: a held node set.
    if (const auto cp = root.optional_map("coupling"))
      if (const auto cr = cp->optional_map("relaxation"))
        if (cr->text_or("constraints", "none") != "none" && c.hold.empty())
          cr->fail("constraints", "wavestrike-ccx holds a node set during the relaxation: name it in "
                                  "structure.relaxation.hold (a *RIGID BODY's ROT NODE set for no_rotation)");
    c.dim = static_cast<int>(root.integer_or("dimension", 3, common::Bounds::closed(2, 3)));
    fs::path deck = s.text("deck");
    if (deck.is_relative()) deck = fs::absolute(fs::path(file).parent_path() / deck);
    if (deck.extension() != ".inp") s.fail("deck", "must name a CalculiX input deck (.inp)");
    std::ifstream in(deck);
    if (!in) s.fail("deck", "cannot read " + deck.string());
    c.deck = deck.lexically_normal().string();
    c.interface = upper(s.text("interface"));
    if (c.interface.empty() || c.interface.size() > 80) s.fail("interface", "a node set name of 1 to 80 characters");
    // What can be seen without running ccx: the set and a *DYNAMIC step (names and keywords are case-free).
    bool has_set = false, has_hold = false, has_dynamic = false, in_el_output = false;
    std::string line;
    while (std::getline(in, line)) {
      std::string u = upper(line);
      u.erase(std::remove(u.begin(), u.end(), ' '), u.end());
      // ccx computes its energies (nener = 1) when an element output asks for them (elprints.f, noelfiles.f)
      if (u.rfind("**", 0) == 0) continue;
      if (u.rfind("*", 0) == 0) in_el_output = u.rfind("*ELPRINT", 0) == 0 || u.rfind("*ELFILE", 0) == 0;
      else if (in_el_output) {
        std::stringstream tokens(u);
        for (std::string key; std::getline(tokens, key, ',');)
          if (key == "ELSE" || key == "ELKE" || key == "ENER") c.energies = true;
      }
      if ((u.rfind("*NSET", 0) == 0 || u.rfind("*NODE", 0) == 0) && (u + ",").find("NSET=" + c.interface + ",") != std::string::npos) has_set = true;
      if (!c.hold.empty() && (u.rfind("*NSET", 0) == 0 || u.rfind("*NODE", 0) == 0) &&
          (u + ",").find("NSET=" + c.hold + ",") != std::string::npos)
        has_hold = true;
      if (u.rfind("*DYNAMIC", 0) == 0) has_dynamic = true;
    }
    if (!c.hold.empty() && !has_hold) s.map("relaxation").fail("hold", "the deck " + c.deck + " defines no *NSET, NSET=" + c.hold);
    if (!has_set) s.fail("interface", "the deck " + c.deck + " defines no *NSET, NSET=" + c.interface);
    if (!has_dynamic) s.fail("deck", c.deck + " has no *DYNAMIC step (the coupling hooks are in ccx's nonlinear dynamic loop)");
    return c;
  }
};

/// What the ccx thread and the runner share; only one of the two runs at a time (`ccx_turn`).
struct Shared {
  std::mutex m;
  std::condition_variable cv;
  bool ccx_turn = true;  ///< false: ccx waits in a hook, the runner may touch CalculiX's arrays
  bool set_up = false, ccx_ended = false;
  std::string failure;  ///< set by the ccx thread: the reason the coupling cannot go on
  pthread_t ccx_thread{};
  std::atomic<bool> runner_done{false};
  std::string log_file;

  CcxCase cfg;
  // The interface, from the set-up hook.
  std::vector<int> nodes;        ///< CalculiX node numbers (1-based), grouped: group g is [group[g], group[g+1])
  std::vector<std::size_t> group;
  std::vector<double> area;      ///< per group, m^2 (2D: m^2 per metre)
  std::vector<double> share;     ///< per group: the force on each member is F_group * share (2D: thickness / members)
  std::vector<std::array<int, 3>> entry;  ///< per member node: its *CLOAD index per direction (-1: none)
  std::vector<std::array<int, 2>> expanded;  ///< per member node: a shell node's expanded nodes through the
                                             ///< thickness (bottom, top), {0, 0} for a solid's node
  std::vector<int> spare_entries;         ///< further *CLOAD entries on interface nodes: held at 0
  double stable_dt = 0, tper = 0;
  int mt = 4, nk = 0, ne = 0, mi0 = 0, nstate = 0;
  bool is_explicit = true;
  double *co = nullptr, *vold = nullptr, *veold = nullptr, *accold = nullptr, *sti = nullptr, *xstate = nullptr,
         *energy = nullptr, *allwk = nullptr, *theta_at_setup = nullptr;
  bool has_energies = false;  ///< ccx computes its energies (nener == 1: *EL PRINT with ELSE/ELKE/ENER)
  double slab_thickness = 1;  ///< 2D: the slab's thickness across z (energies per metre); 3D: 1
  // The window ccx is running.
  std::vector<double> force;      ///< per member node, 3 components, N
  std::vector<double> sub_end;    ///< the window's sub-step ends, s on the step clock (theta * tper)
  std::size_t next_sub = 0;
  bool ends_sub_step = false;     ///< the running increment ends on sub_end[next_sub]
  std::vector<double> resume_accold;  ///< a restart's accelerations, put back at the first increment
  // The coupled relaxation (CcxCase::relaxation_damping, hold).
  bool relaxing = false;          ///< the window ccx runs is a relaxation window: damp the velocities
  bool holding = false;           ///< ... with the relaxation constraints: hold the set `hold`
  std::vector<int> hold_nodes;    ///< CalculiX node numbers of the set `hold`
  /// *RIGID BODY MPCs (wavestrike_ccx_mpcs): per rigid MPC, its node, ref node and rot node (1-based)
  std::vector<std::array<int, 3>> rigid_mpcs;
  int mpcs = 0;                   ///< all of the deck's MPCs (rigid or not)
  /// explicit dynamics' lumped mass per node and direction (mt per node, slot 0 unused), kg; empty: implicit,
  /// or MPCs (their dependent dofs have no equation, so no mass of their own here)
  std::vector<double> lumped_mass;
  /// the nodes of the bodies whose rot node is held, with their ref node: while held, such a node moves with
  /// its ref node (a fixed rotation: a fixed offset). ccx computes a body node's values inside the increment
  /// from its MPC, i.e. with that increment's rotation, before the hold resets the rot node.
  std::vector<std::array<int, 2>> held_body;
  std::vector<double> held_u;     ///< displacements (3 per node) when the hold began: the set, then held_body
  double increment_s = 0;         ///< the running increment's length, s
  double phase_start_s = 0;       ///< the step time (theta * tper) at which the current phase's clock is 0
  long long increments = 0;
  double ccx_wall_s = 0;          ///< wall time ccx ran (its share of the job)
};
Shared* g = nullptr;  // the hooks are C functions: the one coupling of this process

void wait_for_turn(std::unique_lock<std::mutex>& lock, bool ccx) {
  g->cv.wait(lock, [&] { return g->ccx_turn == ccx || (!ccx && g->ccx_ended); });
}

/// ccx thread: gives the runner its turn and waits for the next one.
void hand_to_runner(std::unique_lock<std::mutex>& lock) {
  g->ccx_turn = false;
  g->cv.notify_all();
  wait_for_turn(lock, true);
}

/// ccx thread: the coupling cannot go on. The runner gets the reason; ccx waits for good (the process ends
/// with the runner's failure path, not with CalculiX's own exit).
[[noreturn]] void ccx_fail(std::unique_lock<std::mutex>& lock, const std::string& why) {
  g->failure = why;
  g->ccx_turn = false;
  g->cv.notify_all();
  for (;;) g->cv.wait(lock);
}

double quad_area(const double* a, const double* b, const double* c, const double* d) {
  // Half the norm of the diagonals' cross product: the area of a planar quadrilateral.
  const double p[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]}, q[3] = {d[0] - b[0], d[1] - b[1], d[2] - b[2]};
  const double n[3] = {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
  return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

void* ccx_thread_main(void* arg) {
  auto* argv = static_cast<std::vector<std::string>*>(arg);
  std::vector<char*> a;
  for (auto& s : *argv) a.push_back(s.data());
  a.push_back(nullptr);
  ccx_main(static_cast<int>(argv->size()), a.data());
  std::unique_lock lock(g->m);
  g->ccx_ended = true;
  if (g->failure.empty())
    g->failure = g->set_up ? "CalculiX ended its last step before the coupled run's end (see " + g->log_file + ")"
                           : "CalculiX ended without reaching a coupled step: the deck needs *STEP, NLGEOM with *DYNAMIC "
                             "(see " + g->log_file + ")";
  g->cv.notify_all();
  for (;;) g->cv.wait(lock);  // the runner ends the process
}

/// CalculiX stops the process itself on its own errors (its subroutine stop: exit(201)): say why on stderr.
void on_exit() {
  if (!g || g->runner_done || !pthread_equal(pthread_self(), g->ccx_thread)) return;
  std::ifstream in(g->log_file);
  std::string line, errors;
  int keep = 0;
  while (std::getline(in, line)) {
    if (line.find("*ERROR") != std::string::npos) keep = 4, errors.clear();
    if (keep > 0) errors += "  " + line + "\n", --keep;
  }
  std::fprintf(stderr, "wavestrike-ccx: CalculiX stopped the process (its own error; %s):\n%s", g->log_file.c_str(),
               errors.c_str());
}

class CcxBackend final : public structure::Backend {
 public:
  CcxBackend(const CcxCase& c, const structure::RunContext& ctx) : ctx_(ctx) {
    if (ctx.size != 1) throw std::runtime_error("wavestrike-ccx runs on one rank (CalculiX is one process)");
    common::make_output_dir(ctx.out_dir);
    const fs::path dir = fs::absolute(ctx.out_dir);
    const std::string job = (dir / fs::path(c.deck).stem()).string();
    fs::copy_file(c.deck, job + ".inp", fs::copy_options::overwrite_existing);
    g = new Shared;  // never freed: the ccx thread waits on it until the process ends
    g->cfg = c;
    g->log_file = (dir / "ccx.log").string();
    // CalculiX talks on stdout: into the FE folder beside its .frd and .dat.
    std::fflush(stdout);
    if (!std::freopen(g->log_file.c_str(), "w", stdout)) throw std::runtime_error("cannot write " + g->log_file);
    std::atexit(on_exit);
    // ccx's parallel sections run on the ccx thread one after another (wavestrike_ccx_pthread_create
    // below): one cpu, so each is one worker, as ccx computes with one thread.
    setenv("OMP_NUM_THREADS", "1", 1);
    unsetenv("NUMBER_OF_CPUS");
    argv_ = {"ccx", "-i", job};
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, std::size_t{512} << 20);  // ccx's Fortran keeps large arrays on the stack
    if (pthread_create(&g->ccx_thread, &attr, ccx_thread_main, &argv_) != 0) throw std::runtime_error("cannot start ccx");
    pthread_attr_destroy(&attr);
    std::unique_lock lock(g->m);
    g->cv.wait(lock, [] { return g->set_up || g->ccx_ended || !g->failure.empty(); });
    if (!g->failure.empty()) throw std::runtime_error(c.deck + ": " + g->failure);
  }
  ~CcxBackend() override {
    if (g) g->runner_done = true;
  }

  structure::InterfaceNodes interface_nodes() override {
    structure::InterfaceNodes n;
    n.dim = g->cfg.dim;
    for (std::size_t k = 0; k + 1 < g->group.size(); ++k) n.ids.push_back(g->nodes[g->group[k]]);
    std::vector<double> v;
    interface_state(n.positions, v);
    n.areas = g->area;
    return n;
  }

  void interface_state(std::vector<double>& x, std::vector<double>& v) override {
    const int dim = g->cfg.dim;
    const std::size_t ng = g->group.size() - 1;
    x.assign(ng * dim, 0.0);
    v.assign(ng * dim, 0.0);
    for (std::size_t k = 0; k < ng; ++k) {
      const std::size_t i = g->group[k];  // the group's first member (2D: its twins move with it)
      const int n = g->nodes[i] - 1;
      const auto [bottom, top] = g->expanded[i];
      for (int d = 0; d < dim; ++d) {
        if (bottom > 0) {  // a shell node: the mid-surface, the mean of its expanded nodes through the face
          const int b = g->mt * (bottom - 1) + 1 + d, t = g->mt * (top - 1) + 1 + d;
          x[k * dim + d] = g->co[3 * n + d] + 0.5 * (g->vold[b] + g->vold[t]);
          v[k * dim + d] = 0.5 * (g->veold[b] + g->veold[t]);
        } else {
          x[k * dim + d] = g->co[3 * n + d] + g->vold[g->mt * n + 1 + d];
          v[k * dim + d] = g->veold[g->mt * n + 1 + d];
        }
      }
    }
  }

  double stable_time_step() override { return g->stable_dt; }

  /// on: the windows that follow are damped (advance() reads the window's phase and constraints). off:
  /// the relaxation's end: every velocity to zero (ccx's explicit state keeps its accelerations, those of
  /// the current loads), the hold released, the phase clock back to 0 while ccx's step clock goes on.
  void set_relaxation(bool on) override {
    std::unique_lock lock(g->m);
    g->relaxing = on;
    if (on) return;
    g->holding = false;
    g->held_u.clear();
    std::fill(g->veold, g->veold + static_cast<std::size_t>(g->mt) * g->nk, 0.0);
    g->phase_start_s += common::SimClock::seconds(ticks_);
    ticks_ = 0;
  }

  void advance(const structure::Window& w, std::span<const double> f) override {
    const int dim = g->cfg.dim;
    const std::size_t ng = g->group.size() - 1;
    if (f.size() != ng * dim) throw std::runtime_error(fmt::format("forces of {} values for {} nodes", f.size(), ng));
    std::unique_lock lock(g->m);
    if (!g->failure.empty()) throw structure::Failure(g->failure);
    for (std::size_t k = 0; k < ng; ++k)
      for (std::size_t i = g->group[k]; i < g->group[k + 1]; ++i)
        for (int d = 0; d < 3; ++d) g->force[3 * i + d] = d < dim ? f[k * dim + d] * g->share[k] : 0.0;
    g->relaxing = w.phase == structure::Phase::relaxation;
    if (w.constraints_active && !g->holding) {  // the hold begins: the set stays at its displacements now
      if (g->hold_nodes.empty()) throw structure::Failure("relaxation constraints act but structure.relaxation.hold names no set");
      g->held_u.clear();
      for (int n : g->hold_nodes)
        for (int d = 0; d < 3; ++d) g->held_u.push_back(g->vold[g->mt * (n - 1) + 1 + d]);
      for (const auto& [n, ref] : g->held_body)
        for (int d = 0; d < 3; ++d) g->held_u.push_back(g->vold[g->mt * (n - 1) + 1 + d] - g->vold[g->mt * (ref - 1) + 1 + d]);
    }
    g->holding = w.constraints_active;
    g->sub_end.clear();
    for (int k = 0; k < w.n_sub; ++k)
      g->sub_end.push_back(g->phase_start_s + common::SimClock::seconds(w.sub_step_end_ticks(k + 1)));
    g->next_sub = 0;
    const auto t0 = std::chrono::steady_clock::now();
    g->ccx_turn = true;
    g->cv.notify_all();
    wait_for_turn(lock, false);
    g->ccx_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!g->failure.empty()) throw structure::Failure(g->failure);
    ticks_ = w.t_ticks + w.dt_ticks;
    std::vector<double> x, v;
    lock.unlock();
    interface_state(x, v);
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!std::isfinite(x[i]) || !std::isfinite(v[i]))
        throw structure::Failure(fmt::format("CalculiX: non-finite position or velocity of node {} at t = {:.6g} s",
                                             g->nodes[g->group[i / dim]], w.t_end()));
  }
  std::int64_t time_ticks() const override { return ticks_; }

  /// ccx's own energies at the end of its last increment (energy[0] internal, energy[1] kinetic, allwk the
  /// external work of its loads; nonlingeo.c), computed only when the deck asks for energies (*EL PRINT
  /// with ELSE, ELKE or ENER); 2D: per metre of the slab. The interface forces that enter as *CLOAD are part
  /// of ccx's external work; those on expanded shell nodes are not (they bypass ccx's load vector fnext).
  structure::Energies energies() const override {
    structure::Energies e;
    if (!g->has_energies || !g->energy) return e;
    e.internal = g->energy[0] / g->slab_thickness;
    // ccx's energy[1] is the consistent mass matrix's kinetic energy, while its explicit dynamics integrates
    // with the lumped one (docs/notes/issue-14.md, Session 4): with the lumped masses of the integration
    // (wavestrike_ccx_mass) the kinetic energy is (1/2) sum m v^2 over the dofs, the one that KE + IE conserves.
    if (!g->lumped_mass.empty()) {
      double ke = 0;
      for (std::size_t k = 0; k < g->lumped_mass.size(); ++k) ke += 0.5 * g->lumped_mass[k] * g->veold[k] * g->veold[k];
      e.kinetic = ke / g->slab_thickness;
    } else {
      e.kinetic = g->energy[1] / g->slab_thickness;
    }
    if (g->allwk && std::all_of(g->expanded.begin(), g->expanded.end(), [](const auto& p) { return p[0] == 0; }))
      e.external_work = *g->allwk / g->slab_thickness;
    return e;
  }

  structure::Phase read_restart(const std::string& file) override {
    const auto d = common::RestartData::read(file);
    const auto restore = [&](const char* name, double* to, std::size_t n) {
      const auto& a = d.real_array(name);
      if (a.size() != n) throw std::runtime_error(fmt::format("{}: {} of {} values, the deck has {}", file, name, a.size(), n));
      std::copy(a.begin(), a.end(), to);
    };
    const std::size_t nv = static_cast<std::size_t>(g->mt) * g->nk;
    restore("vold", g->vold, nv);
    restore("veold", g->veold, nv);
    // ccx's initial-acceleration procedure at the step's start adds (f_ext - f_int) / m to accold
    // (iniparll.c: accold += b); the state's own acceleration goes back in at the first increment.
    g->resume_accold = d.real_array("accold");
    if (g->resume_accold.size() != nv) throw std::runtime_error(file + ": accold of the wrong size");
    std::fill(g->accold, g->accold + nv, 0.0);
    restore("sti", g->sti, 6ull * g->mi0 * g->ne);
    if (g->nstate > 0) restore("xstate", g->xstate, static_cast<std::size_t>(g->nstate) * g->mi0 * g->ne);
    ticks_ = d.integer_array("clock").at(0);
    g->phase_start_s = d.real_array("phase_start_s").at(0);
    g->held_u = d.reals.count("held_u") ? d.reals.at("held_u") : std::vector<double>{};
    g->holding = !g->held_u.empty();
    const bool relaxation = d.text("phase") == "relaxation";
    g->relaxing = relaxation;
    *g->theta_at_setup = (g->phase_start_s + common::SimClock::seconds(ticks_)) / g->tper;
    return relaxation ? structure::Phase::relaxation : structure::Phase::transient;
  }
  void write_restart(const std::string& file) override {
    common::RestartData d;
    const std::size_t nv = static_cast<std::size_t>(g->mt) * g->nk;
    d.reals["vold"].assign(g->vold, g->vold + nv);
    d.reals["veold"].assign(g->veold, g->veold + nv);
    d.reals["accold"].assign(g->accold, g->accold + nv);
    d.reals["sti"].assign(g->sti, g->sti + 6ull * g->mi0 * g->ne);
    if (g->nstate > 0) d.reals["xstate"].assign(g->xstate, g->xstate + static_cast<std::size_t>(g->nstate) * g->mi0 * g->ne);
    d.integers["clock"] = {ticks_};
    d.reals["phase_start_s"] = {g->phase_start_s};
    if (g->holding) d.reals["held_u"] = g->held_u;
    d.texts["phase"] = g->relaxing ? "relaxation" : "transient";
    d.texts["program"] = "wavestrike-ccx";
    d.texts["deck"] = g->cfg.deck;
    d.write(file);
  }

  /// fe/interface.csv: t, then the position of every interface node (node-major, dim values each), at
  /// the case's output times (the probes of this back end: an analysis picks its nodes by id).
  void start() override {
    history_.open(ctx_.out_dir + "/interface.csv");
    history_ << "t";
    const char* axis = "xyz";
    for (std::size_t k = 0; k + 1 < g->group.size(); ++k)
      for (int d = 0; d < g->cfg.dim; ++d) history_ << "," << g->nodes[g->group[k]] << "_" << axis[d];
    history_ << "\n";
    if (g->cfg.energies) {  // the first row (t = 0, before ccx's first increment) is NaN
      energies_.open(ctx_.out_dir + "/energies.csv");
      energies_ << "t,kinetic,internal,external_work\n";
    }
    output_row();
  }
  void output(const structure::Window& w) override {
    (void)w;
    output_row();
  }

  nlohmann::json summary() override {
    nlohmann::json s;
    s["program"] = "wavestrike-ccx";
    s["status"] = "ok";
    s["deck"] = g->cfg.deck;
    s["interface"] = g->cfg.interface;
    s["interface_nodes"] = g->group.size() - 1;
    s["ccx_increments"] = g->increments;
    s["ccx_stable_increment"] = g->stable_dt;
    s["ccx_wall_s"] = g->ccx_wall_s;
    s["ccx_wall_s_per_increment"] = g->increments > 0 ? g->ccx_wall_s / static_cast<double>(g->increments) : 0.0;
    s["integration"] = g->is_explicit ? "explicit" : "implicit";
    s["shell_interface_nodes"] = std::count_if(g->expanded.begin(), g->expanded.end(), [](const auto& p) { return p[0] > 0; });
    if (g->has_energies) {
      const auto e = energies();
      s["energies"] = {{"kinetic", e.kinetic}, {"internal", e.internal},
                       {"kinetic_from", g->lumped_mass.empty() ? "ccx energy[1] (consistent mass)" : "lumped masses"}};
    }
    return s;
  }

 private:
  void output_row() {
    std::vector<double> x, v;
    interface_state(x, v);
    history_ << fmt::format("{:.12g}", common::SimClock::seconds(ticks_));
    for (double xi : x) history_ << fmt::format(",{:.12g}", xi);
    history_ << "\n";
    history_.flush();
    if (energies_.is_open()) {  // ccx's energies (J; 2D: J/m), at the same times
      const auto e = energies();
      energies_ << fmt::format("{:.12g},{:.12g},{:.12g},{:.12g}\n", common::SimClock::seconds(ticks_), e.kinetic,
                               e.internal, e.external_work);
      energies_.flush();
    }
  }

  std::ofstream history_, energies_;
  structure::RunContext ctx_;
  std::vector<std::string> argv_;
  std::int64_t ticks_ = 0;
};
}  // namespace

// ---- the hooks (ccx thread) ----

extern "C" void wavestrike_ccx_mpcs(ITG* nmpc, ITG* ipompc, ITG* nodempc, char* labmpc) {
  if (!g) return;
  std::unique_lock lock(g->m);
  g->rigid_mpcs.clear();
  g->mpcs = *nmpc;
  for (int i = 0; i < *nmpc; ++i) {
    if (std::strncmp(labmpc + 20 * i, "RIGID", 5) != 0) continue;
    int term = ipompc[i];  // (node, dof), (ref node, dof), (rot node, 1), ...
    int t[3] = {0, 0, 0};
    for (int k = 0; k < 3 && term > 0; ++k) {
      t[k] = nodempc[3 * (term - 1)];
      term = nodempc[3 * (term - 1) + 2];
    }
    if (t[2] > 0) g->rigid_mpcs.push_back({t[0], t[1], t[2]});
  }
}

extern "C" void wavestrike_ccx_setup(double* co, ITG* nk, ITG* kon, ITG* ipkon, char* lakon, ITG* ne, char* set, ITG* nset,
                                     ITG* istartset, ITG* iendset, ITG* ialset, ITG* nodeforc, ITG* ndirforc, ITG* nforc,
                                     double* xforcact, double* vold, double* veold, double* accold, ITG* mi, double* tinc,
                                     double* tper, double* theta, ITG* iexpl, double* sti, double* xstate, ITG* nstate_) {
  if (!g) return;
  std::unique_lock lock(g->m);
  if (g->set_up) ccx_fail(lock, "a second *DYNAMIC step: wavestrike-ccx couples one step");
  const int dim = g->cfg.dim;
  const std::string& name = g->cfg.interface;
  // The node set: CalculiX stores "NAMEN" (N: a node set), 81 characters; a member < 0 closes a
  // GENERATE range (first, last, -increment).
  int s = -1;
  for (int i = 0; i < *nset; ++i) {
    std::string n(set + 81 * i, 81);
    n = n.substr(0, n.find_last_not_of(" \0", std::string::npos, 2) + 1);
    if (n == name + "N") s = i;
  }
  if (s < 0) ccx_fail(lock, "the deck has no node set " + name);
  std::vector<int> members;
  for (int j = istartset[s] - 1; j < iendset[s]; ++j) {
    if (ialset[j] > 0) members.push_back(ialset[j]);
    else
      for (int n = ialset[j - 2] - ialset[j]; n < ialset[j - 1]; n -= ialset[j]) members.push_back(n);
  }
  std::sort(members.begin(), members.end());
  members.erase(std::unique(members.begin(), members.end()), members.end());
  if (members.empty()) ccx_fail(lock, "the node set " + name + " is empty");
  g->hold_nodes.clear();
  if (!g->cfg.hold.empty()) {
    int h = -1;
    for (int i = 0; i < *nset; ++i) {
      std::string n(set + 81 * i, 81);
      n = n.substr(0, n.find_last_not_of(" \0", std::string::npos, 2) + 1);
      if (n == g->cfg.hold + "N") h = i;
    }
    if (h < 0) ccx_fail(lock, "the deck has no node set " + g->cfg.hold + " (structure.relaxation.hold)");
    for (int j = istartset[h] - 1; j < iendset[h]; ++j) {
      if (ialset[j] > 0) g->hold_nodes.push_back(ialset[j]);
      else
        for (int n = ialset[j - 2] - ialset[j]; n < ialset[j - 1]; n -= ialset[j]) g->hold_nodes.push_back(n);
    }
    if (g->hold_nodes.empty()) ccx_fail(lock, "the node set " + g->cfg.hold + " (structure.relaxation.hold) is empty");
  }
  g->held_body.clear();
  {
    std::map<int, int> ref_of;  // body node -> its ref node, for bodies whose rot node is held
    for (const auto& [node, ref, rot] : g->rigid_mpcs)
      if (std::find(g->hold_nodes.begin(), g->hold_nodes.end(), rot) != g->hold_nodes.end()) ref_of[node] = ref;
    for (const auto& [node, ref] : ref_of) g->held_body.push_back({node, ref});
  }
  std::map<int, std::size_t> index;  // node -> member
  for (std::size_t i = 0; i < members.size(); ++i) index[members[i]] = i;

  // Tributary areas: a quarter of each C3D8 face whose four corners are on the set (2D: faces across z only).
  static const int faces[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 4, 5, 1}, {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 4, 0}};
  std::vector<double> node_area(members.size(), 0.0);
  // Shells: CalculiX expands each into a solid through the thickness (gen3delem.f, gen3dfrom2d.f: lakon
  // "C3D8R L" from S4R, "C3D8I L" from S4, "C3D20RL" from S8R, column 7 'L'); the element keeps its shell
  // nodes after the solid's (kon offset ishift: 8, 11 for C3D8I's incompatible modes, 20) and shell node j
  // has its expanded nodes at offsets j (bottom) and j + 4 (top), mid-side nodes j + 4 and j + 8.
  // A shell node's area: a quarter of each 4-node shell on the set; an 8-node shell's lumped tributary
  // areas on its 3 x 3 lattice of nodes, the missing centre's quarter to each mid-side node (corners A/16,
  // mid-sides 3A/16; positive, unlike the consistent load's -A/12 and A/3).
  std::vector<std::array<int, 2>> expanded(members.size(), {0, 0});
  for (int e = 0; e < *ne; ++e) {
    if (ipkon[e] < 0 || lakon[8 * e + 6] != 'L') continue;
    const char* l = lakon + 8 * e;
    int ishift = 0, nope = 0;
    if (std::strncmp(l, "C3D20", 5) == 0) ishift = 20, nope = 8;
    else if (std::strncmp(l, "C3D8I", 5) == 0) ishift = 11, nope = 4;
    else if (std::strncmp(l, "C3D8", 4) == 0) ishift = 8, nope = 4;
    const ITG* en = kon + ipkon[e];
    if (nope == 0) {  // triangles (S3 -> C3D6, S6 -> C3D15): not handled
      const bool quadratic = std::strncmp(l, "C3D15", 5) == 0;
      for (int j = 0; j < (quadratic ? 6 : 3); ++j)
        if (index.count(en[(quadratic ? 15 : 6) + j]))
          ccx_fail(lock, fmt::format("element {} ({}): a triangular shell on the interface set {} (wavestrike-ccx "
                                     "takes 4- and 8-node shells)", e + 1, std::string(l, 8), name));
      continue;
    }
    bool on = true;
    for (int j = 0; j < nope; ++j) {
      const auto it = index.find(en[ishift + j]);
      if (it == index.end()) {
        on = false;
        continue;
      }
      const int bottom = en[j + (j < 4 ? 0 : 4)], top = en[j + (j < 4 ? 4 : 8)];
      expanded[it->second] = {bottom, top};
    }
    if (!on) continue;
    const double a = quad_area(co + 3 * (en[ishift] - 1), co + 3 * (en[ishift + 1] - 1), co + 3 * (en[ishift + 2] - 1),
                               co + 3 * (en[ishift + 3] - 1));
    for (int j = 0; j < nope; ++j) node_area[index[en[ishift + j]]] += nope == 4 ? 0.25 * a : j < 4 ? a / 16 : 3 * a / 16;
  }
  for (int e = 0; e < *ne; ++e) {
    if (ipkon[e] < 0 || std::strncmp(lakon + 8 * e, "C3D8", 4) != 0 || lakon[8 * e + 6] == 'L') continue;
    const ITG* en = kon + ipkon[e];
    for (const auto& f : faces) {
      bool on = true;
      for (int c : f) on = on && index.count(en[c]);
      if (!on) continue;
      const double* p[4];
      for (int c = 0; c < 4; ++c) p[c] = co + 3 * (en[f[c]] - 1);
      const double a = quad_area(p[0], p[1], p[2], p[3]);
      if (dim == 2) {  // a face whose normal is along z is a face of the slab, not of the body
        const double u[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
        const double v[3] = {p[3][0] - p[1][0], p[3][1] - p[1][1], p[3][2] - p[1][2]};
        const double nz = u[0] * v[1] - u[1] * v[0];
        if (std::abs(0.5 * nz) > 0.5 * a) continue;
      }
      for (int c : f) node_area[index[en[c]]] += 0.25 * a;
    }
  }
  const bool has_shells = std::any_of(expanded.begin(), expanded.end(), [](const auto& p) { return p[0] > 0; });
  if (has_shells && dim == 2) ccx_fail(lock, "shells on the interface of a 2D case (a 2D case is a slab of C3D8 elements)");
  // Groups: 3D one node each; 2D the twins of equal (x, y) across the slab.
  g->expanded.clear();
  g->nodes.clear();
  g->group = {0};
  g->area.clear();
  g->share.clear();
  if (dim == 3) {
    for (std::size_t i = 0; i < members.size(); ++i) {
      g->nodes.push_back(members[i]);
      g->expanded.push_back(expanded[i]);
      g->group.push_back(g->nodes.size());
      g->area.push_back(node_area[i]);
      g->share.push_back(1.0);
    }
  } else {
    std::vector<std::size_t> order(members.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto xy = [&](std::size_t i, int d) { return co[3 * (members[i] - 1) + d]; };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return xy(a, 0) != xy(b, 0) ? xy(a, 0) < xy(b, 0) : xy(a, 1) != xy(b, 1) ? xy(a, 1) < xy(b, 1) : xy(a, 2) < xy(b, 2);
    });
    for (std::size_t k = 0; k < order.size();) {
      std::size_t e = k;
      double a = 0, zmin = xy(order[k], 2), zmax = zmin;
      while (e < order.size() && xy(order[e], 0) == xy(order[k], 0) && xy(order[e], 1) == xy(order[k], 1)) {
        g->nodes.push_back(members[order[e]]);
        g->expanded.push_back({0, 0});
        a += node_area[order[e]];
        zmin = std::min(zmin, xy(order[e], 2));
        zmax = std::max(zmax, xy(order[e], 2));
        ++e;
      }
      const double thickness = zmax - zmin;
      if (!(thickness > 0))
        ccx_fail(lock, fmt::format("2D: interface node {} has no twin across the slab (the set holds both faces' nodes)",
                                   members[order[k]]));
      g->group.push_back(g->nodes.size());
      g->slab_thickness = thickness;
      g->area.push_back(a / thickness);
      g->share.push_back(thickness / static_cast<double>(e - k));
      k = e;
    }
  }
  for (std::size_t k = 0; k + 1 < g->group.size(); ++k)
    if (!(g->area[k] > 0))
      ccx_fail(lock, fmt::format("interface node {} lies on no C3D8 face and no shell of the set {} (its tributary area "
                                 "comes from C3D8/C3D8R/C3D8I faces or 4- and 8-node shells)", g->nodes[g->group[k]], name));
  // The *CLOAD entries the forces go into.
  g->entry.assign(g->nodes.size(), {-1, -1, -1});
  std::map<int, std::size_t> member_of;
  for (std::size_t i = 0; i < g->nodes.size(); ++i) member_of[g->nodes[i]] = i;
  g->spare_entries.clear();
  for (int k = 0; k < *nforc; ++k) {
    const auto it = member_of.find(nodeforc[2 * k]);
    const int d = ndirforc[k] - 1;
    if (it == member_of.end() || d < 0 || d > 2) continue;
    if (g->expanded[it->second][0] > 0)
      ccx_fail(lock, fmt::format("shell node {} of the interface set {} has a *CLOAD: give the interface's shell nodes "
                                 "none (CalculiX ties a loaded shell node to its expanded nodes by an MPC whose massless "
                                 "node spoils explicit dynamics; wavestrike-ccx puts the forces on the expanded nodes)",
                                 nodeforc[2 * k], name));
    if (g->entry[it->second][d] < 0) g->entry[it->second][d] = k;
    else g->spare_entries.push_back(k);
  }
  for (std::size_t i = 0; i < g->nodes.size(); ++i)
    for (int d = 0; d < dim; ++d)
      if (g->entry[i][d] < 0 && g->expanded[i][0] == 0)
        ccx_fail(lock, fmt::format("interface node {} has no *CLOAD in direction {} (the deck needs *CLOAD of 0 on {} "
                                   "in directions 1 to {})", g->nodes[i], d + 1, name, dim));
  g->force.assign(3 * g->nodes.size(), 0.0);
  g->stable_dt = *tinc;
  g->tper = *tper;
  g->mt = mi[1] + 1;
  g->nk = *nk;
  g->ne = *ne;
  g->mi0 = mi[0];
  g->nstate = *nstate_;
  g->is_explicit = *iexpl > 1;
  g->co = co, g->vold = vold, g->veold = veold, g->accold = accold, g->sti = sti, g->xstate = xstate;
  g->theta_at_setup = theta;
  g->set_up = true;
  hand_to_runner(lock);  // handshake, restart, the first window
  wavestrike_ccx_forces(xforcact);
}

extern "C" void wavestrike_ccx_increment_start(double* theta, double* dtheta, double* tper, ITG* icutb, ITG* iexpl) {
  if (!g || !g->set_up) return;
  std::unique_lock lock(g->m);
  if (g->next_sub >= g->sub_end.size()) ccx_fail(lock, "an increment past the window (internal)");
  const double remaining = g->sub_end[g->next_sub] / *tper - *theta;
  if (!(remaining > 0)) ccx_fail(lock, fmt::format("the step clock {} s is past the sub-step end {} s", *theta * *tper,
                                                   g->sub_end[g->next_sub]));
  // Explicit: exactly one increment per sub-step (the coupler keeps sub-steps within ccx's stable step).
  // Implicit: ccx's own increment (a cut-back when icutb > 0), bounded by the sub-step end.
  if (!g->resume_accold.empty()) {
    std::copy(g->resume_accold.begin(), g->resume_accold.end(), g->accold);
    g->resume_accold.clear();
  }
  g->ends_sub_step = *iexpl > 1 || *dtheta >= remaining * (1 - 1e-12);
  if (g->ends_sub_step) *dtheta = remaining;
  g->increment_s = *dtheta * *tper;
  (void)icutb;
}

extern "C" void wavestrike_ccx_forces(double* xforcact) {
  if (!g || !g->set_up) return;
  for (std::size_t i = 0; i < g->nodes.size(); ++i)
    for (int d = 0; d < 3; ++d)
      if (g->entry[i][d] >= 0) xforcact[g->entry[i][d]] = g->force[3 * i + d];
  for (int k : g->spare_entries) xforcact[k] = 0.0;
}

extern "C" void wavestrike_ccx_fext(double* fext, ITG* nactdof, ITG* mi) {
  if (!g || !g->set_up) return;
  // Half of a shell node's force on each of its expanded nodes through the face (the equal split of a
  // load on the mid-surface); a direction without an equation (a support) takes none.
  const int mt = mi[1] + 1;
  for (std::size_t i = 0; i < g->nodes.size(); ++i) {
    if (g->expanded[i][0] == 0) continue;
    for (const int n : g->expanded[i])
      for (int d = 0; d < 3; ++d)
        if (const ITG eq = nactdof[mt * (n - 1) + 1 + d]; eq > 0) fext[eq - 1] += 0.5 * g->force[3 * i + d];
  }
}

extern "C" void wavestrike_ccx_mass(double* adb, ITG* nactdof, ITG* mi, ITG* iexpl) {
  if (!g || !g->set_up || !g->lumped_mass.empty()) return;
  if (*iexpl <= 1 || g->mpcs > 0) return;
  const int mt = mi[1] + 1;
  g->lumped_mass.assign(static_cast<std::size_t>(mt) * g->nk, 0.0);
  for (int n = 0; n < g->nk; ++n)
    for (int d = 1; d <= 3; ++d)
      if (const ITG eq = nactdof[mt * n + d]; eq > 0) g->lumped_mass[mt * n + d] = adb[eq - 1];
}

extern "C" void wavestrike_ccx_increment_end(double* theta, double* vold, double* veold, double* accold, double* sti,
                                             double* xstate, double* energy, double* allwk, ITG* nener) {
  if (!g || !g->set_up) return;
  std::unique_lock lock(g->m);
  g->vold = vold, g->veold = veold, g->accold = accold, g->sti = sti, g->xstate = xstate, g->energy = energy;
  g->allwk = allwk;
  g->has_energies = *nener == 1;
  ++g->increments;
  if (g->relaxing) {  // the coupled relaxation (CcxCase::relaxation_damping): v' = -c v over the increment
    const double f = std::exp(-g->cfg.relaxation_damping * g->increment_s);
    for (int n = 0; n < g->nk; ++n)
      for (int d = 1; d <= 3; ++d) veold[g->mt * n + d] *= f;
  }
  // The relaxation constraints: the set `hold` stays where it was (displacement and velocity; its
  // acceleration stays the one ccx computed under the current loads, so that the release starts the
  // explicit scheme, v += h ((1 - gamma) a_old + gamma a_new), from the right a_old).
  if (g->holding) {
    for (std::size_t i = 0; i < g->hold_nodes.size(); ++i)
      for (int d = 0; d < 3; ++d) {
        const int k = g->mt * (g->hold_nodes[i] - 1) + 1 + d;
        vold[k] = g->held_u[3 * i + d], veold[k] = 0.0;
      }
    // a held rot node's body: each node translates with its ref node, at its offset from the hold's start
    const std::size_t o = 3 * g->hold_nodes.size();
    for (std::size_t i = 0; i < g->held_body.size(); ++i)
      for (int d = 0; d < 3; ++d) {
        const int k = g->mt * (g->held_body[i][0] - 1) + 1 + d, r = g->mt * (g->held_body[i][1] - 1) + 1 + d;
        vold[k] = vold[r] + g->held_u[o + 3 * i + d], veold[k] = veold[r];
      }
  }
  if (!g->ends_sub_step) return;
  *theta = g->sub_end[g->next_sub] / g->tper;  // the sub-step end itself (the sum of increments rounds)
  if (++g->next_sub == g->sub_end.size()) hand_to_runner(lock);
}

extern "C" void wavestrike_ccx_step_end(double* theta) {
  if (!g || !g->set_up) return;
  std::unique_lock lock(g->m);
  ccx_fail(lock, fmt::format("the deck's *DYNAMIC step (period {:.6g} s) ended at t = {:.6g} s, before the coupled run's "
                             "end: give it a period of at least time.end", g->tper, *theta * g->tper));
}

// ccx's C files call these instead of pthread_create/pthread_join (build_ccx.sh renames them): the worker
// runs at once on the calling thread, the ccx thread, and its return value waits for the join. With one
// cpu (the launcher gives the FE one thread) ccx starts one worker per parallel section and joins it before
// it goes on, so this is the same computation, without a thread's creation per section (about 28 per
// explicit increment).
namespace {
thread_local std::map<unsigned long, void*> ccx_worker_result;
thread_local unsigned long ccx_worker_count = 0;
}  // namespace
extern "C" int wavestrike_ccx_pthread_create(pthread_t* thread, const pthread_attr_t* /*attr*/,
                                             void* (*start)(void*), void* arg) {
  const unsigned long id = ++ccx_worker_count;
  std::memset(thread, 0, sizeof(pthread_t));
  std::memcpy(thread, &id, std::min(sizeof(id), sizeof(pthread_t)));
  ccx_worker_result[id] = start(arg);
  return 0;
}
extern "C" int wavestrike_ccx_pthread_join(pthread_t thread, void** result) {
  unsigned long id = 0;
  std::memcpy(&id, &thread, std::min(sizeof(id), sizeof(pthread_t)));
  const auto it = ccx_worker_result.find(id);
  if (it == ccx_worker_result.end()) return ESRCH;
  if (result) *result = it->second;
  ccx_worker_result.erase(it);
  return 0;
}

int main(int argc, char** argv) {
  structure::BackendProgram program;
  program.name = "wavestrike-ccx";
  program.check = [](const std::string& case_file) {
    const CcxCase c = CcxCase::load(case_file);
    return fmt::format("CalculiX ccx 2.20 ({}D): deck {}, interface node set {}", c.dim, c.deck, c.interface);
  };
  program.make = [](const structure::RunContext& ctx) -> std::unique_ptr<structure::Backend> {
    return std::make_unique<CcxBackend>(CcxCase::load(ctx.case_file), ctx);
  };
  return structure::run_backend(argc, argv, program);
}
