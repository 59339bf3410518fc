#!/usr/bin/env python3
"""Bitwise check of a coupled job with the SPH decomposed over MPI ranks (issue 15).

Runs a coupled case through the launcher (`wavestrike run CASE --sph-ranks R`) with one SPH process (the
reference) and with R SPH ranks for every R of --ranks, and compares byte for byte what the structure
received and did (fe/history.csv: the node forces sent by the SPH drive it) and what the SPH wrote
(sph/history.csv with the contact force, work and crossing columns, sph/probes.csv where present, every
dataset and attribute of sph/particles.h5, sph/relaxed.h5 and sph/restart.h5). Each decomposed run must
have had interface terms on at least two ranks (else the gather of the node forces would not be tested).
With --resume R, a job stopped at half time by one SPH process is resumed once by one process and once by
R ranks, and the two resumed jobs are compared the same way (--ranks may then be empty). With
--interface boundary_particles the case's structure enters the fluid's sums as boundary particles.
Prints one PASS/FAIL line per comparison and exits 1 on any FAIL.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_rank_decomposition import compare  # noqa: E402  (the same byte-for-byte comparison)

FILES = ["fe/history.csv", "sph/history.csv", "sph/particles.h5", "sph/restart.h5"]
OPTIONAL = ["sph/probes.csv", "sph/relaxed.h5"]


def launch(a, case, out, ranks, extra=()):
    shutil.rmtree(out, ignore_errors=True)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMP_WAIT_POLICY="PASSIVE")
    cmd = [a.launcher, "run", case, "--out", out, "--sph-ranks", str(ranks), "--cores", str(a.cores),
           "--timeout", str(int(a.timeout))] + list(extra)
    r = subprocess.run(cmd, env=env, timeout=a.timeout + 60, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    if r.returncode != 0:
        print(r.stdout[-4000:])
        print(f"FAIL: exit {r.returncode}: {' '.join(cmd)}")
        sys.exit(1)


def files_of(ref):
    return FILES + [f for f in OPTIONAL if os.path.exists(os.path.join(ref, f))]


def check_terms(out, ranks, label):
    with open(os.path.join(out, "sph", "summary.json")) as f:
        s = json.load(f)
    per = s.get("decomposition", {}).get("per_rank", [])
    with_terms = sum(1 for r in per if r.get("interface_terms_sent", 0) > 0)
    ok = len(per) == ranks and with_terms >= 2
    print(f"{'PASS' if ok else 'FAIL'}: {label}: {len(per)} SPH ranks, {with_terms} of them with interface terms "
          f"(need {ranks} ranks and >= 2 with terms)")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--launcher", required=True, help="build/bin/wavestrike")
    ap.add_argument("--case", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--ranks", type=int, nargs="*", default=[2, 4])
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--interface", choices=["contact_potential", "boundary_particles"])
    ap.add_argument("--resume", type=int, metavar="R", help="resume a 1-process job's restart on R SPH ranks")
    ap.add_argument("--timeout", type=float, default=150)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    text = open(a.case).read()
    if a.interface:
        text = re.sub(r"^structure:", f"interface: {a.interface}\nstructure:", text, count=1, flags=re.M)
    case = os.path.join(a.out, "case.yaml")
    open(case, "w").write(text)

    ok = True
    ref = os.path.join(a.out, "ranks1")
    if a.ranks:
        launch(a, case, ref, 1)
    for r in a.ranks:
        d = os.path.join(a.out, f"ranks{r}")
        launch(a, case, d, r)
        ok = compare(ref, d, files_of(ref), f"{r} SPH ranks") and ok
        ok = check_terms(d, r, f"{r} SPH ranks") and ok
    if a.resume:
        end = float(re.search(r"^\s*end:\s*([0-9.eE+-]+)", text, flags=re.M).group(1))
        part = os.path.join(a.out, "part.yaml")
        open(part, "w").write(re.sub(r"^(\s*end:\s*)[0-9.eE+-]+", rf"\g<1>{end / 2:g}", text, count=1, flags=re.M))
        launch(a, part, os.path.join(a.out, "part"), 1)
        r = a.resume
        launch(a, case, os.path.join(a.out, "resumed1"), 1, ["--resume", os.path.join(a.out, "part")])
        launch(a, case, os.path.join(a.out, f"resumed{r}"), r, ["--resume", os.path.join(a.out, "part")])
        files = [f for f in files_of(os.path.join(a.out, "resumed1")) if f != "sph/relaxed.h5"]
        ok = compare(os.path.join(a.out, "resumed1"), os.path.join(a.out, f"resumed{r}"), files,
                     f"resumed on {r} SPH ranks (a 1-process job's restart)") and ok
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
