#!/usr/bin/python3
"""Runs cases/elastic_gate_2d (coupled) and checks the gate tip against the Antoci et al. (2007) experiment.

Usage: /usr/bin/python3 scripts/check_elastic_gate.py LAUNCHER CASE.yaml OUT_DIR [--job-timeout S] [--expect-miss]

Reads OUT_DIR/fe/history.csv (tip_ux, tip_uy [m]) and the experiment's tip ux CSV beside the case
(a copy of ../shared/reference-data/elastic_gate_antoci2007/antoci2007_experiment_tip_x_displacement.csv),
and computes, independently of the FE's own metrics:
  * tip_ux_peak: the largest tip_ux; must lie in [0.038, 0.050] m (the experiment 46.4 mm, published
    SPH-FEM results 39-43 mm);
  * tip_ux_rms_error: RMS over the experiment's 9 samples (0.04-0.36 s) of tip_ux, linearly interpolated
    at the sample times, minus the measured ux; must be <= 0.012 m.
It also checks that the FE's summary.json reports the same two figures (to 1e-9 m). Exit 0 when all hold.

--expect-miss: the case's known shortfall against the experiment (cases/elastic_gate_2d/README.md): exit 0
only if the job ran, the figures agree with summary.json, at least one of the two targets is missed, and
the peak still agrees with the published SPH-FEM result it resembles (Yang et al. 2012, peak 39.3 mm in
the CSV beside the case) within 10 %. Exit 1 when the targets are met (then the expected-failure mark is
stale: drop the flag) or when anything else fails.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import numpy as np

PEAK_RANGE = (0.038, 0.050)  # m
RMS_MAX = 0.012  # m


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header = [h.split(" [")[0].strip() for h in rows[0]]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return header, data


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("launcher")
    ap.add_argument("case")
    ap.add_argument("out")
    ap.add_argument("--job-timeout", type=int, default=900)
    ap.add_argument("--expect-miss", action="store_true")
    a = ap.parse_args()
    rc = subprocess.call([a.launcher, "run", a.case, "--out", a.out, "--timeout", str(a.job_timeout)])
    if rc != 0:
        sys.exit(f"{a.case}: the job failed (exit {rc})")
    header, hist = read_csv(os.path.join(a.out, "fe", "history.csv"))
    t = hist[:, header.index("t")]
    transient = hist[:, header.index("phase")] == 1
    t, ux, uy = t[transient], hist[transient, header.index("tip_ux")], hist[transient, header.index("tip_uy")]
    _, exp = read_csv(os.path.join(os.path.dirname(os.path.abspath(a.case)),
                                   "antoci2007_experiment_tip_x_displacement.csv"))
    if exp.shape[0] != 9 or t[-1] < exp[-1, 0]:
        sys.exit(f"expected 9 experiment samples within the run (run ends at {t[-1]:.3f} s)")
    peak, t_peak = ux.max(), t[ux.argmax()]
    rms = float(np.sqrt(np.mean((np.interp(exp[:, 0], t, ux) - exp[:, 1]) ** 2)))
    print(f"tip_ux_peak {peak * 1e3:.2f} mm at t = {t_peak:.3f} s (experiment 46.4 mm at 0.16 s; "
          f"pass range {PEAK_RANGE[0] * 1e3:.0f}-{PEAK_RANGE[1] * 1e3:.0f} mm)")
    print(f"tip_ux_rms_error {rms * 1e3:.2f} mm against the experiment (limit {RMS_MAX * 1e3:.0f} mm)")
    print(f"tip_uy peak {uy.max() * 1e3:.2f} mm at t = {t[uy.argmax()]:.3f} s (experiment 17.1 mm at 0.16 s)")
    s = json.load(open(os.path.join(a.out, "summary.json")))
    fe = s.get("metrics", {}).get("fe", {})
    ok = s.get("status") == "ok"
    for name, mine in (("tip_ux_peak", peak), ("tip_ux_rms_error", rms)):
        reported = fe.get(name, {}).get("value")
        if reported is None or abs(reported - mine) > 1e-9:
            print(f"FAIL: summary.json fe.{name} = {reported}, this script computes {mine}")
            ok = False
    print(f"wall time {s.get('wall_time_s', 0):.1f} s, {s.get('windows')} windows, mean n_sub {s.get('mean_n_sub')}")
    met = PEAK_RANGE[0] <= peak <= PEAK_RANGE[1] and rms <= RMS_MAX
    if not a.expect_miss:
        print("pass" if ok and met else "FAIL")
        sys.exit(0 if ok and met else 1)
    _, yang = read_csv(os.path.join(os.path.dirname(os.path.abspath(a.case)),
                                    "numerical_ref_x_displacement_yang_2012_sph_fem.csv"))
    yang_peak = yang[:, 1].max()
    near_yang = abs(peak - yang_peak) <= 0.10 * yang_peak
    print(f"Yang et al. (2012) SPH-FEM peak {yang_peak * 1e3:.2f} mm: this run {100 * (peak / yang_peak - 1):+.1f} %")
    if met:
        print("FAIL: the targets are now met; the expected-failure mark is stale (drop --expect-miss)")
    elif not near_yang:
        print("FAIL: the peak is more than 10 % from the published SPH-FEM result")
    else:
        print("known shortfall against the experiment, as documented (cases/elastic_gate_2d/README.md)")
    sys.exit(0 if ok and not met and near_yang else 1)


if __name__ == "__main__":
    main()
