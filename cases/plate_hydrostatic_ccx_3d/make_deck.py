#!/usr/bin/python3
"""Writes the CalculiX deck of plate_hydrostatic_ccx_3d: the clamped square aluminium plate of
plate_hydrostatic_3d (a = 1 m, t = 0.02 m, rho 2700, E 67.5 GPa, nu 0.3) as CalculiX shells, n x n
elements on the mid-surface z = -0.0125 m (where plate_hydrostatic_3d puts its shell nodes, dp/4 below the
wetted face), all four edges clamped (*BOUNDARY 1-6), the plate's own weight (*DLOAD GRAV).
CalculiX expands each shell into a solid through the thickness (gen3delem.f: S4R -> C3D8R, S4 -> C3D8I,
S8R -> C3D20R); the interface set WET holds the original shell nodes (the mid-surface), where the
coupler's forces enter as *CLOAD (gen3dforc.f ties each loaded shell node to its expanded nodes by an MPC).

  make_deck.py [--element S4|S4R|S8R] [--n N] [--static]
--static: a *STATIC step under the uniform pressure q = 10 340 Pa (*DLOAD P on the shells; the check of the
mesh against Timoshenko's 0.00126 q a^4 / D = 2.635e-4 m), not a coupled deck.
Run: /usr/bin/python3 make_deck.py --element S8R --n 10 > plate.inp
"""
import argparse

p = argparse.ArgumentParser()
p.add_argument("--element", default="S8R", choices=["S4", "S4R", "S8R"])
p.add_argument("--n", type=int, default=10)
p.add_argument("--static", action="store_true")
p.add_argument("--period", type=float, default=0.5)
args = p.parse_args()
n, a, t, z0 = args.n, 1.0, 0.02, -0.0125
quadratic = args.element == "S8R"
m = 2 * n if quadratic else n          # node grid intervals per edge


def nid(i, j):
    return 1 + i + (m + 1) * j


out = ["*HEADING", f"plate_hydrostatic_ccx_3d: clamped square plate, {n} x {n} {args.element} (make_deck.py)"]
out.append("*NODE, NSET=NALL")
for j in range(m + 1):
    for i in range(m + 1):
        if quadratic and i % 2 == 1 and j % 2 == 1:
            continue  # no centre node in an 8-node shell
        out.append(f"{nid(i, j)}, {a * i / m:.12g}, {a * j / m:.12g}, {z0:.12g}")
out.append(f"*ELEMENT, TYPE={args.element}, ELSET=EALL")
e = 1
s = 2 if quadratic else 1
for j in range(0, m, s):
    for i in range(0, m, s):
        c = [nid(i, j), nid(i + s, j), nid(i + s, j + s), nid(i, j + s)]
        if quadratic:
            c += [nid(i + 1, j), nid(i + 2, j + 1), nid(i + 1, j + 2), nid(i, j + 1)]
        out.append(f"{e}, " + ", ".join(map(str, c)))
        e += 1
edge = sorted({nid(i, j) for j in range(m + 1) for i in range(m + 1)
               if (i in (0, m) or j in (0, m)) and not (quadratic and i % 2 == 1 and j % 2 == 1)})
out.append("*NSET, NSET=EDGE")
out += [f"{k}," for k in edge]
out.append("*NSET, NSET=WET")
out += [f"{k}," for j in range(m + 1) for i in range(m + 1) if not (quadratic and i % 2 == 1 and j % 2 == 1)
        for k in [nid(i, j)]]
out.append("*NSET, NSET=CENTRE")
out.append(f"{nid(m // 2, m // 2)},")
out += ["*MATERIAL, NAME=ALUMINIUM", "*ELASTIC", "67.5e9, 0.3", "*DENSITY", "2700.",
        f"*SHELL SECTION, ELSET=EALL, MATERIAL=ALUMINIUM", f"{t}",
        "*BOUNDARY", "EDGE, 1, 6"]
if args.static:
    out += ["*STEP", "*STATIC", "*DLOAD", "EALL, P, 10340.",
            "*NODE PRINT, NSET=CENTRE", "U", "*END STEP"]
else:
    # the interface WET: every shell node (the clamped edges too: their forces go into the supports),
    # without *CLOAD (wavestrike-ccx puts the forces on the expanded nodes: a *CLOAD on a shell node makes
    # ccx tie it to them by an MPC, which spoils explicit dynamics; adapters/calculix/README.md)
    out += ["*STEP, NLGEOM, INC=1000000000", "*DYNAMIC, EXPLICIT", f"1.0e-5, {args.period}",
            "*DLOAD", "EALL, GRAV, 9.81, 0., 0., -1.",
            "*NODE PRINT, NSET=CENTRE, FREQUENCY=1000", "U",
            "*END STEP"]
print("\n".join(out))
