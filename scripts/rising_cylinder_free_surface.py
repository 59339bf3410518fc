#!/usr/bin/python3
"""Linear potential flow with a free surface in time for the rising cylinder's channel (issue 11): how long
the impulsive added mass of scripts/rising_cylinder_added_mass.py holds after release.

That script's m_a = 1.255 rho pi R^2 takes the free surface as phi = 0, the impulsive limit. It holds at
t = 0+ only: once the surface moves, its elevation eta carries pressure (p = rho g eta on it), and for slow
motions the surface tends to a rigid lid, under which the fluid displaced over the cylinder has to flow
round it through the 2 m gaps to the floor: a larger added mass. How fast that happens is set by the
channel's gravity waves (the first sloshing period of this 6 m channel is 2.8 s), so within 0.1-0.7 s it is
neither limit. This script computes it.

Linear theory (small motions, the body's and the surface's displacements neglected in the geometry),
incompressible, inviscid (Cummins 1962 / Wehausen & Laitone 1960 sec. 18, the linearised free-surface
initial-value problem):
    Laplace(phi) = 0 in the water; dphi/dn = v(t) n_y on the body, 0 on the walls and the floor;
    on the surface y = d: phi_t = -g eta and eta_t = phi_y (both start at 0).
At each instant the mixed boundary value problem is solved twice with the boundary elements of
scripts/rising_cylinder_added_mass.py (one factorised matrix): for phi (Dirichlet data phi on the surface,
Neumann v n_y on the body) to advance the surface, and for phi_t (Dirichlet -g eta, Neumann a n_y) for the
hydrodynamic force F = -rho INT phi_t n_y ds on the body. The time stepping is classical RK4.

Two motions:
* `prescribed`: the cylinder driven as in tests/unit/sph/test_added_mass.cpp (its acceleration ramps to
  a_b = 1 m/s^2 over tau = 0.1 s as sin^2, then stays): the effective C_a(t) = -F / (rho pi R^2 a_b) that
  the test measures in the SPH, and its means over the test's windows.
* `free`: the buoyant cylinder released from rest (rho_b = 600): (m_b + m_a0) a = B + F_eta, with m_a0 the
  impulsive added mass and F_eta the force of the surface's elevation; a(t) and its linear-fit slope of
  v over 0.1-0.3 s, the cases' `initial_acceleration`.

Usage: /usr/bin/python3 scripts/rising_cylinder_free_surface.py [--panel 0.05] [--dt 0.002] [--end 1.0]
       [--trace out.csv] [--plot out.png] [--sph-trace FILE ...]
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rising_cylinder_added_mass as bem  # noqa: E402


def geometry(h):
    """Panels (start, end, Dirichlet) of the channel and the cylinder, and their midpoints, normals and lengths."""
    outer = bem.rectangle(bem.WIDTH, bem.DEPTH, h)
    body = bem.circle(bem.XC, bem.YC, bem.R, h)
    panels = outer + body
    a = np.array([p[0] for p in panels])
    b = np.array([p[1] for p in panels])
    dirichlet = np.array([p[2] for p in panels])
    t = b - a
    length = np.hypot(t[:, 0], t[:, 1])
    t /= length[:, None]
    normal = np.c_[t[:, 1], -t[:, 0]]
    on_body = np.zeros(len(panels), bool)
    on_body[len(outer):] = True
    return a, length, t, normal, dirichlet, on_body, 0.5 * (a + b)


def influence(a, length, t, normal, mid):
    """H and G of the direct BEM (the same quadrature as rising_cylinder_added_mass.solve_added_mass)."""
    n = len(length)
    H = np.zeros((n, n))
    Gm = np.zeros((n, n))
    for j in range(n):
        s = 0.5 * (bem.GAUSS_X + 1) * length[j]
        q = a[j][None, :] + s[:, None] * t[j][None, :]
        d = mid[:, None, :] - q[None, :, :]
        r2 = (d ** 2).sum(axis=2)
        w = 0.5 * length[j] * bem.GAUSS_W
        Gm[:, j] = (-np.log(np.sqrt(r2)) / (2 * math.pi)) @ w
        H[:, j] = ((d @ normal[j]) / (2 * math.pi * r2)) @ w
        L = length[j]
        Gm[j, j] = -(L / (2 * math.pi)) * (math.log(L / 2) - 1)
        H[j, j] = 0.0
    return H, Gm


class MixedProblem:
    """Laplace with phi given on the surface panels and dphi/dn = (body speed) n_y on the body, 0 elsewhere."""

    def __init__(self, h):
        self.a, self.length, self.t, self.normal, self.dirichlet, self.on_body, mid = geometry(h)
        H, self.G = influence(self.a, self.length, self.t, self.normal, mid)
        A = 0.5 * np.eye(len(self.length)) + H
        # c phi + H phi = G q: unknown q on Dirichlet panels, unknown phi on Neumann panels
        self.lhs = np.where(self.dirichlet[None, :], -self.G, A)
        self.A = A
        import scipy.linalg
        self.lu = scipy.linalg.lu_factor(self.lhs)
        self.surface = self.dirichlet
        self.ny_body = np.where(self.on_body, self.normal[:, 1], 0.0)
        # surface panels in x order for the plot of eta
        self.surface_x = mid[self.surface, 0]

    def solve(self, phi_surface, body_speed):
        """phi on every panel and q = dphi/dn on the surface panels."""
        import scipy.linalg
        q_known = body_speed * self.ny_body
        phi_known = np.zeros(len(self.length))
        phi_known[self.surface] = phi_surface
        rhs = self.G @ np.where(self.surface, 0.0, q_known) - self.A @ phi_known
        x = scipy.linalg.lu_solve(self.lu, rhs)
        phi = np.where(self.surface, phi_known, x)
        q_surface = x[self.surface]
        return phi, q_surface

    def body_force(self, phi_t):
        """-rho INT phi_t n_y^body ds with n^body = -normal: rho INT phi_t normal_y ds, as m_a in the BEM script."""
        return -bem.RHO * float(np.sum(phi_t[self.on_body] * self.normal[self.on_body, 1] * self.length[self.on_body]))


def prescribed_acceleration(t, accel=1.0, tau=0.1):
    """(a, v) of tests/unit/sph/test_added_mass.cpp's motion: a = accel sin^2(pi t / (2 tau)) up to tau, then accel."""
    if t < tau:
        return accel * math.sin(math.pi * t / (2 * tau)) ** 2, accel * (t / 2 - math.sin(math.pi * t / tau) / (2 * math.pi / tau))
    return accel, accel * tau / 2 + accel * (t - tau)


