#!/usr/bin/python3
"""A floating cylinder on mooring lines in 3D (issue 13, cases/calm_buoy) against closed forms: the fairlead
tensions against the elastic catenary, the draft against Archimedes, no particle through the buoy; and the
histories in the wave (surge, heave, pitch of the centre of gravity, fairlead tensions, the water level at
the buoy).

Usage: /usr/bin/python3 scripts/moored_body_analysis_3d.py CASE.yaml RUN_DIR [--window T0 T1]
           [--level-gauge NAME] [--require FIGURE:LIMIT ...] [--json OUT] [--no-plot]

RUN_DIR is a coupled run's folder (fe/history.csv, sph/history.csv, summary.json). The case's structure holds
one rigid `cylinder` (axis z) and cable parts from an anchor (`line.from`, on the seabed) to a fairlead on the
body (`line.to`), each with the probes `NAME.fairlead_tension` (end: to, magnitude) and `NAME.fairlead_x/y/z`
(the fairlead node's position), and the body probes `keel_centre.{x,y,z}`, `top_centre.{x,y,z}` (the centres
of the two caps: the axis gives the pitch and roll, its keel end the draft) and `buoy.{x,y,z}` (the centre of
gravity).

Figures (the settled state: means over the transient window, default its first second):
  fairlead_tension_error  the largest |T_FE / T_cat - 1| over the lines; T_cat is the elastic catenary (Irvine
                          1981; Jonkman 2007; FORMULAS.md 8c; scripts/moored_body_analysis.py) of the line's L,
                          w = rho A g, EA, in the vertical plane through its anchor and the fairlead where the run
                          put it.
  draft_error             (d - d_A) / d_A: d is the water level at a gauge away from the body minus the keel
                          centre's height; d_A is Archimedes' draft, rho g pi r^2 d_A = M g + sum of the lines'
                          vertical pull V_cat at their fairleads.
  particles_through_structure  from RUN_DIR/summary.json.
Each --require prints "check NAME: |value| <= LIMIT: pass|FAIL"; exit 1 if any fails, 2 on bad input.
It writes RUN_DIR/moored_body_3d.json and RUN_DIR/moored_body_3d.png (surge, heave, pitch, tensions, levels).
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from moored_body_analysis import (TransientWindow, add_common_arguments, add_particles_through_structure,  # noqa: E402
                                  cable_catenary, load_run, print_catenary_row, report, sph_transient)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_common_arguments(ap)
    args = ap.parse_args()
    case, fe = load_run(args)
    st = case["structure"]
    g = abs(float(case["gravity"][2]))
    rho = float(case["fluid"]["density"])
    bodies = [p for p in st["parts"] if p["type"] == "rigid"]
    if len(bodies) != 1 or "cylinder" not in bodies[0]["shape"]:
        sys.exit(f"{args.case}: expected one rigid cylinder")
    body = bodies[0]
    cyl = body["shape"]["cylinder"]
    radius = float(cyl["radius"])
    cg0 = np.array(body.get("centre_of_gravity", cyl["centre"]), float)
    mass = float(body["mass"])
    materials = st.get("materials", {})
    seabed = st.get("seabed")
    name = body["name"]

    win = TransientWindow(fe, args)
    transient, t, t0, t1, mean = win.transient, win.t, win.t0, win.t1, win.mean

    figures = {}
    rows = []
    v_total = 0.0
    for part in st["parts"]:
        if part["type"] != "cable":
            continue
        anchor = np.array(part["line"]["from"], float)
        nm = part["name"]
        fairlead = np.array([mean(f"{nm}.fairlead_{c}") for c in "xyz"])
        r = cable_catenary(part, materials, g, seabed, float(np.hypot(*(fairlead[:2] - anchor[:2]))),
                           fairlead[2] - anchor[2], mean(f"{nm}.fairlead_tension"))
        rows.append(r)
        v_total += r["V_cat_N"]
        print_catenary_row(r, f"{fairlead[0]:.5f}, {fairlead[1]:.5f}, {fairlead[2]:.5f} m")
    if rows:
        figures["fairlead_tension_error"] = max((r["error"] for r in rows), key=abs)

    sph, st_ph, ts = sph_transient(args.run)
    swl = {p["name"]: float(p.get("still_water_level", 0)) for p in case.get("probes", []) if p.get("type") == "wave_gauge"}
    if args.level_gauge:
        if args.level_gauge not in swl:
            sys.exit(f"{args.case}: no wave gauge {args.level_gauge}")
        eta = sph[args.level_gauge][st_ph][(ts >= t0 - 1e-12) & (ts <= t1 + 1e-12)]
        level = swl[args.level_gauge] + float(np.nanmean(eta))
        keel = mean("keel_centre.z")
        draft = level - keel
        d_arch = (mass * g + v_total) / (rho * g * math.pi * radius ** 2)
        figures["draft_error"] = draft / d_arch - 1
        print(f"water level {level:.5f} m, keel centre {keel:.5f} m: draft {draft:.5f} m; Archimedes "
              f"(M g + sum V = {mass * g:.6g} + {v_total:.6g} N over rho g pi r^2) {d_arch:.5f} m: "
              f"{100 * figures['draft_error']:+.3f} %")

    add_particles_through_structure(args.run, figures)

    # the histories in the wave: surge and heave of the centre of gravity from its start, pitch and roll of the
    # axis (keel centre -> top centre; pitch positive when the top leans towards +x)
    tt = t
    surge = fe[f"{name}.x"][transient] - cg0[0]
    heave = fe[f"{name}.z"][transient] - cg0[2]
    ax = np.array([fe[f"top_centre.{c}"][transient] - fe[f"keel_centre.{c}"][transient] for c in "xyz"])
    pitch = np.degrees(np.arctan2(ax[0], ax[2]))
    roll = np.degrees(np.arctan2(-ax[1], ax[2]))
    tension_cols = [f"{r['line']}.fairlead_tension" for r in rows]
    extremes = {"surge_m": [float(surge.min()), float(surge.max())], "heave_m": [float(heave.min()), float(heave.max())],
                "pitch_deg": [float(pitch.min()), float(pitch.max())], "roll_deg": [float(roll.min()), float(roll.max())],
                "fairlead_tension_max_N": {c: float(np.max(fe[c][transient])) for c in tension_cols}}
    print(f"in the run: surge {extremes['surge_m'][0]:+.2f}/{extremes['surge_m'][1]:+.2f} m, heave "
          f"{extremes['heave_m'][0]:+.2f}/{extremes['heave_m'][1]:+.2f} m, pitch {extremes['pitch_deg'][0]:+.1f}/"
          f"{extremes['pitch_deg'][1]:+.1f} deg, roll {extremes['roll_deg'][0]:+.1f}/{extremes['roll_deg'][1]:+.1f} deg")

    failed = report(figures, args, os.path.join(args.run, "moored_body_3d.json"),
                    {"figures": figures, "lines": rows, "window_s": [t0, t1], "extremes": extremes})

    if not args.no_plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(5, 1, figsize=(9, 11), sharex=True)
        axes[0].plot(tt, surge); axes[0].set_ylabel("surge [m]")
        axes[1].plot(tt, heave); axes[1].set_ylabel("heave [m]")
        axes[2].plot(tt, pitch, label="pitch"); axes[2].plot(tt, roll, label="roll"); axes[2].set_ylabel("[deg]")
        axes[2].legend(fontsize=7)
        for c in tension_cols:
            axes[3].plot(tt, fe[c][transient] / 1e3, label=c.split(".")[0], lw=0.8)
        for r in rows:
            axes[3].axhline(r["T_cat_N"] / 1e3, color="k", lw=0.4, ls="--")
        axes[3].set_ylabel("fairlead tension [kN]"); axes[3].legend(fontsize=6, ncol=3)
        for gname in ("g_up", "at_buoy_up", "at_buoy_side", "at_buoy_down"):
            if gname in sph:
                axes[4].plot(ts, sph[gname][st_ph], label=gname, lw=0.8)
        axes[4].set_ylabel("water level eta [m]"); axes[4].legend(fontsize=7); axes[4].set_xlabel("t [s] (transient)")
        fig.suptitle(f"{case['name']}: the moored buoy in the wave")
        fig.tight_layout()
        fig.savefig(os.path.join(args.run, "moored_body_3d.png"), dpi=110)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
