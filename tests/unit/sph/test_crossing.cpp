// CrossingMonitor and the continuous point-facet crossing tests (sph/include/wavestrike/sph/crossing.hpp):
// crossing times against closed forms of linear motion, no crossing beside a facet's end or parallel to
// it, and the binned monitor against the brute-force test of every particle against every facet.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "wavestrike/sph/crossing.hpp"

using wavestrike::Real;
using wavestrike::Vec;
using wavestrike::sph::CrossingMonitor;
using wavestrike::sph::ParticleKind;
using wavestrike::sph::ParticleSet;
using wavestrike::sph::segment_crossing;
using wavestrike::sph::triangle_crossing;

namespace {
Vec<2> v2(Real x, Real y) { return Vec<2>(x, y); }
Vec<3> v3(Real x, Real y, Real z) { return Vec<3>(x, y, z); }
}  // namespace

TEST(SegmentCrossing, ParticleThroughStaticSegment) {
  // from y = 1 to y = -1 through the segment y = 0, x in [0, 1]: half way
  const auto t = segment_crossing(v2(0.5, 1), v2(0.5, -1), v2(0, 0), v2(0, 0), v2(1, 0), v2(1, 0));
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.5, 1e-14);
  // the other way round too (both sides count: a shell is wetted on either)
  EXPECT_TRUE(segment_crossing(v2(0.5, -1), v2(0.5, 1), v2(0, 0), v2(0, 0), v2(1, 0), v2(1, 0)));
}

TEST(SegmentCrossing, BesideTheEndOrParallelOrShortIsNone) {
  EXPECT_FALSE(segment_crossing(v2(1.2, 1), v2(1.2, -1), v2(0, 0), v2(0, 0), v2(1, 0), v2(1, 0)));
  EXPECT_FALSE(segment_crossing(v2(-0.1, 0.1), v2(1.1, 0.1), v2(0, 0), v2(0, 0), v2(1, 0), v2(1, 0)));
  EXPECT_FALSE(segment_crossing(v2(0.5, 1), v2(0.5, 0.01), v2(0, 0), v2(0, 0), v2(1, 0), v2(1, 0)));
}

TEST(SegmentCrossing, MovingSegmentAndParticle) {
  // the segment sweeps down over a particle at rest: y_s = 1 - 2 tau = 0 at tau = 1/2
  auto t = segment_crossing(v2(0.5, 0), v2(0.5, 0), v2(0, 1), v2(0, -1), v2(1, 1), v2(1, -1));
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.5, 1e-14);
  // both move: y_p = tau, y_s = 0.5 - 0.25 tau, equal at tau = 0.4
  t = segment_crossing(v2(0.5, 0), v2(0.5, 1), v2(0, 0.5), v2(0, 0.25), v2(1, 0.5), v2(1, 0.25));
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.4, 1e-14);
  // both move together (the particle rides with the structure): no crossing
  EXPECT_FALSE(segment_crossing(v2(0.5, 0.1), v2(0.5, 1.1), v2(0, 0), v2(0, 1), v2(1, 0), v2(1, 1)));
}

TEST(SegmentCrossing, RotatingSegment) {
  // b goes linearly from (1, 0) to (0, 1) about a = 0; the particle at (0.5, 0.3) is on the line when
  // 0.3 (1 - tau) - 0.5 tau = 0, tau = 3/8, where it lies at s = 0.8 along the segment
  const auto t = segment_crossing(v2(0.5, 0.3), v2(0.5, 0.3), v2(0, 0), v2(0, 0), v2(1, 0), v2(0, 1));
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.375, 1e-14);
  // a particle at (2, 1) is swept by the line but lies beyond the segment's end (s > 1)
  EXPECT_FALSE(segment_crossing(v2(2, 1), v2(2, 1), v2(0, 0), v2(0, 0), v2(1, 0), v2(0, 1)));
}

TEST(TriangleCrossing, InsideAndOutside) {
  const Vec<3> a = v3(0, 0, 0), b = v3(1, 0, 0), c = v3(0, 1, 0);
  auto t = triangle_crossing(v3(0.2, 0.2, 1), v3(0.2, 0.2, -3), a, a, b, b, c, c);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.25, 1e-14);
  EXPECT_FALSE(triangle_crossing(v3(0.6, 0.6, 1), v3(0.6, 0.6, -1), a, a, b, b, c, c));  // beyond the hypotenuse
  // the triangle rises through a particle at rest: z = -1 + 4 tau = 0.5 at tau = 3/8
  const Vec<3> dz = v3(0, 0, 4), lo = v3(0, 0, -1);
  t = triangle_crossing(v3(0.1, 0.1, 0.5), v3(0.1, 0.1, 0.5), a + lo, a + lo + dz, b + lo, b + lo + dz, c + lo,
                        c + lo + dz);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.375, 1e-14);
}

