#!/usr/bin/python3
"""Speed against accuracy for the coupled rising cylinder (issue 4; Campbell & Vignjevic 4.3).

Runs cases/rising_cylinder/dp_*.yaml (particle spacings 0.1, 0.05, 0.025 m by default) through
`wavestrike run`, one after the other, and writes OUT/speed_vs_accuracy.csv and .png: the error
|peak rise velocity - 2.35 m/s| (the paper's finest-spacing value) against wall time.

Usage: /usr/bin/python3 scripts/rising_cylinder_speed_accuracy.py [--out out/rising_cylinder]
       [--build build] [--spacings 0.1 0.05 0.025] [--reuse]
--reuse takes a spacing's existing OUT/dp_X/summary.json instead of running it again.
Needs Debian's python3-matplotlib (scripts/install_dependencies.sh).
"""
import argparse
import csv
import json
import os
import subprocess
import sys

REFERENCE = 2.35  # m/s, Campbell & Vignjevic's peak rise velocity at dp = 0.025 m

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--out", default=os.path.join(root, "out", "rising_cylinder"))
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--spacings", nargs="+", type=float, default=[0.1, 0.05, 0.025])
ap.add_argument("--reuse", action="store_true")
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)
launcher = os.path.join(args.build, "bin", "wavestrike")
if not os.access(launcher, os.X_OK):
    sys.exit(f"{launcher}: not found; build first (cmake --preset default && cmake --build --preset default)")

rows = []
for dp in args.spacings:
    tag = f"{dp:05.3f}"
    case = os.path.join(root, "cases", "rising_cylinder", f"dp_{tag}.yaml")
    if not os.path.exists(case):
        sys.exit(f"{case}: no case file for spacing {dp} m")
    out = os.path.join(args.out, f"dp_{tag}")
    summary_path = os.path.join(out, "summary.json")
    if not (args.reuse and os.path.exists(summary_path)):
        print(f"== dp = {dp} m: wavestrike run {case} --out {out}", flush=True)
        rc = subprocess.call([launcher, "run", case, "--out", out])
        if rc != 0:
            sys.exit(f"dp = {dp} m: the run failed (exit {rc}); see {out}")
    s = json.load(open(summary_path))
    fe = json.load(open(os.path.join(out, "fe", "summary.json")))
    sph = json.load(open(os.path.join(out, "sph", "summary.json")))
    peak = fe["metrics"]["peak_rise_velocity"]["value"]
    rows.append({
        "dp_m": dp,
        "particles": sph["particles"],
        "windows": s["windows"],
        "mean_n_sub": s["mean_n_sub"],
        "peak_rise_velocity_m_s": peak,
        "abs_error_vs_2.35_m_s": abs(peak - REFERENCE),
        "peak_centre_height_m": fe["metrics"]["peak_centre_height"]["value"],
        "wall_time_s": s["wall_time_s"],
        "sph_compute_s": s["wall"]["sph_compute_s"],
        "sph_wait_s": s["wall"]["sph_wait_s"],
        "metrics_pass": bool(fe.get("metrics_pass", False)),
    })

csv_path = os.path.join(args.out, "speed_vs_accuracy.csv")
with open(csv_path, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
print(f"wrote {csv_path}")
for r in rows:
    print(f"  dp {r['dp_m']:<6} peak {r['peak_rise_velocity_m_s']:.3f} m/s  |err| {r['abs_error_vs_2.35_m_s']:.3f}  "
          f"wall {r['wall_time_s']:.0f} s  ({r['particles']} particles, {r['windows']} windows)")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(6.5, 4.5))
x = [r["wall_time_s"] for r in rows]
y = [max(r["abs_error_vs_2.35_m_s"], 1e-4) for r in rows]
ax.loglog(x, y, "o-")
for r, xi, yi in zip(rows, x, y):
    ax.annotate(f"dp {r['dp_m']} m", (xi, yi), textcoords="offset points", xytext=(6, 4))
ax.set_xlabel("wall time [s] (coupled job, this machine)")
ax.set_ylabel("|peak rise velocity - 2.35 m/s| [m/s]")
ax.set_title("rising_cylinder: accuracy against cost")
ax.grid(True, which="both", alpha=0.3)
fig.tight_layout()
png = os.path.join(args.out, "speed_vs_accuracy.png")
fig.savefig(png, dpi=120)
print(f"wrote {png}")
