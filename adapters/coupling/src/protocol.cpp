#include "wavestrike/coupling/protocol.hpp"

#include <fmt/format.h>

#include "byte_buffer.hpp"

namespace wavestrike::coupling {

using detail::Reader;
using detail::Writer;

const char* kind_name(MessageKind kind) {
  switch (kind) {
    case MessageKind::hello: return "Hello";
    case MessageKind::welcome: return "Welcome";
    case MessageKind::structure_state: return "StructureState";
    case MessageKind::interface_state: return "InterfaceState";
    case MessageKind::fluid_forces: return "FluidForces";
    case MessageKind::window_command: return "WindowCommand";
    case MessageKind::end_run: return "EndRun";
    case MessageKind::bye: return "Bye";
    case MessageKind::abort_job: return "AbortJob";
  }
  return "unknown";
}

namespace detail {
void Reader::finish() const {
  if (pos_ != bytes_.size())
    throw ProtocolError(fmt::format("{} message has {} unexpected trailing bytes (the sender speaks another "
                                    "version of the protocol?)",
                                    message_, bytes_.size() - pos_));
}
void Reader::short_buffer(const char* field) const {
  throw ProtocolError(fmt::format("{} message truncated at field '{}' ({} bytes in all)", message_, field,
                                  bytes_.size()));
}
}  // namespace detail

namespace {

constexpr std::uint16_t kMaxKind = static_cast<std::uint16_t>(MessageKind::abort_job);

Writer start(MessageKind kind, std::int64_t window) {
  Writer w;
  w.put<std::uint32_t>(kProtocolMagic);
  w.put<std::uint16_t>(kProtocolVersion);
  w.put<std::uint16_t>(static_cast<std::uint16_t>(kind));
  w.put<std::int64_t>(window);
  return w;
}

Header read_header(Reader& r) {
  const auto magic = r.get<std::uint32_t>("magic");
  if (magic != kProtocolMagic)
    throw ProtocolError(fmt::format("not a wavestrike coupling message (magic 0x{:08x}, expected 0x{:08x})",
                                    magic, kProtocolMagic));
  const auto version = r.get<std::uint16_t>("version");
  if (version != kProtocolVersion)
    throw ProtocolError(fmt::format("coupling protocol version {} received, this program speaks version {}; "
                                    "rebuild all programs of the job from one source tree",
                                    version, kProtocolVersion));
  const auto kind = r.get<std::uint16_t>("kind");
  if (kind == 0 || kind > kMaxKind) throw ProtocolError(fmt::format("unknown coupling message kind {}", kind));
  Header h;
  h.kind = static_cast<MessageKind>(kind);
  h.window = r.get<std::int64_t>("window");
  return h;
}

Reader open(std::span<const std::byte> bytes, MessageKind expected, Header* header = nullptr) {
  Reader r(bytes, kind_name(expected));
  const Header h = read_header(r);
  if (h.kind != expected)
    throw ProtocolError(fmt::format("expected a {} message, got a {} message (window {})", kind_name(expected),
                                    kind_name(h.kind), h.window));
  if (header) *header = h;
  return r;
}

Role get_role(Reader& r) {
  const auto v = r.get<std::uint8_t>("role");
  if (v > 2) throw ProtocolError(fmt::format("unknown role {}", v));
  return static_cast<Role>(v);
}

Phase get_phase(Reader& r) {
  const auto v = r.get<std::uint8_t>("phase");
  if (v > 1) throw ProtocolError(fmt::format("unknown phase {}", v));
  return static_cast<Phase>(v);
}

}  // namespace

Header decode_header(std::span<const std::byte> bytes) {
  Reader r(bytes, "coupling");
  return read_header(r);
}

void check_window(const Header& got, std::int64_t expected, const std::string& sender) {
  if (got.window != expected)
    throw ProtocolError(fmt::format("window {}: {} sent a {} for window {}; the participants are out of step "
                                    "(a participant skipped or repeated a coupling call)",
                                    expected, sender, kind_name(got.kind), got.window));
}

// ---- Hello -------------------------------------------------------------------------------------
Bytes encode(const Hello& m) {
  Writer w = start(MessageKind::hello, -1);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(m.role));
  w.put<std::uint16_t>(m.protocol_version);
  w.put<std::uint64_t>(m.case_hash);
  w.put_string(m.case_path);
  w.put<std::int32_t>(m.group_size);
  w.put<std::int32_t>(m.dim);
  w.put_array(m.node_ids);
  w.put_array(m.positions);
  w.put_array(m.areas);
  w.put_array(m.facets);
  return w.take();
}

