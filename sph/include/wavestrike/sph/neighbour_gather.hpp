#pragma once
// Neighbour gathering (the search structure itself is cell_list.hpp; the buffers neighbours.hpp): from the contiguous index ranges
// a cell list gives for a particle's cell, the indices of the candidates that lie within the kernel
// support, written in index order to a per-thread buffer. The pair loops then run over that list with
// no branch on the distance, which lets them vectorise (`#pragma omp simd` with gathers).
//
// The 2h test mispredicts too often to be a branch: the scalar form appends branch-free. With AVX-512,
// eight candidates are tested and compressed at once (register compress then a plain store: the memory
// form of vpcompressd is microcoded on some cores); with AVX2 (no AVX-512), four at a time, compressed
// through a 16-entry shuffle table. Every form gives the same list, so the sums over it, and the
// results, do not depend on the instruction set.

#include <immintrin.h>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "wavestrike/common/real.hpp"
#include "wavestrike/sph/neighbours.hpp"

namespace wavestrike::sph {

namespace detail {
#if defined(__AVX2__) && !(defined(__AVX512F__) && defined(__AVX512VL__))
/// kCompress4[m]: the lane numbers of the set bits of the 4-bit mask m, in ascending order (the rest 0).
alignas(16) inline constexpr std::uint32_t kCompress4[16][4] = {
    {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0}, {1, 2, 0, 0}, {0, 1, 2, 0},
    {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0}, {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
#endif
}  // namespace detail

/// Candidates of `ranges` within the support of the particle at xi (r^2 < support2), excluding the
/// index `self`, written to buf in index order (buf grows as needed, never shrinks). Returns the count.
/// X[d] is the d-th coordinate of every particle (structure of arrays).
template <int D, std::size_t R>
std::size_t gather_neighbours(const std::array<std::pair<std::uint32_t, std::uint32_t>, R>& ranges,
                              const std::array<const Real*, D>& X, const Real* xi, std::uint32_t self,
                              Real support2, std::vector<std::uint32_t>& buf) {
  std::size_t total = 0;
  for (const auto& [b, e] : ranges) total += e - b;
  if (buf.size() < total + 16) buf.resize(total + 64);
  std::uint32_t* out = buf.data();
  std::size_t cnt = 0;
  for (const auto& [b, e] : ranges) {
    std::uint32_t j = b;
#if defined(__AVX512F__) && defined(__AVX512VL__)
    const __m512d s2 = _mm512_set1_pd(support2);
    __m512d xv[D];
    for (int d = 0; d < D; ++d) xv[d] = _mm512_set1_pd(xi[d]);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    for (; j + 8 <= e; j += 8) {
      __m512d r2 = _mm512_setzero_pd();
      for (int d = 0; d < D; ++d) {
        const __m512d dx = _mm512_sub_pd(xv[d], _mm512_loadu_pd(X[d] + j));
        r2 = _mm512_fmadd_pd(dx, dx, r2);
      }
      __mmask8 m = _mm512_cmp_pd_mask(r2, s2, _CMP_LT_OQ);
      if (self >= j && self < j + 8) m = static_cast<__mmask8>(m & ~(1u << (self - j)));
      const __m256i idx = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), lane);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + cnt), _mm256_maskz_compress_epi32(m, idx));
      cnt += static_cast<std::size_t>(__builtin_popcount(m));
    }
#elif defined(__AVX2__) && defined(__FMA__)
    // The same test as the scalar loop below (dx^2 accumulated with FMA from 0, as the compiler
    // contracts the scalar form): the same r^2 bit for bit, hence the same list.
    const __m256d s2 = _mm256_set1_pd(support2);
    __m256d xv[D];
    for (int d = 0; d < D; ++d) xv[d] = _mm256_set1_pd(xi[d]);
    for (; j + 4 <= e; j += 4) {
      __m256d r2 = _mm256_setzero_pd();
      for (int d = 0; d < D; ++d) {
        const __m256d dx = _mm256_sub_pd(xv[d], _mm256_loadu_pd(X[d] + j));
        r2 = _mm256_fmadd_pd(dx, dx, r2);
      }
      unsigned m = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(r2, s2, _CMP_LT_OQ)));
      if (self >= j && self < j + 4) m &= ~(1u << (self - j));
      const __m128i lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(detail::kCompress4[m]));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + cnt),
                       _mm_add_epi32(_mm_set1_epi32(static_cast<int>(j)), lanes));
      cnt += static_cast<std::size_t>(__builtin_popcount(m));
    }
#endif
    for (; j < e; ++j) {
      Real r2 = 0;
      for (int d = 0; d < D; ++d) {
        const Real dx = xi[d] - X[d][j];
        r2 += dx * dx;
      }
      out[cnt] = j;
      cnt += static_cast<std::size_t>((r2 < support2) & (j != self));
    }
  }
  return cnt;
}

}  // namespace wavestrike::sph
