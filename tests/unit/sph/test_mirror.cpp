// Mirror walls for symmetry planes (mirror.hpp; issue 12). References: the hydrostatic pressure
// p = rho0 g (H - z) beside a mirror plane (closed form, FORMULAS.md 1), and symmetry itself: a scene
// symmetric about a plane, run whole, is the reference of its half (quarter) run with the mirror, particle
// by particle (a collapsing column in 2D with one plane and in 3D with two, the corner's doubly mirrored
// ghosts included), and node by node for the contact of a structure's nodes on and beside the plane.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <map>
#include <string>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/mirror.hpp"
#include "wavestrike/sph/solver.hpp"

namespace {

using namespace wavestrike;
using namespace wavestrike::sph;
using common::CaseNode;
using common::SimClock;

SphCase load(const std::string& text) { return parse_sph_case(CaseNode::load_string(text, "inline_case.yaml")); }

// The key of a fluid particle's initial lattice point, to match it between two runs.
template <int D>
std::array<long, 3> lattice(const Vec<D>& x0, Real dp) {
  std::array<long, 3> k{0, 0, 0};
  for (int d = 0; d < D; ++d) k[d] = std::lround(x0[d] / dp - 0.5);
  return k;
}

TEST(MirrorPlanes, GhostsOfACornerParticleAndTheirRemoval) {
  std::vector<SymmetryPlane> planes{{0, 0.0, 1}, {1, 0.0, 1}};
  MirrorPlanes<3> m(planes, 0.1);
  ParticleSet<3> p;
  p.resize(3);
  p.x[0] = {0.05, 0.02, 0.3};  // near both planes: 3 ghosts
  p.x[1] = {0.5, 0.07, 0.3};   // near y = 0 only: 1 ghost
  p.x[2] = {0.5, 0.5, 0.3};    // near neither
  for (int i = 0; i < 3; ++i) {
    p.v[i] = {1.0, 2.0, 3.0};
    p.rho[i] = 1000 + i;
    p.p[i] = 10.0 * i;
    p.mass[i] = 0.1;
    p.id[i] = i;
  }
  std::vector<Real> extra{7, 8, 9};
  EXPECT_EQ(m.append_ghosts(p, &extra), 4u);
  ASSERT_EQ(p.size(), 7u);
  ASSERT_EQ(extra.size(), 7u);
  std::map<std::array<long, 3>, int> seen;
  for (std::size_t g = 3; g < 7; ++g) {
    EXPECT_EQ(p.motion[g], kMirrorGhostMotion);
    const std::size_t s = static_cast<std::size_t>(p.id[g]);
    EXPECT_EQ(p.rho[g], p.rho[s]);
    EXPECT_EQ(p.p[g], p.p[s]);
    EXPECT_EQ(extra[g], extra[s]);
    for (int d = 0; d < 2; ++d) {
      // each horizontal component mirrored or not, and the velocity with it
      const bool flipped = p.x[g][d] == -p.x[s][d];
      EXPECT_TRUE(flipped || p.x[g][d] == p.x[s][d]);
      EXPECT_EQ(p.v[g][d], flipped ? -p.v[s][d] : p.v[s][d]);
    }
    EXPECT_EQ(p.x[g][2], p.x[s][2]);
    EXPECT_EQ(p.v[g][2], p.v[s][2]);
    ++seen[{std::lround(p.x[g][0] * 100), std::lround(p.x[g][1] * 100), static_cast<long>(s)}];
  }
  EXPECT_EQ(seen.size(), 4u);  // (-x, y), (x, -y), (-x, -y) of particle 0 and (x, -y) of particle 1
  EXPECT_EQ((seen.count({-5, -2, 0})), 1u);
  std::vector<Real>* extras[] = {&extra};
  m.remove_ghosts(p, extras, 1);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(extra.size(), 3u);
  EXPECT_EQ(p.x[2][0], 0.5);

  // A particle beyond a plane is reflected back, with its velocities.
  p.x[1] = {0.5, -0.01, 0.3};
  p.v_prev[1] = {0, -1, 0};
  EXPECT_EQ(m.reflect_crossed(p, 3), 1u);
  EXPECT_DOUBLE_EQ(p.x[1][1], 0.01);
  EXPECT_EQ(p.v[1][1], -2.0);
  EXPECT_EQ(p.v_prev[1][1], 1.0);
}

TEST(MirrorPlanes, CaseKeysAreValidated) {
  const std::string head = R"(
name: m
dimension: 3
time: {end: 0.1, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0, -9.81]}
numerics: {particle_spacing: 0.02}
geometry:
  fluid:
    - box: {min: [0, 0, 0], max: [0.2, 0.2, 0.2]}
)";
  const SphCase ok = load(head + "  symmetry_planes: [{axis: x, at: 0.0}, {axis: y, at: 0.0}]\n");
  ASSERT_EQ(ok.symmetry_planes.size(), 2u);
  EXPECT_EQ(ok.symmetry_planes[1].axis, 1);
  EXPECT_EQ(ok.symmetry_planes[0].side, 1);
  auto message = [&](const std::string& planes) {
    try {
      load(head + planes);
    } catch (const common::CaseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("  symmetry_planes: [{axis: z, at: 0.0}]\n").find("inline_case.yaml:10"), std::string::npos);
  EXPECT_NE(message("  symmetry_planes: [{axis: x, at: 0.1}]\n").find("crosses the symmetry plane"), std::string::npos);
  EXPECT_NE(message("  symmetry_planes: [{axis: x, at: 0.0}, {axis: x, at: 0.2}]\n").find("second symmetry plane"),
            std::string::npos);
  EXPECT_NE(message("  symmetry_planes: [{axis: x, at: 0.0, side: 1}]\n").find("side"), std::string::npos);
}

