#include "wavestrike/coupler/coupler.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupler/interface_work.hpp"
#include "wavestrike/coupler/schedule.hpp"
#include "wavestrike/coupling/mpi/link.hpp"
#include "wavestrike/coupling/protocol.hpp"

namespace wavestrike::coupler {

using common::SimClock;
using namespace coupling;
using coupling::mpi::Link;

namespace {
/// User + system CPU time of this process so far [s].
double process_cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// Long enough for the slowest participant's set-up (mesh, particles) before its Hello.
constexpr double kHandshakeTimeout_s = 600.0;

struct SideTimes {
  double compute_s = 0.0, wait_s = 0.0;  // as the participant reports them
  double coupler_wait_s = 0.0;           // the coupler's time blocked on this side
};

/// One history row, completed in two steps: the structure's work when the FE reports x(t+dt), the
/// fluid's when SPH reports it (with the next window's forces, or in its Bye).
struct Row {
  Window w;
  double dt_sph = 0, dt_fe = 0;
  double force[3] = {0, 0, 0};
  double work_structure = NAN, work_fluid = NAN;
};

std::string hex(std::uint64_t h) { return fmt::format("0x{:016x}", h); }

class Run {
 public:
  Run(const CouplingCase& c, mpi::JobComms& comms, std::string out)
      : case_(c),
        comms_(comms),
        out_(std::move(out)),
        sph_(comms.to_sph, "sph"),
        fe_(comms.to_fe, "fe"),
        schedule_(c),
        case_hash_(common::hash_file(c.file)) {}

  void handshake();
  void loop();
  void finish();

 private:
  [[noreturn]] void fail(const std::string& reason, int code = common::kExitRunFailed) {
    mpi::abort_job(comms_, window_, reason, code);
  }

  Bytes receive(Link& from, Link& other, const std::string& what, double timeout_s, double& wait_acc) {
    const double t0 = MPI_Wtime();
    Link* watch[] = {&other};
    try {
      Bytes b = from.receive(timeout_s, what, watch);
      wait_acc += MPI_Wtime() - t0;
      return b;
    } catch (const mpi::RemoteAbort& e) {
      mpi::abort_silently(comms_, window_, e.what());
    } catch (const mpi::WaitTimeout& e) {
      fail(e.what());
    }
  }

  template <typename M>
  M expect(Link& from, Link& other, MessageKind kind, std::int64_t window, M (*decode)(std::span<const std::byte>),
           double timeout_s, double& wait_acc) {
    const Bytes bytes = receive(from, other, fmt::format("{} for window {}", kind_name(kind), window), timeout_s,
                                wait_acc);
    try {
      const Header h = decode_header(bytes);
      if (h.kind != kind)
        fail(fmt::format("{} sent a {} (for window {}) where a {} was due; the participant left the coupling "
                         "loop or called the client out of order",
                         from.remote_name(), kind_name(h.kind), h.window, kind_name(kind)));
      if (window >= 0) check_window(h, window, from.remote_name());
      return decode(bytes);
    } catch (const ProtocolError& e) {
      fail(fmt::format("bad message from {}: {}", from.remote_name(), e.what()));
    }
  }

