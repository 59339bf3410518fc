#!/usr/bin/python3
"""Sub-cycling check (issue 4): a coupled case run with n_sub chosen by the coupler (the case as written,
`coupling.n_sub: auto`) and with n_sub forced to 1; prints and writes the relative difference of every
FE metric and the wall-time ratio.

Usage: /usr/bin/python3 scripts/subcycling_comparison.py CASE.yaml [--out DIR] [--build build] [--reuse]
The forced run uses a copy of the case in DIR with `n_sub: auto` replaced by `n_sub: 1`.
--reuse takes an existing DIR/auto or DIR/n_sub_1 summary instead of running it again.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("case")
ap.add_argument("--out")
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--reuse", action="store_true")
args = ap.parse_args()
name = os.path.splitext(os.path.basename(args.case))[0]
if name == "case":
    name = os.path.basename(os.path.dirname(os.path.abspath(args.case)))
out = args.out or os.path.join(root, "out", "subcycling", name)
os.makedirs(out, exist_ok=True)
launcher = os.path.join(args.build, "bin", "wavestrike")

text = open(args.case).read()
if not re.search(r"^\s*n_sub:\s*auto\b", text, re.M):
    sys.exit(f"{args.case}: expected 'n_sub: auto' in its coupling section")
forced = os.path.join(out, os.path.basename(args.case).replace(".yaml", "") + "_n_sub_1.yaml")
with open(forced, "w") as f:
    f.write(re.sub(r"^(\s*)n_sub:\s*auto\b", r"\1n_sub: 1", text, count=1, flags=re.M))
# The forced copy lives in another folder: files the case names relative to itself must still resolve.
case_dir = os.path.dirname(os.path.abspath(args.case))
for entry in os.listdir(case_dir):
    src = os.path.join(case_dir, entry)
    if os.path.isfile(src) and not entry.endswith(".yaml") and not os.path.exists(os.path.join(out, entry)):
        os.symlink(src, os.path.join(out, entry))

results = {}
for label, case in (("auto", os.path.abspath(args.case)), ("n_sub_1", forced)):
    d = os.path.join(out, label)
    if not (args.reuse and os.path.exists(os.path.join(d, "summary.json"))):
        print(f"== {label}: wavestrike run {case} --out {d}", flush=True)
        rc = subprocess.call([launcher, "run", case, "--out", d])
        if rc != 0:
            sys.exit(f"{label}: the run failed (exit {rc}); see {d}")
    results[label] = (json.load(open(os.path.join(d, "summary.json"))), json.load(open(os.path.join(d, "fe", "summary.json"))))

rows = []
for k, m in results["auto"][1]["metrics"].items():
    a, b = m["value"], results["n_sub_1"][1]["metrics"][k]["value"]
    rel = abs(a - b) / max(abs(a), abs(b), 1e-300)
    rows.append({"metric": k, "auto": a, "n_sub_1": b, "relative_difference": rel, "below_1_percent": rel < 0.01})
wa, wb = results["auto"][0]["wall_time_s"], results["n_sub_1"][0]["wall_time_s"]
with open(os.path.join(out, "subcycling.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
print(f"{name}: mean n_sub auto {results['auto'][0]['mean_n_sub']:.3f}, forced {results['n_sub_1'][0]['mean_n_sub']:.3f}")
for r in rows:
    print(f"  {r['metric']}: auto {r['auto']:.6g}, n_sub 1 {r['n_sub_1']:.6g}, relative difference {r['relative_difference']:.2e}")
print(f"  wall time auto {wa:.1f} s, n_sub 1 {wb:.1f} s, ratio auto / n_sub 1 = {wa / wb:.3f}")
print(f"wrote {os.path.join(out, 'subcycling.csv')}")
