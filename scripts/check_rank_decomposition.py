#!/usr/bin/env python3
"""Bitwise check of the SPH decomposed over MPI ranks (issue 15).

Runs a fluid-only case for a number of steps in one process (1 thread: the reference) and under
`mpirun -np R` for every R of --ranks and T of --threads, and compares every dataset and attribute of
restart.h5 and particles.h5, and history.csv, byte for byte with the reference. With --restart it also
checks that a restart written by 2 ranks continues bitwise on 1, and one written by 1 process on 2.
With --require-migration, some decomposed run must have migrated particles between ranks (else the
check would not test migration). Prints one PASS/FAIL line per comparison and exits 1 on any FAIL.
"""
import argparse
import json
import os
import subprocess
import sys

import h5py
import numpy as np


def run(cmd, timeout):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMP_WAIT_POLICY="PASSIVE")
    r = subprocess.run(cmd, env=env, timeout=timeout, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        print(r.stdout[-4000:])
        print(f"FAIL: exit {r.returncode}: {' '.join(cmd)}")
        sys.exit(1)


def h5_items(path):
    items = {}

    def visit(name, obj):
        for k, v in obj.attrs.items():
            items[f"{name}@{k}"] = np.asarray(v).tobytes()
        if isinstance(obj, h5py.Dataset):
            items[name] = np.asarray(obj[()]).tobytes()

    with h5py.File(path, "r") as f:
        for k, v in f.attrs.items():
            items[f"/@{k}"] = np.asarray(v).tobytes()
        f.visititems(visit)
    return items


def compare(ref_dir, dir_, files, label):
    ok = True
    for name in files:
        a, b = os.path.join(ref_dir, name), os.path.join(dir_, name)
        if name.endswith(".h5"):
            ia, ib = h5_items(a), h5_items(b)
            diff = sorted(k for k in set(ia) | set(ib) if ia.get(k) != ib.get(k))
            same = not diff
            what = f"{len(ia)} datasets/attributes" if same else f"differ: {diff[:6]}"
        else:
            same = open(a, "rb").read() == open(b, "rb").read()
            what = "bytes"
        print(f"{'PASS' if same else 'FAIL'}: {label}: {name} identical to the 1-process run ({what})")
        ok = ok and same
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--sph", required=True)
    ap.add_argument("--mpirun", default="mpirun")
    ap.add_argument("--case", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--ranks", type=int, nargs="+", default=[2, 4])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--restart", action="store_true")
    ap.add_argument("--require-migration", action="store_true",
                    help="FAIL unless some decomposed run migrated particles between ranks")
    ap.add_argument("--timeout", type=float, default=120)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    t = int(a.timeout)

    def sph(out, threads, steps, extra=()):
        return [a.sph, a.case, "--out", out, "--threads", str(threads), "--max-steps", str(steps), "--no-plots", *extra]

    def mpi(ranks, threads, cmd):
        return [a.mpirun, "--oversubscribe", "--timeout", str(t), "--mca", "mpi_yield_when_idle", "1", "-np", str(ranks), "env",
                f"OMP_NUM_THREADS={threads}", *cmd]

    ref = os.path.join(a.out, "ref")
    run(sph(ref, 1, a.steps), a.timeout)
    files = ["restart.h5", "particles.h5", "history.csv"]
    if os.path.exists(os.path.join(ref, "relaxed.h5")):
        files.append("relaxed.h5")  # the state at the end of the dynamic relaxation
    ok = True
    total_migrated = 0
    for r in a.ranks:
        for th in a.threads:
            d = os.path.join(a.out, f"ranks{r}_threads{th}")
            run(mpi(r, th, sph(d, th, a.steps)), a.timeout)
            ok = compare(ref, d, files, f"{r} ranks x {th} threads") and ok
            if r > 1:
                s = json.load(open(os.path.join(d, "summary.json")))
                per = s["decomposition"]["per_rank"]
                migrated = sum(p["migrated"] for p in per)
                exch = max(p["exchange_s"] for p in per)
                step = max(p["step_s"] for p in per)
                total_migrated += migrated
                print(f"{r} ranks x {th} threads: {int(migrated)} particle migrations, "
                      f"{int(sum(p['ghosts_sent'] for p in per))} ghosts sent, owned fluid "
                      f"{[int(p['owned_fluid']) for p in per]}, exchange {exch:.3f} s of {step:.3f} s step time")
    if a.require_migration:
        print(f"{'PASS' if total_migrated > 0 else 'FAIL'}: {int(total_migrated)} migrations in the decomposed runs")
        ok = ok and total_migrated > 0
    if a.restart:
        half = a.steps // 2
        # 2 ranks write the restart, 1 process continues it.
        d2 = os.path.join(a.out, "restart_by_2")
        run(mpi(2, 1, sph(d2, 1, half)), a.timeout)
        d1 = os.path.join(a.out, "continued_on_1")
        run(sph(d1, 1, a.steps - half, ["--restart", os.path.join(d2, "restart.h5")]), a.timeout)
        ok = compare(ref, d1, ["restart.h5"], "restart by 2 ranks, continued on 1") and ok
        # 1 process writes it, 2 ranks continue it.
        e1 = os.path.join(a.out, "restart_by_1")
        run(sph(e1, 1, half), a.timeout)
        e2 = os.path.join(a.out, "continued_on_2")
        run(mpi(2, 2, sph(e2, 2, a.steps - half, ["--restart", os.path.join(e1, "restart.h5")])), a.timeout)
        ok = compare(ref, e2, ["restart.h5"], "restart by 1 process, continued on 2 ranks") and ok
        ok = compare(d2, e1, ["restart.h5"], "restart file written by 2 ranks and by 1 process") and ok
    print("PASS: decomposed runs bitwise identical" if ok else "FAIL: decomposed runs differ")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
