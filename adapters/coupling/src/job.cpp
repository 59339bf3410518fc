#include "wavestrike/coupling/mpi/job.hpp"

#include <fmt/format.h>
#include <time.h>

#include <cstdio>
#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/coupling/mpi/link.hpp"
#include "wavestrike/coupling/protocol.hpp"

namespace wavestrike::coupling::mpi {

namespace {
// Tags of MPI_Intercomm_create, one per link, so the coupler can build both without crosstalk.
constexpr int kTagLinkSph = 4101;
constexpr int kTagLinkFe = 4102;
// Programs reach the start-up at different times (each loads its case first); generous.
constexpr double kStartupTimeout_s = 600.0;

[[noreturn]] void bad_layout(int world_rank, const std::string& problem) {
  if (world_rank == 0) {
    std::fprintf(stderr,
                 "wavestrike-coupling: %s\n  a coupled job is one MPMD line: mpirun -np 1 wavestrike-coupler "
                 "CASE : -np Ns wavestrike-sph CASE : -np 1 <fe back end> CASE (the `wavestrike run` "
                 "launcher builds it)\n",
                 problem.c_str());
    std::fflush(stderr);
  }
  MPI_Abort(MPI_COMM_WORLD, common::kExitBadInput);
  std::abort();
}

void sleep_s(double s) {
  timespec ts{static_cast<time_t>(s), static_cast<long>((s - static_cast<double>(static_cast<time_t>(s))) * 1e9)};
  nanosleep(&ts, nullptr);
}
}  // namespace

JobComms connect(Role role, int* argc, char*** argv) {
  JobComms c;
  c.role = role;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    c.owns_mpi = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &c.world_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &c.world_size);

  // Every rank learns the whole layout, so every rank reaches the same verdict on a bad job line.
  const int mine = static_cast<int>(role);
  std::vector<int> roles(static_cast<std::size_t>(c.world_size));
  // Non-blocking, with sleeps: a program that is slow to get here (long set-up before its
  // Participant) must not make the others spin a core in a blocking collective.
  MPI_Request request;
  MPI_Iallgather(&mine, 1, MPI_INT, roles.data(), 1, MPI_INT, MPI_COMM_WORLD, &request);
  const double deadline = MPI_Wtime() + kStartupTimeout_s;
  for (Backoff backoff;;) {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) break;
    if (MPI_Wtime() > deadline) {
      std::fprintf(stderr,
                   "wavestrike-coupling: %s (world rank %d): not every program of the job reached its coupling "
                   "start-up within %.0f s\n",
                   role_name(role), c.world_rank, kStartupTimeout_s);
      std::fflush(stderr);
      MPI_Abort(MPI_COMM_WORLD, common::kExitRunFailed);
    }
    backoff.sleep();
  }
  int n_coupler = 0, first_coupler = -1, first_sph = -1, first_fe = -1;
  for (int r = 0; r < c.world_size; ++r) {
    const int v = roles[static_cast<std::size_t>(r)];
    if (v == static_cast<int>(Role::coupler)) {
      ++n_coupler;
      if (first_coupler < 0) first_coupler = r;
    } else if (v == static_cast<int>(Role::sph)) {
      ++c.sph_size;
      if (first_sph < 0) first_sph = r;
    } else if (v == static_cast<int>(Role::fe)) {
      ++c.fe_size;
      if (first_fe < 0) first_fe = r;
    } else {
      bad_layout(c.world_rank, fmt::format("world rank {} declared an unknown role {}", r, v));
    }
  }
  if (n_coupler != 1)
    bad_layout(c.world_rank, fmt::format("the job has {} coupler ranks; it needs exactly 1", n_coupler));
  if (c.sph_size == 0) bad_layout(c.world_rank, "the job has no sph ranks");
  if (c.fe_size == 0) bad_layout(c.world_rank, "the job has no fe (structure back end) ranks");

  MPI_Comm_split(MPI_COMM_WORLD, mine, c.world_rank, &c.app);
  MPI_Comm_rank(c.app, &c.app_rank);
  MPI_Comm_size(c.app, &c.app_size);
  switch (role) {
    case Role::coupler:
      MPI_Intercomm_create(c.app, 0, MPI_COMM_WORLD, first_sph, kTagLinkSph, &c.to_sph);
      MPI_Intercomm_create(c.app, 0, MPI_COMM_WORLD, first_fe, kTagLinkFe, &c.to_fe);
      break;
    case Role::sph:
      MPI_Intercomm_create(c.app, 0, MPI_COMM_WORLD, first_coupler, kTagLinkSph, &c.to_coupler);
      break;
    case Role::fe:
      MPI_Intercomm_create(c.app, 0, MPI_COMM_WORLD, first_coupler, kTagLinkFe, &c.to_coupler);
      break;
  }
  return c;
}

