#!/usr/bin/python3
"""A floating body on mooring lines (issue 13) against closed forms: the fairlead tensions against the elastic
catenary, the draft against Archimedes, and in waves the heave response against the measured wave.

Usage: /usr/bin/python3 scripts/moored_body_analysis.py CASE.yaml RUN_DIR [--window T0 T1]
           [--level-gauge NAME] [--wave-gauges A,B] [--require FIGURE:LIMIT ...] [--json OUT] [--no-plot]

RUN_DIR is a coupled run's folder (RUN_DIR/fe/history.csv, RUN_DIR/sph/history.csv, RUN_DIR/summary.json).
The case's structure holds one rigid body (a 2D polygon with vertical sides at the waterline: a box) and
cable parts from an anchor (`line.from`, on the seabed) to a fairlead (`line.to`, a vertex of the body),
each with a probe `{cable: NAME, quantity: tension, end: to, component: magnitude}` (the fairlead tension).

Figures (the settled state: means over the transient window, default its first second, started from the
coupled dynamic relaxation):
  fairlead_tension_error  the largest |T_FE / T_cat - 1| over the lines. T_cat is the elastic catenary
                          (Irvine 1981; Jonkman 2007; FORMULAS.md 8c) of the line's L, w = rho A g, EA, from its
                          anchor to the fairlead where the run put it (the body's mean pose), with the part on
                          a frictionless seabed where the line touches it.
  draft_error             (d - d_A) / d_A: d is the water level (a wave gauge away from the body, plus its
                          still_water_level) minus the body's lowest point; d_A is Archimedes' draft
                          rho g B d_A = M g + sum of the lines' vertical pull V_cat at their fairleads.
  heave_rao_error         (with --wave-gauges, over --window) the first harmonic of the body's heave at the
                          paddle's frequency over that of the wave at the gauges (their mean: gauges either
                          side of the body, so that the wave's decay along the flume cancels to first order),
                          minus 1 (long waves: RAO -> C33 / (C33 + K_m) = 1 for a free body, FORMULAS.md 7.3).
  particles_through_structure  from RUN_DIR/summary.json.
Each --require prints "check NAME: |value| <= LIMIT: pass|FAIL"; exit 1 if any fails, 2 on bad input.
"""
import argparse
import json
import math
import os
import sys

import numpy as np
import yaml
from scipy.optimize import fsolve

from figure_checks import check_requirements

def read_history(path):
    with open(path) as f:
        header = [h.split(" [")[0] for h in f.readline().strip().split(",")]
    data = np.genfromtxt(path, delimiter=",", skip_header=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


def catenary_fairlead(x, z, length, w, ea, seabed=True):
    """Fairlead tension components (H, V) of an elastic line whose fairlead is x, z (> 0) from its anchor,
    the anchor on a frictionless seabed (Jonkman 2007 eqs. 2.1-2.2 and 2.4-2.5; FORMULAS.md 8c)."""
    def suspended(h, v):
        va = v - w * length
        return (h / w * (math.asinh(v / h) - math.asinh(va / h)) + h * length / ea,
                h / w * (math.sqrt(1 + (v / h) ** 2) - math.sqrt(1 + (va / h) ** 2)) + (v * length - w * length ** 2 / 2) / ea)

    def touching(h, v):
        return (length - v / w + h / w * math.asinh(v / h) + h * length / ea,
                h / w * (math.sqrt(1 + (v / h) ** 2) - 1) + v * v / (2 * ea * w))

    def solve(shape, guess):
        sol, info, ok, _ = fsolve(lambda p: np.array(shape(abs(p[0]), p[1])) - (x, z), guess, full_output=True,
                                  xtol=1e-13)
        return abs(sol[0]), sol[1], ok == 1
    # a starting point from the inextensible line with touchdown: H from the horizontal span
    a0 = max(1e-3 * length, (x - (length - z)) if x > length - z else 0.1 * length)
    guesses = [(w * a0, w * math.sqrt(z * (z + 2 * a0))), (w * length, w * length), (0.1 * w * length, 0.5 * w * length)]
    if seabed:
        for g in guesses:
            h, v, ok = solve(touching, g)
            if ok and 0 < v <= w * length and h > 0:
                return h, v, "touchdown"
    for g in guesses + [(w * length, 1.5 * w * length)]:
        h, v, ok = solve(suspended, g)
        if ok and h > 0 and (not seabed or v >= w * length):
            return h, v, "suspended"
    raise RuntimeError(f"no catenary for x = {x}, z = {z}, L = {length}")


def first_harmonic(t, y, omega):
    """Amplitude of the component of y at omega (least squares on [1, cos, sin])."""
    a = np.column_stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)])
    c, *_ = np.linalg.lstsq(a, y, rcond=None)
    return math.hypot(c[1], c[2])