def run(problem, motion, dt, end, accel=1.0):
    """RK4 on (phi_s, eta, [v]) with the body's motion prescribed or free. Returns rows (t, a, v, F, C_a_eff)."""
    g = bem.G
    ns = int(problem.surface.sum())
    m_b = bem.RHO_B * math.pi * bem.R ** 2
    buoyancy = (bem.RHO - bem.RHO_B) * g * math.pi * bem.R ** 2
    # m_a0: the force for a unit upward acceleration with eta = 0 is -m_a0 (phi_t solves phi's problem)
    phi_unit, _ = problem.solve(np.zeros(ns), 1.0)
    m_a0 = -problem.body_force(phi_unit)

    def forces(eta, a_body):
        phi_t, _ = problem.solve(-g * eta, a_body)
        return problem.body_force(phi_t)

    def rates(t, phi_s, eta, v):
        if motion == "prescribed":
            a_b, v_b = prescribed_acceleration(t, accel)
        else:
            # (m_b + m_a0) a = B + F_eta, F_eta the force of the elevation alone (a = 0 in that solve)
            f_eta = forces(eta, 0.0)
            a_b, v_b = (buoyancy + f_eta) / (m_b + m_a0), v
        _, q_s = problem.solve(phi_s, v_b)
        return -g * eta, q_s, a_b

    phi_s, eta, v, t = np.zeros(ns), np.zeros(ns), 0.0, 0.0
    rows = []
    while t <= end + 1e-12:
        if motion == "prescribed":
            a_b, v_b = prescribed_acceleration(t, accel)
        else:
            a_b = (buoyancy + forces(eta, 0.0)) / (m_b + m_a0)
            v_b = v
        F = forces(eta, a_b)
        rows.append((t, a_b, v_b, F, -F / (bem.RHO * math.pi * bem.R ** 2 * accel) if motion == "prescribed" else float("nan")))
        k1 = rates(t, phi_s, eta, v)
        k2 = rates(t + dt / 2, phi_s + dt / 2 * k1[0], eta + dt / 2 * k1[1], v + dt / 2 * k1[2])
        k3 = rates(t + dt / 2, phi_s + dt / 2 * k2[0], eta + dt / 2 * k2[1], v + dt / 2 * k2[2])
        k4 = rates(t + dt, phi_s + dt * k3[0], eta + dt * k3[1], v + dt * k3[2])
        phi_s = phi_s + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        eta = eta + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        v = v + dt / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
        t += dt
    return np.array(rows), m_a0


