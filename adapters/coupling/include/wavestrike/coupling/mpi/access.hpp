#pragma once
// For program mains only: the MPI communicator of a participant's own group, for the program's own
// parallel work (e.g. the SPH domain decomposition over its Ns ranks). Never MPI_COMM_WORLD, never the
// coupler's intercommunicator: those stay inside the coupling client.

#include <mpi.h>

#include "wavestrike/coupling/participant.hpp"

namespace wavestrike::coupling {

namespace detail {
struct Access {
  static MPI_Comm application_comm(const Participant& p);
  static void skew_next_window_index(Participant& p, int offset);
};
}  // namespace detail

/// This program's own ranks (the split of MPI_COMM_WORLD by role). Owned by the Participant.
inline MPI_Comm application_comm(const Participant& p) { return detail::Access::application_comm(p); }

namespace testing {
/// Tests only: the next message this participant sends carries a window index off by `offset`, so
/// that the coupler's out-of-step check can be exercised.
inline void skew_next_window_index(Participant& p, int offset) { detail::Access::skew_next_window_index(p, offset); }
}  // namespace testing

}  // namespace wavestrike::coupling
