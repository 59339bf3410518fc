#pragma once
// Fault injection of the fake participants (tests only): at a given window a fake misbehaves in one
// of the ways a real participant can fail, so the integration tests can show the job stops cleanly.

#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/coupling/mpi/access.hpp"
#include "wavestrike/coupling/participant.hpp"

namespace wavestrike::fake {

struct Fault {
  long long window = -1;  ///< -1: no fault
  int rank = 0;           ///< which rank of the program misbehaves
  /// abort: Participant::abort; throw: an uncaught exception; exit: _Exit(1) without MPI_Finalize;
  /// kill: SIGKILL; hang: stop answering; stale_window: send the previous window's index;
  /// nan: a NaN in the data sent; clock_skew (a structure back end): its clock ends the window one tick
  /// late, which the back-end runner must refuse.
  std::string mode = "none";

  static Fault from(const common::CaseNode& section) {
    Fault f;
    auto n = section.optional_map("fault");
    if (!n) return f;
    n->allow_keys({"window", "rank", "mode"});
    f.window = n->integer("window", common::Bounds::non_negative());
    f.rank = static_cast<int>(n->integer_or("rank", 0, common::Bounds::non_negative()));
    f.mode = n->choice("mode", {"abort", "throw", "exit", "kill", "hang", "stale_window", "nan", "clock_skew"});
    return f;
  }

  bool due(const coupling::Participant& p) const { return p.window_index() == window && p.rank() == rank; }

  /// Acts out the fault; returns true when the caller must corrupt its data with a NaN.
  bool trigger(coupling::Participant& p, const char* who) const {
    if (mode == "clock_skew") return false;  // acted out by the back end itself, in its window
    const std::string what = std::string("fault injected by the test case (") + who + ", mode " + mode + ")";
    if (mode == "abort") p.abort(what);
    if (mode == "throw") throw std::runtime_error(what);
    if (mode == "exit") std::_Exit(1);
    if (mode == "kill") std::raise(SIGKILL);
    if (mode == "hang")
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    if (mode == "stale_window") coupling::testing::skew_next_window_index(p, -1);
    return mode == "nan";
  }
};

}  // namespace wavestrike::fake