def window_mean(rows, col, t1, t2):
    m = (rows[:, 0] >= t1) & (rows[:, 0] <= t2)
    return float(np.mean(rows[m, col]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--panel", type=float, default=0.05, help="panel length [m]")
    ap.add_argument("--dt", type=float, default=0.002, help="RK4 step [s]")
    ap.add_argument("--end", type=float, default=1.0, help="end time [s]")
    ap.add_argument("--trace", help="write t, C_a_eff (prescribed), a, v (free) as CSV")
    ap.add_argument("--plot", help="PNG of C_a_eff(t) and a(t), with --sph-trace files beside")
    ap.add_argument("--sph-trace", nargs="*", default=[],
                    help="AM_TRACE files of test_sph_added_mass (t, C_a_eff) to draw beside, as LABEL=FILE")
    args = ap.parse_args()
    problem = MixedProblem(args.panel)
    pres, m_a0 = run(problem, "prescribed", args.dt, args.end)
    free, _ = run(problem, "free", args.dt, args.end)
    rhopr2 = bem.RHO * math.pi * bem.R ** 2
    print(f"panel {args.panel} m, dt {args.dt} s: impulsive m_a0 = {m_a0 / rhopr2:.3f} rho pi R^2 "
          f"(rising_cylinder_added_mass.py, phi = 0 on the surface)")
    for t1, t2 in ((0.15, 0.4), (0.15, 0.7)):
        if t2 <= args.end:
            print(f"prescribed motion (a_b 1 m/s^2 after a 0.1 s ramp): mean C_a_eff over {t1}-{t2} s = "
                  f"{window_mean(pres, 4, t1, t2):.3f}")
    for tt in (0.1, 0.2, 0.3, 0.5, 0.7, 1.0):
        if tt <= args.end:
            k = int(round(tt / args.dt))
            print(f"  t = {tt:.1f} s: C_a_eff {pres[k, 4]:.3f};  free rise a = {free[k, 1]:.3f} m/s^2, v = {free[k, 2]:.3f} m/s")
    m = (free[:, 0] >= 0.1 - 1e-9) & (free[:, 0] <= 0.3 + 1e-9)
    slope = np.polyfit(free[m, 0], free[m, 2], 1)[0]
    a0 = free[0, 1]
    print(f"free rise: a(0) = {a0:.3f} m/s^2; initial_acceleration (slope of v over 0.1-0.3 s) = {slope:.3f} m/s^2 "
          f"({(slope / a0 - 1) * 100:+.1f} % from a0)")
    if args.trace:
        np.savetxt(args.trace, np.c_[pres[:, 0], pres[:, 4], free[:, 1], free[:, 2]], delimiter=",",
                   header="t [s],C_a_eff prescribed [-],a free [m/s^2],v free [m/s]", comments="")
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.6))
        ax1.plot(pres[:, 0], pres[:, 4], "k-", lw=2, label="linear potential flow with free surface")
        ax1.axhline(m_a0 / rhopr2, color="k", ls=":", label=f"impulsive limit (phi = 0) {m_a0 / rhopr2:.3f}")
        for spec in args.sph_trace:
            label, path = spec.split("=", 1) if "=" in spec else (os.path.basename(spec), spec)
            d = np.loadtxt(path)
            ax1.plot(d[:, 0], d[:, 1], lw=0.8, label=f"SPH, {label}")
        ax1.set_xlim(0, args.end)
        ax1.set_ylim(0, 4)
        ax1.set_xlabel("t [s]")
        ax1.set_ylabel("C_a,eff = -dF / (rho pi R^2 a_b)")
        ax1.set_title("prescribed motion: a_b ramps to 1 m/s^2 over 0.1 s")
        ax1.legend(fontsize=8)
        ax1.grid(alpha=0.3)
        ax2.plot(free[:, 0], free[:, 1], "k-", lw=2, label="free rise, linear potential flow")
        ax2.axhline(a0, color="k", ls=":", label=f"a0 = {a0:.3f} m/s^2 (impulsive)")
        ax2.set_xlabel("t [s]")
        ax2.set_ylabel("a [m/s^2]")
        ax2.set_title("buoyant release (rho_b 600)")
        ax2.legend(fontsize=8)
        ax2.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)


if __name__ == "__main__":
    main()