void disconnect(JobComms& c) {
  // MPI_Finalize synchronises the whole job and spins while it waits; a program that ends first (the
  // FE, while SPH still writes its last fields) would burn a core in it. Meet in a non-blocking
  // barrier with sleeps first, so the blocking part is short. Every program of the job calls
  // disconnect() (through Participant::finalize() or the coupler's main), so the barrier matches.
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) {
    MPI_Request request;
    MPI_Ibarrier(MPI_COMM_WORLD, &request);
    const double deadline = MPI_Wtime() + kStartupTimeout_s;
    int done = 0;
    for (Backoff backoff; !done && MPI_Wtime() < deadline; backoff.sleep())
      MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (!done) MPI_Request_free(&request);
  }
  for (MPI_Comm* comm : {&c.to_coupler, &c.to_sph, &c.to_fe, &c.app})
    if (*comm != MPI_COMM_NULL) MPI_Comm_free(comm);
  if (c.owns_mpi) {
    if (!finalised) MPI_Finalize();
    c.owns_mpi = false;
  }
}

namespace {
void print_reason(const JobComms& c, long long window, const std::string& reason) {
  if (window >= 0)
    std::fprintf(stderr, "wavestrike-coupling: %s rank %d, window %lld: %s\n", role_name(c.role), c.app_rank,
                 window, reason.c_str());
  else
    std::fprintf(stderr, "wavestrike-coupling: %s rank %d: %s\n", role_name(c.role), c.app_rank, reason.c_str());
  std::fflush(stderr);
}

[[noreturn]] void stop_everything(int exit_code) {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::_Exit(exit_code);
}
}  // namespace

void abort_job(const JobComms& c, long long window, const std::string& reason, int exit_code) {
  print_reason(c, window, reason);
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) {
    // Tell the other side so that its log names the reason too; then stop everything. The sends are
    // best effort (bounded wait): MPI_Abort below ends the job whether or not they arrive.
    AbortJob m{c.role, c.app_rank, window, reason};
    const Bytes bytes = encode(m);
    std::vector<MPI_Request> requests;
    for (MPI_Comm comm : {c.to_coupler, c.to_sph, c.to_fe}) {
      if (comm == MPI_COMM_NULL) continue;
      MPI_Request r;
      MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, static_cast<int>(MessageKind::abort_job),
                comm, &r);
      requests.push_back(r);
    }
    const double deadline = MPI_Wtime() + 0.5;
    int done = requests.empty();
    while (!done && MPI_Wtime() < deadline) {
      MPI_Testall(static_cast<int>(requests.size()), requests.data(), &done, MPI_STATUSES_IGNORE);
      if (!done) sleep_s(1e-3);
    }
    if (done && !requests.empty()) sleep_s(0.3);  // a moment for the receiver to log it
  }
  stop_everything(exit_code);
}

void abort_silently(const JobComms& c, long long window, const std::string& reason, int exit_code, bool print) {
  if (print) print_reason(c, window, reason);
  stop_everything(exit_code);
}

}  // namespace wavestrike::coupling::mpi