// A 2D tank of water 0.1 m deep whose left wall is the mirror plane x = 0: over 0.1-0.2 s the pressure of the
// particles within the kernel's support of the plane is the hydrostatic p = rho0 g (H - z) and the water
// stays at rest; without the mirror the same water collapses (the check can fail).
TEST(MirrorWall, HydrostaticPressureBesideTheMirrorPlane) {
  omp_set_num_threads(1);  // the sums do not depend on it (test_determinism); 1 is cheaper on a shared machine
  const std::string text = R"(
name: mirror_hydrostatic
dimension: 2
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, -9.81]}
numerics: {particle_spacing: 0.005, h_over_dp: 1.3, cfl: 0.2}
geometry:
  fluid:
    - box: {min: [0, 0], max: [0.1, 0.1]}
  walls:
    - box: {min: [0, -0.015], max: [0.115, 0]}
    - box: {min: [0.1, 0], max: [0.115, 0.15]}
)";
  const Real H = 0.1, rho0 = 1000, g = 9.81;
  const Real mgh = rho0 * H * 0.1 * g * H;  // M g H per metre
  const std::int64_t dt = SimClock::to_ticks_nearest(5e-5);  // below the stable step 0.2 h / c0 = 6.5e-5 s
  {
    const SphCase c = load(text + "  symmetry_planes: [{axis: x, at: 0.0}]\n");
    Solver<2> s(c, build_particles<2>(c));
    double sum2 = 0, max_err = 0, ke = 0;
    long samples = 0;
    Real x_min = 1;
    for (int k = 1; k <= 4000; ++k) {
      s.step(dt);
      if (k % 200 != 0 || k < 2000) continue;
      const auto& p = s.particles();
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (!p.is_fluid(i)) continue;
        x_min = std::min(x_min, p.x[i][0]);
        // beside the plane (within the support 2h), off the free surface and the floor
        if (p.x[i][0] > 2 * c.h() || p.x[i][1] < 0.02 || p.x[i][1] > 0.08) continue;
        const double err = (p.p[i] - rho0 * g * (H - p.x[i][1])) / (rho0 * g * H);
        sum2 += err * err;
        max_err = std::max(max_err, std::abs(err));
        ++samples;
      }
      ke = std::max(ke, s.kinetic_energy());
    }
    const double l2 = std::sqrt(sum2 / static_cast<double>(samples));
    std::printf("mirror hydrostatic 0.1-0.2 s: L2 %.4f, max %.4f of rho0 g H over %ld samples; max KE %.3e M g H\n", l2,
                max_err, samples, ke / mgh);
    EXPECT_LT(l2, 0.02) << "L2 error of p/(rho0 g H) beside the plane";
    EXPECT_LT(max_err, 0.05);
    EXPECT_GE(x_min, 0.0);  // no particle beyond the plane
    EXPECT_LT(ke / mgh, 1e-3) << "the water beside the mirror stays at rest";
  }
  {
    // Without the mirror the same water runs off to the left: the check above can fail.
    const SphCase c = load(text);
    Solver<2> s(c, build_particles<2>(c));
    for (int k = 1; k <= 1000; ++k) s.step(dt);
    EXPECT_GT(s.kinetic_energy() / mgh, 1e-2) << "without the mirror the column collapses";
  }
}

