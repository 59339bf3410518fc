#!/usr/bin/python3
"""Pictures of the water over the top of the 3D CALM buoy as the wave passes (issue 13, cases/calm_buoy).

Usage: /usr/bin/python3 scripts/calm_buoy_frames.py CASE.yaml RUN_DIR [--out DIR] [--times T0 T1]
           [--every N] [--half-width M]

Reads the SPH particle output (RUN_DIR/sph/particles.h5, its frame times from particles.xdmf) and the buoy's
pose from RUN_DIR/fe/history.csv (the probes keel_centre.{x,y,z} and top_centre.{x,y,z} of the case). For each
chosen frame it draws two panels: a side view (x-z) of the fluid particles within a slab |y - y_c| < half-width
about the buoy's axis, coloured by speed, with the buoy's outline in its pose; and a top view (x-y) of the
particles above the buoy's deck, over the deck's disc (the water on top of the buoy), coloured by the depth of
water over the deck. Writes DIR/frame_NNNN.png (DIR defaults to RUN_DIR/frames) and DIR/frames.csv (time,
particles on the deck, deepest water over the deck).
"""
import argparse
import csv
import math
import os
import re
import sys

import numpy as np

# read without HDF5's file lock: the SPH of a running job opens particles.h5 read-write at every output
# time, and a reader holding the lock makes that open fail (it stopped a job once, docs/notes/issue-13.md)
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
import h5py  # noqa: E402
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from moored_body_analysis import read_history  # noqa: E402


