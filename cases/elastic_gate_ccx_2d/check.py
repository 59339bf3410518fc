#!/usr/bin/python3
"""Checks a run of elastic_gate_ccx_2d (the gate in CalculiX) against the Antoci et al. (2007) experiment,
with the same two targets as ../elastic_gate_2d (scripts/check_elastic_gate.py):
  * tip_ux_peak: the largest horizontal displacement of the gate's free end, in [0.038, 0.050] m;
  * tip_ux_rms_error: RMS over the experiment's 9 samples (0.04-0.36 s) of the run's tip ux (linearly
    interpolated) minus the measured one, <= 0.012 m.
The tip is node 4 of gate.inp (the middle of the free end, z = 0), column 4_x of OUT/fe/interface.csv
(wavestrike-ccx writes every interface node's position at the case's output times).
Usage: /usr/bin/python3 check.py OUT_DIR        Prints one PASS or FAIL line per target; exit 0 when both pass.
"""
import csv
import json
import os
import sys

import numpy as np

PEAK_RANGE = (0.038, 0.050)  # m
RMS_MAX = 0.012  # m
TIP = "4_x"

here = os.path.dirname(os.path.abspath(__file__))
out = sys.argv[1]
with open(os.path.join(out, "fe", "interface.csv")) as f:
    rows = list(csv.reader(f))
col = rows[0].index(TIP)
data = np.array([[float(r[0]), float(r[col])] for r in rows[1:]])
t, ux = data[:, 0], data[:, 1] - data[0, 1]
with open(os.path.join(here, "antoci2007_experiment_tip_x_displacement.csv")) as f:
    exp = np.array([[float(v) for v in r] for r in csv.reader(f) if r and not r[0].startswith("#") and not r[0].startswith("t [")])
peak = ux.max()
rms = float(np.sqrt(np.mean((np.interp(exp[:, 0], t, ux) - exp[:, 1]) ** 2)))
ok_peak = PEAK_RANGE[0] <= peak <= PEAK_RANGE[1]
ok_rms = rms <= RMS_MAX
print(f"tip_ux_peak = {peak * 1e3:.2f} mm at t = {t[ux.argmax()]:.3f} s (target {PEAK_RANGE[0] * 1e3:.0f}-{PEAK_RANGE[1] * 1e3:.0f} mm; "
      f"experiment 46.4 mm): {'PASS' if ok_peak else 'FAIL'}")
print(f"tip_ux_rms_error = {rms * 1e3:.2f} mm over {len(exp)} samples (target <= {RMS_MAX * 1e3:.0f} mm): {'PASS' if ok_rms else 'FAIL'}")
try:
    s = json.load(open(os.path.join(out, "fe", "summary.json")))
    print(f"FE: {s.get('ccx_increments')} ccx increments, {s.get('ccx_wall_s', 0):.1f} s in ccx, "
          f"{1e3 * s.get('ccx_wall_s_per_increment', 0):.2f} ms per increment; {s.get('windows')} windows")
except (OSError, ValueError):
    pass
if not (ok_peak and ok_rms):
    print("elastic_gate_ccx_2d: FAIL")
    sys.exit(1)
print("elastic_gate_ccx_2d: PASS")