  void check_node_array(const std::vector<double>& v, const char* what, const std::string& who) {
    if (v.size() != n_values())
      fail(fmt::format("{} sent {} with {} values; expected {} nodes * {} = {}", who, what, v.size(),
                       setup_.node_ids.size(), setup_.dim, n_values()));
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]))
        fail(fmt::format("{} sent {} {} for interface node {} (component {}); the {} solution is unstable", who,
                         what, v[i], setup_.node_ids[i / setup_.dim], i % setup_.dim, who));
  }

  std::size_t n_values() const { return setup_.node_ids.size() * static_cast<std::size_t>(setup_.dim); }

  void reject(const std::string& error) {
    Welcome w;
    w.accepted = false;
    w.error = error;
    sph_.send(MessageKind::welcome, encode(w));
    fe_.send(MessageKind::welcome, encode(w));
    sph_.drain_sends(1.0);
    fe_.drain_sends(1.0);
    fail(error, common::kExitBadInput);
  }

  std::string check_hello(const Hello& h, Role role, int group_size) {
    if (h.role != role)
      return fmt::format("the {} link's program declared role {}", role_name(role), role_name(h.role));
    if (h.protocol_version != kProtocolVersion)
      return fmt::format("{} speaks coupling protocol version {}, the coupler version {}", role_name(role),
                         h.protocol_version, kProtocolVersion);
    if (h.case_hash != case_hash_)
      return fmt::format("case-file mismatch: the coupler read '{}' (hash {}) but {} read '{}' (hash {}); every "
                         "program of a coupled job must read the same case file",
                         case_.file, hex(case_hash_), role_name(role), h.case_path, hex(h.case_hash));
    if (h.group_size != group_size)
      return fmt::format("{} reports {} ranks, the job has {}", role_name(role), h.group_size, group_size);
    return {};
  }

  void write_row(const Row& r);
  void write_progress(bool final);
  void log_sub_cycling(const Window& w, double dt_fe);

  const CouplingCase& case_;
  mpi::JobComms& comms_;
  std::string out_;
  Link sph_, fe_;
  Schedule schedule_;
  std::uint64_t case_hash_;
  CouplingSetup setup_;
  std::int64_t window_ = -1;
  SideTimes sph_times_, fe_times_;
  common::HistoryWriter history_;
  double start_wall_ = 0.0, loop_start_ = 0.0, last_progress_ = -1.0, last_log_ = -1.0;
  double start_cpu_ = 0.0;  // process CPU time when start_wall_ was taken
  int last_logged_n_sub_ = -1, current_n_sub_ = 0;
  std::int64_t windows_ = 0, windows_relaxation_ = 0, n_sub_total_ = 0;
  int n_sub_min_ = 0, n_sub_max_ = 0;
  double work_structure_ = 0.0, work_fluid_ = 0.0;
  // The critical path of the job: per window, the longer of the two participants' compute times (they
  // run side by side). What the loop's wall time has beyond it is the coupling overhead: messages, the
  // coupler's own work, and the time a sleeping process takes to wake (DESIGN.md, "Waiting must not
  // burn a core"). compute_s as each side reports it is cumulative: marks hold the last pairing.
  double critical_compute_s_ = 0.0, sph_compute_mark_ = 0.0, fe_compute_mark_ = 0.0;
  void add_critical_compute(double sph_compute_s, double fe_compute_s) {
    critical_compute_s_ += std::max(sph_compute_s - sph_compute_mark_, fe_compute_s - fe_compute_mark_);
    sph_compute_mark_ = sph_compute_s;
    fe_compute_mark_ = fe_compute_s;
  }
  bool fluid_work_known_ = true;
};

