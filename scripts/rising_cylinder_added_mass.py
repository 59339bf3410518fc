#!/usr/bin/python3
"""Potential-flow reference for the start of the rising cylinder (issue 4): the added mass of the cylinder
in its channel at the instant of release, and the initial acceleration it gives.

At release the fluid is at rest, so nothing but inertia resists the buoyancy: the flow is potential,
the free surface is a potential node (phi = 0, the impulsive limit: the surface has not moved yet),
and the walls and the floor carry no flux. For a unit upward velocity of the cylinder
    Laplace(phi) = 0 in the water, dphi/dn = n_y on the cylinder, 0 on walls and floor, phi = 0 on the surface,
the added mass is m_a = rho * INT_cylinder phi n_y ds, and the initial acceleration
    a0 = (rho - rho_b) g pi R^2 / (rho_b pi R^2 + m_a).
Solved with a direct boundary element method: constant straight panels, collocation at panel midpoints,
G = -ln(r) / (2 pi) (Brebbia & Dominguez, Boundary Elements, ch. 3), Gauss quadrature off the panel and
the exact integrals on it. The same code checks itself on a cylinder far from every boundary
(m_a -> rho pi R^2) before it gives the channel's value.

Usage: /usr/bin/python3 scripts/rising_cylinder_added_mass.py [--panel 0.02] [--history out/rising_cylinder/dp_0.025/fe/history.csv ...]
With --history, also prints each run's mean acceleration over the first 0.5 s of its transient.
"""
import argparse
import csv
import math
import sys

import numpy as np

RHO, RHO_B, G = 1000.0, 600.0, 9.81
R, XC, YC = 1.0, 3.0, 1.9          # cylinder radius and centre (the case files)
WIDTH, DEPTH = 6.0, 6.9            # channel width and water depth

GAUSS_X, GAUSS_W = np.polynomial.legendre.leggauss(8)


def panels_of_polyline(points, closed):
    """Straight panels between consecutive points: (start, end) arrays."""
    p = np.asarray(points, float)
    q = np.roll(p, -1, axis=0) if closed else p[1:]
    return (p if closed else p[:-1]), q


def rectangle(width, depth, h):
    """Walls and floor (Neumann) and the free surface (Dirichlet) of the channel, fluid inside; panels
    ordered anticlockwise, so that the outward normal of the fluid region is on the right of each panel."""
    def line(a, b):
        n = max(1, int(math.ceil(np.hypot(*(np.subtract(b, a))) / h)))
        return [np.add(a, np.subtract(b, a) * k / n) for k in range(n + 1)]
    floor = line((0, 0), (width, 0))
    right = line((width, 0), (width, depth))
    surface = line((width, depth), (0, depth))
    left = line((0, depth), (0, 0))
    out = []
    for pts, dirichlet in ((floor, False), (right, False), (surface, True), (left, False)):
        a, b = panels_of_polyline(pts, closed=False)
        out += [(ai, bi, dirichlet) for ai, bi in zip(a, b)]
    return out


def circle(xc, yc, r, h):
    """The cylinder as a hole in the fluid: panels clockwise (the fluid's outward normal points into the body)."""
    n = max(16, int(math.ceil(2 * math.pi * r / h)))
    ang = -2 * math.pi * np.arange(n) / n
    pts = np.c_[xc + r * np.cos(ang), yc + r * np.sin(ang)]
    a, b = panels_of_polyline(pts, closed=True)
    return [(ai, bi, False) for ai, bi in zip(a, b)]


