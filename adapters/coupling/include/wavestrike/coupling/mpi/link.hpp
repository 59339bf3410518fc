#pragma once
// One end of a coupling link: messages to and from the leader (rank 0) of the remote group of an
// intercommunicator. Sends never block (MPI_Isend, buffer kept until complete); receives wait with a
// deadline and without burning a core: MPI_Iprobe and a short sleep (20 us growing to 200 us), so on
// a 2-core machine a waiting process leaves the core to the one computing.

#include <mpi.h>

#include <list>
#include <span>
#include <stdexcept>
#include <string>

#include "wavestrike/coupling/protocol.hpp"

namespace wavestrike::coupling::mpi {

/// The other side asked to stop the job (an AbortJob message). what() is its reason, with role and rank.
class RemoteAbort : public std::runtime_error {
 public:
  RemoteAbort(const AbortJob& m);
  AbortJob message;
};

/// No message within the deadline.
class WaitTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Waits between probes: polls without sleeping for the first `spin_us` of a wait (a reply that is
/// already on its way costs no wake-up), then sleeps 20 us at first, doubling to `max_sleep_us`, so
/// long waits cost almost no CPU. The thread's timer slack is set to 1 us on first use: Linux's
/// default 50 us slack would stretch every 20 us sleep to about 70 us.
///
/// The spin phase lasts `WAVESTRIKE_COUPLING_SPIN_US` microseconds where that environment variable is set
/// (read once per process): where every process of the job has a core of its own, a long spin removes the
/// wake-up latency from each hop of a window (docs/notes/issue-10.md); where processes share cores, a
/// spinning waiter takes the core from the one computing, so the default stays short.
class Backoff {
 public:
  static constexpr long default_spin_us = 50, max_sleep_us = 100;
  static long spin_us();  ///< the spin phase [us]: WAVESTRIKE_COUPLING_SPIN_US, else default_spin_us
  Backoff();
  void sleep();
  void reset();

 private:
  long us_ = 20;
  long long start_ns_ = 0;
};

class Link {
 public:
  Link() = default;
  Link(MPI_Comm inter, std::string remote_name) : comm_(inter), remote_name_(std::move(remote_name)) {}
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;
  Link(Link&&) = default;
  Link& operator=(Link&&) = default;

  const std::string& remote_name() const { return remote_name_; }

  /// Queues a message to the remote leader; the kind is the MPI tag.
  void send(MessageKind kind, Bytes bytes);
  /// Completes what it can of the queued sends; true when none are left.
  bool progress_sends();
  /// Waits up to timeout_s for every queued send to complete; false on timeout.
  bool drain_sends(double timeout_s);

  /// Waits for the next message from the remote leader and returns it. While waiting it also looks
  /// for an AbortJob from any rank of this link's remote group and of every link in `watch`, and
  /// throws RemoteAbort when it sees one; throws WaitTimeout naming `waiting_for` after timeout_s.
  Bytes receive(double timeout_s, const std::string& waiting_for, std::span<Link* const> watch = {});

  /// An AbortJob waiting from any rank of the remote group: throws RemoteAbort. Never blocks.
  void check_abort();

 private:
  struct Pending {
    Bytes bytes;
    MPI_Request request;
  };
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::string remote_name_;
  std::list<Pending> pending_;  // std::list: a buffer must not move while its send is in flight
};

}  // namespace wavestrike::coupling::mpi