// Runs a case for `steps` of dt and returns its fluid particles by initial lattice point.
template <int D>
std::map<std::array<long, 3>, std::pair<Vec<D>, Real>> run_fluid(const SphCase& c, int steps, Real dt, double* ke) {
  Solver<D> s(c, build_particles<D>(c));
  const std::int64_t ticks = SimClock::to_ticks_nearest(dt);
  for (int k = 0; k < steps; ++k) s.step(ticks);
  std::map<std::array<long, 3>, std::pair<Vec<D>, Real>> out;
  const auto& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) out[lattice<D>(p.x0[i], c.dp)] = {p.x[i], p.p[i]};
  *ke = s.kinetic_energy();
  return out;
}

// Compares the half (quarter) run with the particles of the whole run on its side: the largest position
// difference [m] and the largest pressure difference over rho0 g H.
template <int D>
void compare_with_whole(const SphCase& whole, const SphCase& part, int steps, Real dt, Real pressure_scale,
                        Real symmetry_factor, Real* dx_max, Real* dp_max, Real* ke_rel) {
  double ke_whole = 0, ke_part = 0;
  const auto w = run_fluid<D>(whole, steps, dt, &ke_whole);
  const auto q = run_fluid<D>(part, steps, dt, &ke_part);
  *dx_max = 0;
  *dp_max = 0;
  std::size_t matched = 0;
  for (const auto& [key, xp] : q) {
    const auto it = w.find(key);
    ASSERT_NE(it, w.end());
    *dx_max = std::max(*dx_max, (it->second.first - xp.first).norm());
    *dp_max = std::max(*dp_max, std::abs(it->second.second - xp.second) / pressure_scale);
    ++matched;
  }
  EXPECT_EQ(static_cast<double>(matched) * symmetry_factor, static_cast<double>(w.size()));
  *ke_rel = std::abs(ke_part * symmetry_factor - ke_whole) / ke_whole;
}

const char* kColumn2D = R"(
name: column_2d
dimension: 2
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, -9.81]}
numerics: {particle_spacing: 0.01, h_over_dp: 1.3, cfl: 0.2}
geometry:
  fluid:
    - box: {min: [XLO, 0], max: [0.1, 0.2]}
  walls:
    WALLS
)";

std::string with(std::string t, const std::string& key, const std::string& value) {
  for (std::size_t at = t.find(key); at != std::string::npos; at = t.find(key, at + value.size())) t.replace(at, key.size(), value);
  return t;
}

