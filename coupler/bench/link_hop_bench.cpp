// wavestrike-link-bench: the time one hop of a coupling window takes on the coupling link itself, with
// nothing else to wait for. Two MPI ranks, each a group of an intercommunicator as in a job, pass a
// message of the window's size back and forth through coupling::mpi::Link (the same Isend, Iprobe and
// Backoff as the coupler and the participants); a hop is half a round trip. Run it with each rank on a
// core of its own, with the spinning wait and with the sleeping one:
//   mpirun -n 2 --bind-to core build/bin/wavestrike-link-bench --bytes 16,4096,65536 --work-us 500
//   WAVESTRIKE_COUPLING_SPIN_US=100000 mpirun -x WAVESTRIKE_COUPLING_SPIN_US -n 2 --bind-to core ...
// A coupled window is four such hops in a chain (fluid forces SPH -> coupler -> FE, structure state
// FE -> coupler -> SPH), plus the coupler's own work: docs/notes/issue-10.md turns the figure into the
// overhead a job has where every process has a core.
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "wavestrike/coupling/mpi/link.hpp"

using namespace wavestrike::coupling;

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  CLI::App app{"wavestrike-link-bench: one hop of the coupling link (two ranks)"};
  std::vector<int> sizes{16, 4096, 65536};
  int round_trips = 20000, warmup = 2000;
  double work_us = 0;
  app.add_option("--bytes", sizes, "message sizes [bytes]")->delimiter(',');
  app.add_option("--work-us", work_us,
                 "the answering rank computes this long before it replies (a window's SPH step: 500-1200 us), "
                 "so the waiting rank's wait outlasts a short spin as in a job")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--round-trips", round_trips, "timed round trips per size")->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    MPI_Finalize();
    return app.exit(e) == 0 ? 0 : 2;
  }
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size != 2) {
    if (rank == 0) std::fprintf(stderr, "wavestrike-link-bench: run with exactly 2 ranks (mpirun -n 2)\n");
    MPI_Finalize();
    return 2;
  }
  MPI_Comm local = MPI_COMM_NULL, inter = MPI_COMM_NULL;
  MPI_Comm_split(MPI_COMM_WORLD, rank, 0, &local);
  MPI_Intercomm_create(local, 0, MPI_COMM_WORLD, 1 - rank, 77, &inter);
  mpi::Link link(inter, rank == 0 ? "pong" : "ping");
  if (rank == 0)
    std::printf("bytes,round_trips,work_us,hop_us_mean,hop_us_median,spin_us\n");
  for (int bytes : sizes) {
    std::vector<double> rtt;
    rtt.reserve(round_trips);
    for (int k = 0; k < warmup + round_trips; ++k) {
      if (rank == 0) {
        const double t0 = MPI_Wtime();
        link.send(MessageKind::fluid_forces, Bytes(static_cast<std::size_t>(bytes)));
        (void)link.receive(30.0, "pong");
        if (k >= warmup) rtt.push_back(MPI_Wtime() - t0);
      } else {
        Bytes b = link.receive(30.0, "ping");
        const double until = MPI_Wtime() + 1e-6 * work_us;
        while (MPI_Wtime() < until) {
        }
        link.send(MessageKind::structure_state, std::move(b));
      }
    }
    link.drain_sends(30.0);
    if (rank == 0) {
      double sum = 0;
      for (double r : rtt) sum += r;
      std::nth_element(rtt.begin(), rtt.begin() + rtt.size() / 2, rtt.end());
      // A hop: half of what a round trip takes beyond the answering rank's work.
      const double mean = sum / rtt.size(), median = rtt[rtt.size() / 2];
      std::printf("%d,%d,%g,%.2f,%.2f,%ld\n", bytes, round_trips, work_us, 0.5 * (1e6 * mean - work_us),
                  0.5 * (1e6 * median - work_us), mpi::Backoff::spin_us());
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }
  MPI_Comm_free(&inter);
  MPI_Comm_free(&local);
  MPI_Finalize();
  return 0;
}
