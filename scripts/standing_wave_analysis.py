#!/usr/bin/python3
"""The first sloshing mode of cases/standing_wave_2d against linear theory (issue 13).

Theory (FORMULAS.md 7.1's dispersion relation): a closed tank of length l and still-water depth h holds the
standing wave eta = a cos(k x) cos(omega t), k = pi / l, omega^2 = g k tanh(k h). Viscosity damps it as
exp(-2 nu k^2 t) (Lamb, Hydrodynamics, art. 348); Monaghan's artificial viscosity acts in 2D as
nu = alpha h c0 / 8 (Monaghan 2005, Rep. Prog. Phys. 68, eq. 4.21), which gives the expected decay rate
printed beside the measured one (a figure, not a check: the free surface adds its own dissipation).

Figures, from the gauge `eta_wall` (history.csv) after the first 0.5 s:
  period_error      mean zero-up-crossing period / (2 pi / omega) - 1
  decay_rate        [1/s] slope of the log of the crest heights
  theory_decay_rate [1/s] 2 nu k^2 with nu = alpha h c0 / 8

Usage: /usr/bin/python3 scripts/standing_wave_analysis.py CASE RUN_DIR [--require period_error:0.015]
Prints `check NAME: ... pass|FAIL` per --require and exits 1 on a failure.
"""
import argparse
import json
import math
import os
import sys

import numpy as np
import yaml

from figure_checks import check_requirements

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("run_dir")
    ap.add_argument("--gauge", default="eta_wall")
    ap.add_argument("--require", action="append", default=[], metavar="FIGURE:LIMIT")
    args = ap.parse_args()

    with open(args.case) as f:
        case = yaml.safe_load(f)
    g = math.hypot(*case["fluid"]["gravity"])
    tanks = [w["tank"] for w in case["geometry"]["walls"] if "tank" in w]
    if len(tanks) != 1:
        sys.exit(f"{args.case}: expected one tank wall")
    length = float(tanks[0]["max"][0]) - float(tanks[0]["min"][0])
    gauge = [p for p in case["probes"] if p["name"] == args.gauge]
    if not gauge:
        sys.exit(f"{args.case}: no probe named {args.gauge}")
    depth = float(gauge[0]["still_water_level"]) - float(tanks[0]["min"][1])
    k = math.pi / length
    omega = math.sqrt(g * k * math.tanh(k * depth))
    period_theory = 2 * math.pi / omega
    num = case.get("numerics", {})
    h = float(num.get("h_over_dp", 1.3)) * float(num["particle_spacing"])
    alpha = float(case["fluid"].get("artificial_viscosity", 0.02))
    nu = alpha * h * float(case["fluid"]["sound_speed"]) / 8

    path = os.path.join(args.run_dir, "history.csv")
    with open(path) as f:
        header = [c.split(" [")[0] for c in f.readline().strip().split(",")]
    data = np.genfromtxt(path, delimiter=",", skip_header=1)
    t = data[:, header.index("t")]
    eta = data[:, header.index(args.gauge)]
    sel = (t > 0.5) & np.isfinite(eta)
    t, eta = t[sel], eta[sel] - np.mean(eta[sel])
    up = np.where((eta[:-1] < 0) & (eta[1:] >= 0))[0]
    crossings = t[up] - eta[up] * (t[up + 1] - t[up]) / (eta[up + 1] - eta[up])
    if len(crossings) < 3:
        sys.exit(f"{path}: fewer than three up-crossings of {args.gauge}: run longer")
    period = float(np.mean(np.diff(crossings)))
    crests = [(0.5 * (a + b), float(eta[i:j + 1].max())) for a, b, i, j in
              zip(crossings[:-1], crossings[1:], up[:-1], up[1:])]
    tc, ac = np.array([c[0] for c in crests]), np.array([c[1] for c in crests])
    decay = float(-np.polyfit(tc, np.log(ac), 1)[0]) if len(crests) >= 2 else float("nan")
    figures = {
        "period_error": period / period_theory - 1,
        "decay_rate": decay,
        "theory_decay_rate": 2 * nu * k * k,
        "theory": {"length_m": length, "depth_m": depth, "k_1_m": k, "kh": k * depth, "period_s": period_theory,
                   "nu_artificial_m2_s": nu},
        "measured": {"period_s": period, "periods": len(crossings) - 1, "crest_times_s": tc.tolist(),
                     "crest_heights_m": ac.tolist()},
    }
    with open(os.path.join(args.run_dir, "standing_wave.json"), "w") as f:
        json.dump(figures, f, indent=2)
    print(f"theory: l = {length:.4f} m, h = {depth:.3f} m, kh = {k * depth:.4f}, T = {period_theory:.4f} s")
    print(f"measured: T = {period:.4f} s over {len(crossings) - 1} periods, crests {np.round(ac, 4).tolist()} m")
    print(f"period_error = {figures['period_error']:+.4f}")
    print(f"decay_rate = {decay:.4f} 1/s (viscous theory 2 nu k^2 = {figures['theory_decay_rate']:.4f} 1/s, "
          f"nu = alpha h c0 / 8 = {nu:.2e} m^2/s)")
    failed = check_requirements(figures, args.require)
    if failed:
        sys.exit(1)


if __name__ == "__main__":
    main()