// A column 0.2 m wide and 0.2 m high collapsing both ways in a 0.8 m tank: its right half with the mirror at
// x = 0 against the whole, 0.1 s (1000 steps, the surge under way; measured 1.3e-15 m at 0.15 s). Tolerance: 1e-6 m and 1e-4 rho0 g H,
// far below the particle spacing and the pressure noise (the two runs sum the same pairs in other orders:
// round-off, grown by the flow's sensitivity).
TEST(MirrorWall, HalfColumnWithTheMirrorMatchesTheWholeColumn2D) {
  omp_set_num_threads(1);  // the sums do not depend on it (test_determinism); 1 is cheaper on a shared machine
  const SphCase whole =
      load(with(with(kColumn2D, "XLO", "-0.1"), "WALLS", "- tank: {min: [-0.4, 0], max: [0.4, 0.4], layers: 3}"));
  const SphCase half = load(with(with(kColumn2D, "XLO", "0"), "WALLS",
                                 "- box: {min: [0, -0.03], max: [0.43, 0]}\n"
                                 "    - box: {min: [0.4, 0], max: [0.43, 0.4]}\n"
                                 "  symmetry_planes: [{axis: x, at: 0.0}]"));
  Real dx = 0, dpr = 0, ke = 0;
  compare_with_whole<2>(whole, half, 1000, 1e-4, 1000 * 9.81 * 0.2, 2.0, &dx, &dpr, &ke);
  RecordProperty("dx_max", std::to_string(dx));
  RecordProperty("dp_max", std::to_string(dpr));
  std::printf("2D half vs whole at 0.1 s: max |dx| %.3e m, max |dp|/(rho0 g H) %.3e, KE %.3e\n", dx, dpr, ke);
  EXPECT_LT(dx, 1e-6);
  EXPECT_LT(dpr, 1e-4);
  EXPECT_LT(ke, 1e-6);
}

const char* kColumn3D = R"(
name: column_3d
dimension: 3
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0, -9.81]}
numerics: {particle_spacing: 0.02, h_over_dp: 1.3, cfl: 0.2}
geometry:
  fluid:
    - box: {min: [LO, LO, 0], max: [0.1, 0.1, 0.2]}
  walls:
    WALLS
)";

// The same in 3D with the two planes x = 0 and y = 0: the quarter against the whole, 0.05 s (250 steps),
// the corner's doubly mirrored ghosts included.
TEST(MirrorWall, QuarterColumnWithTwoMirrorsMatchesTheWholeColumn3D) {
  omp_set_num_threads(1);  // the sums do not depend on it (test_determinism); 1 is cheaper on a shared machine
  const SphCase whole = load(
      with(with(kColumn3D, "LO", "-0.1"), "WALLS", "- tank: {min: [-0.3, -0.3, 0], max: [0.3, 0.3, 0.3], layers: 3}"));
  const SphCase quarter = load(with(with(kColumn3D, "LO", "0"), "WALLS",
                                    "- box: {min: [0, 0, -0.06], max: [0.36, 0.36, 0]}\n"
                                    "    - box: {min: [0.3, 0, 0], max: [0.36, 0.36, 0.3]}\n"
                                    "    - box: {min: [0, 0.3, 0], max: [0.36, 0.36, 0.3]}\n"
                                    "  symmetry_planes: [{axis: x, at: 0.0}, {axis: y, at: 0.0}]"));
  Real dx = 0, dpr = 0, ke = 0;
  compare_with_whole<3>(whole, quarter, 250, 2e-4, 1000 * 9.81 * 0.2, 4.0, &dx, &dpr, &ke);
  std::printf("3D quarter vs whole at 0.05 s: max |dx| %.3e m, max |dp|/(rho0 g H) %.3e, KE %.3e\n", dx, dpr, ke);
  EXPECT_LT(dx, 1e-6);
  EXPECT_LT(dpr, 1e-4);
  EXPECT_LT(ke, 1e-6);
}