def solve_added_mass(outer, body):
    """m_a per unit length for a unit upward velocity of `body`; `outer` is the fixed boundary."""
    panels = outer + body
    n = len(panels)
    a = np.array([p[0] for p in panels])
    b = np.array([p[1] for p in panels])
    dirichlet = np.array([p[2] for p in panels])
    mid = 0.5 * (a + b)
    t = b - a
    length = np.hypot(t[:, 0], t[:, 1])
    t /= length[:, None]
    normal = np.c_[t[:, 1], -t[:, 0]]  # outward from the fluid (right of the panel direction)
    # H[i, j] = INT_j dG/dn_y ds, Gm[i, j] = INT_j G ds, for collocation point i.
    H = np.zeros((n, n))
    Gm = np.zeros((n, n))
    for j in range(n):
        s = 0.5 * (GAUSS_X + 1) * length[j]
        q = a[j][None, :] + s[:, None] * t[j][None, :]          # quadrature points on panel j
        d = mid[:, None, :] - q[None, :, :]                      # x_i - y
        r2 = (d ** 2).sum(axis=2)
        w = 0.5 * length[j] * GAUSS_W
        Gm[:, j] = (-np.log(np.sqrt(r2)) / (2 * math.pi)) @ w
        H[:, j] = ((d @ normal[j]) / (2 * math.pi * r2)) @ w     # dG/dn_y = (x - y).n / (2 pi r^2)
        # on its own panel: INT G = -(L/2pi)(ln(L/2) - 1); INT dG/dn = 0 (straight panel)
        L = length[j]
        Gm[j, j] = -(L / (2 * math.pi)) * (math.log(L / 2) - 1)
        H[j, j] = 0.0
    # c phi_i + sum_j H_ij phi_j = sum_j G_ij q_j, c = 1/2 at a smooth point (the panel midpoint),
    # with q = dphi/dn (outward). Unknowns: phi on Neumann panels, q on Dirichlet panels.
    q_known = np.zeros(n)
    nb = len(outer)
    q_known[nb:] = normal[nb:, 1]  # on the body: dphi/dn = v.n with v = (0, 1)
    A = 0.5 * np.eye(n) + H
    lhs = np.where(dirichlet[None, :], -Gm, A)
    rhs = np.where(dirichlet[None, :], 0.0, Gm) @ np.where(dirichlet, 0.0, q_known)
    x = np.linalg.solve(lhs, rhs)
    phi = np.where(dirichlet, 0.0, x)
    # Force on the body from the impulsive pressure p = -rho dphi/dt: F_y = -rho (dv/dt) INT phi n_y^body ds,
    # with n^body = -normal (pointing out of the body into the fluid): m_a = rho INT phi normal_y ds.
    return RHO * float(np.sum(phi[nb:] * normal[nb:, 1] * length[nb:]))


def early_acceleration(path, t0=0.0, t1=0.5):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = [h.split(" [")[0] for h in rows[0]]
    it, ip, iv = head.index("t"), head.index("phase"), head.index("vy_centre")
    data = np.array([[float(r[it]), float(r[iv])] for r in rows[1:] if r and float(r[ip]) == 1.0])
    m = (data[:, 0] >= t0 - 1e-9) & (data[:, 0] <= t1 + 1e-9)
    return np.polyfit(data[m, 0], data[m, 1], 1)[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--panel", type=float, default=0.02, help="panel length [m]")
    ap.add_argument("--history", nargs="*", default=[], help="fe/history.csv of rising_cylinder runs")
    ap.add_argument("--check-initial", type=float, metavar="TOL",
                    help="exit 1 unless every run's initial_acceleration (the mean over 0.1-0.3 s after release, a "
                         "linear fit of vy) is a0 within the relative TOL (issue 11: 0.05)")
    ap.add_argument("--expect-miss", action="store_true",
                    help="with --check-initial: a known shortfall; exit 1 unless every run misses the limit (a "
                         "missing or unreadable history still exits 1)")
    args = ap.parse_args()
    h = args.panel
    # Self-check: a cylinder in a 100 m box (walls Neumann, the top phi = 0): m_a -> rho pi R^2, up to the
    # box's own effect, of order (R / 50 m)^2.
    far = solve_added_mass(rectangle(100.0, 100.0, 0.5), circle(50.0, 50.0, R, h))
    exact = RHO * math.pi * R * R
    print(f"check, cylinder far from every boundary: m_a = {far:.1f} kg/m against rho pi R^2 = {exact:.1f} "
          f"({(far / exact - 1) * 100:+.2f} %)")
    ma = solve_added_mass(rectangle(WIDTH, DEPTH, h), circle(XC, YC, R, h))
    mb = RHO_B * math.pi * R * R
    a0 = (RHO - RHO_B) * G * math.pi * R * R / (mb + ma)
    print(f"channel {WIDTH} m x water {DEPTH} m, cylinder R = {R} m at ({XC}, {YC}): added mass {ma:.1f} kg/m "
          f"= {ma / exact:.3f} rho pi R^2; initial acceleration a0 = {a0:.3f} m/s^2 (panel {h} m)")
    failed = False
    for path in args.history:
        a = early_acceleration(path)
        print(f"  {path}: mean acceleration over the first 0.5 s {a:.3f} m/s^2 ({(a / a0 - 1) * 100:+.1f} % from a0)")
        # initial_acceleration: 0.1-0.3 s, after the release transient and before drag (v < 0.7 m/s)
        ai = early_acceleration(path, 0.1, 0.3)
        ok = args.check_initial is None or abs(ai / a0 - 1) <= args.check_initial
        print(f"  {path}: initial_acceleration (0.1-0.3 s) {ai:.3f} m/s^2 ({(ai / a0 - 1) * 100:+.1f} % from a0)"
              + ("" if args.check_initial is None else f", limit {100 * args.check_initial:g} %: {'within' if ok else 'missed'}"
                                                  f"{' (expected to miss it)' if args.expect_miss else ''}"))
        failed = failed or (ok == args.expect_miss if args.check_initial is not None else False)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