def add_common_arguments(ap):
    """The arguments both moored-body analyses take (this script's 2D body, moored_body_analysis_3d.py's buoy)."""
    ap.add_argument("case")
    ap.add_argument("run")
    ap.add_argument("--window", nargs=2, type=float, default=None, metavar=("T0", "T1"))
    ap.add_argument("--level-gauge", default=None, help="wave gauge of the water level (draft_error)")
    ap.add_argument("--require", action="append", default=[], metavar="FIGURE:LIMIT")
    ap.add_argument("--json", default=None)
    ap.add_argument("--no-plot", action="store_true")


def load_run(args):
    """The case and the FE history of the run; exit 2 on unreadable input."""
    try:
        return yaml.safe_load(open(args.case)), read_history(os.path.join(args.run, "fe", "history.csv"))
    except (OSError, yaml.YAMLError) as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)


class TransientWindow:
    """The transient rows of the FE history and the averaging window in them (default its first second)."""
    def __init__(self, fe, args):
        self.fe, self.run = fe, args.run
        self.transient = fe["phase"] == 1
        self.t = fe["t"][self.transient]
        self.t0, self.t1 = args.window if args.window else (0.0, min(1.0, self.t.max()))
        self.sel = (self.t >= self.t0 - 1e-12) & (self.t <= self.t1 + 1e-12)
        if self.sel.sum() < 1:
            sys.exit(f"{args.run}: no transient rows in [{self.t0}, {self.t1}] s")

    def mean(self, col):
        if col not in self.fe:
            sys.exit(f"{self.run}: fe/history.csv has no column {col}")
        return float(np.mean(self.fe[col][self.transient][self.sel]))


def cable_catenary(part, materials, g, seabed, span, height, t_fe):
    """One line's row: the elastic catenary of the cable part for its fairlead `span` and `height` from the
    anchor, against the FE's fairlead tension t_fe."""
    mat = materials[part["material"]]
    a = float(part["area"])
    w = float(mat["density"]) * a * g
    ea = float(mat["youngs_modulus"]) * a
    ln = part["line"]
    length = float(ln.get("length", np.linalg.norm(np.array(ln["to"], float) - np.array(ln["from"], float))))
    h, v, regime = catenary_fairlead(span, height, length, w, ea, seabed is not None)
    t_cat = math.hypot(h, v)
    return {"line": part["name"], "span_m": span, "height_m": height, "regime": regime, "H_cat_N": h,
            "V_cat_N": v, "T_cat_N": t_cat, "T_fe_N": t_fe, "error": t_fe / t_cat - 1}


def print_catenary_row(r, fairlead_text):
    print(f"{r['line']}: fairlead {fairlead_text} (span {r['span_m']:.5f}, height {r['height_m']:.5f}); catenary "
          f"({r['regime']}) H = {r['H_cat_N']:.6g}, V = {r['V_cat_N']:.6g}, T = {r['T_cat_N']:.6g} N; FE T = "
          f"{r['T_fe_N']:.6g} N: {100 * r['error']:+.3f} %")


def sph_transient(run):
    """The SPH history, the transient rows' mask and their times."""
    sph = read_history(os.path.join(run, "sph", "history.csv"))
    st_ph = sph["phase"] == 1 if "phase" in sph else np.ones_like(sph["t"], bool)
    return sph, st_ph, sph["t"][st_ph]


def add_particles_through_structure(run, figures):
    try:
        s = json.load(open(os.path.join(run, "summary.json")))
        m = (s.get("metrics", {}).get("sph") or {}).get("particles_through_structure")
        if m is not None:
            figures["particles_through_structure"] = float(m["value"])
            print(f"particles_through_structure = {m['value']}")
    except FileNotFoundError:
        pass