// The contact of a row of structure nodes under still water (no gravity: only the contact acts), the
// plane x = 0 through the middle of the row: the half's particles get the whole's contact accelerations,
// the half's nodes beside the plane the whole's forces, and its node on the plane (half the contact
// volume: the half model's share of it) half of the whole's node force there.
TEST(MirrorWall, NodesOnAndBesideThePlaneSeeTheWholeFluid) {
  omp_set_num_threads(1);  // the sums do not depend on it (test_determinism); 1 is cheaper on a shared machine
  const std::string text = R"(
name: mirror_contact
dimension: 2
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0]}
numerics: {particle_spacing: 0.01, h_over_dp: 1.3, cfl: 0.2}
contact: {stiffness: 1.0e9, exponent: 4, dp_avg: 0.01}
geometry:
  fluid:
    - box: {min: [XLO, 0], max: [0.05, 0.05]}
)";
  const Real dn = 0.0025, vol = dn * 0.01;
  auto run = [&](bool half, InterfaceNodes<2>& nodes) {
    const SphCase c = load(with(text, "XLO", half ? "0" : "-0.05") +
                           (half ? "  symmetry_planes: [{axis: x, at: 0.0}]\n" : ""));
    for (int k = half ? 0 : -24; k <= 24; ++k) {
      nodes.x.push_back(Vec<2>(k * dn, -0.0025));
      nodes.v.push_back(Vec<2>::Zero());
      nodes.volume.push_back(half && k == 0 ? 0.5 * vol : vol);
    }
    Solver<2> s(c, build_particles<2>(c));
    s.set_interface_nodes(&nodes);
    s.update_contact();
    std::map<std::array<long, 3>, Vec<2>> a;
    const auto& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i) a[lattice<2>(p.x0[i], c.dp)] = p.a[i];
    return a;
  };
  InterfaceNodes<2> whole_nodes, half_nodes;
  const auto a_whole = run(false, whole_nodes);
  const auto a_half = run(true, half_nodes);
  Real a_scale = 0, a_diff = 0;
  for (const auto& [key, a] : a_half) {
    a_scale = std::max(a_scale, a_whole.at(key).norm());
    a_diff = std::max(a_diff, (a - a_whole.at(key)).norm());
  }
  ASSERT_GT(a_scale, 0);
  EXPECT_LT(a_diff, 1e-12 * a_scale) << "particle contact accelerations";
  const Real f_scale = whole_nodes.force[24].norm();
  ASSERT_GT(f_scale, 0);
  for (std::size_t k = 1; k < half_nodes.size(); ++k)
    EXPECT_LT((half_nodes.force[k] - whole_nodes.force[24 + k]).norm(), 1e-12 * f_scale) << "node " << k;
  EXPECT_NEAR(half_nodes.force[0][1], 0.5 * whole_nodes.force[24][1], 1e-12 * f_scale);
  EXPECT_NEAR(half_nodes.force[0][0], 0.0, 1e-12 * f_scale);
}

}  // namespace

namespace {
// The mirror keeps the sums independent of the thread count: the quarter column with both planes, 100 steps at
// 1 and at 2 threads, bitwise equal.
TEST(MirrorWall, QuarterColumnIsBitwiseIndependentOfTheThreadCount) {
  const SphCase quarter = load(with(with(kColumn3D, "LO", "0"), "WALLS",
                                    "- box: {min: [0, 0, -0.06], max: [0.36, 0.36, 0]}\n"
                                    "    - box: {min: [0.3, 0, 0], max: [0.36, 0.36, 0.3]}\n"
                                    "    - box: {min: [0, 0.3, 0], max: [0.36, 0.36, 0.3]}\n"
                                    "  symmetry_planes: [{axis: x, at: 0.0}, {axis: y, at: 0.0}]"));
  double ke = 0;
  omp_set_num_threads(1);
  const auto one = run_fluid<3>(quarter, 100, 2e-4, &ke);
  omp_set_num_threads(2);
  const auto two = run_fluid<3>(quarter, 100, 2e-4, &ke);
  omp_set_num_threads(1);
  ASSERT_EQ(one.size(), two.size());
  for (const auto& [key, xp] : one) {
    const auto& other = two.at(key);
    for (int d = 0; d < 3; ++d) ASSERT_EQ(xp.first[d], other.first[d]);
    ASSERT_EQ(xp.second, other.second);
  }
}
}  // namespace