namespace {
template <int D>
ParticleSet<D> particles(const std::vector<Vec<D>>& x, const std::vector<ParticleKind>& kind) {
  ParticleSet<D> p;
  p.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    p.x[i] = x[i];
    p.kind[i] = static_cast<std::uint8_t>(kind[i]);
    p.id[i] = static_cast<std::int64_t>(x.size() - 1 - i);  // ids in reverse: the monitor must go by id
  }
  return p;
}
}  // namespace

TEST(CrossingMonitor, ClosedOutlineCountsFluidOnly) {
  // a unit square outline (a rigid body's surface): 4 nodes, 4 segments
  const std::vector<Vec<2>> nodes{v2(0, 0), v2(1, 0), v2(1, 1), v2(0, 1)};
  CrossingMonitor<2> m({0, 1, 1, 2, 2, 3, 3, 0});
  auto p = particles<2>({v2(0.5, 1.2), v2(-0.2, 0.5), v2(2, 2), v2(0.5, -0.3)},
                        {ParticleKind::fluid, ParticleKind::fluid, ParticleKind::fluid, ParticleKind::wall});
  m.begin_window(p, nodes);
  p.x[0] = v2(0.5, 0.9);   // into the body through the top (id 3)
  p.x[1] = v2(-0.1, 0.5);  // towards it, not through (id 2)
  p.x[2] = v2(2.5, 2);     // far away (id 1)
  p.x[3] = v2(0.5, 0.2);   // a wall particle through the bottom: not fluid, not counted (id 0)
  EXPECT_EQ(m.end_window(p, nodes), 1u);
  ASSERT_TRUE(m.last());
  EXPECT_EQ(m.last()->particle, 3);
  EXPECT_EQ(m.last()->facet, 2);  // nodes 2-3: the top
  EXPECT_NEAR(m.last()->where[1], 1.0, 1e-12);
  EXPECT_EQ(m.total(), 1);
  // the next window: the body moves down by 0.5 and the particle inside rides with it; the particle
  // below at rest (x = (0.5, -0.3) as a fluid particle now) is swept into the body
  auto q = particles<2>({v2(0.5, 0.9), v2(0.5, -0.3)}, {ParticleKind::fluid, ParticleKind::fluid});
  m.begin_window(q, nodes);
  std::vector<Vec<2>> moved = nodes;
  for (auto& n : moved) n[1] -= 0.5;
  q.x[0][1] -= 0.5;
  EXPECT_EQ(m.end_window(q, moved), 1u);
  EXPECT_EQ(m.last()->particle, 0);  // index 1 has id 0
  EXPECT_EQ(m.last()->facet, 0);     // the bottom
  EXPECT_NEAR(m.last()->tau, 0.6, 1e-12);  // bottom at y = -0.5 tau reaches -0.3 at tau = 0.6
  EXPECT_EQ(m.total(), 2);
  EXPECT_EQ(m.first()->particle, 3);
}

TEST(CrossingMonitor, ShellQuadBothSides) {
  // one quad in z = 0, [0, 1]^2; two particles cross it from either side, one passes beside it
  const std::vector<Vec<3>> nodes{v3(0, 0, 0), v3(1, 0, 0), v3(1, 1, 0), v3(0, 1, 0)};
  CrossingMonitor<3> m({0, 1, 2, 3});
  auto p = particles<3>({v3(0.3, 0.7, 0.05), v3(0.9, 0.1, -0.05), v3(1.1, 0.5, 0.05)},
                        {ParticleKind::fluid, ParticleKind::fluid, ParticleKind::fluid});
  m.begin_window(p, nodes);
  p.x[0][2] = -0.05;
  p.x[1][2] = 0.05;
  p.x[2][2] = -0.05;
  EXPECT_EQ(m.end_window(p, nodes), 2u);
  EXPECT_EQ(m.last()->particle, 1);  // index 1 has id 1, index 0 id 2
}

