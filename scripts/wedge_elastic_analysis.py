#!/usr/bin/env python3
"""The Scolan hydroelastic wedge (cases/wedge_elastic_10deg_2d): the deflection w_B(t) of the middle of the
right panel relative to the rigid motion, and the keel pressure p_A(t), against the analytical curves and the
published SPH-FEM / SPH results (reference tables copied into the case folder from
../shared/reference-data/wedge_elastic_10deg/).

  /usr/bin/python3 scripts/wedge_elastic_analysis.py RUN_DIR [--case-dir cases/wedge_elastic_10deg_2d]
      [--max-wb-error 0.15] [--max-keel-pressure-mean-error 0.20] [--t-end 0.0022]

w_B = (u_B - u_rigid) . n_in, u_rigid = (0, -V t) (the outer ends' motion), n_in = (-sin beta, cos beta) the
right panel's normal towards the inside of the wedge (positive when the panel bows in, as in the tables).
wB_error: the largest |w_B - w_analytical| at the analytical curve's samples up to --t-end, over the analytical
w_B at --t-end (its largest value). p_A = the keel node's vertical interface force / its tributary length (one
element length: the keel joins two elements). keel_pressure_mean_error: |mean p_A / mean p_analytical - 1| over
the analytical curve's time span (both as time averages, trapezoidal).

Writes RUN_DIR/wedge_elastic_metrics.json and RUN_DIR/wedge_elastic.png; prints one line per check,
`NAME = VALUE (<= LIMIT): pass|FAIL`; exit 1 if one fails, 2 on a missing or malformed input.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

BETA = math.radians(10.0)
V = 30.0
PANEL = 0.6 / math.cos(BETA)


def fail_input(msg):
    print(f"wedge_elastic_analysis: {msg}", file=sys.stderr)
    sys.exit(2)


def table(path, scale=1.0):
    if not os.path.exists(path):
        fail_input(f"{path}: missing")
    d = np.loadtxt(path, delimiter=",", ndmin=2)
    if d.shape[1] != 2:
        fail_input(f"{path}: expected two columns")
    d = d[np.argsort(d[:, 0])]
    return d[:, 0], d[:, 1] * scale


def history(run):
    path = os.path.join(run, "fe", "history.csv")
    if not os.path.exists(path):
        fail_input(f"{path}: missing")
    with open(path) as fh:
        lines = [ln for ln in fh if not ln.startswith("#")]
    names = [s.strip().split(" ")[0] for s in lines[0].split(",")]  # "t [s]" -> "t"
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:] if ln.strip()])
    for key in ("t", "b_ux", "b_uy", "keel_fy"):
        if key not in names:
            fail_input(f"{path}: no column '{key}'")
    col = {k: data[:, names.index(k)] for k in names}
    keep = col["phase"] > 0.5 if "phase" in col else np.ones(len(data), bool)
    t, idx = np.unique(col["t"][keep][::-1], return_index=True)  # a repeated time keeps the last row
    return t, {k: v[keep][::-1][idx] for k, v in col.items()}


def time_mean(t, y, t0, t1):
    tt = np.linspace(t0, t1, 2001)
    return float(np.trapz(np.interp(tt, t, y), tt) / (t1 - t0))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--case-dir", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cases",
                                                      "wedge_elastic_10deg_2d"))
    ap.add_argument("--max-wb-error", type=float, default=0.15)
    ap.add_argument("--max-keel-pressure-mean-error", type=float, default=0.20)
    ap.add_argument("--t-end", type=float, default=0.0022)
    ap.add_argument("--elements", type=int, default=122, help="elements per panel (the keel's tributary length is one)")
    ap.add_argument("--no-plot", action="store_true")
    ap.add_argument("--only", choices=("wB_error", "keel_pressure_mean_error"),
                    help="check (and exit on) this metric only; the other is still computed and written")
    a = ap.parse_args()

    t, h = history(a.run)
    w_b = (h["b_ux"] * -math.sin(BETA) + (h["b_uy"] + V * t) * math.cos(BETA))
    p_a = h["keel_fy"] / (PANEL / a.elements)

    ref = lambda name, s=1.0: table(os.path.join(a.case_dir, name), s)  # noqa: E731
    tw, ww = ref("y_displacement_analytical.csv")
    tp, pp = ref("pressure_point_A_analytical.csv", 1e7)
    if t[-1] < a.t_end:
        fail_input(f"the run ends at {t[-1]:.6g} s, before --t-end {a.t_end} s")
    sel = tw <= a.t_end + 1e-12
    w_ref_end = float(np.interp(a.t_end, tw, ww))
    dev = np.abs(np.interp(tw[sel], t, w_b) - ww[sel])
    wb_error = float(np.max(dev) / abs(w_ref_end))
    wb_rms = float(np.sqrt(np.mean(dev ** 2)) / abs(w_ref_end))
    t0, t1 = float(tp[0]), float(min(tp[-1], t[-1]))
    mean_sim, mean_ref = time_mean(t, p_a, t0, t1), time_mean(tp, pp, t0, t1)
    keel_err = abs(mean_sim / mean_ref - 1.0)

    m = {
        "wB_error": {"value": wb_error, "tolerance": a.max_wb_error, "pass": wb_error <= a.max_wb_error,
                     "note": f"max |w_B - analytical| to {a.t_end} s over the analytical w_B there ({w_ref_end:.4g} m)"},
        "wB_rms_error": {"value": wb_rms, "note": "RMS of the same, over the same"},
        "wB_at_t_end": {"value": float(np.interp(a.t_end, t, w_b)), "reference": w_ref_end, "unit": "m"},
        "keel_pressure_mean_error": {"value": keel_err, "tolerance": a.max_keel_pressure_mean_error,
                                     "pass": keel_err <= a.max_keel_pressure_mean_error,
                                     "note": f"time mean of p_A over {t0:.4g}-{t1:.4g} s: {mean_sim:.4g} Pa against "
                                             f"{mean_ref:.4g} Pa (analytical)"},
        "keel_pressure_mean": {"value": mean_sim, "reference": mean_ref, "unit": "Pa"},
    }
    with open(os.path.join(a.run, "wedge_elastic_metrics.json"), "w") as fh:
        json.dump(m, fh, indent=2)

    if not a.no_plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
        ax[0].plot(t * 1e3, w_b * 1e3, "k-", label="wavestrike (SPH + FE beams)")
        ax[0].plot(tw * 1e3, ww * 1e3, "b--", label="analytical (Scolan 2004)")
        for f, lab in (("y_displacement_fourey_2010_sph_fem.csv", "SPH-FEM Fourey 2010"),
                       ("y_displacement_li_2015_sph_fem.csv", "SPH-FEM Li 2015")):
            tt, yy = ref(f)
            ax[0].plot(tt * 1e3, yy * 1e3, ":", label=lab)
        ax[0].fill_between(tw[sel] * 1e3, (ww[sel] - 0.15 * w_ref_end) * 1e3, (ww[sel] + 0.15 * w_ref_end) * 1e3,
                           color="b", alpha=0.1, label="analytical +- 15 % of w_B(2.2 ms)")
        ax[0].set_xlabel("t [ms]")
        ax[0].set_ylabel("w_B [mm]")
        ax[0].set_title(f"mid-panel deflection: wB_error {wb_error:.3f}")
        ax[0].set_xlim(0, t[-1] * 1e3)
        ax[0].legend(fontsize=8)
        ax[1].plot(t * 1e3, p_a / 1e6, "k-", lw=0.8, label="wavestrike keel node force / tributary length")
        ax[1].plot(tp * 1e3, pp / 1e6, "b--", label="analytical")
        for f, lab in (("pressure_point_A_khayyer_2018_sph.csv", "SPH Khayyer 2018"),
                       ("pressure_point_A_oger_2010_sph.csv", "SPH Oger 2010")):
            tt, yy = ref(f, 1e7)
            ax[1].plot(tt * 1e3, yy / 1e6, ":", label=lab)
        ax[1].axhline(mean_ref / 1e6, color="b", lw=0.6)
        ax[1].axhline(mean_sim / 1e6, color="k", lw=0.6)
        ax[1].set_xlabel("t [ms]")
        ax[1].set_ylabel("p_A [MPa]")
        ax[1].set_title(f"keel pressure: mean error {keel_err:.3f}")
        ax[1].set_xlim(0, t[-1] * 1e3)
        ax[1].legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(a.run, "wedge_elastic.png"), dpi=110)

    failed = False
    for name in (a.only,) if a.only else ("wB_error", "keel_pressure_mean_error"):
        ok = m[name]["pass"]
        failed |= not ok
        print(f"{name} = {m[name]['value']:.4f} (<= {m[name]['tolerance']}): {'pass' if ok else 'FAIL'}")
    print(f"w_B at {a.t_end} s: {m['wB_at_t_end']['value']:.5g} m (analytical {w_ref_end:.5g} m); "
          f"mean p_A {mean_sim:.4g} Pa (analytical {mean_ref:.4g} Pa)")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