void Run::handshake() {
  start_wall_ = MPI_Wtime();
  start_cpu_ = process_cpu_seconds();
  double ignore = 0.0;
  const Hello sph = expect(sph_, fe_, MessageKind::hello, -1, decode_hello, kHandshakeTimeout_s, ignore);
  const Hello fe = expect(fe_, sph_, MessageKind::hello, -1, decode_hello, kHandshakeTimeout_s, ignore);
  for (const std::string& e : {check_hello(sph, Role::sph, comms_.sph_size), check_hello(fe, Role::fe, comms_.fe_size)})
    if (!e.empty()) reject(e);
  if (!sph.node_ids.empty()) reject("sph sent interface nodes in its Hello; the FE side defines them");
  if (fe.dim != 2 && fe.dim != 3) reject(fmt::format("fe declared dimension {} (2 or 3)", fe.dim));
  if (fe.node_ids.empty()) reject("fe declared no interface nodes");
  if (fe.positions.size() != fe.node_ids.size() * static_cast<std::size_t>(fe.dim) ||
      fe.areas.size() != fe.node_ids.size())
    reject(fmt::format("fe declared {} interface nodes with {} position values and {} areas", fe.node_ids.size(),
                       fe.positions.size(), fe.areas.size()));
  std::set<std::int64_t> ids(fe.node_ids.begin(), fe.node_ids.end());
  if (ids.size() != fe.node_ids.size()) reject("fe declared an interface node id twice");
  const std::size_t per_facet = fe.dim == 2 ? 2 : 4;
  if (fe.facets.size() % per_facet != 0)
    reject(fmt::format("fe declared {} facet indices, not a multiple of {}", fe.facets.size(), per_facet));
  for (std::int32_t k : fe.facets)
    if (k < 0 || static_cast<std::size_t>(k) >= fe.node_ids.size())
      reject(fmt::format("fe declared a facet on node index {} ({} interface nodes)", k, fe.node_ids.size()));
  if (!sph.facets.empty()) reject("sph sent interface facets in its Hello; the FE side defines them");

  setup_.dim = fe.dim;
  setup_.node_ids = fe.node_ids;
  setup_.node_areas = fe.areas;
  setup_.initial_positions = fe.positions;
  setup_.facets = fe.facets;
  setup_.window_timeout_s = case_.window_timeout_s;
  setup_.relaxation_ticks = case_.relaxation_ticks;
  setup_.relaxation_constraints = case_.relaxation_constraints;
  setup_.end_ticks = case_.end_ticks;
  setup_.start_ticks = case_.relaxation_ticks > 0 ? 0 : case_.start_ticks;
  Welcome w;
  w.accepted = true;
  w.setup = setup_;
  const Bytes bytes = encode(w);
  sph_.send(MessageKind::welcome, bytes);
  fe_.send(MessageKind::welcome, bytes);
  spdlog::info("handshake: sph ({} rank{}), fe ({} rank{}), {} interface nodes in {}D, case hash {}, back end '{}'",
               comms_.sph_size, comms_.sph_size > 1 ? "s" : "", comms_.fe_size, comms_.fe_size > 1 ? "s" : "",
               setup_.node_ids.size(), setup_.dim, hex(case_hash_), case_.backend);
  if (case_.relaxation_ticks > 0)
    spdlog::info("phases: relaxation {:g} s (constraints: {}), then transient to {:g} s",
                 SimClock::seconds(case_.relaxation_ticks), case_.relaxation_constraints,
                 SimClock::seconds(case_.end_ticks));

  history_ = common::HistoryWriter(
      out_ + "/history.csv",
      {{"window", "-"}, {"phase", "0=relaxation/1=transient"}, {"t", "s"}, {"dt", "s"}, {"n_sub", "-"},
       {"dt_sph", "s"}, {"dt_fe", "s"}, {"force_x", "N"}, {"force_y", "N"}, {"force_z", "N"},
       {"work_structure", "J"}, {"work_structure_total", "J"}, {"work_fluid", "J"}, {"work_fluid_total", "J"}});
}

void Run::log_sub_cycling(const Window& w, double dt_fe) {
  const double now = MPI_Wtime();
  spdlog::debug("window {}: {} t = {:.9g} s, dt = {:.6g} s, n_sub = {}", w.index, phase_name(w.phase), w.t_start(),
                w.dt(), w.n_sub);
  // Every change of the sub-cycling ratio would flood the log when dt varies each window: log the
  // first, then changes at most once a second (history.csv has every window).
  if (w.n_sub != last_logged_n_sub_ && (last_logged_n_sub_ < 0 || now - last_log_ > 1.0)) {
    spdlog::info("window {}: sub-cycling n_sub = {} (dt = {:.6g} s, dt_fe = {:.6g} s, dt/dt_fe = {:.4g}{})", w.index,
                 w.n_sub, w.dt(), dt_fe, w.dt() / dt_fe, case_.n_sub.fixed ? ", fixed by the case" : "");
    last_logged_n_sub_ = w.n_sub;
    last_log_ = now;
  }
}

