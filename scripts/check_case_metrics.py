#!/usr/bin/python3
"""Runs one case with `wavestrike run` and checks every metric it reports against its reference.

Usage: /usr/bin/python3 scripts/check_case_metrics.py LAUNCHER CASE.yaml OUT_DIR
Prints each metric (value, reference, tolerance, pass) of every participant and exits 0 only if the job
succeeded and all metrics pass; used by the opt-in ctest label `validation_long` (coupled cases that take
minutes to tens of minutes: `ctest --preset validation-long`).
"""
import json
import subprocess
import sys

launcher, case, out = sys.argv[1:4]
rc = subprocess.call([launcher, "run", case, "--out", out])
if rc != 0:
    sys.exit(f"{case}: the job failed (exit {rc})")
s = json.load(open(f"{out}/summary.json"))
ok = s.get("status") == "ok"
for role, metrics in s.get("metrics", {}).items():
    for name, m in metrics.items():
        if m.get("reference") is None:
            continue
        print(f"{role}.{name}: {m['value']:.6g} {m.get('unit', '')} (reference {m['reference']:.6g} "
              f"+- {m.get('tolerance')}) {'pass' if m['pass'] else 'FAIL'}")
        ok = ok and bool(m["pass"])
print(f"wall time {s.get('wall_time_s', 0):.1f} s, {s.get('windows')} windows, mean n_sub {s.get('mean_n_sub')}")
sys.exit(0 if ok else 1)