def frame_times(xdmf):
    text = open(xdmf).read()
    return [float(v) for v in re.findall(r'<Time Value="([^"]+)"', text)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("run")
    ap.add_argument("--out", default=None)
    ap.add_argument("--times", nargs=2, type=float, default=None, metavar=("T0", "T1"),
                    help="frames whose time lies in [T0, T1] (the xdmf's times)")
    ap.add_argument("--every", type=int, default=1, help="every N-th frame")
    ap.add_argument("--half-width", type=float, default=None, help="slab half-width for the side view [m] (default: dp)")
    args = ap.parse_args()

    case = yaml.safe_load(open(args.case))
    dp = float(case["numerics"]["particle_spacing"])
    body = [p for p in case["structure"]["parts"] if p["type"] == "rigid"][0]
    cyl = body["shape"]["cylinder"]
    r, height = float(cyl["radius"]), float(cyl["length"])
    yc = float(cyl["centre"][1])
    half = args.half_width or dp
    sph_dir = os.path.join(args.run, "sph")
    h5 = os.path.join(sph_dir, "particles.h5")
    times = frame_times(os.path.join(sph_dir, "particles.xdmf"))
    fe = read_history(os.path.join(args.run, "fe", "history.csv"))
    out = args.out or os.path.join(args.run, "frames")
    os.makedirs(out, exist_ok=True)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # a frame's time in the xdmf is the phase's clock: the relaxation's frames run from 0 to its duration, then
    # the transient's start again from its first output time (the first drop in time marks it); the history's
    # rows carry the same times and a phase column. Relaxation frames get a negative transient time.
    t_hist = fe["t"]
    phase = fe["phase"] if "phase" in fe else np.ones_like(t_hist)
    relax_end = float(case.get("coupling", {}).get("relaxation", {}).get("duration", 0.0))
    drops = [k for k in range(1, len(times)) if times[k] < times[k - 1]]
    first_transient = drops[0] if drops else (0 if relax_end == 0 else len(times))
    chosen = []
    for k, tf in enumerate(times):
        t_tr = tf if k >= first_transient else tf - relax_end
        if args.times and not (args.times[0] - 1e-9 <= t_tr <= args.times[1] + 1e-9):
            continue
        chosen.append((k, tf, t_tr))
    chosen = chosen[:: max(1, args.every)]
    if not chosen:
        sys.exit(f"{args.run}: no frame in the chosen times (frames at {times[:3]} ... {times[-3:]})")
    rows = []
    with h5py.File(h5, "r") as f:
        for n, (k, tf, t_tr) in enumerate(chosen):
            g = f[f"frame_{k:06d}"]
            x = g["points"][:]
            kind = g["kind"][:].ravel()
            v = g["velocity"][:]
            fluid = kind == 0
            xf, vf = x[fluid], v[fluid]
            speed = np.linalg.norm(vf, axis=1)
            # the buoy's pose at this time (nearest history row of the same phase)
            ph = 1 if k >= first_transient else 0
            tt = tf
            cand = np.where(phase == ph)[0]
            i = cand[np.argmin(np.abs(t_hist[cand] - tt))]
            keel = np.array([fe[f"keel_centre.{c}"][i] for c in "xyz"])
            top = np.array([fe[f"top_centre.{c}"][i] for c in "xyz"])
            axis = (top - keel) / np.linalg.norm(top - keel)
            # side view: the outline of the section through the axis in the x-z plane
            ex = np.array([axis[2], 0.0, -axis[0]])  # perpendicular to the axis in the x-z plane
            corners = [keel - r * ex, keel + r * ex, top + r * ex, top - r * ex, keel - r * ex]
            # the water on the deck: above the deck's plane, within the deck's disc
            rel = xf - top
            above = rel @ axis
            radial = np.linalg.norm(rel - np.outer(above, axis), axis=1)
            on_deck = (above > 0) & (radial < r)
            depth = above[on_deck]
            rows.append({"t_transient_s": round(t_tr, 6), "particles_on_deck": int(on_deck.sum()),
                         "max_water_over_deck_m": float(depth.max()) if depth.size else 0.0})

            fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 4.6), gridspec_kw={"width_ratios": [2.2, 1]})
            slab = np.abs(xf[:, 1] - yc) < half
            win = slab & (xf[:, 0] > keel[0] - 8 * r) & (xf[:, 0] < keel[0] + 8 * r)
            sc = a1.scatter(xf[win, 0], xf[win, 2], c=speed[win], s=4, cmap="viridis", vmin=0, vmax=8)
            a1.plot([c[0] for c in corners], [c[2] for c in corners], "r-", lw=1.5)
            a1.set_aspect("equal")
            a1.set_xlim(keel[0] - 8 * r, keel[0] + 8 * r)
            a1.set_ylim(0, 36)
            a1.set_xlabel("x [m]"); a1.set_ylabel("z [m]")
            a1.set_title(f"side view |y - {yc:g}| < {half:g} m, t = {t_tr:.1f} s (transient)" if ph == 1
                         else f"side view, relaxation t = {tf:.1f} s")
            fig.colorbar(sc, ax=a1, label="speed [m/s]", fraction=0.03)
            th = np.linspace(0, 2 * np.pi, 200)
            a2.plot(top[0] + r * np.cos(th), top[1] + r * np.sin(th), "r-", lw=1.5)
            if on_deck.any():
                sc2 = a2.scatter(xf[on_deck, 0], xf[on_deck, 1], c=depth, s=10, cmap="Blues", vmin=0, vmax=6)
                fig.colorbar(sc2, ax=a2, label="water over the deck [m]", fraction=0.05)
            a2.set_aspect("equal")
            a2.set_xlim(top[0] - 1.5 * r, top[0] + 1.5 * r)
            a2.set_ylim(top[1] - 1.5 * r, top[1] + 1.5 * r)
            a2.set_xlabel("x [m]"); a2.set_ylabel("y [m]")
            a2.set_title(f"on the deck: {int(on_deck.sum())} particles")
            fig.tight_layout()
            fig.savefig(os.path.join(out, f"frame_{n:04d}.png"), dpi=90)
            plt.close(fig)
            print(f"frame {k} (t = {t_tr:.2f} s): {int(on_deck.sum())} particles on the deck, deepest "
                  f"{rows[-1]['max_water_over_deck_m']:.2f} m")
    with open(os.path.join(out, "frames.csv"), "w", newline="") as fcsv:
        w = csv.DictWriter(fcsv, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