void Run::write_row(const Row& r) {
  if (std::isfinite(r.work_structure)) work_structure_ += r.work_structure;
  if (std::isfinite(r.work_fluid))
    work_fluid_ += r.work_fluid;
  else
    fluid_work_known_ = false;
  history_.row({static_cast<double>(r.w.index), static_cast<double>(r.w.phase), r.w.t_end(), r.w.dt(),
                static_cast<double>(r.w.n_sub), r.dt_sph, r.dt_fe, r.force[0], r.force[1], r.force[2], r.work_structure,
                work_structure_, r.work_fluid, fluid_work_known_ ? work_fluid_ : NAN});
}

void Run::write_progress(bool final) {
  const double now = MPI_Wtime();
  if (!final && now - last_progress_ < 0.5) return;
  last_progress_ = now;
  nlohmann::json p;
  p["t"] = SimClock::seconds(schedule_.elapsed_ticks());
  p["t_total"] = SimClock::seconds(schedule_.total_ticks());
  p["phase"] = phase_name(schedule_.phase());
  p["phase_t"] = SimClock::seconds(schedule_.t_ticks());
  p["window"] = windows_;
  p["n_sub"] = current_n_sub_;
  p["wall_s"] = now - start_wall_;
  p["done"] = final;
  try {
    common::write_text_atomic(out_ + "/progress.json", p.dump());
  } catch (const std::exception& e) {
    spdlog::warn("progress file: {}", e.what());  // progress is cosmetic; the run goes on
  }
}