// The binned monitor counts exactly what the brute-force test of every fluid particle against every
// facet counts, for a wavy moving line of 200 segments among 20 000 particles in random motion, at 1 and
// 2 threads (the count and the first crossing do not depend on the thread count).
TEST(CrossingMonitor, BinnedEqualsBruteForce) {
  const int nseg = 200;
  std::vector<Vec<2>> n0(nseg + 1), n1(nseg + 1);
  std::vector<std::int32_t> facets;
  for (int k = 0; k <= nseg; ++k) {
    const Real x = Real(k) / nseg;
    n0[k] = v2(x, 0.5 + 0.05 * std::sin(12 * x));
    n1[k] = v2(x + 0.002, 0.5 + 0.05 * std::sin(12 * x + 0.3) - 0.004);
    if (k < nseg) facets.insert(facets.end(), {k, k + 1});
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<Real> u(0, 1), d(-0.01, 0.01);
  std::vector<Vec<2>> x0, x1;
  for (int i = 0; i < 20000; ++i) {
    x0.push_back(v2(u(rng), 0.4 + 0.2 * u(rng)));
    x1.push_back(x0.back() + v2(d(rng), d(rng)));
  }
  std::size_t brute = 0;
  std::int64_t first_id = -1;
  for (std::size_t i = 0; i < x0.size(); ++i)
    for (int f = 0; f < nseg; ++f)
      if (segment_crossing(x0[i], x1[i], n0[f], n1[f], n0[f + 1], n1[f + 1])) {
        ++brute;
        const auto id = static_cast<std::int64_t>(x0.size() - 1 - i);
        if (first_id < 0 || id < first_id) first_id = id;
        break;
      }
  ASSERT_GT(brute, 50u);  // the test means something: the line sweeps through many particles
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    CrossingMonitor<2> m(facets);
    auto p = particles<2>(x0, std::vector<ParticleKind>(x0.size(), ParticleKind::fluid));
    m.begin_window(p, n0);
    for (std::size_t i = 0; i < x1.size(); ++i) p.x[i] = x1[i];
    EXPECT_EQ(m.end_window(p, n1), brute) << threads << " threads";
    EXPECT_EQ(m.last()->particle, first_id);
  }
}

TEST(CrossingMonitor, RejectsBadFacets) {
  EXPECT_THROW(CrossingMonitor<2>({0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(CrossingMonitor<3>({0, 1, 2}), std::invalid_argument);
  CrossingMonitor<2> m({0, 5});
  ParticleSet<2> p;
  std::vector<Vec<2>> nodes{v2(0, 0), v2(1, 0)};
  m.begin_window(p, nodes);
  EXPECT_THROW(m.end_window(p, nodes), std::invalid_argument);
}

// Issue 12, eroded shells: a facet whose element failed is out of the structure. Two quads side by side
// in z = 0 ([0, 1] and [1, 2] in x); one particle crosses each. With the second quad failed, the one
// through it went through an opening (counted apart, not as a crossing of the structure); a path that
// crosses a standing and a failed facet in one window still crosses the structure.
TEST(CrossingMonitor, FailedFacetsAreOpenings) {
  const std::vector<Vec<3>> nodes{v3(0, 0, 0), v3(1, 0, 0), v3(2, 0, 0), v3(0, 1, 0), v3(1, 1, 0), v3(2, 1, 0)};
  CrossingMonitor<3> m({0, 1, 4, 3, 1, 2, 5, 4});
  auto cross_both = [&](CrossingMonitor<3>& mon) {
    auto p = particles<3>({v3(0.5, 0.5, 0.05), v3(1.5, 0.5, 0.05)}, {ParticleKind::fluid, ParticleKind::fluid});
    mon.begin_window(p, nodes);
    p.x[0][2] = -0.05;
    p.x[1][2] = -0.05;
    return mon.end_window(p, nodes);
  };
  EXPECT_EQ(cross_both(m), 2u);  // both standing
  EXPECT_EQ(m.through_openings(), 0);
  m.set_active({1, 0});
  EXPECT_EQ(cross_both(m), 1u);  // through the standing quad only
  EXPECT_EQ(m.last()->facet, 0);
  EXPECT_EQ(m.total(), 3);
  EXPECT_EQ(m.through_openings(), 1);
  m.set_active({0, 0});  // the whole panel gone: nothing crosses the structure, both pass the opening
  EXPECT_EQ(cross_both(m), 0u);
  EXPECT_EQ(m.through_openings(), 3);
  m.set_active({});  // empty: every facet stands again
  EXPECT_EQ(cross_both(m), 2u);
  EXPECT_EQ(m.through_openings(), 3);
  // a path through the shared edge region crosses both quads' planes: a standing one wins
  m.set_active({1, 0});
  auto p = particles<3>({v3(1.0, 0.5, 0.05)}, {ParticleKind::fluid});
  m.begin_window(p, nodes);
  p.x[0][2] = -0.05;
  EXPECT_EQ(m.end_window(p, nodes), 1u);
  EXPECT_EQ(m.through_openings(), 3);
  EXPECT_THROW(m.set_active({1, 0, 1}), std::invalid_argument);
}
