#!/usr/bin/python3
"""Checks a run of plate_hydrostatic_ccx_3d (the plate in CalculiX) against the same two references as
../plate_hydrostatic_3d (README.md there):
  * centre_deflection: the mean over 0.2-0.4 s of the centre's vertical displacement, within 5 % of the
    clamped plate's 0.00126 q a^4 / D = -2.635e-4 m (Timoshenko & Woinowsky-Krieger, table 35);
  * contact_force: the mean over 0.2-0.4 s of the water's vertical force on the plate (sph/history.csv
    contact_force_z), within 1 % of the water's weight, rho g H a^2 = -9810 N (downwards).
The centre is shell node 221 of plate.inp (x = y = 0.5 m), column 221_z of OUT/fe/interface.csv
(wavestrike-ccx writes each interface node's position, for a shell node the mid-surface's).
Usage: /usr/bin/python3 check.py OUT_DIR [--window T0 T1]   One PASS or FAIL line per target; exit 0 when both pass.
"""
import argparse
import csv
import json
import os
import sys

import numpy as np

DEFLECTION, DEFLECTION_TOL = -2.635e-4, 0.05  # m
FORCE, FORCE_TOL = -9810.0, 0.01  # N
CENTRE = "221_z"

ap = argparse.ArgumentParser()
ap.add_argument("out")
ap.add_argument("--window", type=float, nargs=2, default=[0.2, 0.4])
a = ap.parse_args()
t0, t1 = a.window


def table(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    names = [h.split(" [")[0] for h in rows[0]]
    return names, np.array([[float(v) if v not in ("", "nan") else np.nan for v in r] for r in rows[1:] if r])


names, fe = table(os.path.join(a.out, "fe", "interface.csv"))
t, uz = fe[:, 0], fe[:, names.index(CENTRE)] - fe[0, names.index(CENTRE)]
sel = (t >= t0 - 1e-12) & (t <= t1 + 1e-12)
w = uz[sel].mean()
names, sph = table(os.path.join(a.out, "sph", "history.csv"))
ts, fz = sph[:, 0], sph[:, names.index("contact_force_z")]
fsel = (ts >= t0 - 1e-12) & (ts <= t1 + 1e-12)
f = np.nanmean(fz[fsel])
ok_w = abs(w - DEFLECTION) <= DEFLECTION_TOL * abs(DEFLECTION)
ok_f = abs(f - FORCE) <= FORCE_TOL * abs(FORCE)
print(f"centre_deflection: mean over [{t0:g}, {t1:g}] s = {w:.4e} m ({sel.sum()} samples), reference {DEFLECTION:.4e} m, "
      f"error {100 * (w - DEFLECTION) / abs(DEFLECTION):+.2f} % (tolerance {100 * DEFLECTION_TOL:g} %): {'PASS' if ok_w else 'FAIL'}")
print(f"contact_force: mean over [{t0:g}, {t1:g}] s = {f:.1f} N ({fsel.sum()} samples), reference {FORCE:.0f} N, "
      f"error {100 * (f - FORCE) / abs(FORCE):+.2f} % (tolerance {100 * FORCE_TOL:g} %): {'PASS' if ok_f else 'FAIL'}")
try:
    s = json.load(open(os.path.join(a.out, "fe", "summary.json")))
    print(f"FE: {s.get('ccx_increments')} ccx increments, {s.get('ccx_wall_s', 0):.1f} s in ccx, "
          f"{1e3 * s.get('ccx_wall_s_per_increment', 0):.2f} ms per increment; {s.get('windows')} windows")
    m = json.load(open(os.path.join(a.out, "summary.json"))).get("metrics", {}).get("sph", {}).get("particles_through_structure")
    if m is not None:
        print(f"particles_through_structure: {m['value']}")
except (OSError, ValueError, AttributeError):
    pass
if not (ok_w and ok_f):
    print("plate_hydrostatic_ccx_3d: FAIL")
    sys.exit(1)
print("plate_hydrostatic_ccx_3d: PASS")