void Run::loop() {
  loop_start_ = MPI_Wtime();
  std::vector<double> x_prev, forces_prev;
  Row row;
  bool have_row = false;
  for (;;) {
    window_ = schedule_.window_index();
    // 1. FE -> coupler: the interface at t and dt_fe (at the end of the run: the final state).
    StructureState st = expect(fe_, sph_, MessageKind::structure_state, window_, decode_structure_state,
                                     case_.window_timeout_s, fe_times_.coupler_wait_s);
    const Phase want_phase = schedule_.done() ? Phase::transient : schedule_.phase();
    if (st.phase != want_phase || st.t_ticks != schedule_.t_ticks())
      fail(fmt::format("fe reports its state at {} t = {} ticks; the coupler's clock is at {} t = {} ticks", phase_name(st.phase),
                       st.t_ticks, phase_name(want_phase), schedule_.t_ticks()));
    check_node_array(st.positions, "a position", "fe");
    check_node_array(st.velocities, "a velocity", "fe");
    if (!st.facet_active.empty() && st.facet_active.size() * (setup_.dim == 2 ? 2 : 4) != setup_.facets.size())
      fail(fmt::format("fe sent a facet mask of {} entries; the interface has {} facets", st.facet_active.size(),
                       setup_.facets.size() / (setup_.dim == 2 ? 2 : 4)));
    fe_times_.compute_s = st.compute_s;
    fe_times_.wait_s = st.wait_s;
    if (have_row) row.work_structure = interface_work(forces_prev, x_prev, st.positions);
    if (schedule_.done()) break;
    if (!(std::isfinite(st.dt_fe) && st.dt_fe > 0.0)) fail(fmt::format("fe proposed dt_fe = {}", st.dt_fe));

    // 2. coupler -> SPH: the nodes; SPH -> coupler: the forces on them and dt_sph.
    InterfaceState is;
    is.window = window_;
    is.phase = schedule_.phase();
    is.t_ticks = schedule_.t_ticks();
    is.constraints_active = schedule_.phase() == Phase::relaxation && case_.relaxation_constraints != "none";
    // Moved, not copied, through the message and back: with 1e5 nodes each copy is megabytes.
    is.positions = std::move(st.positions);
    is.velocities = std::move(st.velocities);
    is.facet_active = std::move(st.facet_active);
    sph_.send(MessageKind::interface_state, encode(is));
    st.positions = std::move(is.positions);
    FluidForces ff = expect(sph_, fe_, MessageKind::fluid_forces, window_, decode_fluid_forces,
                                  case_.window_timeout_s, sph_times_.coupler_wait_s);
    check_node_array(ff.forces, "a contact force", "sph");
    if (!(std::isfinite(ff.dt_sph) && ff.dt_sph > 0.0)) fail(fmt::format("sph proposed dt_sph = {}", ff.dt_sph));
    sph_times_.compute_s = ff.compute_s;
    sph_times_.wait_s = ff.wait_s;
    add_critical_compute(ff.compute_s, st.compute_s);
    if (have_row) {
      row.work_fluid = ff.work_previous;
      write_row(row);
    }

    // 3. the window: dt from dt_sph bounded by outputs, phase end and the sub-cycling cap.
    Window w;
    try {
      w = schedule_.next(ff.dt_sph, st.dt_fe);
    } catch (const std::exception& e) {
      fail(fmt::format("cannot schedule the window: {}", e.what()));
    }
    log_sub_cycling(w, st.dt_fe);

    // 4. to both before waiting on either, so SPH and the FE sub-steps run at the same time.
    row = Row{};
    row.w = w;
    row.dt_sph = ff.dt_sph;
    row.dt_fe = st.dt_fe;
    for (std::size_t i = 0; i < ff.forces.size(); ++i) row.force[i % setup_.dim] += ff.forces[i];
    have_row = true;

    sph_.send(MessageKind::window_command, encode(WindowCommand{w, {}}));
    WindowCommand to_fe{w, std::move(ff.forces)};
    fe_.send(MessageKind::window_command, encode(to_fe));
    x_prev = std::move(st.positions);
    forces_prev = std::move(to_fe.forces);

    ++windows_;
    if (w.phase == Phase::relaxation) ++windows_relaxation_;
    n_sub_total_ += w.n_sub;
    n_sub_min_ = windows_ == 1 ? w.n_sub : std::min(n_sub_min_, w.n_sub);
    n_sub_max_ = std::max(n_sub_max_, w.n_sub);
    current_n_sub_ = w.n_sub;
    if (w.write_restart) spdlog::info("window {}: end of relaxation at t = {:g} s: participants write restart files", w.index, w.t_end());
    schedule_.advance(w);
    write_progress(false);
  }

  // The end: both participants are waiting (SPH for nodes, FE for a command).
  window_ = schedule_.window_index();
  const EndRun end{window_, "end time reached"};
  sph_.send(MessageKind::end_run, encode(end));
  fe_.send(MessageKind::end_run, encode(end));
  const Bye bye_sph = expect(sph_, fe_, MessageKind::bye, window_, decode_bye, case_.window_timeout_s, sph_times_.coupler_wait_s);
  const Bye bye_fe = expect(fe_, sph_, MessageKind::bye, window_, decode_bye, case_.window_timeout_s, fe_times_.coupler_wait_s);
  sph_times_.compute_s = bye_sph.compute_s;
  sph_times_.wait_s = bye_sph.wait_s;
  fe_times_.compute_s = bye_fe.compute_s;
  fe_times_.wait_s = bye_fe.wait_s;
  add_critical_compute(bye_sph.compute_s, bye_fe.compute_s);
  if (have_row) {
    row.work_fluid = bye_sph.work_last;
    write_row(row);
  }
  sph_.drain_sends(1.0);
  fe_.drain_sends(1.0);
}