Hello decode_hello(std::span<const std::byte> bytes) {
  Reader r = open(bytes, MessageKind::hello);
  Hello m;
  m.role = get_role(r);
  m.protocol_version = r.get<std::uint16_t>("protocol_version");
  m.case_hash = r.get<std::uint64_t>("case_hash");
  m.case_path = r.get_string("case_path");
  m.group_size = r.get<std::int32_t>("group_size");
  m.dim = r.get<std::int32_t>("dim");
  m.node_ids = r.get_array<std::int64_t>("node_ids");
  m.positions = r.get_array<double>("positions");
  m.areas = r.get_array<double>("areas");
  m.facets = r.get_array<std::int32_t>("facets");
  r.finish();
  return m;
}

// ---- Welcome -----------------------------------------------------------------------------------
Bytes encode(const Welcome& m) {
  Writer w = start(MessageKind::welcome, -1);
  w.put<std::uint8_t>(m.accepted ? 1 : 0);
  w.put_string(m.error);
  const CouplingSetup& s = m.setup;
  w.put<std::int32_t>(s.dim);
  w.put_array(s.node_ids);
  w.put_array(s.node_areas);
  w.put_array(s.initial_positions);
  w.put_array(s.facets);
  w.put<double>(s.window_timeout_s);
  w.put<std::int64_t>(s.relaxation_ticks);
  w.put_string(s.relaxation_constraints);
  w.put<std::int64_t>(s.end_ticks);
  w.put<std::int64_t>(s.start_ticks);
  return w.take();
}

Welcome decode_welcome(std::span<const std::byte> bytes) {
  Reader r = open(bytes, MessageKind::welcome);
  Welcome m;
  m.accepted = r.get<std::uint8_t>("accepted") != 0;
  m.error = r.get_string("error");
  CouplingSetup& s = m.setup;
  s.dim = r.get<std::int32_t>("dim");
  s.node_ids = r.get_array<std::int64_t>("node_ids");
  s.node_areas = r.get_array<double>("node_areas");
  s.initial_positions = r.get_array<double>("initial_positions");
  s.facets = r.get_array<std::int32_t>("facets");
  s.window_timeout_s = r.get<double>("window_timeout_s");
  s.relaxation_ticks = r.get<std::int64_t>("relaxation_ticks");
  s.relaxation_constraints = r.get_string("relaxation_constraints");
  s.end_ticks = r.get<std::int64_t>("end_ticks");
  s.start_ticks = r.get<std::int64_t>("start_ticks");
  r.finish();
  return m;
}

// ---- StructureState ----------------------------------------------------------------------------
Bytes encode(const StructureState& m) {
  Writer w = start(MessageKind::structure_state, m.window);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(m.phase));
  w.put<std::int64_t>(m.t_ticks);
  w.put_array(m.positions);
  w.put_array(m.velocities);
  w.put<double>(m.dt_fe);
  w.put_array(m.facet_active);
  w.put<double>(m.compute_s);
  w.put<double>(m.wait_s);
  return w.take();
}

StructureState decode_structure_state(std::span<const std::byte> bytes) {
  Header h;
  Reader r = open(bytes, MessageKind::structure_state, &h);
  StructureState m;
  m.window = h.window;
  m.phase = get_phase(r);
  m.t_ticks = r.get<std::int64_t>("t_ticks");
  m.positions = r.get_array<double>("positions");
  m.velocities = r.get_array<double>("velocities");
  m.dt_fe = r.get<double>("dt_fe");
  m.facet_active = r.get_array<std::uint8_t>("facet_active");
  m.compute_s = r.get<double>("compute_s");
  m.wait_s = r.get<double>("wait_s");
  r.finish();
  return m;
}

// ---- InterfaceState ----------------------------------------------------------------------------
Bytes encode(const InterfaceState& m) {
  Writer w = start(MessageKind::interface_state, m.window);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(m.phase));
  w.put<std::int64_t>(m.t_ticks);
  w.put<std::uint8_t>(m.constraints_active ? 1 : 0);
  w.put_array(m.positions);
  w.put_array(m.velocities);
  w.put_array(m.facet_active);
  return w.take();
}

InterfaceState decode_interface_state(std::span<const std::byte> bytes) {
  Header h;
  Reader r = open(bytes, MessageKind::interface_state, &h);
  InterfaceState m;
  m.window = h.window;
  m.phase = get_phase(r);
  m.t_ticks = r.get<std::int64_t>("t_ticks");
  m.constraints_active = r.get<std::uint8_t>("constraints_active") != 0;
  m.positions = r.get_array<double>("positions");
  m.velocities = r.get_array<double>("velocities");
  m.facet_active = r.get_array<std::uint8_t>("facet_active");
  r.finish();
  return m;
}

