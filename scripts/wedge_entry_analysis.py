#!/usr/bin/python3
"""Rigid wedge entering calm water at constant speed (cases/wedge_constant_speed_2d): the vertical force
coefficient F / (rho V^3 t) and the wetted half-width c(t) against the closed forms of FORMULAS.md 4a,
read from cases/wedge_constant_speed_2d/wedge_constant_velocity_theory.csv, a copy of
../shared/reference-data/wedge_rigid_theory/wedge_constant_velocity_theory.csv (Wagner 1932,
von Karman 1929).

* F(t): the water's vertical force on the wedge, `contact_force_y` of sph/history.csv [N/m].
  force_coefficient = the mean of F / (rho V^3 t) over t in [t_from, t_end]; it must lie between von
  Karman's and Wagner's values and closer to Wagner's (above their midpoint).
* c(t): the spray root, where the pressure on the wedge peaks (Wagner's c includes the pile-up; his
  pressure peaks there). In every field frame of sph/particles.h5 at t >= t_from, the fluid particles within
  `--layer` particle spacings of each face (the first layer, held 0.75 dp off the nodes) are binned by their
  position along the face, one spacing per bin (--smooth S: averaged over 2S + 1 bins; S = 1 is about the
  support 2h, and measured worse here: docs/notes/issue-12.md); c on that side is the horizontal coordinate of the bin of the largest mean pressure; c(t) is the mean of both sides. half_width_error = the RMS over the frames of
  (c - c_Wagner) / c_Wagner, c_Wagner = (pi/2) V t / tan(beta).
t = 0 when the wedge as the water sees it touches the free surface: with the contact potential its nodes less
the contact layer's dp/4 offset (the case's README); with boundary particles (--interface boundary_particles) the
nodes' surface itself, the fluid's boundary being the surface the boundary particles lie under.

Usage: /usr/bin/python3 scripts/wedge_entry_analysis.py RUN_DIR [--beta 20 --speed 2 --keel 0.50266044
       --surface 0.5 --dp 0.01 --t-from 0.01] [--check-force] [--max-half-width-error 0.10]
Writes RUN_DIR/wedge_metrics.json and RUN_DIR/wedge_entry.png; with the check options, exits 1 if a
check fails (the thresholds are the caller's: the ctest line holds them).
"""
import argparse
import csv
import json
import math
import os
import re
import sys

import numpy as np

# A copy of ../shared/reference-data/wedge_rigid_theory/wedge_constant_velocity_theory.csv beside the case
# (a clean clone has no ../shared).
THEORY = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cases", "wedge_constant_speed_2d",
                      "wedge_constant_velocity_theory.csv")


def theory_row(path, beta):
    with open(path) as fh:
        rows = [r for r in csv.DictReader(line for line in fh if not line.startswith("#"))]
    for r in rows:
        if abs(float(r["beta_deg"]) - beta) < 1e-9:
            return {k: float(v) for k, v in r.items() if v}
    sys.exit(f"{path}: no row for beta = {beta:g} deg")