void Run::finish() {
  const double now = MPI_Wtime();
  write_progress(true);
  const double loop_wall = now - loop_start_;
  const double coupler_wait = sph_times_.coupler_wait_s + fe_times_.coupler_wait_s;
  nlohmann::json s;
  s["program"] = "wavestrike-coupler";
  s["case"] = case_.name;
  s["case_file"] = case_.file;
  s["case_hash"] = hex(case_hash_);
  s["status"] = "ok";
  s["backend"] = case_.backend;
  s["dim"] = setup_.dim;
  s["interface_nodes"] = setup_.node_ids.size();
  s["sph_ranks"] = comms_.sph_size;
  s["fe_ranks"] = comms_.fe_size;
  s["t_end"] = SimClock::seconds(case_.end_ticks);
  s["t_end_ticks"] = case_.end_ticks;
  s["relaxation_duration"] = SimClock::seconds(case_.relaxation_ticks);
  s["windows"] = windows_;
  s["windows_relaxation"] = windows_relaxation_;
  s["windows_transient"] = windows_ - windows_relaxation_;
  s["n_sub"] = {{"mode", case_.n_sub.fixed ? "fixed" : "auto"},
                {"mean", windows_ ? static_cast<double>(n_sub_total_) / static_cast<double>(windows_) : 0.0},
                {"min", n_sub_min_},
                {"max", n_sub_max_},
                {"total_fe_steps", n_sub_total_}};
  s["wall_time_s"] = now - start_wall_;
  // CPU time of the coupler over wall_time_s (the same interval): far below it when the coupler waits
  // without spinning. The process's start-up (MPI_Init, ~0.1 s of CPU) is in cpu_total_s only.
  const double cpu_now = process_cpu_seconds();
  s["cpu_s"] = cpu_now - start_cpu_;
  s["cpu_total_s"] = cpu_now;
  s["wall"] = {
      {"sph", {{"compute_s", sph_times_.compute_s}, {"wait_s", sph_times_.wait_s}}},
      {"fe", {{"compute_s", fe_times_.compute_s}, {"wait_s", fe_times_.wait_s}}},
      {"coupler",
       {{"loop_s", loop_wall},
        {"wait_for_sph_s", sph_times_.coupler_wait_s},
        {"wait_for_fe_s", fe_times_.coupler_wait_s},
        {"work_s", loop_wall - coupler_wait},
        {"work_per_window_us", windows_ ? 1e6 * (loop_wall - coupler_wait) / static_cast<double>(windows_) : 0.0},
        {"wall_per_window_us", windows_ ? 1e6 * loop_wall / static_cast<double>(windows_) : 0.0}}},
      {"critical_compute_s", critical_compute_s_}};
  // Share of the coupled loop's wall time in which neither participant computed on the critical path.
  s["coupling_overhead_fraction"] = loop_wall > 0 ? std::max(0.0, loop_wall - critical_compute_s_) / loop_wall : 0.0;
  s["energy"] = {{"work_structure_J", work_structure_},
                 {"work_fluid_J", fluid_work_known_ ? nlohmann::json(work_fluid_) : nlohmann::json(nullptr)},
                 {"note", "work of the contact forces on the interface nodes (from the forces held over each window "
                          "and the FE node displacements) and on the particles (as SPH reports it)"}};
  common::write_text_atomic(out_ + "/summary.json", s.dump(2) + "\n");
  spdlog::info("done: {} windows ({} relaxation), t = {:g} s, mean n_sub = {:.3g}, coupler work {:.1f} us/window, "
               "wall {:.2f} s",
               windows_, windows_relaxation_, SimClock::seconds(case_.end_ticks),
               windows_ ? static_cast<double>(n_sub_total_) / static_cast<double>(windows_) : 0.0,
               windows_ ? 1e6 * (loop_wall - coupler_wait) / static_cast<double>(windows_) : 0.0, now - start_wall_);
}

}  // namespace

void run_coupler(const CouplingCase& c, mpi::JobComms& comms, const std::string& out_dir) {
  Run run(c, comms, out_dir);
  run.handshake();
  run.loop();
  run.finish();
}

}  // namespace wavestrike::coupler
