#!/usr/bin/python3
"""Writes float.inp: the 10 cm square float of float_square_half (density 500 kg/m^3, 5 kg per metre) for
CalculiX as a *RIGID BODY, a plane-strain slab T = 5 mm across z.

A rigid body's elements carry no physics beyond its mass and inertia (ccx still computes each of them in
every increment: 24 ms per increment for a 40 x 40 C3D8 square, docs/notes/issue-14.md), so the body is
  - a ring of C3D8R one cell (W = a / N) deep along the outline: its outer nodes, every a / N = dp / 4 as
    wavestrike-fe's float (docs/notes/issue-4.md: at dp/2 a wall of nodes is bumpy with n = 12), are the
    interface (set WET, both faces of the slab), its outer faces give their tributary areas;
  - a point mass (a MASS element) at the centre.
The ring's density is chosen so that the lumped nodal masses' moment of inertia about the centre (ccx's
explicit dynamics lumps: 1/8 of a cell's mass on each of its 8 nodes; a rigid body's inertia is the sum of
m_i r_i^2, measured in session 3) equals a solid square's M a^2 / 6; the centre mass makes the total M.
The ring's stiffness is irrelevant to a rigid motion (the rigid MPCs leave no strain), so its E is set
low to make ccx's Courant increment longer than a coupling window (n_sub = 1: one increment per window)
instead of a step set by stiff small cells.
Rotation: *RIGID BODY's ROT NODE (set ROT) turns about z only (dofs 1, 2 held), the reference node
(set REF) moves in x, y (dof 3 held); the coupled relaxation holds set ROT (case.yaml structure.relaxation).
Run: /usr/bin/python3 make_deck.py > float.inp   (prints the mass check on stderr)
"""
import sys

import numpy as np

a, N, T = 0.1, 80, 0.005          # side, cells per side, slab thickness (m)
x0, y0 = 0.25, 0.25               # lower left corner (float_square_half)
M = 5.0 * T                       # 5 kg/m x T
I_target = M * a * a / 6          # solid square about its centre, x T
g = 9.81
W = a / N
xc, yc = x0 + a / 2, y0 + a / 2
E, nu = 2.0e5, 0.0                # see above: only sets ccx's Courant increment


def on_ring(i, j):
    return i in (0, 1, N - 1, N) or j in (0, 1, N - 1, N)


nid = {}
for k in range(2):
    for j in range(N + 1):
        for i in range(N + 1):
            if on_ring(i, j):
                nid[i, j, k] = len(nid) + 1
cells = [(i, j) for j in range(N) for i in range(N) if i in (0, N - 1) or j in (0, N - 1)]
# lumped mass per node with unit density: 1/8 of each adjacent cell's volume
vol = W * W * T
m_unit = {}
for (i, j) in cells:
    for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
        for k in range(2):
            key = (i + di, j + dj, k)
            m_unit[key] = m_unit.get(key, 0.0) + vol / 8
r2 = {key: (x0 + key[0] * W - xc) ** 2 + (y0 + key[1] * W - yc) ** 2 for key in m_unit}
rho = I_target / sum(m_unit[k] * r2[k] for k in m_unit)
m_ring = rho * len(cells) * vol
m_centre = M - m_ring
assert m_centre > 0
print(f"ring density {rho:.6g} kg/m^3, ring mass {m_ring:.6g} kg, centre mass {m_centre:.6g} kg, "
      f"total {M:.6g} kg ({M / T:.6g} kg/m), I_z {I_target:.6g} kg m^2 ({I_target / T:.6g} per metre)",
      file=sys.stderr)
# ccx's explicit Courant estimate for the cells (dilatational wave speed)
c = np.sqrt(E * (1 - nu) / (rho * (1 + nu) * (1 - 2 * nu)))
print(f"dilatational wave speed {c:.4g} m/s, W / c = {W / c:.4g} s", file=sys.stderr)

centre, ref, rot = len(nid) + 1, len(nid) + 2, len(nid) + 3
out = ["*HEADING", "float_square_half_ccx: 10 cm square float as a *RIGID BODY (make_deck.py)"]
out.append("*NODE, NSET=NBODY")
for (i, j, k), n in nid.items():
    out.append(f"{n}, {x0 + i * W:.12g}, {y0 + j * W:.12g}, {T * k:.12g}")
out.append(f"{centre}, {xc:.12g}, {yc:.12g}, {T / 2:.12g}")
out.append("*NODE, NSET=REF")
out.append(f"{ref}, {xc:.12g}, {yc:.12g}, {T / 2:.12g}")
out.append("*NODE, NSET=ROT")
out.append(f"{rot}, {xc:.12g}, {yc:.12g}, {T / 2:.12g}")
out.append("*ELEMENT, TYPE=C3D8R, ELSET=ERING")
for e, (i, j) in enumerate(cells, start=1):
    n = [nid[i, j, 0], nid[i + 1, j, 0], nid[i + 1, j + 1, 0], nid[i, j + 1, 0],
         nid[i, j, 1], nid[i + 1, j, 1], nid[i + 1, j + 1, 1], nid[i, j + 1, 1]]
    out.append(f"{e}, " + ", ".join(map(str, n)))
out.append("*ELEMENT, TYPE=MASS, ELSET=ECENTRE")
out.append(f"{len(cells) + 1}, {centre}")
wet = sorted(n for (i, j, k), n in nid.items() if i in (0, N) or j in (0, N))
out.append("*NSET, NSET=WET")
out += [f"{n}," for n in wet]
out += ["*MATERIAL, NAME=RING", "*ELASTIC", f"{E:.6g}, {nu}", "*DENSITY", f"{rho:.12g}",
        "*SOLID SECTION, ELSET=ERING, MATERIAL=RING",
        "*MASS, ELSET=ECENTRE", f"{m_centre:.12g}",
        f"*RIGID BODY, NSET=NBODY, REF NODE={ref}, ROT NODE={rot}",
        "*BOUNDARY", f"{ref}, 3, 3", f"{rot}, 1, 2",
        # the period covers the relaxation (0.5 s) and the transient (40 s)
        "*STEP, NLGEOM, INC=1000000000", "*DYNAMIC, EXPLICIT", "1.0e-4, 41.0",
        # the point mass's weight as a load on its node: ccx 2.20's GRAV does not act on a MASS element in
        # explicit dynamics (measured: a free fall of this body with GRAV on both sets fell at 0.516 g, the
        # ring's share of the mass)
        "*CLOAD", "WET, 1, 0.", "WET, 2, 0.", f"{centre}, 2, {-m_centre * g:.12g}",
        "*DLOAD", f"ERING, GRAV, {g}, 0., -1., 0.",
        "*NODE FILE, FREQUENCY=100000", "U",
        "*END STEP"]
print("\n".join(out))
