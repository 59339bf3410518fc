#pragma once
// The coupling protocol: the messages the coupler and the participants exchange, and their binary
// encoding. No MPI here: a message is a byte buffer; the transport (mpi/link.hpp) sends it with the
// message kind as the MPI tag, so a receiver can look for one kind (an abort) without taking another.
//
// Every message starts with a header {magic, protocol version, kind, window index}. decode_* checks
// the magic, the version and the kind and that the buffer holds exactly one well-formed message;
// the receiver checks the window index (check_window) so a participant out of step stops the job
// with a message like "window 12: fe sent a StructureState for window 11".

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "wavestrike/coupling/window.hpp"

namespace wavestrike::coupling {

inline constexpr std::uint32_t kProtocolMagic = 0x50435357;  // "WSCP" little-endian
inline constexpr std::uint16_t kProtocolVersion = 5;  // 2: Welcome carries the transient start; 3: areas, not volumes; 4: interface facets; 5: per-window facet mask

/// A malformed, unexpected or out-of-step message. what() says who sent what, and in which window.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MessageKind : std::uint16_t {
  hello = 1,            ///< participant -> coupler: who I am, which case, (FE) the interface nodes
  welcome = 2,          ///< coupler -> participant: accepted or rejected, the coupling setup
  structure_state = 3,  ///< FE -> coupler: node positions and velocities at t, dt_fe
  interface_state = 4,  ///< coupler -> SPH: those nodes
  fluid_forces = 5,     ///< SPH -> coupler: contact force on every node, dt_sph
  window_command = 6,   ///< coupler -> both: the window (dt, n_sub, flags); to FE with the forces
  end_run = 7,          ///< coupler -> both: the run is over (no further window)
  bye = 8,              ///< participant -> coupler: finalised cleanly, final timings
  abort_job = 9,        ///< any -> any: stop the whole job, with the reason
};

const char* kind_name(MessageKind kind);

using Bytes = std::vector<std::byte>;

struct Header {
  MessageKind kind{};
  std::int64_t window = 0;
};

/// Reads only the header; throws ProtocolError on a bad magic, version or kind.
Header decode_header(std::span<const std::byte> bytes);

/// Throws ProtocolError if `got` is not `expected`, naming the sender and both windows.
void check_window(const Header& got, std::int64_t expected, const std::string& sender);

// ---- the messages ------------------------------------------------------------------------------
// Arrays of node data are node-major with `dim` values per node (x0 y0 [z0] x1 ...), SI units.
// Cumulative timings (compute_s, wait_s) are wall seconds of the sender's group rank 0 since its
// initialize(): time in the solver between coupling calls, and time blocked inside coupling calls.

struct Hello {
  Role role = Role::sph;
  std::uint16_t protocol_version = kProtocolVersion;
  std::uint64_t case_hash = 0;
  std::string case_path;
  std::int32_t group_size = 1;
  std::int32_t dim = 0;                 ///< FE: 2 or 3; SPH: 0 (takes the FE's)
  std::vector<std::int64_t> node_ids;   ///< FE only
  std::vector<double> positions;        ///< FE only, initial, node_count * dim
  std::vector<double> areas;            ///< FE only, tributary area per node, m^2 (2D: m^2 per metre)
  std::vector<std::int32_t> facets;     ///< FE only, optional: CouplingSetup::facets
};

struct Welcome {
  bool accepted = false;
  std::string error;  ///< why the coupler rejected the job (empty when accepted)
  CouplingSetup setup;
};

struct StructureState {
  std::int64_t window = 0;
  Phase phase = Phase::transient;
  std::int64_t t_ticks = 0;
  std::vector<double> positions, velocities;
  double dt_fe = 0.0;  ///< stable FE step at t, s
  /// Optional: 1 per facet (CouplingSetup::facets order) that still stands at t, 0 for one whose element
  /// has failed (eroded); empty: every facet stands (InterfaceState::facet_active).
  std::vector<std::uint8_t> facet_active;
  double compute_s = 0.0, wait_s = 0.0;
};

struct FluidForces {
  std::int64_t window = 0;
  std::vector<double> forces;  ///< contact force on every interface node, N (3D) or N/m (2D)
  double dt_sph = 0.0;         ///< stable SPH step at t, s
  double work_previous = 0.0;  ///< work of the contact forces on the particles in the previous window, J (NaN: not computed)
  double compute_s = 0.0, wait_s = 0.0;
};

struct WindowCommand {
  Window window;
  std::vector<double> forces;  ///< to FE: the forces to hold over the sub-steps; to SPH: empty
};

struct EndRun {
  std::int64_t window = 0;  ///< the index the next window would have had
  std::string reason;
};

struct Bye {
  std::int64_t window = 0;
  double work_last = 0.0;  ///< SPH: work on the particles in the last window, J (NaN: not computed)
  double compute_s = 0.0, wait_s = 0.0;
};

struct AbortJob {
  Role role = Role::coupler;
  std::int32_t rank = 0;  ///< rank in the sender's own group
  std::int64_t window = -1;
  std::string reason;
};

Bytes encode(const Hello& m);
Bytes encode(const Welcome& m);
Bytes encode(const StructureState& m);
Bytes encode(const InterfaceState& m);
Bytes encode(const FluidForces& m);
Bytes encode(const WindowCommand& m);
Bytes encode(const EndRun& m);
Bytes encode(const Bye& m);
Bytes encode(const AbortJob& m);

Hello decode_hello(std::span<const std::byte> bytes);
Welcome decode_welcome(std::span<const std::byte> bytes);
StructureState decode_structure_state(std::span<const std::byte> bytes);
InterfaceState decode_interface_state(std::span<const std::byte> bytes);
FluidForces decode_fluid_forces(std::span<const std::byte> bytes);
WindowCommand decode_window_command(std::span<const std::byte> bytes);
EndRun decode_end_run(std::span<const std::byte> bytes);
Bye decode_bye(std::span<const std::byte> bytes);
AbortJob decode_abort_job(std::span<const std::byte> bytes);

}  // namespace wavestrike::coupling