def history(path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    names = [h.split(" [")[0] for h in rows[0]]
    data = np.array([[float(v) for v in r] for r in rows[1:] if r])
    return {n: data[:, k] for k, n in enumerate(names)}


def frame_times(xdmf):
    with open(xdmf) as fh:
        return [float(v) for v in re.findall(r'<Time Value="([^"]+)"', fh.read())]


def half_width(points, pressure, keel_y, beta, dp, layer, smooth=1):
    """c from the pressure peak along each face (see the module's doc)."""
    sb, cb = math.sin(beta), math.cos(beta)
    sides = []
    for sign in (1.0, -1.0):
        x, y = sign * points[:, 0], points[:, 1] - keel_y
        d = sb * x - cb * y  # distance below the face (> 0 in the water)
        s = cb * x + sb * y  # along the face from the keel
        near = (d > 0) & (d < layer * dp) & (s > 0)
        if near.sum() < 3:
            return float("nan")
        bins = np.floor(s[near] / dp).astype(int)
        count = np.bincount(bins)
        psum = np.bincount(bins, weights=pressure[near])
        # spatial averaging over 3 bins (3 dp, about the kernel's support 2h = 2.6 dp; FORMULAS.md 4a
        # compares peak pressures "after spatial averaging over <= 2h"): one particle's pressure noise
        # does not move the peak
        w = np.ones(2 * smooth + 1)
        pmean = np.convolve(psum, w, "same") / np.maximum(np.convolve(count, w, "same"), 1)
        k = int(np.argmax(pmean))
        sides.append((k + 0.5) * dp * cb)
    return 0.5 * (sides[0] + sides[1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--beta", type=float, default=20.0, help="deadrise [deg]")
    ap.add_argument("--speed", type=float, default=2.0, help="entry speed V [m/s]")
    ap.add_argument("--rho", type=float, default=1000.0)
    ap.add_argument("--keel", type=float, default=0.50266044, help="keel node height at t = 0 [m]")
    ap.add_argument("--surface", type=float, default=0.5, help="free surface height [m]")
    ap.add_argument("--dp", type=float, default=0.01)
    ap.add_argument("--layer", type=float, default=1.5, help="particles within this many dp of a face")
    ap.add_argument("--t-from", type=float, default=0.01)
    ap.add_argument("--smooth", type=int, default=0,
                    help="average the pressure over 2 SMOOTH + 1 bins of dp along the face (0: none)")
    ap.add_argument("--interface", choices=("contact_potential", "boundary_particles"), default="contact_potential",
                    help="the run's interface model: where the water sees the wedge's surface (t = 0)")
    ap.add_argument("--theory", default=THEORY)
    ap.add_argument("--check-force", action="store_true",
                    help="fail unless von Karman < force_coefficient < Wagner and closer to Wagner")
    ap.add_argument("--max-half-width-error", type=float, help="fail if half_width_error exceeds this")
    a = ap.parse_args(argv)
    beta = math.radians(a.beta)
    th = theory_row(a.theory, a.beta)
    cw, cvk = th["F_over_rhoV3t_wagner"], th["F_over_rhoV3t_vonkarman"]
    kw, kvk = th["c_over_Vt_wagner"], th["c_over_Vt_vonkarman"]
    V = a.speed
    # the wedge as the water sees it: with the potential, nodes less dp/4 along the normal (vertical offset
    # dp/4 / cos beta); with boundary particles, the nodes' surface
    offset = 0.25 * a.dp if a.interface == "contact_potential" else 0.0
    t0 = (a.keel - offset / math.cos(beta) - a.surface) / V

    h = history(os.path.join(a.run_dir, "sph", "history.csv"))
    t, F = h["t"] - t0, h["contact_force_y"]
    sel = t >= a.t_from
    coeff = F[sel] / (a.rho * V ** 3 * t[sel])
    force_coefficient = float(np.mean(coeff))

    import h5py
    times = frame_times(os.path.join(a.run_dir, "sph", "particles.xdmf"))
    ct, cc = [], []
    with h5py.File(os.path.join(a.run_dir, "sph", "particles.h5"), "r") as f:
        for k, tf in enumerate(times):
            te = tf - t0
            if te < a.t_from:
                continue
            g = f[f"frame_{k:06d}"]
            fluid = g["kind"][:] == 0
            pts = g["points"][:][fluid]
            pres = g["pressure"][:][fluid]
            c = half_width(pts, pres, a.keel - V * tf, beta, a.dp, a.layer, a.smooth)
            ct.append(te)
            cc.append(c)
    ct, cc = np.array(ct), np.array(cc)
    c_wagner = kw * V * ct
    rel = (cc - c_wagner) / c_wagner
    half_width_error = float(np.sqrt(np.mean(rel ** 2))) if len(rel) else float("nan")

    force_ok = cvk < force_coefficient < cw and force_coefficient > 0.5 * (cw + cvk)
    hw_ok = a.max_half_width_error is None or half_width_error <= a.max_half_width_error
    metrics = {
        "force_coefficient": {"value": force_coefficient, "wagner": cw, "von_karman": cvk, "pass": bool(force_ok),
                              "window": [a.t_from, float(t[-1])],
                              "note": "mean F/(rho V^3 t); between von Karman and Wagner, closer to Wagner"},
        "half_width_error": {"value": half_width_error, "tolerance": a.max_half_width_error, "pass": bool(hw_ok),
                             "frames": len(ct), "t": ct.tolist(), "c": cc.tolist(), "c_wagner": c_wagner.tolist(),
                             "note": "RMS of (c - c_Wagner)/c_Wagner over the field frames, c at the pressure peak"},
        "t0_shift": t0,
        "interface": a.interface,
    }
    with open(os.path.join(a.run_dir, "wedge_metrics.json"), "w") as fh:
        json.dump(metrics, fh, indent=2)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.8))
    pos = t > 0.002
    ax1.plot(t[pos], F[pos] / (a.rho * V ** 3 * t[pos]), label="wavestrike SPH-FE", color="C0")
    ax1.axhline(cw, color="k", ls="--", label=f"Wagner {cw:.1f}")
    ax1.axhline(cvk, color="k", ls=":", label=f"von Karman {cvk:.1f}")
    ax1.axvline(a.t_from, color="0.7", lw=0.8)
    ax1.set_xlabel("t [s]")
    ax1.set_ylabel("F / (rho V^3 t)")
    ax1.set_title(f"vertical force coefficient (mean from {a.t_from:g} s: {force_coefficient:.1f})")
    ax1.legend()
    ax1.grid(alpha=0.3)
    tt = np.linspace(0, float(t[-1]), 50)
    ax2.plot(ct, cc, "o", color="C0", label="wavestrike (pressure peak on the faces)")
    ax2.plot(tt, kw * V * tt, "k--", label="Wagner (pi/2) V t / tan(beta)")
    ax2.plot(tt, kvk * V * tt, "k:", label="von Karman V t / tan(beta)")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("wetted half-width c [m]")
    ax2.set_title(f"wetted half-width (RMS error against Wagner {100 * half_width_error:.1f} %)")
    ax2.legend()
    ax2.grid(alpha=0.3)
    fig.suptitle(f"rigid wedge, deadrise {a.beta:g} deg, V = {V:g} m/s, dp = {a.dp:g} m")
    fig.tight_layout()
    fig.savefig(os.path.join(a.run_dir, "wedge_entry.png"), dpi=120)
    print(f"force_coefficient {force_coefficient:.3f} (von Karman {cvk:.3f}, Wagner {cw:.3f}): "
          f"{'pass' if force_ok else 'FAIL'}")
    print(f"half_width_error {half_width_error:.4f} over {len(ct)} frames"
          + (f" (tolerance {a.max_half_width_error:g}): {'pass' if hw_ok else 'FAIL'}" if a.max_half_width_error else ""))
    for te, c, w in zip(ct, cc, c_wagner):
        print(f"  t = {te:.4f} s: c = {c:.4f} m, Wagner {w:.4f} m ({100 * (c - w) / w:+.1f} %)")
    failed = (a.check_force and not force_ok) or not hw_ok
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
