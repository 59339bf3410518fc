// The added mass of the rising cylinder (cases/rising_cylinder) with the structure in the fluid's sums as
// boundary particles (issue 11), from the SPH alone: the cylinder's motion is prescribed (no FE, no
// coupling). The fluid relaxes with the cylinder held, then the cylinder is driven upwards at an
// acceleration ramped smoothly to a_b. The force change against the held force, -F/(rho pi R^2 a_b), is the
// effective added-mass coefficient; potential flow (the boundary-element solution of
// scripts/rising_cylinder_added_mass.py, this channel and free surface) gives C_a = 1.255.
// Why: the coupled rising cylinder starts 15-25 % slower than potential flow (docs/notes/issue-11.md);
// this separates the fluid's share from the coupling's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/solver.hpp"

namespace {

using namespace wavestrike;
using namespace wavestrike::sph;
using V2 = Vec<2>;

// The rising cylinder's own channel (cases/rising_cylinder), gravity on: the cylinder held while the
// fluid relaxes (damping), then driven upwards at a prescribed acceleration. The force change against the
// held force is -m_a a; the boundary-element m_a of scripts/rising_cylinder_added_mass.py is 1.255 rho pi R^2.
double channel_added_mass(const std::string& case_file, double accel, double relax) {
  const SphCase c = parse_sph_case(common::CaseNode::load_file(case_file));
  Solver<2> s(c, build_particles<2>(c));
  // AM_CENTRE="x,y" moves the cylinder for a case copy in another tank (a diagnostic; the test uses the case's)
  double xc = 3.0, yc = 1.9;
  if (const char* centre = std::getenv("AM_CENTRE")) std::sscanf(centre, "%lf,%lf", &xc, &yc);
  const double R = 1.0, spacing = 0.025, rho = 1000;
  const int n = static_cast<int>(std::lround(2 * M_PI * R / spacing));
  InterfaceNodes<2> nodes;
  std::vector<V2> x0;
  for (int k = 0; k < n; ++k) {
    const double th = 2 * M_PI * k / n;
    x0.push_back(V2(xc + R * std::cos(th), yc + R * std::sin(th)));
    nodes.x.push_back(x0.back());
    nodes.v.push_back(V2::Zero());
    nodes.volume.push_back(2 * M_PI * R / n * c.contact.dp_avg);
  }
  s.set_interface_nodes(&nodes);
  s.update_contact();
  auto total_fy = [&] {
    double fy = 0;
    for (const V2& f : nodes.force) fy += f[1];
    return fy;
  };
  s.set_damping(c.relaxation.damping);
  double f_held = 0, held_span = 0;
  while (s.clock().time() < relax) {
    const double dt = s.stable_time_step();
    s.step(common::SimClock::to_ticks_nearest(dt));
    s.update_contact();
    if (s.clock().time() > relax - 0.2) f_held += total_fy() * dt, held_span += dt;
  }
  f_held /= held_span;
  // AM_DUMP=PREFIX (a diagnostic): the particles within 0.5 m of the cylinder's surface, held and at the end
  // (x y p kind motion), to compare the surface pressure with potential flow's.
  auto dump = [&](const char* tag) {
    const char* prefix = std::getenv("AM_DUMP");
    if (!prefix) return;
    FILE* f = std::fopen((std::string(prefix) + tag).c_str(), "w");
    const auto& P = s.particles();
    for (std::size_t i = 0; i < P.size(); ++i) {
      const V2 r = P.x[i] - V2(xc, yc);
      if (r.norm() < R + 0.5) std::fprintf(f, "%.6f %.6f %.3f %d %d\n", P.x[i][0], P.x[i][1], P.p[i], int(P.kind[i]), int(P.motion[i]));
    }
    std::fclose(f);
  };
  dump(".held");
  s.reset_after_relaxation();
  s.update_contact();
  const double tau = 0.1, t1 = tau + 0.05, t2 = tau + (std::getenv("AM_WINDOW") ? std::atof(std::getenv("AM_WINDOW")) : 0.3), w = M_PI / tau;
  FILE* trace = std::getenv("AM_TRACE") ? std::fopen(std::getenv("AM_TRACE"), "w") : nullptr;
  // AM_SPIN=1 (a diagnostic): the cylinder spins about its axis instead, its surface speed following the
  // same profile; potential flow exerts no torque on it, so the torque measures the tangential resistance
  // of the boundary particles' surface.
  const bool spin = std::getenv("AM_SPIN") != nullptr;
  double impulse = 0, span = 0, torque_impulse = 0;
  while (s.clock().time() < t2) {
    const double dt = s.stable_time_step();
    s.step(common::SimClock::to_ticks_nearest(dt));
    const double t = s.clock().time();
    double disp, vel;
    if (t < tau) {
      vel = accel * (t / 2 - std::sin(w * t) / (2 * w));
      disp = accel * (t * t / 4 + (std::cos(w * t) - 1) / (2 * w * w));
    } else {
      const double v_tau = accel * tau / 2, x_tau = accel * (tau * tau / 4 - 1 / (w * w));
      vel = v_tau + accel * (t - tau);
      disp = x_tau + v_tau * (t - tau) + 0.5 * accel * (t - tau) * (t - tau);
    }
    for (int k = 0; k < n; ++k) {
      if (spin) {
        const double th = disp / R, c = std::cos(th), sn = std::sin(th);
        const V2 r0 = x0[k] - V2(xc, yc), r(c * r0[0] - sn * r0[1], sn * r0[0] + c * r0[1]);
        nodes.x[k] = V2(xc, yc) + r;
        nodes.v[k] = (vel / R) * V2(-r[1], r[0]);
      } else {
        nodes.x[k] = x0[k] + V2(0, disp);
        nodes.v[k] = V2(0, vel);
      }
    }
    s.update_contact();
    const double df = total_fy() - f_held;
    double torque = 0;
    for (int k = 0; k < n; ++k) {
      const V2 r = nodes.x[k] - V2(xc, yc);
      torque += r[0] * nodes.force[k][1] - r[1] * nodes.force[k][0];
    }
    if (t > t1) impulse += df * dt, span += dt, torque_impulse += torque * dt;
    if (trace) std::fprintf(trace, "%.6f %.6f %.6f %.6f\n", t, -df / (rho * M_PI * R * R * accel), torque, vel);
  }
  if (trace) std::fclose(trace);
  dump(".end");
  if (spin)
    std::printf("spinning cylinder: mean torque %.2f N m/m over %.2f-%.2f s; as a shear stress T / (2 pi R^2) %.2f Pa\n",
                torque_impulse / span, t1, t2, torque_impulse / span / (2 * M_PI * R * R));
  std::printf("held force %.1f N/m (Archimedes rho g pi R^2 = %.1f)\n", f_held, rho * 9.81 * M_PI * R * R);
  return -(impulse / span) / (rho * M_PI * R * R * accel);
}

// A known shortfall, asserted as such: the SPH's effective C_a is far above potential flow's, and it grows
// with the velocity (a force ~ v that is there with the artificial viscosity off too; issue-11 note). When
// it comes within 5 % this test fails: then make it the pass test it should be.
TEST(AddedMass, RisingCylinderPrescribedMotionKnownShortfall) {
  const std::string file = std::getenv("AM_CASE") ? std::getenv("AM_CASE")
                                                  : std::string(WAVESTRIKE_CASES_DIR) + "/rising_cylinder/dp_0.100_boundary_particles.yaml";
  const double accel = std::getenv("AM_ACCEL") ? std::atof(std::getenv("AM_ACCEL")) : 1.0;
  const double relax = std::getenv("AM_RELAX") ? std::atof(std::getenv("AM_RELAX")) : 1.5;
  const double ca = channel_added_mass(file, accel, relax);
  const double reference = 1.255;
  std::printf("added mass of the prescribed cylinder: %s, a_b %g m/s^2: C_a %.4f (potential flow %.3f, %+.1f %%)\n",
              file.c_str(), accel, ca, reference, 100 * (ca / reference - 1));
  EXPECT_GT(std::abs(ca / reference - 1), 0.05) << "the known shortfall is gone: C_a " << ca;
}

}  // namespace
