#!/usr/bin/python3
"""Checks a run of float_square_half_ccx (the float in CalculiX) against the same references as
../float_square_half (whose metrics wavestrike-fe computes itself):
  * final_angle_deg: |tilt| at the end of the transient, 45 +- 2 deg (FORMULAS.md 5.1: the stable tilt of a
    floating square of density ratio 0.5; Campbell & Vignjevic 4.1);
  * final_angular_velocity: |d tilt / dt| over the last output interval < 1e-3 rad/s = 0.0573 deg/s.
Also printed (not a target): the centre's height at the end of the relaxation against Archimedes' 0.3 m
(draft a/2 = 50 mm below a water level of (0.175 + 0.005) m^2 / 0.6 m = 0.3 m: the case's water, the box
0.6 x 0.3 m less the float's 0.1 x 0.05 m below y = 0.3, plus the displaced half of the float, incompressible;
the float starts there).
The tilt comes from OUT/fe/interface.csv (every interface node's position at the output times; the phase
clock restarts at 0 when the transient starts): the least-squares rotation of the outline about its
centroid from the relaxed state (2D Kabsch: atan2(sum r0 x r, sum r0 . r)).
Usage: /usr/bin/python3 check.py OUT_DIR [--upto T]   (--upto: a run still going or stopped: the tilt at the
last row up to T). Prints PASS or FAIL lines; exit 0 when both pass.
"""
import argparse
import csv
import json
import os

import numpy as np

ANGLE, ANGLE_TOL = 45.0, 2.0  # deg
OMEGA_MAX = 0.0573  # deg/s
Y_ARCHIMEDES = (0.175 + 0.005) / 0.6

ap = argparse.ArgumentParser()
ap.add_argument("out")
ap.add_argument("--upto", type=float, default=None)
args = ap.parse_args()
rows = []
with open(os.path.join(args.out, "fe", "interface.csv")) as f:
    r = csv.reader(f)
    head = next(r)
    for row in r:
        if len(row) == len(head):
            try:
                rows.append([float(v) for v in row])
            except ValueError:
                pass
a = np.array(rows)
t = a[:, 0]
xy = a[:, 1:].reshape(len(a), -1, 2)
starts = np.flatnonzero(np.diff(t) < 0) + 1  # the transient's clock restarts at 0
if len(starts) == 0:
    raise SystemExit("no transient rows yet in interface.csv")
k0 = starts[-1]
relaxed = xy[k0 - 1]
c_relaxed = relaxed.mean(axis=0)
print(f"relaxed: centre y = {c_relaxed[1]:.5f} m at t = {t[k0 - 1]:.3f} s of relaxation "
      f"(Archimedes {Y_ARCHIMEDES:.5f} m: draft {1e3 * (Y_ARCHIMEDES - c_relaxed[1] + 0.05):.2f} mm against 50 mm)")
tt, pp = t[k0:], xy[k0:]
if args.upto is not None:
    keep = tt <= args.upto
    tt, pp = tt[keep], pp[keep]
r0 = relaxed - c_relaxed
angles = []
for p in pp:
    r = p - p.mean(axis=0)
    angles.append(np.degrees(np.arctan2(np.sum(r0[:, 0] * r[:, 1] - r0[:, 1] * r[:, 0]), np.sum(r0 * r))))
angles = np.array(angles)
np.savetxt(os.path.join(args.out, "angle.csv"), np.column_stack([tt, angles]), delimiter=",", header="t,tilt_deg",
           comments="")
for tq in (1, 2, 5, 10, 20, 30, 40):
    if tt[-1] >= tq:
        print(f"  tilt at {tq:>2} s: {angles[np.searchsorted(tt, tq - 1e-9)]:+.3f} deg")
final = abs(angles[-1])
omega = abs(angles[-1] - angles[-2]) / (tt[-1] - tt[-2]) if len(tt) > 1 else float("nan")
ok_a = abs(final - ANGLE) <= ANGLE_TOL
ok_w = omega < OMEGA_MAX
print(f"final_angle_deg = {final:.3f} at t = {tt[-1]:.2f} s (target {ANGLE} +- {ANGLE_TOL}): {'PASS' if ok_a else 'FAIL'}")
print(f"final_angular_velocity = {omega:.4f} deg/s over the last output interval (target < {OMEGA_MAX}): "
      f"{'PASS' if ok_w else 'FAIL'}")
try:
    s = json.load(open(os.path.join(args.out, "fe", "summary.json")))
    print(f"FE: {s.get('ccx_increments')} ccx increments, {s.get('ccx_wall_s', 0):.1f} s in ccx, "
          f"{1e3 * s.get('ccx_wall_s_per_increment', 0):.2f} ms per increment; {s.get('windows')} windows")
except (OSError, ValueError):
    pass
if not (ok_a and ok_w):
    print("float_square_half_ccx: FAIL")
    raise SystemExit(1)
print("float_square_half_ccx: PASS")