def report(figures, args, out, content):
    """Prints the figures, checks the --require limits, writes the JSON; True if a check failed."""
    for k, val in figures.items():
        print(f"{k} = {val:+.5f}")
    failed = check_requirements(figures, args.require, digits=5)
    with open(args.json or out, "w") as f:
        json.dump(content, f, indent=1)
    return failed


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_common_arguments(ap)
    ap.add_argument("--wave-gauges", default=None, help="gauges whose mean first harmonic is the wave (heave RAO)")
    args = ap.parse_args()
    case, fe = load_run(args)
    st = case["structure"]
    g = abs(float(case.get("gravity", case.get("fluid", {}).get("gravity", [0, -9.81]))[1]))
    rho = float(case["fluid"]["density"])
    bodies = [p for p in st["parts"] if p["type"] == "rigid"]
    if len(bodies) != 1 or "polygon" not in bodies[0]["shape"]:
        sys.exit(f"{args.case}: expected one rigid polygon body")
    body = bodies[0]
    poly = np.array(body["shape"]["polygon"]["points"], float)
    mass = float(body["mass"])
    # centroid of the polygon (the body's centre of mass unless centre_of_gravity is given)
    xs, ys = poly[:, 0], poly[:, 1]
    cr = xs * np.roll(ys, -1) - np.roll(xs, -1) * ys
    area = cr.sum() / 2
    cg0 = np.array(body.get("centre_of_gravity",
                            [((xs + np.roll(xs, -1)) * cr).sum() / (6 * area), ((ys + np.roll(ys, -1)) * cr).sum() / (6 * area)]),
                   float)
    width = xs.max() - xs.min()
    materials = st.get("materials", {})
    seabed = st.get("seabed")
    name = body["name"]

    win = TransientWindow(fe, args)
    transient, t, t0, t1, sel, mean = win.transient, win.t, win.t0, win.t1, win.sel, win.mean
    x_cg = np.array([mean(f"{name}.x"), mean(f"{name}.y")])
    theta = math.radians(mean(f"{name}.angle"))
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])

    def placed(p):
        return x_cg + rot @ (np.asarray(p, float) - cg0)

    figures = {}
    rows = []
    v_total = 0.0
    for part in st["parts"]:
        if part["type"] != "cable":
            continue
        anchor = np.array(part["line"]["from"], float)
        fairlead = placed(part["line"]["to"])
        probe = [p["name"] for p in st.get("probes", []) if p.get("cable") == part["name"]
                 and p.get("quantity") == "tension" and p.get("end") == "to" and p.get("component") == "magnitude"]
        if not probe:
            sys.exit(f"{args.case}: cable {part['name']} has no fairlead tension probe (end: to, component: magnitude)")
        r = cable_catenary(part, materials, g, seabed, abs(fairlead[0] - anchor[0]), fairlead[1] - anchor[1],
                           mean(probe[0]))
        rows.append(r)
        v_total += r["V_cat_N"]
        print_catenary_row(r, f"{fairlead[0]:.5f}, {fairlead[1]:.5f} m")
    if rows:
        figures["fairlead_tension_error"] = max((r["error"] for r in rows), key=abs)

    if args.level_gauge:
        sph, st_ph, ts = sph_transient(args.run)
        swl = [float(p.get("still_water_level", 0)) for p in case.get("probes", []) if p["name"] == args.level_gauge]
        if not swl:
            sys.exit(f"{args.case}: no probe {args.level_gauge}")
        eta = sph[args.level_gauge][st_ph][(ts >= t0 - 1e-12) & (ts <= t1 + 1e-12)]
        level = swl[0] + float(np.nanmean(eta))
        bottom = min(placed(p)[1] for p in poly)
        draft = level - bottom
        d_arch = (mass * g + v_total) / (rho * g * width)
        figures["draft_error"] = draft / d_arch - 1
        print(f"water level {level:.6f} m, body bottom {bottom:.6f} m: draft {draft:.6f} m; Archimedes "
              f"(M g + sum V = {mass * g:.6g} + {v_total:.6g} N/m over rho g B) {d_arch:.6f} m: "
              f"{100 * figures['draft_error']:+.3f} %")

    if args.wave_gauges:
        sph, st_ph, ts = sph_transient(args.run)
        paddle = [m for m in case.get("motions", {}).values() if m.get("type") == "piston_wave"]
        omega = 2 * math.pi / float(paddle[0]["period"])
        ws = (ts >= t0) & (ts <= t1)
        amps = []
        for gname in args.wave_gauges.split(","):
            eta = sph[gname][st_ph][ws]
            ok = np.isfinite(eta)
            amps.append(first_harmonic(ts[ws][ok], eta[ok], omega))
        heave = first_harmonic(t[sel], fe[f"{name}.y"][transient][sel], omega)
        wave = float(np.mean(amps))
        figures["heave_rao_error"] = heave / wave - 1
        print(f"wave amplitude (first harmonic) at {args.wave_gauges}: {', '.join(f'{a:.5f}' for a in amps)} m "
              f"(mean {wave:.5f}); heave {heave:.5f} m: RAO {heave / wave:.4f}")

    add_particles_through_structure(args.run, figures)
    failed = report(figures, args, os.path.join(args.run, "moored_body.json"),
                    {"figures": figures, "lines": rows, "window_s": [t0, t1]})

    if not args.no_plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        cols = [p["name"] for p in st.get("probes", []) if p.get("quantity") == "tension"]
        fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
        tt = fe["t"][transient]
        axes[0].plot(tt, fe[f"{name}.x"][transient] - cg0[0]); axes[0].set_ylabel("surge [m]")
        axes[1].plot(tt, fe[f"{name}.y"][transient] - cg0[1]); axes[1].set_ylabel("heave [m]")
        axes[2].plot(tt, fe[f"{name}.angle"][transient]); axes[2].set_ylabel("pitch [deg]")
        for c in cols:
            axes[3].plot(tt, fe[c][transient], label=c)
        for r in rows:
            axes[3].axhline(r["T_cat_N"], color="k", lw=0.5, ls="--")
        axes[3].set_ylabel("tension [N(/m)]"); axes[3].legend(fontsize=7); axes[3].set_xlabel("t [s]")
        fig.tight_layout()
        fig.savefig(os.path.join(args.run, "moored_body.png"), dpi=110)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
