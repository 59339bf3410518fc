#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "wavestrike/coupling/protocol.hpp"

using namespace wavestrike::coupling;

namespace {
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "(no error)";
}

FluidForces fluid_forces(std::int64_t window, std::vector<double> forces = {}) {
  FluidForces f;
  f.window = window;
  f.forces = std::move(forces);
  return f;
}
}  // namespace

TEST(Protocol, HelloRoundTrip) {
  Hello h;
  h.role = Role::fe;
  h.case_hash = 0x0123456789abcdefull;
  h.case_path = "/cases/ditching/case.yaml";
  h.group_size = 3;
  h.dim = 3;
  h.node_ids = {7, 9, 11};
  h.positions = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  h.areas = {0.1, 0.2, 0.3};
  h.facets = {0, 1, 2, 2};
  const Hello d = decode_hello(encode(h));
  EXPECT_EQ(d.role, Role::fe);
  EXPECT_EQ(d.protocol_version, kProtocolVersion);
  EXPECT_EQ(d.case_hash, h.case_hash);
  EXPECT_EQ(d.case_path, h.case_path);
  EXPECT_EQ(d.group_size, 3);
  EXPECT_EQ(d.dim, 3);
  EXPECT_EQ(d.node_ids, h.node_ids);
  EXPECT_EQ(d.positions, h.positions);
  EXPECT_EQ(d.areas, h.areas);
  h.facets = {0, 1, 2, 2};
}

TEST(Protocol, WelcomeRoundTrip) {
  Welcome w;
  w.accepted = false;
  w.error = "case-file mismatch";
  w.setup.dim = 2;
  w.setup.node_ids = {1, 2};
  w.setup.node_areas = {1e-4, 2e-4};
  w.setup.initial_positions = {0, 1, 2, 3};
  w.setup.facets = {0, 1};
  w.setup.window_timeout_s = 12.5;
  w.setup.relaxation_ticks = 500000000000;
  w.setup.relaxation_constraints = "no_rotation";
  w.setup.end_ticks = 2000000000000;
  w.setup.start_ticks = 500000000000;
  const Welcome d = decode_welcome(encode(w));
  EXPECT_FALSE(d.accepted);
  EXPECT_EQ(d.error, w.error);
  EXPECT_EQ(d.setup.dim, 2);
  EXPECT_EQ(d.setup.node_ids, w.setup.node_ids);
  EXPECT_EQ(d.setup.node_areas, w.setup.node_areas);
  EXPECT_EQ(d.setup.initial_positions, w.setup.initial_positions);
  EXPECT_EQ(d.setup.facets, w.setup.facets);
  EXPECT_EQ(d.setup.window_timeout_s, 12.5);
  EXPECT_EQ(d.setup.relaxation_ticks, w.setup.relaxation_ticks);
  EXPECT_EQ(d.setup.relaxation_constraints, "no_rotation");
  EXPECT_EQ(d.setup.end_ticks, w.setup.end_ticks);
  EXPECT_EQ(d.setup.start_ticks, w.setup.start_ticks);
}

TEST(Protocol, StateAndForcesRoundTrip) {
  StructureState s;
  s.window = 12;
  s.phase = Phase::relaxation;
  s.t_ticks = 123456789;
  s.positions = {1.5, -2.5};
  s.velocities = {0.25, 0.125};
  s.dt_fe = 1.5e-5;
  s.facet_active = {1, 0, 1};
  s.compute_s = 3.0;
  s.wait_s = 4.0;
  const StructureState ds = decode_structure_state(encode(s));
  EXPECT_EQ(ds.window, 12);
  EXPECT_EQ(ds.phase, Phase::relaxation);
  EXPECT_EQ(ds.t_ticks, 123456789);
  EXPECT_EQ(ds.positions, s.positions);
  EXPECT_EQ(ds.velocities, s.velocities);
  EXPECT_EQ(ds.dt_fe, 1.5e-5);
  EXPECT_EQ(ds.facet_active, s.facet_active);
  EXPECT_EQ(ds.compute_s, 3.0);
  EXPECT_EQ(ds.wait_s, 4.0);

  InterfaceState i;
  i.window = 5;
  i.phase = Phase::transient;
  i.t_ticks = 42;
  i.constraints_active = true;
  i.positions = {1, 2, 3};
  i.velocities = {4, 5, 6};
  i.facet_active = {0, 1};
  const InterfaceState di = decode_interface_state(encode(i));
  EXPECT_EQ(di.window, 5);
  EXPECT_EQ(di.t_ticks, 42);
  EXPECT_TRUE(di.constraints_active);
  EXPECT_EQ(di.positions, i.positions);
  EXPECT_EQ(di.velocities, i.velocities);
  EXPECT_EQ(di.facet_active, i.facet_active);
  // an empty mask (every facet stands) round-trips empty
  i.facet_active.clear();
  EXPECT_TRUE(decode_interface_state(encode(i)).facet_active.empty());

  FluidForces f;
  f.window = 6;
  f.forces = {10, 20, 30};
  f.dt_sph = 1e-4;
  f.work_previous = std::nan("");
  const FluidForces df = decode_fluid_forces(encode(f));
  EXPECT_EQ(df.window, 6);
  EXPECT_EQ(df.forces, f.forces);
  EXPECT_EQ(df.dt_sph, 1e-4);
  EXPECT_TRUE(std::isnan(df.work_previous));
}

