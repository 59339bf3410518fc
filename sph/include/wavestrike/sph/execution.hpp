#pragma once
// The one loop construct of the SPH step, separate from the physics it runs (CONVENTIONS.md "Physics
// code"; SPHinXsys `particle_for`, MFEM `forall`). A pass hands `particle_for` an execution policy, an
// index count and a body `f(k)`; the body reads shared inputs and writes only the outputs of item k, so
// the result does not depend on the policy or the thread count (each item's sums run in a fixed order
// inside the body). A GPU policy is a new overload here, not a change to the passes.
//
// The policies:
//   serial             one thread, in index order;
//   openmp_static      OpenMP, equal contiguous chunks (cheap, uniform items: per-particle updates);
//   openmp_dynamic     OpenMP, chunks of `chunk` items handed out as threads free up (uneven items:
//                      cells with different particle counts).
// `thread_slot()` names the calling thread's scratch slot (per-thread neighbour buffers) under either.
//
// Limitation (GCC 12): an `omp simd` pair loop inside a body lambda is not vectorised once the lambda is
// inlined into the parallel region (checked with -fopt-info-vec and the assembly: scalar code, no
// gathers, and different sums). The pair passes of solver.cpp therefore keep the OpenMP loop of the
// openmp_dynamic policy written out in their own body; the per-particle updates use particle_for.

#include <omp.h>

#include <cstddef>

namespace wavestrike::sph::execution {

struct Serial {};
struct OpenMPStatic {};
struct OpenMPDynamic {
  int chunk = 16;
};

inline constexpr Serial serial{};
inline constexpr OpenMPStatic openmp_static{};
inline constexpr OpenMPDynamic openmp_dynamic{};

/// Put after a body lambda's parameter list: the body is inlined into the loop, so that the compiler
/// optimises body and loop together as one (a body called out of line vectorises differently).
#define WAVESTRIKE_PARTICLE_BODY __attribute__((always_inline))

/// Index of the calling thread's scratch slot, in [0, max_slots()).
inline int thread_slot() { return omp_get_thread_num(); }
/// Number of scratch slots a parallel loop may use.
inline int max_slots() { return omp_get_max_threads(); }

template <class F>
inline void particle_for(Serial, std::size_t n, F&& f) {
  for (std::size_t k = 0; k < n; ++k) f(k);
}

template <class F>
inline void particle_for(OpenMPStatic, std::size_t n, F&& f) {
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) f(k);
}

template <class F>
inline void particle_for(OpenMPDynamic p, std::size_t n, F&& f) {
#pragma omp parallel for schedule(dynamic, p.chunk)
  for (std::size_t k = 0; k < n; ++k) f(k);
}

}  // namespace wavestrike::sph::execution
