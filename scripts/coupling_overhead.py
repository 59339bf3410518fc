#!/usr/bin/python3
"""Coupling overhead of the coupled job: runs cases with `wavestrike run` at chosen core counts and prints
(and writes as CSV) the wall time, the coupled loop's critical path (per window, the longer of the SPH's
and the FE's compute time), the overhead fraction beyond it (messages, the coupler's work, the time a
sleeping process takes to wake), the SPH's thread count after its timing trials, and the mean n_sub.

  /usr/bin/python3 scripts/coupling_overhead.py [--cases A.yaml,B.yaml] [--cores 1,2] [--out DIR]

On a machine with fewer cores than busy processes the figure includes the time processes wait for a core;
`--cores 1` on a 2-core machine gives the SPH one thread and leaves the other core to the coupler and the
FE, the nearest this machine comes to every process having its own core. Wall times are the machine's
own: rerun the baseline in the same session before comparing.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_CASES = ["cases/wall_push_2d/case.yaml", "cases/rising_cylinder/dp_0.100.yaml", "cases/elastic_gate_2d/case.yaml"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", default=",".join(DEFAULT_CASES))
    ap.add_argument("--cores", default="1,2")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "coupling_overhead"))
    ap.add_argument("--launcher", default=os.path.join(ROOT, "build", "bin", "wavestrike"))
    ap.add_argument("--timeout", type=float, default=900)
    args = ap.parse_args()
    rows = []
    for case in args.cases.split(","):
        for cores in [int(c) for c in args.cores.split(",")]:
            name = os.path.basename(os.path.dirname(case)) + "_" + os.path.splitext(os.path.basename(case))[0]
            out = os.path.join(args.out, f"{name}_cores{cores}")
            cmd = [args.launcher, "run", os.path.join(ROOT, case), "--out", out, "--cores", str(cores),
                   "--timeout", str(int(args.timeout))]
            r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if r.returncode != 0:
                print(f"{case} --cores {cores}: exit {r.returncode}\n{r.stderr[-2000:]}", file=sys.stderr)
                continue
            s = json.load(open(os.path.join(out, "summary.json")))
            c = json.load(open(os.path.join(out, "coupler", "summary.json")))
            loop = c["wall"]["coupler"]["loop_s"]
            row = {"case": case, "cores": cores, "sph_threads": s.get("sph_threads_used"), "windows": s["windows"],
                   "mean_n_sub": round(s["mean_n_sub"], 2), "wall_s": round(s["wall_time_s"], 2),
                   "loop_s": round(loop, 2), "critical_compute_s": round(c["wall"]["critical_compute_s"], 2),
                   "sph_compute_s": round(c["wall"]["sph"]["compute_s"], 2),
                   "fe_compute_s": round(c["wall"]["fe"]["compute_s"], 2),
                   "us_per_window_overhead": round(1e6 * (loop - c["wall"]["critical_compute_s"]) / s["windows"], 1),
                   "coupling_overhead_fraction": round(s["coupling_overhead_fraction"], 4)}
            rows.append(row)
            print(" ".join(f"{k}={v}" for k, v in row.items()), flush=True)
    if rows:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, "coupling_overhead.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
        print(f"wrote {os.path.join(args.out, 'coupling_overhead.csv')}")


if __name__ == "__main__":
    main()
