#pragma once
// RankLink (decomposition.hpp) over an MPI communicator, for the SPH program's decomposed loops: the
// fluid-only one (distributed_run.cpp, MPI_COMM_WORLD) and the coupled one (coupled_run.cpp, the SPH
// ranks' own communicator from the coupling client). Program side: the SPH library sees no MPI type.
#include <mpi.h>

#include <array>
#include <cstdint>
#include <ctime>
#include <limits>
#include <stdexcept>
#include <vector>

#include "wavestrike/sph/decomposition.hpp"

namespace wavestrike::sph {

inline double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

/// RankLink over an MPI communicator: non-blocking point-to-point messages with the two neighbours
/// (sizes first, then the records), MPI_Allreduce(MAX) and MPI_Gatherv to rank 0.
class MpiRankLink final : public RankLink {
 public:
  explicit MpiRankLink(MPI_Comm comm) : comm_(comm) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void exchange_neighbours(const std::array<std::vector<char>, 2>& send,
                           std::array<std::vector<char>, 2>& recv) override {
    const double t0 = MPI_Wtime(), c0 = cpu_seconds();
    const int peer[2] = {rank_ - 1, rank_ + 1};
    std::uint64_t out_n[2] = {send[0].size(), send[1].size()}, in_n[2] = {0, 0};
    MPI_Request req[4];
    int nreq = 0;
    for (int k = 0; k < 2; ++k) {
      if (peer[k] < 0 || peer[k] >= size_) continue;
      MPI_Irecv(&in_n[k], 1, MPI_UINT64_T, peer[k], kSizeTag, comm_, &req[nreq++]);
      MPI_Isend(&out_n[k], 1, MPI_UINT64_T, peer[k], kSizeTag, comm_, &req[nreq++]);
    }
    MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
    nreq = 0;
    for (int k = 0; k < 2; ++k) {
      recv[k].resize(in_n[k]);
      if (peer[k] < 0 || peer[k] >= size_) continue;
      if (in_n[k] > 0)
        MPI_Irecv(recv[k].data(), static_cast<int>(in_n[k]), MPI_BYTE, peer[k], kDataTag, comm_, &req[nreq++]);
      if (out_n[k] > 0)
        MPI_Isend(send[k].data(), static_cast<int>(out_n[k]), MPI_BYTE, peer[k], kDataTag, comm_, &req[nreq++]);
    }
    MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
    neighbour_s_ += MPI_Wtime() - t0;
    mpi_cpu_s_ += cpu_seconds() - c0;
  }
  void max_all(double* values, int n) override {
    const double t0 = MPI_Wtime(), c0 = cpu_seconds();
    MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_MAX, comm_);
    allreduce_s_ += MPI_Wtime() - t0;
    mpi_cpu_s_ += cpu_seconds() - c0;
  }
  /// Seconds in the neighbour messages (waits for a slower neighbour included) and in the maxima.
  double neighbour_seconds() const { return neighbour_s_; }
  double allreduce_seconds() const { return allreduce_s_; }
  /// CPU seconds of this process inside those calls (a waiting rank polls: its CPU time is not work).
  double mpi_cpu_seconds() const { return mpi_cpu_s_; }
  void gather_to_root(const std::vector<char>& send, std::vector<char>& recv) override {
    const int n = static_cast<int>(send.size());
    std::vector<int> counts(rank_ == 0 ? size_ : 0), displs(rank_ == 0 ? size_ : 0);
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
    recv.clear();
    if (rank_ == 0) {
      long long total = 0;
      for (int r = 0; r < size_; ++r) {
        displs[r] = static_cast<int>(total);
        total += counts[r];
      }
      if (total > std::numeric_limits<int>::max()) throw std::runtime_error("gather to rank 0: more than 2 GiB");
      recv.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(send.data(), n, MPI_BYTE, recv.data(), counts.data(), displs.data(), MPI_BYTE, 0, comm_);
  }
  std::int64_t broadcast_from_root(std::int64_t value) override {
    MPI_Bcast(&value, 1, MPI_INT64_T, 0, comm_);
    return value;
  }
  std::vector<double> all_gather(double value) override {
    std::vector<double> all(size_);
    MPI_Allgather(&value, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, comm_);
    return all;
  }

 private:
  static constexpr int kSizeTag = 1501, kDataTag = 1502;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  double neighbour_s_ = 0, allreduce_s_ = 0, mpi_cpu_s_ = 0;
};

}  // namespace wavestrike::sph
