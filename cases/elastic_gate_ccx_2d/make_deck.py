#!/usr/bin/python3
"""Writes gate.inp: the rubber gate of elastic_gate_2d (Antoci et al. 2007) for CalculiX, a plane-strain
slab of C3D8 elements, 6 through the 5 mm thickness and 64 along the 79 mm length, one layer 2.5 mm
across z with u_z = 0 on every node; clamped at its top (y = 0.079 m); rho 1100 kg/m^3, E 12 MPa, nu 0.4
(Antoci et al. 2007). Its wetted (upstream) face lies on x = 0.100625 m, where elastic_gate_2d puts the
beam's nodes (the first particle column then starts at the contact gap). The interface set WET holds the
nodes of the upstream face, the free end and the downstream face (both z faces of the slab).

Static check of the mesh (a uniform 100 N/m on the upstream face, *STATIC, same mesh): tip deflection
3.126 mm against Euler-Bernoulli's q L^4 / (8 E/(1-nu^2) I) = 3.272 mm (-4.5 %: full-integration C3D8
are stiff in bending; C3D8I give -0.1 % but ccx's explicit stable increment for them is 8 times smaller).
Run: /usr/bin/python3 make_deck.py > gate.inp
"""
nx, ny = 6, 64
x0, h, L, t = 0.100625, 0.005, 0.079, 0.0025


def nid(i, j, k):
    return 1 + i + (nx + 1) * (j + (ny + 1) * k)


out = ["*HEADING", "elastic_gate_ccx_2d: Antoci et al. (2007) rubber gate, plane-strain slab of C3D8 (make_deck.py)"]
out.append("*NODE, NSET=NALL")
for k in range(2):
    for j in range(ny + 1):
        for i in range(nx + 1):
            out.append(f"{nid(i, j, k)}, {x0 + h * i / nx:.12g}, {L * j / ny:.12g}, {t * k:.12g}")
out.append("*ELEMENT, TYPE=C3D8, ELSET=EALL")
e = 1
for j in range(ny):
    for i in range(nx):
        n = [nid(i, j, 0), nid(i + 1, j, 0), nid(i + 1, j + 1, 0), nid(i, j + 1, 0),
             nid(i, j, 1), nid(i + 1, j, 1), nid(i + 1, j + 1, 1), nid(i, j + 1, 1)]
        out.append(f"{e}, " + ", ".join(map(str, n)))
        e += 1
wet = sorted({nid(0, j, k) for j in range(ny + 1) for k in range(2)} |
             {nid(nx, j, k) for j in range(ny + 1) for k in range(2)} |
             {nid(i, 0, k) for i in range(nx + 1) for k in range(2)})
out.append("*NSET, NSET=WET")
out += [f"{n}," for n in wet]
out.append("*NSET, NSET=TOP")
out += [f"{nid(i, ny, k)}," for k in range(2) for i in range(nx + 1)]
out += ["*MATERIAL, NAME=RUBBER", "*ELASTIC", "12.0e6, 0.4", "*DENSITY", "1100.",
        "*SOLID SECTION, ELSET=EALL, MATERIAL=RUBBER",
        "*BOUNDARY", "NALL, 3, 3", "TOP, 1, 2",
        "*STEP, NLGEOM, INC=1000000000", "*DYNAMIC, EXPLICIT", "1.0e-5, 0.5",
        "*CLOAD", "WET, 1, 0.", "WET, 2, 0.",
        "*DLOAD", "EALL, GRAV, 9.81, 0., -1., 0.",
        "*NODE FILE, FREQUENCY=5000", "U",
        "*END STEP"]
print("\n".join(out))
