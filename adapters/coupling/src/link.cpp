#include "wavestrike/coupling/mpi/link.hpp"

#include <cstdlib>

#include <fmt/format.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>

namespace wavestrike::coupling::mpi {

RemoteAbort::RemoteAbort(const AbortJob& m)
    : std::runtime_error(fmt::format("{} rank {} stopped the job{}: {}", role_name(m.role), m.rank,
                                     m.window >= 0 ? fmt::format(" in window {}", m.window) : std::string(),
                                     m.reason)),
      message(m) {}

namespace {
long long monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
}  // namespace

Backoff::Backoff() : start_ns_(monotonic_ns()) {
  thread_local const bool slack_set = prctl(PR_SET_TIMERSLACK, 1000UL, 0, 0, 0) == 0;
  (void)slack_set;
}

void Backoff::reset() {
  us_ = 20;
  start_ns_ = monotonic_ns();
}

long Backoff::spin_us() {
  static const long us = [] {
    const char* v = std::getenv("WAVESTRIKE_COUPLING_SPIN_US");
    if (!v || !*v) return default_spin_us;
    char* end = nullptr;
    const long parsed = std::strtol(v, &end, 10);
    return end && *end == '\0' && parsed >= 0 ? parsed : default_spin_us;
  }();
  return us;
}

void Backoff::sleep() {
  if (monotonic_ns() - start_ns_ < spin_us() * 1000) return;  // spin phase: probe again at once
  timespec ts{0, us_ * 1000};
  nanosleep(&ts, nullptr);
  us_ = std::min<long>(us_ * 2, max_sleep_us);
}

void Link::send(MessageKind kind, Bytes bytes) {
  pending_.push_back(Pending{std::move(bytes), MPI_REQUEST_NULL});
  Pending& p = pending_.back();
  MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, 0, static_cast<int>(kind), comm_,
            &p.request);
  progress_sends();
}

bool Link::progress_sends() {
  for (auto it = pending_.begin(); it != pending_.end();) {
    int done = 0;
    MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    it = done ? pending_.erase(it) : std::next(it);
  }
  return pending_.empty();
}

bool Link::drain_sends(double timeout_s) {
  const double deadline = MPI_Wtime() + timeout_s;
  Backoff backoff;
  while (!progress_sends()) {
    if (MPI_Wtime() > deadline) return false;
    backoff.sleep();
  }
  return true;
}

void Link::check_abort() {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, static_cast<int>(MessageKind::abort_job), comm_, &flag, &st);
  if (!flag) return;
  int count = 0;
  MPI_Get_count(&st, MPI_BYTE, &count);
  Bytes bytes(static_cast<std::size_t>(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, comm_, MPI_STATUS_IGNORE);
  AbortJob m;
  try {
    m = decode_abort_job(bytes);
  } catch (const ProtocolError& e) {
    m.reason = std::string("(undecodable abort message: ") + e.what() + ")";
    m.rank = st.MPI_SOURCE;
  }
  throw RemoteAbort(m);
}

Bytes Link::receive(double timeout_s, const std::string& waiting_for, std::span<Link* const> watch) {
  const double start = MPI_Wtime();
  Backoff backoff;
  for (;;) {
    progress_sends();
    for (Link* other : watch) other->progress_sends();
    // Aborts first: an AbortJob from a non-leader rank would otherwise wait behind the expected message.
    check_abort();
    for (Link* other : watch) other->check_abort();
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, MPI_ANY_TAG, comm_, &flag, &st);
    if (flag) {
      int count = 0;
      MPI_Get_count(&st, MPI_BYTE, &count);
      Bytes bytes(static_cast<std::size_t>(count));
      MPI_Recv(bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, comm_, MPI_STATUS_IGNORE);
      if (st.MPI_TAG == static_cast<int>(MessageKind::abort_job)) throw RemoteAbort(decode_abort_job(bytes));
      return bytes;
    }
    if (MPI_Wtime() - start > timeout_s)
      throw WaitTimeout(fmt::format("no {} from {} within {:g} s (window_timeout_s); {} hangs, died or is far "
                                    "slower than expected",
                                    waiting_for, remote_name_, timeout_s, remote_name_));
    backoff.sleep();
  }
}

}  // namespace wavestrike::coupling::mpi
