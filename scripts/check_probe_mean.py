#!/usr/bin/python3
"""Runs a case with `wavestrike run` and checks the time mean of one history column against a reference
given here (the caller's threshold: a loosened case file cannot make it pass).

Usage: /usr/bin/python3 scripts/check_probe_mean.py LAUNCHER CASE.yaml OUT_DIR --history fe/history.csv
         --column NAME --window T0 T1 --reference VALUE --relative-tolerance TOL [--expect-miss]
         [--job-timeout S] [--no-run]
Exits 0 when |mean - reference| <= TOL |reference| (with --expect-miss: when it is not, the known
shortfall), 1 otherwise, 2 if the job failed. Also requires the coupled run's particles_through_structure
to be 0 where the summary reports it.
"""
import argparse
import csv
import json
import math
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument("launcher")
ap.add_argument("case")
ap.add_argument("out")
ap.add_argument("--history", required=True)
ap.add_argument("--column", required=True)
ap.add_argument("--window", type=float, nargs=2, required=True)
ap.add_argument("--reference", type=float, required=True)
ap.add_argument("--relative-tolerance", type=float, required=True)
ap.add_argument("--expect-miss", action="store_true")
ap.add_argument("--job-timeout", type=int, default=3600)
ap.add_argument("--no-run", action="store_true", help="check an existing OUT_DIR")
a = ap.parse_args()
if not a.no_run:
    rc = subprocess.call([a.launcher, "run", a.case, "--out", a.out, "--timeout", str(a.job_timeout)])
    if rc != 0:
        print(f"{a.case}: the job failed (exit {rc})")
        sys.exit(2)
with open(f"{a.out}/{a.history}") as fh:
    rows = list(csv.reader(fh))
names = [h.split(" [")[0] for h in rows[0]]
if a.column not in names:
    sys.exit(f"{a.out}/{a.history}: no column {a.column}")
k = names.index(a.column)
# a coupled history holds the relaxation's rows too (its clock restarts at 0): the transient's only
ph = names.index("phase") if "phase" in names else None
vals = [float(r[k]) for r in rows[1:] if r and a.window[0] <= float(r[0]) <= a.window[1] and r[k] not in ("", "nan")
        and (ph is None or float(r[ph]) == 1.0)]
if not vals:
    sys.exit(f"{a.out}/{a.history}: no samples of {a.column} in [{a.window[0]}, {a.window[1]}] s")
mean = sum(vals) / len(vals)
err = abs(mean - a.reference) / abs(a.reference)
met = err <= a.relative_tolerance
print(f"{a.column}: mean over [{a.window[0]:g}, {a.window[1]:g}] s = {mean:.6g} ({len(vals)} samples), reference "
      f"{a.reference:.6g}, error {100 * err:.2f} % (tolerance {100 * a.relative_tolerance:g} %): {'met' if met else 'MISSED'}")
crossing_ok = True
try:
    s = json.load(open(f"{a.out}/summary.json"))
    m = (s.get("metrics", {}).get("sph") or {}).get("particles_through_structure")
    if m is not None:
        print(f"particles_through_structure: {m['value']}")
        crossing_ok = m["value"] == 0
except FileNotFoundError:
    pass
ok = (not met if a.expect_miss else met) and crossing_ok
sys.exit(0 if ok else 1)