TEST(Protocol, WindowCommandRoundTripKeepsEveryFlag) {
  for (int flags = 0; flags < 32; ++flags) {
    WindowCommand c;
    c.window.index = 99;
    c.window.phase = (flags & 1) ? Phase::relaxation : Phase::transient;
    c.window.t_ticks = 1000;
    c.window.dt_ticks = 77;
    c.window.n_sub = 8;
    c.window.constraints_active = flags & 1;
    c.window.write_output = flags & 2;
    c.window.write_restart = flags & 4;
    c.window.ends_phase = flags & 8;
    c.window.ends_run = flags & 16;
    c.forces = {1.0, -1.0};
    const WindowCommand d = decode_window_command(encode(c));
    EXPECT_EQ(d.window.index, 99);
    EXPECT_EQ(d.window.phase, c.window.phase);
    EXPECT_EQ(d.window.t_ticks, 1000);
    EXPECT_EQ(d.window.dt_ticks, 77);
    EXPECT_EQ(d.window.n_sub, 8);
    EXPECT_EQ(d.window.constraints_active, c.window.constraints_active);
    EXPECT_EQ(d.window.write_output, c.window.write_output);
    EXPECT_EQ(d.window.write_restart, c.window.write_restart);
    EXPECT_EQ(d.window.ends_phase, c.window.ends_phase);
    EXPECT_EQ(d.window.ends_run, c.window.ends_run);
    EXPECT_EQ(d.forces, c.forces);
  }
}

TEST(Protocol, EndByeAbortRoundTrip) {
  const EndRun e = decode_end_run(encode(EndRun{40, "end time reached"}));
  EXPECT_EQ(e.window, 40);
  EXPECT_EQ(e.reason, "end time reached");
  const Bye b = decode_bye(encode(Bye{40, 1.25, 2.0, 3.0}));
  EXPECT_EQ(b.window, 40);
  EXPECT_EQ(b.work_last, 1.25);
  EXPECT_EQ(b.compute_s, 2.0);
  EXPECT_EQ(b.wait_s, 3.0);
  const AbortJob a = decode_abort_job(encode(AbortJob{Role::sph, 3, 17, "NaN density"}));
  EXPECT_EQ(a.role, Role::sph);
  EXPECT_EQ(a.rank, 3);
  EXPECT_EQ(a.window, 17);
  EXPECT_EQ(a.reason, "NaN density");
}

TEST(Protocol, HeaderCarriesKindAndWindow) {
  const Header h = decode_header(encode(fluid_forces(31)));
  EXPECT_EQ(h.kind, MessageKind::fluid_forces);
  EXPECT_EQ(h.window, 31);
}

TEST(Protocol, WrongKindIsAnError) {
  const Bytes b = encode(Bye{3, 0, 0, 0});
  const std::string e = error_of([&] { decode_structure_state(b); });
  EXPECT_NE(e.find("expected a StructureState message, got a Bye message"), std::string::npos) << e;
}

TEST(Protocol, BadMagicVersionKindAreErrors) {
  Bytes b = encode(EndRun{1, "x"});
  Bytes bad = b;
  bad[0] = std::byte{0};
  EXPECT_NE(error_of([&] { decode_end_run(bad); }).find("not a wavestrike coupling message"), std::string::npos);
  bad = b;
  bad[4] = std::byte{9};  // version, low byte
  EXPECT_NE(error_of([&] { decode_end_run(bad); }).find("protocol version 9"), std::string::npos);
  bad = b;
  bad[6] = std::byte{99};  // kind, low byte
  EXPECT_NE(error_of([&] { decode_header(bad); }).find("unknown coupling message kind 99"), std::string::npos);
}

TEST(Protocol, TruncatedAndTrailingBytesAreErrors) {
  const Bytes b = encode(fluid_forces(2, {1, 2, 3, 4}));
  for (std::size_t cut = 0; cut < b.size(); ++cut) {
    const Bytes shorter(b.begin(), b.begin() + static_cast<long>(cut));
    EXPECT_THROW(decode_fluid_forces(shorter), ProtocolError) << "cut at " << cut;
  }
  Bytes longer = b;
  longer.push_back(std::byte{0});
  EXPECT_NE(error_of([&] { decode_fluid_forces(longer); }).find("trailing bytes"), std::string::npos);
}

TEST(Protocol, HugeArrayLengthIsAnErrorNotAnAllocation) {
  Bytes b = encode(fluid_forces(2, {1.0}));
  // The forces array length sits right after the 16-byte header: make it absurd.
  const std::uint64_t absurd = 1ull << 60;
  std::memcpy(b.data() + 16, &absurd, sizeof absurd);
  EXPECT_THROW(decode_fluid_forces(b), ProtocolError);
}

TEST(Protocol, StaleWindowIsAnErrorNamingBothWindows) {
  StructureState s;
  s.window = 11;
  const Header h = decode_header(encode(s));
  EXPECT_NO_THROW(check_window(h, 11, "fe"));
  const std::string e = error_of([&] { check_window(h, 12, "fe"); });
  EXPECT_NE(e.find("window 12: fe sent a StructureState for window 11"), std::string::npos) << e;
}

TEST(Protocol, ImpossibleWindowCommandIsRejected) {
  WindowCommand c;
  c.window.dt_ticks = 0;
  EXPECT_THROW(decode_window_command(encode(c)), ProtocolError);
  c.window.dt_ticks = 5;
  c.window.n_sub = 0;
  EXPECT_THROW(decode_window_command(encode(c)), ProtocolError);
}