// ---- FluidForces -------------------------------------------------------------------------------
Bytes encode(const FluidForces& m) {
  Writer w = start(MessageKind::fluid_forces, m.window);
  w.put_array(m.forces);
  w.put<double>(m.dt_sph);
  w.put<double>(m.work_previous);
  w.put<double>(m.compute_s);
  w.put<double>(m.wait_s);
  return w.take();
}

FluidForces decode_fluid_forces(std::span<const std::byte> bytes) {
  Header h;
  Reader r = open(bytes, MessageKind::fluid_forces, &h);
  FluidForces m;
  m.window = h.window;
  m.forces = r.get_array<double>("forces");
  m.dt_sph = r.get<double>("dt_sph");
  m.work_previous = r.get<double>("work_previous");
  m.compute_s = r.get<double>("compute_s");
  m.wait_s = r.get<double>("wait_s");
  r.finish();
  return m;
}

// ---- WindowCommand -----------------------------------------------------------------------------
namespace {
enum WindowFlags : std::uint8_t {
  kConstraints = 1,
  kOutput = 2,
  kRestart = 4,
  kEndsPhase = 8,
  kEndsRun = 16,
};
}

Bytes encode(const WindowCommand& m) {
  const Window& win = m.window;
  Writer w = start(MessageKind::window_command, win.index);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(win.phase));
  w.put<std::int64_t>(win.t_ticks);
  w.put<std::int64_t>(win.dt_ticks);
  w.put<std::int32_t>(win.n_sub);
  std::uint8_t flags = 0;
  if (win.constraints_active) flags |= kConstraints;
  if (win.write_output) flags |= kOutput;
  if (win.write_restart) flags |= kRestart;
  if (win.ends_phase) flags |= kEndsPhase;
  if (win.ends_run) flags |= kEndsRun;
  w.put<std::uint8_t>(flags);
  w.put_array(m.forces);
  return w.take();
}

WindowCommand decode_window_command(std::span<const std::byte> bytes) {
  Header h;
  Reader r = open(bytes, MessageKind::window_command, &h);
  WindowCommand m;
  Window& win = m.window;
  win.index = h.window;
  win.phase = get_phase(r);
  win.t_ticks = r.get<std::int64_t>("t_ticks");
  win.dt_ticks = r.get<std::int64_t>("dt_ticks");
  win.n_sub = r.get<std::int32_t>("n_sub");
  const auto flags = r.get<std::uint8_t>("flags");
  win.constraints_active = flags & kConstraints;
  win.write_output = flags & kOutput;
  win.write_restart = flags & kRestart;
  win.ends_phase = flags & kEndsPhase;
  win.ends_run = flags & kEndsRun;
  m.forces = r.get_array<double>("forces");
  r.finish();
  if (win.dt_ticks < 1 || win.n_sub < 1 || win.t_ticks < 0)
    throw ProtocolError(fmt::format("window {}: WindowCommand with t_ticks = {}, dt_ticks = {}, n_sub = {} "
                                    "(need t >= 0, dt >= 1 tick, n_sub >= 1)",
                                    win.index, win.t_ticks, win.dt_ticks, win.n_sub));
  return m;
}

// ---- EndRun, Bye, AbortJob ---------------------------------------------------------------------
Bytes encode(const EndRun& m) {
  Writer w = start(MessageKind::end_run, m.window);
  w.put_string(m.reason);
  return w.take();
}

EndRun decode_end_run(std::span<const std::byte> bytes) {
  Header h;
  Reader r = open(bytes, MessageKind::end_run, &h);
  EndRun m;
  m.window = h.window;
  m.reason = r.get_string("reason");
  r.finish();
  return m;
}

Bytes encode(const Bye& m) {
  Writer w = start(MessageKind::bye, m.window);
  w.put<double>(m.work_last);
  w.put<double>(m.compute_s);
  w.put<double>(m.wait_s);
  return w.take();
}

Bye decode_bye(std::span<const std::byte> bytes) {
  Header h;
  Reader r = open(bytes, MessageKind::bye, &h);
  Bye m;
  m.window = h.window;
  m.work_last = r.get<double>("work_last");
  m.compute_s = r.get<double>("compute_s");
  m.wait_s = r.get<double>("wait_s");
  r.finish();
  return m;
}

Bytes encode(const AbortJob& m) {
  Writer w = start(MessageKind::abort_job, m.window);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(m.role));
  w.put<std::int32_t>(m.rank);
  w.put_string(m.reason);
  return w.take();
}

AbortJob decode_abort_job(std::span<const std::byte> bytes) {
  Header h;
  Reader r = open(bytes, MessageKind::abort_job, &h);
  AbortJob m;
  m.window = h.window;
  m.role = get_role(r);
  m.rank = r.get<std::int32_t>("rank");
  m.reason = r.get_string("reason");
  r.finish();
  return m;
}

}  // namespace wavestrike::coupling
